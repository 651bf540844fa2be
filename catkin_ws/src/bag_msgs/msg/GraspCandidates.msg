# Ranked candidates (best first) of one frame, and the strategy that produced them.
std_msgs/Header header
string strategy
GraspCandidate[] candidates
