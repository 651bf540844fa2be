# All detections of one image; header copied from the image. Empty when nothing is seen.
std_msgs/Header header
std_msgs/Header image_header
BoundingBox[] bounding_boxes
