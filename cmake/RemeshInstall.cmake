# Install support: GNU directory layout, the exported package (remeshConfig,
# remeshConfigVersion, remeshTargets with namespace remesh::) and a helper for
# the command-line programs. Included by the top-level CMakeLists.txt.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(REMESH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/remesh"
    CACHE STRING "Where remeshConfig.cmake is installed (relative to the prefix)")

# Installed programs find an installed shared libremesh next to them
# (<prefix>/bin -> <prefix>/lib), whatever prefix `cmake --install --prefix` gets.
file(RELATIVE_PATH _remesh_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set(REMESH_PROGRAM_INSTALL_RPATH "$ORIGIN/${_remesh_bin_to_lib}")
unset(_remesh_bin_to_lib)

# remesh_install_program(<target>): install an executable to <prefix>/bin.
function(remesh_install_program target)
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "${REMESH_PROGRAM_INSTALL_RPATH}")
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# remesh_install_package(): the library, its public headers and the package
# files. Called from libremesh/CMakeLists.txt once the target exists.
function(remesh_install_package)
  install(TARGETS remesh EXPORT remeshTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # (include dir: the target's INSTALL_INTERFACE)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/libremesh/include/remesh
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT remeshTargets
    NAMESPACE remesh::
    FILE remeshTargets.cmake
    DESTINATION ${REMESH_INSTALL_CMAKEDIR})

  # Values substituted into remeshConfig.cmake.in.
  if(REMESH_SHARED)
    set(REMESH_SHARED ON)
  else()
    set(REMESH_SHARED OFF)
  endif()
  if(OpenMP_CXX_FOUND)
    set(REMESH_WITH_OPENMP ON)
  else()
    set(REMESH_WITH_OPENMP OFF)
  endif()
  list(JOIN REMESH_VTK_COMPONENTS " " REMESH_VTK_COMPONENTS)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/remeshConfig.cmake.in
    ${PROJECT_BINARY_DIR}/cmake/remeshConfig.cmake
    INSTALL_DESTINATION ${REMESH_INSTALL_CMAKEDIR})
  # 0.x: a minor release may break the API, so only the same major.minor matches.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/remeshConfigVersion.cmake
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/cmake/remeshConfig.cmake
                ${PROJECT_BINARY_DIR}/cmake/remeshConfigVersion.cmake
    DESTINATION ${REMESH_INSTALL_CMAKEDIR})
endfunction()
