<?xml version="1.0"?>
<package format="3">
  <name>bag_experiment</name>
  <version>0.1.0</version>
  <description>The paper's pick-and-place experiment and the demo, run through the real nodes:
    a trial driver (simulated camera + task sequencing), the rosrun session launcher, and the
    report writer (Table 2 layout, Fig. 11, failure causes, Wilson intervals).</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>bag_msgs</exec_depend>
  <exec_depend>bag_sim</exec_depend>
  <exec_depend>bag_perception</exec_depend>
  <exec_depend>bag_detector_py</exec_depend>
  <exec_depend>ur5_suction_control</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>bagpick_session</exec_depend>
</package>
