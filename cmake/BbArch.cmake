# The instruction set every beliefbench target is compiled for (BB_ARCH), applied in one place:
# the top-level CMakeLists.txt includes this file before it adds any target, so the flags reach
# every library, test and benchmark alike (Eigen's packet size and alignment must agree across all
# the objects of one program).
#
#   native     -march=native: every extension of the configuring machine (the default)
#   x86-64-v3  AVX2, FMA, BMI1/2, F16C, LZCNT, MOVBE (Haswell, Zen and later)
#   x86-64-v2  SSE3 to SSE4.2, POPCNT (Nehalem, Bulldozer and later)
#   portable   no flag: the compiler's default, SSE2 on x86-64
#
# A flag the compiler rejects (another architecture, another compiler) falls back to portable
# with a message. Sets, for the rest of the build:
#   BB_INSTRUCTION_SET   "native (x86-64-v4: avx512f avx2 fma)": what was asked and what it means
#   BB_CPU_FEATURES      the CPU features the compiled code may use, as the check at start-up
#                        names them (core/src/cpu_check.cc)
#   BB_ARCH_BASELINE     the flag that compiles a file for the baseline of the architecture (the
#                        start-up check, which must run on a CPU without the features)
#
# Floating-point contraction: -ffp-contract=off for every target, stated explicitly (GCC's ISO mode
# implies it, Clang's default is "on"), so no scalar a * b + c is ever fused. Eigen's vectorised
# kernels call FMA intrinsics when __FMA__ is defined: a build with FMA rounds some products
# differently from one without, so results may differ in the last bits between builds with other
# flags, but within one build every thread count runs the same instructions on the same data and
# gives bit-identical results (docs/architecture.md, "Determinism").
include(CheckCXXCompilerFlag)

set(BB_ARCH native CACHE STRING "Instruction set: native, x86-64-v3, x86-64-v2 or portable")
set_property(CACHE BB_ARCH PROPERTY STRINGS native x86-64-v3 x86-64-v2 portable)

if(BB_ARCH STREQUAL "native")
  set(bb_arch_flag -march=native)
elseif(BB_ARCH STREQUAL "x86-64-v3" OR BB_ARCH STREQUAL "x86-64-v2")
  set(bb_arch_flag -march=${BB_ARCH})
elseif(BB_ARCH STREQUAL "portable")
  set(bb_arch_flag "")
else()
  message(FATAL_ERROR "BB_ARCH=${BB_ARCH}: not one of native, x86-64-v3, x86-64-v2, portable")
endif()

set(bb_arch_applied ${BB_ARCH})
if(bb_arch_flag)
  # The result is cached per flag, so a second configure does not compile the test again.
  string(MAKE_C_IDENTIFIER "BB_CXX_ACCEPTS${bb_arch_flag}" bb_arch_check)
  check_cxx_compiler_flag(${bb_arch_flag} ${bb_arch_check})
  if(NOT ${bb_arch_check})
    message(STATUS "BB_ARCH=${BB_ARCH}: ${CMAKE_CXX_COMPILER_ID} does not accept ${bb_arch_flag} "
                   "on ${CMAKE_SYSTEM_PROCESSOR}; building portable binaries instead")
    set(bb_arch_flag "")
    set(bb_arch_applied portable)
  endif()
endif()

# The macros the compiler predefines with the flag: the extensions it may emit code for.
execute_process(
  COMMAND ${CMAKE_CXX_COMPILER} ${bb_arch_flag} -dM -E -x c++ /dev/null
  OUTPUT_VARIABLE bb_arch_macros
  ERROR_QUIET
  RESULT_VARIABLE bb_arch_rc)
if(NOT bb_arch_rc EQUAL 0)
  set(bb_arch_macros "")
endif()
macro(bb_arch_has macro_name out)
  if(bb_arch_macros MATCHES "#define ${macro_name} ")
    set(${out} TRUE)
  else()
    set(${out} FALSE)
  endif()
endmacro()

# Feature macro -> the CPU feature's name at start-up, in the order the check reports them.
set(bb_feature_macros
    __SSE3__ sse3 __SSSE3__ ssse3 __SSE4_1__ sse4.1 __SSE4_2__ sse4.2 __POPCNT__ popcnt
    __AVX__ avx __AVX2__ avx2 __FMA__ fma __F16C__ f16c __BMI__ bmi __BMI2__ bmi2
    __LZCNT__ lzcnt __MOVBE__ movbe __AVXVNNI__ avxvnni
    __AVX512F__ avx512f __AVX512CD__ avx512cd __AVX512DQ__ avx512dq __AVX512BW__ avx512bw
    __AVX512VL__ avx512vl __AVX512IFMA__ avx512ifma __AVX512VBMI__ avx512vbmi
    __AVX512VBMI2__ avx512vbmi2 __AVX512VNNI__ avx512vnni __AVX512BITALG__ avx512bitalg
    __AVX512VPOPCNTDQ__ avx512vpopcntdq __AVX512BF16__ avx512bf16
    __AVX512VP2INTERSECT__ avx512vp2intersect)
set(BB_CPU_FEATURES "")
list(LENGTH bb_feature_macros bb_n)
math(EXPR bb_last "${bb_n} - 1")
foreach(i RANGE 0 ${bb_last} 2)
  math(EXPR j "${i} + 1")
  list(GET bb_feature_macros ${i} macro_name)
  list(GET bb_feature_macros ${j} feature)
  bb_arch_has(${macro_name} has)
  if(has)
    list(APPEND BB_CPU_FEATURES ${feature})
  endif()
endforeach()

# What the features amount to: the highest x86-64 microarchitecture level they cover, and the
# extensions that decide Eigen's kernels (the widest vector unit, and FMA).
set(bb_v2 sse3 ssse3 sse4.1 sse4.2 popcnt)
set(bb_v3 ${bb_v2} avx avx2 bmi bmi2 f16c fma lzcnt movbe)
set(bb_v4 ${bb_v3} avx512f avx512bw avx512cd avx512dq avx512vl)
function(bb_covers level out)
  set(${out} TRUE PARENT_SCOPE)
  foreach(feature IN LISTS ${level})
    if(NOT feature IN_LIST BB_CPU_FEATURES)
      set(${out} FALSE PARENT_SCOPE)
    endif()
  endforeach()
endfunction()
bb_arch_has(__x86_64__ bb_x86_64)
if(NOT bb_x86_64)
  set(bb_level "${CMAKE_SYSTEM_PROCESSOR}")
else()
  bb_covers(bb_v4 v4)
  bb_covers(bb_v3 v3)
  bb_covers(bb_v2 v2)
  if(v4)
    set(bb_level x86-64-v4)
  elseif(v3)
    set(bb_level x86-64-v3)
  elseif(v2)
    set(bb_level x86-64-v2)
  else()
    set(bb_level "x86-64 baseline")
  endif()
endif()
set(bb_headline "")
foreach(feature avx512f avx2 avx sse4.2)
  if(feature IN_LIST BB_CPU_FEATURES)
    list(APPEND bb_headline ${feature})
    break()
  endif()
endforeach()
if(avx512f IN_LIST bb_headline AND avx2 IN_LIST BB_CPU_FEATURES)
  list(APPEND bb_headline avx2)
endif()
if(fma IN_LIST BB_CPU_FEATURES)
  list(APPEND bb_headline fma)
endif()
list(JOIN bb_headline " " bb_headline)
if(bb_headline STREQUAL "")
  if(bb_x86_64)
    set(BB_INSTRUCTION_SET "${bb_arch_applied} (${bb_level}, SSE2)")
  else()
    set(BB_INSTRUCTION_SET "${bb_arch_applied} (${bb_level})")
  endif()
else()
  set(BB_INSTRUCTION_SET "${bb_arch_applied} (${bb_level}: ${bb_headline})")
endif()
message(STATUS "beliefbench instruction set: ${BB_INSTRUCTION_SET}")

set(BB_ARCH_BASELINE "")
if(bb_arch_flag AND bb_x86_64)
  # The last -march wins, -march=native's expansion included.
  set(BB_ARCH_BASELINE -march=x86-64 -mtune=generic)
endif()

add_compile_options(${bb_arch_flag} -ffp-contract=off)
if(bb_arch_flag STREQUAL "-march=native")
  # ccache hashes the command line, and "-march=native" reads the same on every CPU: a cache shared
  # by (or copied between) machines with other CPUs would hand out objects built for the wrong one
  # (a known ccache limitation). A digest of what the flag expands to here makes the command
  # lines differ.
  string(MD5 bb_native_digest "${bb_arch_macros}")
  string(SUBSTRING ${bb_native_digest} 0 12 bb_native_digest)
  add_compile_definitions(BB_NATIVE_CPU_DIGEST=${bb_native_digest})
endif()

# The header core/src/instruction_set.cc reads (rewritten only when its text changes).
set(BB_CPU_FEATURE_LIST "")
foreach(feature IN LISTS BB_CPU_FEATURES)
  string(APPEND BB_CPU_FEATURE_LIST "\"${feature}\", ")
endforeach()
set(BB_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
configure_file(${CMAKE_CURRENT_LIST_DIR}/bb_instruction_set.h.in
               ${BB_GENERATED_DIR}/bb_instruction_set.h @ONLY)
