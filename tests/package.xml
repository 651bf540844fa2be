<?xml version="1.0"?>
<package format="3">
  <name>bagpick_system_tests</name>
  <version>0.1.0</version>
  <description>System tests of bagpick: rostest suites over the real nodes and pytest of the experiment core.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>bag_experiment</test_depend>
  <test_depend>bagpick_session</test_depend>
  <test_depend>bag_perception</test_depend>
  <test_depend>bag_detector_py</test_depend>
  <test_depend>bag_sim</test_depend>
  <test_depend>ur5_suction_control</test_depend>
</package>
