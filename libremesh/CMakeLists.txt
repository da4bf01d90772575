# libremesh: the library. Public headers live in include/remesh/, everything
# else (CGAL, VTK, internal headers) stays private.
find_package(CGAL REQUIRED)
set(REMESH_VTK_COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(VTK REQUIRED COMPONENTS ${REMESH_VTK_COMPONENTS})

file(GLOB_RECURSE REMESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(REMESH_SHARED)
  set(REMESH_LIBRARY_TYPE SHARED)
else()
  set(REMESH_LIBRARY_TYPE STATIC)
endif()
add_library(remesh ${REMESH_LIBRARY_TYPE} ${REMESH_SOURCES})
add_library(remesh::remesh ALIAS remesh)
target_include_directories(remesh
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(remesh PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL ${VTK_LIBRARIES})
# The public headers use C++17 (inline constexpr variables): clients
# of the installed package get the requirement with the target.
target_compile_features(remesh PUBLIC cxx_std_17)
# OpenMP is private: no public header uses it, and a public link would turn
# on every client's own `#pragma omp` (and Eigen's parallel paths) behind its
# back. Thread counts are options (parallel.hpp), not OpenMP calls.
if(OpenMP_CXX_FOUND)
  target_link_libraries(remesh PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(remesh PRIVATE -Wall -Wextra -Wno-unused-parameter)
# No contraction of a*b+c into fused multiply-adds, even where the target has
# them (-march=native, the AVX2 clones of quality/star_kernel.cpp): results
# stay bit-identical across CPUs and between the scalar and the SIMD kernels.
target_compile_options(remesh PRIVATE -ffp-contract=off)
# REMESH_SHARED (top-level CMakeLists.txt) picks shared or static. No export
# macros: every symbol has default visibility (tests and benches call internal
# functions), so no remesh_EXPORTS define either, and the objects are the same
# for both library types.
set_target_properties(remesh PROPERTIES POSITION_INDEPENDENT_CODE ON DEFINE_SYMBOL ""
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Release builds with GCC: link-time optimization, and calls inside the
# library bound to its own definitions (-fno-semantic-interposition), so that
# the small accessors and quality functions used across files inline (the
# schedule ran 1-6 % faster, output identical; docs/performance.md).
option(REMESH_LTO "Link-time optimization of the library in Release builds (GCC)" ON)
if(REMESH_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT REMESH_IPO_OK OUTPUT REMESH_IPO_ERROR LANGUAGES CXX)
  if(REMESH_IPO_OK)
    set_property(TARGET remesh PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELEASE TRUE)
    target_compile_options(remesh PRIVATE $<$<CONFIG:Release>:-fno-semantic-interposition>)
  endif()
endif()

remesh_install_package()  # cmake/RemeshInstall.cmake
