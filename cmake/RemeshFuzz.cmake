# REMESH_FUZZ: the libFuzzer targets of tests/fuzz (run by tools/fuzz.sh).
# The fuzzers only learn from coverage of code built with sanitizer coverage,
# so the whole build — the library, elastic_sim, the fuzz targets — gets
# -fsanitize=fuzzer-no-link plus ASan and UBSan (a report aborts: no
# recovery); only the fuzz executables link libFuzzer's main. Use a build
# tree of its own (tools/fuzz.sh: build/fuzz): these flags do not belong in
# a release build.
option(REMESH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments the whole build)" OFF)
if(REMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "REMESH_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: CXX=clang++ cmake ...")
  endif()
  set(REMESH_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${REMESH_SANITIZE_FLAGS} -g)
  add_link_options(${REMESH_SANITIZE_FLAGS})
endif()
