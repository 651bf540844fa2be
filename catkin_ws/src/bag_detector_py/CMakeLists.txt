cmake_minimum_required(VERSION 3.10)
project(bag_detector_py)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# Plain install(PROGRAMS), not catkin_install_python: the latter writes devel-space
# wrappers with a /usr/bin/python3 shebang, which cannot import torch (it lives in the
# project venv). '#!/usr/bin/env python3' picks the venv's python when it is first on PATH.
install(PROGRAMS
  scripts/detector_node scripts/train scripts/bench scripts/voc_annotation scripts/kmeans
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY model_data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/detector_node.test)
  add_rostest(test/detector_fail_fast.test)
endif()
