"""Loading of the package's YAML configuration (physics.yaml, camera_extrinsics.yaml)."""
import copy
import os
from pathlib import Path

import numpy as np
import yaml

from .geometry import quat_to_R, make_T

CONFIG_DIR = Path(os.environ.get("BAG_SIM_CONFIG_DIR", Path(__file__).resolve().parents[2] / "config"))


_PHYS_CACHE = {}


def load_physics(path=None):
    """Returns {section: {name: value}} from physics.yaml (values only, units stripped).
    Parsed once per path; callers get a fresh copy."""
    path = Path(path) if path else CONFIG_DIR / "physics.yaml"
    key = str(path.resolve())
    if key not in _PHYS_CACHE:
        _PHYS_CACHE[key] = _parse_physics(path)
    return copy.deepcopy(_PHYS_CACHE[key])


def _parse_physics(path):
    with open(path) as f:
        raw = yaml.safe_load(f)
    out = {}
    for sec, items in raw.items():
        out[sec] = {}
        for k, v in items.items():
            if not isinstance(v, dict) or "value" not in v or "unit" not in v or "source" not in v:
                raise ValueError("%s: parameter %s.%s needs value, unit and source" % (path, sec, k))
            out[sec][k] = v["value"]
    return out


def load_extrinsics(path=None):
    """Returns dict with T_base_link (base_link -> camera_link), T_link_opt and
    T_base_opt (4x4, mapping points of the child frame into the parent frame)."""
    path = Path(path) if path else CONFIG_DIR / "camera_extrinsics.yaml"
    with open(path) as f:
        y = yaml.safe_load(f)
    for key in ("parent_frame", "camera_frame", "optical_frame", "camera_link", "optical"):
        if key not in y:
            raise ValueError("%s: missing key %r" % (path, key))

    def T_of(d, name):
        t = np.asarray(d.get("translation"), float)
        q = np.asarray(d.get("rotation_xyzw"), float)
        if t.shape != (3,) or q.shape != (4,) or not np.isfinite(t).all() or abs(np.linalg.norm(q) - 1) > 1e-3:
            raise ValueError("%s: %s needs translation [3] and a unit rotation_xyzw [4]" % (path, name))
        return make_T(quat_to_R(q), t)

    Tl = T_of(y["camera_link"], "camera_link")
    To = T_of(y["optical"], "optical")
    return dict(parent_frame=y["parent_frame"], camera_frame=y["camera_frame"],
                optical_frame=y["optical_frame"], T_base_link=Tl, T_link_opt=To, T_base_opt=Tl @ To)
