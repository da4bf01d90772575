# CMake generated Testfile for 
# Source directory: /work/wt-par/tests
# Build directory: /work/wt-par/build2/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/wt-par/build2/tests/remesh_tests_include-b12d07c.cmake")
add_test([=[threads1.remesh_tests]=] "/work/wt-par/build2/tests/remesh_tests")
set_tests_properties([=[threads1.remesh_tests]=] PROPERTIES  ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT "2400" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;33;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.bad_input]=] "bash" "/work/wt-par/tests/cli/bad_input.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.bad_input]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.deform]=] "bash" "/work/wt-par/tests/cli/deform.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.deform]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.formats_roundtrip]=] "bash" "/work/wt-par/tests/cli/formats_roundtrip.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.formats_roundtrip]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.improve]=] "bash" "/work/wt-par/tests/cli/improve.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.improve]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.render]=] "bash" "/work/wt-par/tests/cli/render.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.render]=] PROPERTIES  ENVIRONMENT "ELASTIC_SIM=/work/wt-par/build2/elastic_sim/elastic-sim" SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.size]=] "bash" "/work/wt-par/tests/cli/size.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.size]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.tensor]=] "bash" "/work/wt-par/tests/cli/tensor.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.tensor]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.tetstats_agreement]=] "bash" "/work/wt-par/tests/cli/tetstats_agreement.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.tetstats_agreement]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.threads]=] "bash" "/work/wt-par/tests/cli/threads.sh" "/work/wt-par/build2/tools/remesh" "/work/wt-par/tests/data")
set_tests_properties([=[cli.threads]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "600" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;42;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
add_test([=[cli.install_package]=] "bash" "/work/wt-par/tests/cli/install_package.sh" "/work/wt-par/build2" "/work/wt-par" "/work/wt-par/tests/data")
set_tests_properties([=[cli.install_package]=] PROPERTIES  SKIP_RETURN_CODE "77" TIMEOUT "900" _BACKTRACE_TRIPLES "/work/wt-par/tests/CMakeLists.txt;56;add_test;/work/wt-par/tests/CMakeLists.txt;0;")
