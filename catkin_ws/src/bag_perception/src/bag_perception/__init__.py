"""bag_perception's Python side: the method descriptions (methods.py), without ROS."""
