"""bag_experiment: trial grids, statistics and reports (no rospy here); ROS parts in ros_driver."""
