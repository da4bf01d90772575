# libremesh: the library. Public headers live in include/remesh/, everything
# else (CGAL, VTK, internal headers) stays private.
find_package(CGAL REQUIRED)
set(REMESH_VTK_COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(VTK REQUIRED COMPONENTS ${REMESH_VTK_COMPONENTS})

file(GLOB_RECURSE REMESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# src/distributed/mpi/ is the MPI driver: its own library (below), so that
# libremesh itself never needs MPI.
list(FILTER REMESH_SOURCES EXCLUDE REGEX "/src/distributed/mpi/")

# The sources compile once, into an object library that both the library and
# the tests' internal archive are made of.
add_library(remesh_objects OBJECT ${REMESH_SOURCES})
target_include_directories(remesh_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(remesh_objects PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL ${VTK_LIBRARIES})
# The public headers use C++17 (inline constexpr variables).
target_compile_features(remesh_objects PUBLIC cxx_std_17)
# OpenMP is private: no public header uses it, and a public link would turn
# on every client's own `#pragma omp` (and Eigen's parallel paths) behind its
# back. Thread counts are options (parallel.hpp), not OpenMP calls.
if(OpenMP_CXX_FOUND)
  target_link_libraries(remesh_objects PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(remesh_objects PRIVATE -Wall -Wextra -Wno-unused-parameter)
# No contraction of a*b+c into fused multiply-adds, even where the target has
# them (-march=native, the AVX2 clones of quality/star_kernel.cpp): results
# stay bit-identical across CPUs and between the scalar and the SIMD kernels.
target_compile_options(remesh_objects PRIVATE -ffp-contract=off)
# Hidden visibility: the library exports exactly what include/remesh/
# declares with REMESH_API (export.hpp); internals cannot be linked against
# and cannot clash with a client's symbols.
set_target_properties(remesh_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Release builds with GCC: link-time optimization, and calls inside the
# library bound to its own definitions (-fno-semantic-interposition), so that
# the small accessors and quality functions used across files inline (the
# schedule ran 1-6 % faster, output identical; docs/performance.md). The
# objects are fat (-ffat-lto-objects): the tests' archive links them without LTO.
option(REMESH_LTO "Link-time optimization of the library in Release builds (GCC)" ON)
set(REMESH_IPO OFF)
if(REMESH_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT REMESH_IPO_OK OUTPUT REMESH_IPO_ERROR LANGUAGES CXX)
  set(REMESH_IPO ${REMESH_IPO_OK})
endif()
if(REMESH_IPO)
  set_property(TARGET remesh_objects PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELEASE TRUE)
  target_compile_options(remesh_objects PRIVATE $<$<CONFIG:Release>:-fno-semantic-interposition -ffat-lto-objects>)
endif()

# REMESH_SHARED (top-level CMakeLists.txt) picks shared or static.
if(REMESH_SHARED)
  set(REMESH_LIBRARY_TYPE SHARED)
else()
  set(REMESH_LIBRARY_TYPE STATIC)
endif()
add_library(remesh ${REMESH_LIBRARY_TYPE} $<TARGET_OBJECTS:remesh_objects>)
add_library(remesh::remesh ALIAS remesh)
target_include_directories(remesh
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(remesh PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL ${VTK_LIBRARIES})
target_compile_features(remesh PUBLIC cxx_std_17)
if(OpenMP_CXX_FOUND)
  target_link_libraries(remesh PRIVATE OpenMP::OpenMP_CXX)
endif()
set_target_properties(remesh PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(REMESH_IPO)
  set_property(TARGET remesh PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELEASE TRUE)
endif()

# The same objects as a static archive with the internal headers, for the
# unit tests of internals (never installed).
add_library(remesh_internal STATIC $<TARGET_OBJECTS:remesh_objects>)
target_include_directories(remesh_internal
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(remesh_internal PUBLIC Eigen3::Eigen CGAL::CGAL ${VTK_LIBRARIES})
target_compile_features(remesh_internal PUBLIC cxx_std_17)
if(OpenMP_CXX_FOUND)
  target_link_libraries(remesh_internal PUBLIC OpenMP::OpenMP_CXX)
endif()
if(REMESH_IPO)
  # The fat objects' regular code: without -fno-lto GCC's linker plugin would
  # run link-time optimization of the whole library at every test link.
  target_link_options(remesh_internal INTERFACE -fno-lto)
endif()

# REMESH_MPI (top-level CMakeLists.txt): libremesh_mpi, the distributed
# driver (include/remesh/distributed.hpp) on MPI and PT-Scotch, over the
# public API of libremesh only.
if(REMESH_MPI)
  file(GLOB REMESH_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/distributed/mpi/*.cpp)
  add_library(remesh_mpi ${REMESH_LIBRARY_TYPE} ${REMESH_MPI_SOURCES})
  add_library(remesh::remesh_mpi ALIAS remesh_mpi)
  target_include_directories(remesh_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PTSCOTCH_INCLUDE_DIR})
  target_link_libraries(remesh_mpi PUBLIC remesh MPI::MPI_CXX PRIVATE ${PTSCOTCH_LIBRARIES})
  target_compile_options(remesh_mpi PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(remesh_mpi PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS remesh_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

remesh_install_package()  # cmake/RemeshInstall.cmake
