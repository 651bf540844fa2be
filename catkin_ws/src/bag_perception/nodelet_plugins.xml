<library path="lib/libbag_perception_nodelets">
  <class name="bag_perception/Preprocess" type="bag_perception::PreprocessNodelet" base_class_type="nodelet::Nodelet">
    <description>RANSAC table removal, 5 mm voxel grid, keep nearest 25 %, largest Euclidean cluster.</description>
  </class>
  <class name="bag_perception/Grasp" type="bag_perception::GraspNodelet" base_class_type="nodelet::Nodelet">
    <description>Grasp pose by normal_error | z_error | ascc | yolo_box, published in target_frame.</description>
  </class>
  <class name="bag_perception/CloudReplay" type="bag_perception::CloudReplayNodelet" base_class_type="nodelet::Nodelet">
    <description>Plays realsense topics (cloud, colour image, camera_info) from a bag_sim frame folder or a rosbag at a set rate, zero-copy, looping.</description>
  </class>
  <class name="bag_perception/StreamTracer" type="bag_perception::StreamTracerNodelet" base_class_type="nodelet::Nodelet">
    <description>Per-frame latency and drop statistics of every stage's perception_trace, written as JSON.</description>
  </class>
  <class name="bag_perception/PclReference" type="bag_perception::PclReferenceNodelet" base_class_type="nodelet::Nodelet">
    <description>Benchmark anchor: PCL's PassThrough, SACSegmentation, ExtractIndices, VoxelGrid and EuclideanClusterExtraction on each camera cloud.</description>
  </class>
</library>
