# Outcome of one pick attempt.
std_msgs/Header header
bool success
string cause          # "" on success, else e.g. unreachable, singular, collision, approach_not_downward, stale_state, implausible_state, state_lost, no_seal, seal_lost, timeout, edge, seam, port, peel, slip, push_off, melting
string detail         # human-readable explanation
geometry_msgs/PoseStamped grasp_pose
int32 attempts
float64 cycle_time    # simulated seconds
