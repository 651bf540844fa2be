# YOLO box centre (paper "YOLO Grasp"): the organized cloud at the detector box's centre pixel.
strategy: yolo_box
