"""bag_detector_py: a Keras-style (keras-yolo3 workflow) tiny-YOLOv3 bag detector in PyTorch.

The core has no ROS dependency; ``scripts/detector_node`` is the thin rospy wrapper."""
__all__ = ["anchors", "augment", "data", "loss", "metrics", "model", "postprocess", "voc", "yolo"]
