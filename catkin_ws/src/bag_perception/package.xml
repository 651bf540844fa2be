<?xml version="1.0"?>
<package format="3">
  <name>bag_perception</name>
  <version>0.1.0</version>
  <description>Suction grasp poses for frozen blood bags from RGB-D point clouds: RANSAC table
    removal, voxel grid, Euclidean clustering, PCA normals and the paper's Normal Error, Z-Error,
    ASCC and YOLO-box strategies. A ROS-free PCL core, PCL nodelets and a PCD CLI.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>yaml-cpp</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>message_filters</depend>
  <depend>pcl_conversions</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>bag_msgs</depend>
  <depend>rosbag_storage</depend>
  <depend>libpng-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>bag_sim</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
