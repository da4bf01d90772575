# CMake generated Testfile for 
# Source directory: /work/wt-par
# Build directory: /work/wt-par/build2
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("libremesh")
subdirs("tools")
subdirs("elastic_sim")
subdirs("tests")
subdirs("bench")
