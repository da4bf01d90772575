# The Python package remesh: the pybind11 extension _remesh (the C++ files
# here, linked to the shared libremesh, public headers only) under the
# pure-Python layer remesh/. The build tree holds the importable package in
# ${REMESH_PYTHON_BUILD_DIR} (PYTHONPATH=build/release/python);
# `cmake --install` puts it in the interpreter's platform site directory
# under the prefix (Debian, /usr/local: /usr/local/lib/python3.11/dist-packages).
set(REMESH_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")

file(GLOB REMESH_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimization or stripping of its own (the work is
# in libremesh; the binding's code is conversions).
pybind11_add_module(remesh_python MODULE NO_EXTRAS ${REMESH_PYTHON_SOURCES})
target_link_libraries(remesh_python PRIVATE remesh::remesh)
target_compile_options(remesh_python PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(remesh_python PROPERTIES
  OUTPUT_NAME _remesh
  LIBRARY_OUTPUT_DIRECTORY ${REMESH_PYTHON_BUILD_DIR}/remesh
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python files, copied next to the extension (configure_file: a
# change re-runs the copy).
file(GLOB REMESH_PYTHON_PACKAGE_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/remesh/*.py ${CMAKE_CURRENT_SOURCE_DIR}/remesh/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/remesh/py.typed)
foreach(file ${REMESH_PYTHON_PACKAGE_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${REMESH_PYTHON_BUILD_DIR}/remesh/${name} COPYONLY)
endforeach()

# Install: the interpreter's platlib relative to its data prefix (Debian:
# lib/python3.11/dist-packages, the directory /usr/local's python3 imports
# from), below CMAKE_INSTALL_PREFIX.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
  OUTPUT_VARIABLE _remesh_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(REMESH_PYTHON_INSTALL_DIR "${_remesh_platlib}" CACHE STRING
  "Where the remesh Python package is installed (relative to the prefix)")
# The installed extension finds the installed libremesh: <prefix>/<platlib>/remesh -> <prefix>/lib.
file(RELATIVE_PATH _remesh_py_to_lib "/${REMESH_PYTHON_INSTALL_DIR}/remesh" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(remesh_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_remesh_py_to_lib}")
install(TARGETS remesh_python LIBRARY DESTINATION ${REMESH_PYTHON_INSTALL_DIR}/remesh)
install(FILES ${REMESH_PYTHON_PACKAGE_FILES} DESTINATION ${REMESH_PYTHON_INSTALL_DIR}/remesh)
