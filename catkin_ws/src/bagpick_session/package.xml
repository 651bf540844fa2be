<?xml version="1.0"?>
<package format="3">
  <name>bagpick_session</name>
  <version>0.1.0</version>
  <description>The one description of a bagpick rosrun session (nodes, nodelets, parameters,
    remaps; a template per method) and the ROS-free reader that expands it into rosrun lines.
    Read by bag_experiment's session launcher, bag_perception's stream bench, the system
    rostests and the README generator; it names the other packages' nodes but imports none.</description>
  <maintainer email="dev@bagpick.invalid">bagpick developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-yaml</exec_depend>
</package>
