cmake_minimum_required(VERSION 3.22)
project(drlf VERSION 0.1.0 LANGUAGES CXX)

# drlf: light field rendering by dynamic reparameterization (Isaksen, McMillan, Gortler 2000).
# One library in layers under src/drlf/ (see docs/architecture.md); each folder is a target that
# links only the layers below it.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRLF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DRLF_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(DRLF_BUILD_VIEWER "Build the interactive viewer drlf-view (GLFW + ImGui + libepoxy)" ON)
option(DRLF_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(DRLF_WERROR "Treat warnings as errors" OFF)
option(DRLF_BUILD_FUZZERS
       "Link the fuzz/ targets with libFuzzer (clang only; turns on DRLF_SANITIZE and coverage)" OFF)
if(DRLF_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DRLF_BUILD_FUZZERS needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  set(DRLF_SANITIZE ON CACHE BOOL "" FORCE)
endif()
option(DRLF_BUILD_PYTHON "Build the Python module drlf (pybind11 + NumPy, python/)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config lists /usr/include/opencv4 among its include directories even when
# OpenCV is not installed; drop include paths that do not exist so the target stays usable.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_inc_kept)
foreach(_dir IN LISTS _oiio_inc)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_inc_kept "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc_kept}")
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# poses_bounds.npy (LLFF): xtensor's NumPy .npy reader.
find_package(xtensor REQUIRED)
find_package(CLI11 QUIET)
find_package(Threads REQUIRED)
find_package(hwy REQUIRED)
# The old HCI archive's light fields are HDF5 files (lightfield/hci2013.cc): the C library, found
# through pkg-config (CMake's FindHDF5 needs the C language enabled; this project is C++ only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)

include(cmake/DrlfHelpers.cmake)

if(DRLF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where tests look for the shared real data sets (../shared/data beside the checkout). Tests that
# need them skip, saying so, when the folder is absent. DRLF_DATA_DIR in the environment wins.
set(DRLF_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared real light fields")

add_subdirectory(src/drlf)
add_subdirectory(apps/drlf)
add_subdirectory(fuzz)
if(DRLF_BUILD_VIEWER)
  add_subdirectory(apps/drlf-view)
endif()
if(DRLF_BUILD_PYTHON AND DRLF_SANITIZE)
  # A sanitized extension cannot load into an unsanitized interpreter (the ASan runtime must come
  # first); the sanitizer builds test the library through the C++ suite.
  message(STATUS "DRLF_SANITIZE: the Python module is not built")
elseif(DRLF_BUILD_PYTHON)
  # The Python that Debian's python3-numpy, python3-dask and python3-pytest serve (a python3
  # earlier on PATH, e.g. pyenv's, lacks them); -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()
if(DRLF_BUILD_TESTS)
  # The library speaks in its own terms: no message in src/drlf names a command-line flag.
  add_test(NAME library_messages_name_no_flags
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -P ${CMAKE_SOURCE_DIR}/cmake/CheckLibraryMessages.cmake)
endif()
if(DRLF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
