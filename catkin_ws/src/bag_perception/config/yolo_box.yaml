# YOLO box centre (paper "YOLO Grasp"): the organized cloud at the detector box's centre pixel.
label: YG
group: paper
order: 1
seal_attempts: 1
reads: shared
strategy: yolo_box
