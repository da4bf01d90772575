cmake_minimum_required(VERSION 3.20)
project(libremesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REMESH_BUILD_TESTS "Build the Catch2 test suite" ON)
option(REMESH_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(REMESH_BUILD_TOOLS "Build the remesh command" ON)
# libremesh is a shared library by default. Its CGAL (exact predicates, which
# drag in GMP/MPFR) and VTK (VTU/VTK I/O) are private implementation details:
# linked into a shared library they stay inside it, so an installed package
# needs only Eigen (the public headers use it); OpenMP is private too.
# A static libremesh would hand every consumer the whole CGAL/GMP/VTK link
# line, and remeshConfig.cmake then has to find those packages too (it does,
# when REMESH_SHARED=OFF). The object code is the same either way (the library
# was already built position-independent); the calls through the PLT cost
# nothing measurable in bench/ (edge/face removal attempts, smoothing, quality).
option(REMESH_SHARED "Build libremesh as a shared library" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP)

# Distributed improvement (libremesh_mpi, remesh-mpi, tests/distributed): on
# when MPI and PT-Scotch are found (Debian libopenmpi-dev, libptscotch-dev);
# nothing else needs them.
find_package(MPI COMPONENTS CXX QUIET)
find_path(PTSCOTCH_INCLUDE_DIR ptscotch.h PATH_SUFFIXES scotch)
find_library(PTSCOTCH_LIBRARY ptscotch)
find_library(PTSCOTCHERR_LIBRARY ptscotcherr)
find_library(SCOTCH_LIBRARY scotch)
set(PTSCOTCH_LIBRARIES ${PTSCOTCH_LIBRARY} ${SCOTCH_LIBRARY} ${PTSCOTCHERR_LIBRARY})
if(MPI_CXX_FOUND AND PTSCOTCH_INCLUDE_DIR AND PTSCOTCH_LIBRARY AND PTSCOTCHERR_LIBRARY AND SCOTCH_LIBRARY)
  set(REMESH_MPI_FOUND ON)
else()
  set(REMESH_MPI_FOUND OFF)
endif()
# Off by default in the sanitizer and fuzzing trees (tools/sanitize.sh,
# tools/fuzz.sh): Open MPI's own allocations fill the leak reports.
set(REMESH_MPI_DEFAULT ${REMESH_MPI_FOUND})
if(REMESH_FUZZ OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(REMESH_MPI_DEFAULT OFF)
endif()
option(REMESH_MPI "Build the distributed driver on MPI and PT-Scotch (libremesh_mpi, remesh-mpi)" ${REMESH_MPI_DEFAULT})
if(REMESH_MPI AND NOT REMESH_MPI_FOUND)
  message(FATAL_ERROR "REMESH_MPI needs MPI and PT-Scotch (Debian: libopenmpi-dev openmpi-bin libptscotch-dev)")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RemeshInstall)  # cmake --install: library, headers, remesh:: package, programs
include(RemeshFuzz)     # REMESH_FUZZ: sanitizer coverage for tests/fuzz

add_subdirectory(libremesh)

# The Python package (libremesh/bindings/python, docs/python.md): on when
# pybind11 and the headers of the system Python are found. The system Python
# (/usr/bin/python3), not whichever python3 comes first on PATH: Debian's
# numpy, scipy and meshio are its packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the remesh module is built for")
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(REMESH_PYTHON_DEFAULT ON)
else()
  set(REMESH_PYTHON_DEFAULT OFF)
endif()
option(REMESH_PYTHON "Build the Python package remesh (pybind11)" ${REMESH_PYTHON_DEFAULT})
if(REMESH_PYTHON)
  if(NOT (Python_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "REMESH_PYTHON needs pybind11 and the Python headers (Debian: pybind11-dev python3-dev)")
  endif()
  add_subdirectory(libremesh/bindings/python)
endif()
if(REMESH_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
option(REMESH_BUILD_SIM "Build elastic_sim (the bundled FEM and its scenes)" ON)
if(REMESH_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/elastic_sim/CMakeLists.txt)
  add_subdirectory(elastic_sim)
endif()
if(REMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The fuzz targets: libFuzzer binaries with REMESH_FUZZ, else replays of
# their corpora and past findings as tests.
if(REMESH_FUZZ OR REMESH_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(REMESH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ targets skipped")
  endif()
endif()
