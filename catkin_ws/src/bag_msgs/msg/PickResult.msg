# Outcome of one pick attempt.
std_msgs/Header header
bool success
string cause          # "" on success, else the controller's cause: a bag_msgs/PickCause name (unreachable, no_seal, seal_lost, ...)
uint8 cause_code      # the same as a bag_msgs/PickCause constant
string oracle_cause   # sim: the seal oracle's physical cause behind a failure (edge, seam, peel, ...); "" when not asked or it found none
uint8 oracle_cause_code  # the same as a bag_msgs/PickCause constant
string detail         # human-readable explanation
geometry_msgs/PoseStamped grasp_pose
int32 attempts
float64 cycle_time    # simulated seconds
