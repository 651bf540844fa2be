<?xml version="1.0"?>
<package format="3">
  <name>bag_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of bagpick: detector boxes, grasp candidates, pick results, oracle checks.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
