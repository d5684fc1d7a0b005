# CMake generated Testfile for 
# Source directory: /work/main
# Build directory: /work/main/build2
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("src/core")
subdirs("src/nn")
subdirs("src/costmap")
subdirs("src/dataset")
subdirs("src/seg")
subdirs("src/sim")
subdirs("src/eval")
subdirs("src/ros")
subdirs("tools")
subdirs("test")
