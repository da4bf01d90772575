# libremesh: the library. Public headers live in include/remesh/, everything
# else (CGAL, VTK, internal headers) stays private.
find_package(CGAL REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)

file(GLOB_RECURSE REMESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(remesh ${REMESH_SOURCES})
add_library(remesh::remesh ALIAS remesh)
target_include_directories(remesh
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(remesh PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL ${VTK_LIBRARIES})
if(OpenMP_CXX_FOUND)
  target_link_libraries(remesh PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_options(remesh PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(remesh PROPERTIES POSITION_INDEPENDENT_CODE ON)
