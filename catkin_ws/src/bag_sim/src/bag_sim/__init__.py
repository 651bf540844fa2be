"""bag_sim: synthetic D435 RGB-D scenes of frozen blood bags and a seal-and-hold oracle.

Core modules import without rospy: bag (meshes), scene (cell, platform, placement),
camera (D435 model, render -> Frame), io (PCD/PNG/JSON), dataset (detector data),
oracle (check_grasp). ROS glue lives in rosbag_io and the scripts/.
"""
__all__ = ["bag", "scene", "camera", "io", "dataset", "oracle", "config", "geometry"]
