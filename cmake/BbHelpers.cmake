# Shared warning flags for every beliefbench target.
set(BB_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(BB_SANITIZE)
  # GCC's manual (under -fsanitize=address) warns that the sanitizers raise the rate of false
  # -Wmaybe-uninitialized reports; GCC 12 emits them inside libstdc++'s <regex> at -O1. The
  # Release build keeps the warning as an error, so real cases are still caught there.
  list(APPEND BB_WARNINGS -Wno-maybe-uninitialized)
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13
       AND "avx512f" IN_LIST BB_CPU_FEATURES)
  # Two false positives of GCC 12 that only AVX-512 code triggers, both in Eigen's inlined
  # kernels: its AVX-512 headers build "undefined" vectors by self-initialisation
  # (_mm256_undefined_pd), which -Wmaybe-uninitialized reports in every reduction that extracts
  # half of a 512-bit register (fixed in GCC 13); and -Warray-bounds reports the 512-bit load of
  # a packet branch that a 2-vector assigned to a dynamic-size Ref never takes (the size is checked
  # at run time). Builds without AVX-512 (x86-64-v3, x86-64-v2, portable) keep both warnings.
  list(APPEND BB_WARNINGS -Wno-maybe-uninitialized -Wno-array-bounds)
endif()

# bb_add_library(NAME folder SOURCES ... DEPS ...)
# One static library per top-level folder; headers live in <folder>/include/bb/<folder>/ so a
# sibling cannot include them unless it links the target (the dependency rule of
# docs/architecture.md is enforced by the include paths).
function(bb_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(bb_${name} STATIC ${ARG_SOURCES})
  add_library(bb::${name} ALIAS bb_${name})
  # The installed package (cmake/BbInstall.cmake) puts every exported library's headers under
  # <prefix>/include.
  target_include_directories(bb_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
  target_link_libraries(bb_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(bb_${name} PRIVATE ${BB_WARNINGS})
endfunction()

# bb_add_test(NAME SOURCES ... DEPS ... [LABELLED PATTERN LABEL]): a GoogleTest executable,
# warnings as errors, each case registered with ctest through gtest_discover_tests. With LABELLED,
# the cases matching the gtest filter PATTERN carry the ctest label LABEL (`ctest -L LABEL` runs
# them, `ctest -LE LABEL` leaves them out).
function(bb_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELLED" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${BB_WARNINGS} -Werror)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(ARG_LABELLED)
    list(GET ARG_LABELLED 0 pattern)
    list(GET ARG_LABELLED 1 label)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${pattern}" PROPERTIES TIMEOUT 600)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${pattern}"
                         PROPERTIES TIMEOUT 600 LABELS ${label})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()
