import os
import sys

# import the core from the source tree when the devel space is not sourced
SRC = os.path.join(os.path.dirname(__file__), "..", "..", "src")
if SRC not in sys.path:
    sys.path.insert(0, os.path.abspath(SRC))

import pytest  # noqa: E402


@pytest.fixture(autouse=True, scope="session")
def declared_world():
    """bag_sim's unit tests check the models at physics.yaml's declared values: the values
    make calibrate fitted (calibration.yaml, applied by load_physics) are set back to them for
    every free parameter, so a recalibration does not move what these tests assert."""
    from bag_sim.config import declared_ranges, physics_overrides
    with physics_overrides({k: d.value for k, d in declared_ranges().items() if d.free}):
        yield
