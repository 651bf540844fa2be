# seal_aware's per-candidate reasons, in the order of the GraspCandidates of the same stamp.
std_msgs/Header header
SealAwareTerms[] candidates
