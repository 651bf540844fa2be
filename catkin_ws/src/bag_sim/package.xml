<?xml version="1.0"?>
<package format="3">
  <name>bag_sim</name>
  <version>0.1.0</version>
  <description>Synthetic Intel D435 RGB-D scenes of frozen blood bags (meshes, scenes, camera model,
    ground truth), detector dataset writer, rosbag writer and a physical seal-and-hold oracle.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>bag_msgs</depend>
  <test_depend>rostest</test_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
</package>
