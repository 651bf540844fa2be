"""The experiment's cause names, each read from its bag_msgs/PickCause code (the one list of
causes, which the controller and the seal models share): what a trial row's `cause` says
when no pick ran, or when a dead session node explains the failure."""
from bag_msgs.msg import PickCause
from bag_sim.causes import name

NO_GRASP = name(PickCause.NO_GRASP)                  # no pose from the strategy
NO_SEALABLE_PATCH = name(PickCause.NO_SEALABLE_PATCH)  # seal_aware predicts no candidate seals
PICK_CALL_FAILED = name(PickCause.PICK_CALL_FAILED)  # the pick service call itself failed
ORACLE_UNKNOWN = name(PickCause.ORACLE_UNKNOWN)      # the restarted oracle never learned the scene
PERCEPTION_DOWN = name(PickCause.PERCEPTION_DOWN)
DETECTOR_DOWN = name(PickCause.DETECTOR_DOWN)
ORACLE_DOWN = name(PickCause.ORACLE_DOWN)
BACKEND_ERROR, ORACLE_TIMEOUT = name(PickCause.BACKEND_ERROR), name(PickCause.ORACLE_TIMEOUT)
