# One perception stage's report on one camera frame, for latency tracing of a stream.
# header.stamp is the frame's stamp (the camera cloud's), so every stage of one frame
# shares it; the times below are wall-clock ROS time of this stage.
Header header
string stage           # who reports: the node's name, or "replay" for the frame source
time received          # the stage's callback started on this frame
time done              # its outputs were published (or it gave up)
float64 cpu_seconds    # CPU time of the callback's thread on this frame
string outcome         # "pose" / "published", or the named error cause
string[] steps         # optional breakdown of the callback ...
float64[] step_seconds # ... wall time of each step
