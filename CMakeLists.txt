cmake_minimum_required(VERSION 3.25)
project(beliefbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BB_FUZZ "Build only the file readers and their libFuzzer targets (fuzz/, clang only)" OFF)

# sqrt (and the other <cmath> functions GCC can expand) as one instruction, not a call that may set
# errno: nothing in the project reads errno after a math call, and the results are the same (an
# IEEE square root is correctly rounded either way). It keeps sqrt out of line calls in the
# estimators' per-step loops.
add_compile_options(-fno-math-errno)

if(BB_SANITIZE)
  # -O1 -g1 (they come after the build type's -O2 -g, and the last one wins): ASan's recommended
  # level, line tables for the reports, and ~30 % less compile time and memory than -O2 -g on the
  # Eigen-heavy sources, which dominate the CI run.
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12 at -O1 with the sanitizers reports "'__Y' is used uninitialized" inside its own
  # avx512fintrin.h (the _mm512_undefined_* idiom that Eigen's AVX-512 kernels inline): a false
  # positive in a system header, so a warning here rather than an error that stops the build.
  add_compile_options(-Wno-error=uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

if(BB_FUZZ)
  # libFuzzer ships with clang; GCC has no -fsanitize=fuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BB_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}): configure a fresh build "
                        "folder with CC=clang CXX=clang++ (scripts/test --fuzz does)")
  endif()
  if(BB_SANITIZE)
    message(FATAL_ERROR "BB_FUZZ=ON already builds with AddressSanitizer and "
                        "UndefinedBehaviorSanitizer; leave BB_SANITIZE off")
  endif()
  # Every object the readers run is instrumented for libFuzzer's coverage (fuzzer-no-link; only
  # the targets link its main, fuzz/CMakeLists.txt) and checked by ASan and UBSan, UB stopping the
  # run (-fno-sanitize-recover) so that the fuzzer reports it as a crash. -O1 -g1 as for
  # BB_SANITIZE: line tables for the reports at the optimisation level ASan recommends.
  add_compile_options(-O1 -g1 -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 3.35 REQUIRED)  # INSERT ... RETURNING
find_package(NLopt 2.7 REQUIRED CONFIG)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(SDPA REQUIRED)
if(NOT BB_FUZZ)
  # `mpirun -np K beliefbench run` spreads a suite over K ranks (docs/scaling.md); on by default
  # when an MPI implementation is installed (Debian: libopenmpi-dev), and every test works without.
  # The C API, compiled as C++ (the project enables no C compiler); not the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  option(BB_MPI "Spread suite runs over MPI ranks (needs an MPI implementation)" ${MPI_CXX_FOUND})
  if(BB_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "BB_MPI=ON but no MPI was found: install libopenmpi-dev or configure "
                        "with -DBB_MPI=OFF")
  endif()
endif()
find_package(CHOLMOD REQUIRED)
if(NOT BB_FUZZ)
  # The Python module `beliefbench` (python/, docs/python.md): on by default when pybind11, the
  # Python headers and numpy are installed (Debian: pybind11-dev, python3-dev, python3-numpy).
  # Not with the sanitizers: an instrumented extension needs the sanitizer runtime preloaded
  # into the interpreter.
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT BB_SANITIZE)
    set(bb_python_default ON)
  else()
    set(bb_python_default OFF)
  endif()
  option(BB_PYTHON "Build the Python module (needs pybind11, the Python headers and numpy)"
         ${bb_python_default})
  if(BB_PYTHON AND NOT (Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "BB_PYTHON=ON but pybind11, the Python headers or numpy are missing: "
                        "install pybind11-dev python3-dev python3-numpy or configure with "
                        "-DBB_PYTHON=OFF")
  endif()
  if(BB_PYTHON)
    # Where `cmake --install` puts the package: beside the interpreter's other site packages of the
    # prefix (Debian: dist-packages of /usr/local for the default prefix). Here, not in python/,
    # because the install test (tests/install) reads it and is configured first.
    set(BB_PYTHON_INSTALL_DIR
        "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
        CACHE STRING "Where `cmake --install` puts the beliefbench Python package (relative to the prefix)")
    # The module is a shared object that links the static libraries, so their code must be
    # position-independent (no semantic interposition: nothing replaces these functions at load
    # time, so the compiler inlines them as in position-dependent code).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

include(cmake/BbArch.cmake)
include(cmake/BbHelpers.cmake)

add_subdirectory(core)
add_subdirectory(yaml)
if(BB_FUZZ)
  # The libraries of the file readers and the fuzz targets over them, nothing else: no estimators
  # (SDPA, NLopt), no CLI, tests or benchmarks. ctest runs each target briefly (docs/fuzzing.md).
  add_subdirectory(envs)
  add_subdirectory(policies)
  enable_testing()
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(estimators)
add_subdirectory(envs)
add_subdirectory(policies)
add_subdirectory(sparse)
add_subdirectory(verify)
add_subdirectory(reports)
add_subdirectory(suites)
add_subdirectory(cli)

if(BB_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()

if(BB_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(conformance)
  add_subdirectory(tests)
endif()

# After enable_testing(): python/ registers its pytest suite as a ctest test, which CMake ignores
# in a directory added before testing is enabled.
if(BB_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/BbInstall.cmake)
