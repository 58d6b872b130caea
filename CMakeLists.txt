cmake_minimum_required(VERSION 3.20)
project(graspcheck VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Determinism: no fused multiply-add contraction, no -ffast-math anywhere.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off)

option(GRASPCHECK_BUILD_TESTS "Build the test suite" ON)
option(GRASPCHECK_BUILD_BENCH "Build the benchmarks" ON)
# Hostile-input checking (docs/fuzzing.md). GRASPCHECK_SANITIZE: everything is built with
# AddressSanitizer + UndefinedBehaviorSanitizer, halting on the first report, and only the
# loader and parser tests are built (GRASPCHECK_SANITIZE_TESTS in tests/CMakeLists.txt).
# GRASPCHECK_FUZZ (clang only; implies GRASPCHECK_SANITIZE): the libraries also carry
# libFuzzer's coverage instrumentation and tests/fuzz builds one fuzzer per input kind.
option(GRASPCHECK_SANITIZE "ASan + UBSan build of the loader and parser tests" OFF)
option(GRASPCHECK_FUZZ "libFuzzer targets in tests/fuzz (CC=clang CXX=clang++)" OFF)
if(GRASPCHECK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPCHECK_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  set(GRASPCHECK_SANITIZE ON)
endif()
if(GRASPCHECK_SANITIZE)
  # -O1 keeps stack traces exact and the build short; NDEBUG as in Release, so the code under
  # test is the code that ships. -fno-sanitize-recover: a UBSan finding is a failure.
  set(sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${sanitize_flags} -O1 -DNDEBUG $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(${sanitize_flags})
  if(GRASPCHECK_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
  set(GRASPCHECK_BUILD_BENCH OFF)
  # Neither the Python module (an ASan library cannot be loaded into an uninstrumented
  # interpreter) nor the install test (it builds a consumer against the install) are loader tests.
  set(GRASPCHECK_BUILD_PYTHON OFF)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(PkgConfig REQUIRED)
# bullet-float64 brings -DBT_USE_DOUBLE_PRECISION; find_package(Bullet) would give the float build.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Qhull REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 2 REQUIRED)  # the command line (validation/cli), header-only
# The field's grasp files (validation/dataset_*.cpp, docs/datasets.md): ACRONYM HDF5 (libhdf5's C
# API), isaac_grasp YAML (yaml-cpp), .npz members (minizip).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)

set(GRASPCHECK_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Every library sees headers as "planner/mesh.h", "sim/world.h", ...
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(validation)

# The Python module (validation/python): a front-end like the CLI, built with Debian's
# interpreter (GRASPCHECK_PYTHON, default /usr/bin/python3, which has NumPy).
# Before tests/: its python_module test and the package test need the option and the
# interpreter on the first configure, not only once they are cached.
option(GRASPCHECK_BUILD_PYTHON "Build the Python module (pybind11, NumPy)" ON)
if(GRASPCHECK_BUILD_PYTHON)
  add_subdirectory(validation/python)
endif()

if(GRASPCHECK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/fuzz)
endif()
if(GRASPCHECK_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()

# Install: libraries, public headers, the tool, assets, the Python module and a CMake package
# (find_package(graspcheck) gives graspcheck::planner, ::sim, ::render, ::validation).
include(cmake/install.cmake)
