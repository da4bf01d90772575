# remeshConfig.cmake: the package file behind find_package(remesh).
# Provides the imported target remesh::remesh (headers in <prefix>/include/remesh/).

####### Expanded from @PACKAGE_INIT@ by configure_package_config_file() #######
####### Any changes to this file will be overwritten by the next CMake run ####
####### The input file was remeshConfig.cmake.in                            ########

get_filename_component(PACKAGE_PREFIX_DIR "${CMAKE_CURRENT_LIST_DIR}/../../../" ABSOLUTE)

macro(set_and_check _var _file)
  set(${_var} "${_file}")
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "File or directory ${_file} referenced by variable ${_var} does not exist !")
  endif()
endmacro()

macro(check_required_components _NAME)
  foreach(comp ${${_NAME}_FIND_COMPONENTS})
    if(NOT ${_NAME}_${comp}_FOUND)
      if(${_NAME}_FIND_REQUIRED_${comp})
        set(${_NAME}_FOUND FALSE)
      endif()
    endif()
  endforeach()
endmacro()

####################################################################################

include(CMakeFindDependencyMacro)

# Public dependency: the public headers include Eigen. OpenMP is private
# (needed by a consumer's link only when libremesh is static, below).
find_dependency(Eigen3 3.3 NO_MODULE)

# A static libremesh leaves its private dependencies to the final link, so the
# consumer has to find them too. A shared one (the default) keeps them inside.
set(remesh_SHARED ON)
if(NOT remesh_SHARED)
  if(ON)
    find_dependency(OpenMP)
  endif()
  find_dependency(CGAL)
  find_dependency(VTK COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/remeshTargets.cmake")
check_required_components(remesh)
