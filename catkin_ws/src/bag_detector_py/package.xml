<?xml version="1.0"?>
<package format="3">
  <name>bag_detector_py</name>
  <version>0.1.0</version>
  <description>Keras-style (keras-yolo3 workflow) tiny-YOLOv3 blood-bag detector in PyTorch, trained from scratch on bag_sim data: torch core without ROS and a thin rospy node publishing bag_msgs/BoundingBoxes.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>bag_msgs</exec_depend>
  <exec_depend>bag_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <!-- torch, tqdm, matplotlib come from the project venv (docker/requirements.txt) -->
  <test_depend>rostest</test_depend>
</package>
