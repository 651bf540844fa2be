# One grasp candidate tried within a pick by ur5_suction_control (seal feedback):
# planned only (a planning failure: contact = false) or executed up to where it ended.
int32 grasp_index                  # index into the request's ranked grasps
geometry_msgs/PoseStamped grasp_pose   # that grasp in base_link
string step                        # failed step (pre_grasp, approach, seal, lift, ...); "" = picked
string cause                       # "" on success, else as PickResult.cause
uint8 cause_code                   # bag_msgs/PickCause constant of cause
string oracle_cause                # as PickResult.oracle_cause, for this attempt's seal
uint8 oracle_cause_code
string detail
bool contact                       # the cup was pushed onto the bag and the vacuum switched on
float64 vacuum_pressure            # Pa below ambient at the end of the seal wait (0 without contact)
float64 start_time                 # backend seconds since the pick started (simulated for sim)
float64 end_time
