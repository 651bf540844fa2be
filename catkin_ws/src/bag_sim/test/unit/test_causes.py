"""Every cause the seal models can give is a bag_msgs/PickCause code, names and codes map
one to one, and a list of causes is made of PickCause codes (an unknown code is refused)."""
import pytest
from bag_msgs.msg import PickCause

from bag_sim import causes
from bag_sim.dexnet_judge import CAUSES as DEXNET_CAUSES
from bag_sim.judge import SEAL_CAUSES
from bag_sim.lip_model import CAUSES as LIP_CAUSES
from bag_sim.oracle import CAUSES


def test_every_model_cause_has_a_code():
    for c in CAUSES + LIP_CAUSES + DEXNET_CAUSES:
        assert causes.code(c) not in (causes.NONE, causes.UNKNOWN), c
    assert SEAL_CAUSES <= set(CAUSES) and SEAL_CAUSES <= set(LIP_CAUSES)
    assert CAUSES[:3] == ("off_body", "straddles_edge", "tilt_limit")  # the lip model breaks ties in this order


def test_a_list_of_causes_is_made_of_codes():
    assert causes.names(PickCause.NO_SEAL, PickCause.NO_GRASP) == ("no_seal", "no_grasp")
    with pytest.raises(ValueError, match=r"not bag_msgs/PickCause codes: \[200\]"):
        causes.names(PickCause.NO_SEAL, 200)
    with pytest.raises(ValueError, match="not bag_msgs/PickCause codes"):
        causes.names(PickCause.UNKNOWN)


def test_the_experiments_causes_are_listed_in_their_range():
    experiment = "no_grasp perception_down detector_down oracle_down oracle_unknown pick_call_failed".split()
    assert [causes.code(c) for c in experiment] == list(range(80, 86))


def test_names_and_codes_map_one_to_one():
    assert len(causes.NAMES) == len(causes.CODES) >= 27
    for n, c in causes.CODES.items():
        assert causes.name(c) == n
    assert causes.code("") == causes.NONE
    assert causes.code("no_seal") == 10 and causes.code("edge") == 30
    assert causes.code("not_a_cause") == causes.UNKNOWN and causes.name(200) == "unknown"


def test_the_controllers_causes_are_listed():
    controller = ("invalid_input approach_not_downward outside_workspace below_table unreachable singular "
                  "collision discontinuity speed_limit no_seal timeout seal_lost stale_state implausible_state "
                  "state_mismatch state_lost backend_error busy oracle_timeout pick_exception vacuum_fault "
                  "vacuum_held").split()
    assert all(causes.code(c) != causes.UNKNOWN for c in controller)
