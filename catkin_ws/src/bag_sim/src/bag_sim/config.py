"""Loading of the package's YAML configuration (physics.yaml, camera_extrinsics.yaml)."""
import contextlib
import copy
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from .geometry import quat_to_R, make_T, R_to_quat

CONFIG_DIR = Path(os.environ.get("BAG_SIM_CONFIG_DIR", Path(__file__).resolve().parents[2] / "config"))


_PHYS_CACHE = {}
CALIBRATION_FILE = "calibration.yaml"
# The physics.yaml sections that shape the rendered scene (the bag's film body and flange, its
# tubing, the camera's pose and the D435's depth model): a change in any of them changes what
# perception sees; every other section is read only by the judges.
RENDER_SECTIONS = ("bag", "tubing", "flange", "camera", "d435")
# {"section.name": value} applied by load_physics on top of everything while physics_overrides
# is active (a calibration trial's scene-shaping values, in the process that builds the scene).
_OVERRIDES = {}


@dataclass(frozen=True)
class Declared:
    """A physics.yaml parameter's declared range; `free`: calibration may move it."""
    section: str
    name: str
    value: float
    low: float
    high: float
    free: bool

    @property
    def key(self):
        return "%s.%s" % (self.section, self.name)


def load_physics(path=None, calibrated=True):
    """Returns {section: {name: value}} from physics.yaml (values only, units stripped),
    with the fitted values of calibration.yaml (beside it) applied when `calibrated`.
    Parsed once per path; callers get a fresh copy."""
    path = Path(path) if path else CONFIG_DIR / "physics.yaml"
    key = (str(path.resolve()), bool(calibrated))
    if key not in _PHYS_CACHE:
        values, declared = _parse_physics(path)
        if calibrated:
            values = with_values(values, load_calibration(path.parent / CALIBRATION_FILE), declared)
        _PHYS_CACHE[key] = values, declared
    values, declared = _PHYS_CACHE[key]
    if _OVERRIDES:
        return with_values(values, _OVERRIDES, declared)
    return copy.deepcopy(values)


@contextlib.contextmanager
def physics_overrides(values):
    """While active, load_physics() (calibrated or not) returns physics with {"section.name":
    value} applied (each inside its declared range): the scene, its bag and the camera are then
    built and rendered under them, as a calibration trial of a scene-shaping parameter needs."""
    global _OVERRIDES
    saved = _OVERRIDES
    _OVERRIDES = dict(saved, **{k: float(v) for k, v in dict(values or {}).items()})
    try:
        yield
    finally:
        _OVERRIDES = saved


def render_key(physics):
    """Short hash of every value of RENDER_SECTIONS in `physics`: two scenes built from the same
    spec under physics of the same key render the same frames (the perception cache's key)."""
    shaping = {sec: physics[sec] for sec in RENDER_SECTIONS if sec in physics}
    return hashlib.sha1(json.dumps(shaping, sort_keys=True, default=str).encode()).hexdigest()[:16]


def declared_ranges(path=None):
    """{"section.name": Declared} for every parameter with a declared range."""
    return _parse_physics(Path(path) if path else CONFIG_DIR / "physics.yaml")[1]


def with_values(physics, overrides, declared=None):
    """A copy of `physics` with {"section.name": value} applied; each value must lie inside
    the parameter's declared range (a parameter without one cannot be overridden)."""
    declared = declared if declared is not None else declared_ranges()
    out = copy.deepcopy(physics)
    for key, value in overrides.items():
        d = declared.get(key)
        if d is None:
            raise ValueError("physics parameter %s has no declared range; it cannot be overridden" % key)
        if not (d.low <= float(value) <= d.high):
            raise ValueError("physics parameter %s = %g lies outside its declared range [%g, %g]"
                             % (key, value, d.low, d.high))
        out[d.section][d.name] = float(value)
    return out


def load_calibration(path):
    """{"section.name": value} fitted by make calibrate; {} when there is no file."""
    path = Path(path)
    if not path.exists():
        return {}
    with open(path) as f:
        y = yaml.safe_load(f) or {}
    fitted = y.get("fitted", {})
    if not isinstance(fitted, dict):
        raise ValueError("%s: `fitted` must map section.name to a value" % path)
    return {k: float(v["value"] if isinstance(v, dict) else v) for k, v in fitted.items()}


def _parse_physics(path):
    with open(path) as f:
        raw = yaml.safe_load(f)
    out, declared = {}, {}
    for sec, items in raw.items():
        out[sec] = {}
        for k, v in items.items():
            if not isinstance(v, dict) or "value" not in v or "unit" not in v or "source" not in v:
                raise ValueError("%s: parameter %s.%s needs value, unit and source" % (path, sec, k))
            out[sec][k] = v["value"]
            if "range" in v:
                lo, hi = (float(x) for x in v["range"])
                if not lo <= float(v["value"]) <= hi:
                    raise ValueError("%s: %s.%s = %s lies outside its range [%g, %g]" % (path, sec, k, v["value"], lo, hi))
                declared["%s.%s" % (sec, k)] = Declared(sec, k, float(v["value"]), lo, hi, bool(v.get("free", False)))
            elif v.get("free"):
                raise ValueError("%s: free parameter %s.%s needs a range" % (path, sec, k))
    return out, declared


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


def write_extrinsics(path, ex, comment=""):
    """Writes `ex` (load_extrinsics' dict: frames, T_base_link, T_link_opt) in the format
    load_extrinsics reads; `comment` becomes '#' lines at the top. Returns the path."""
    def entry(T):
        q = R_to_quat(T[:3, :3])
        return {"translation": [float(v) for v in T[:3, 3]],
                "rotation_xyzw": [float(v) for v in (q if q[3] >= 0 else -q)]}   # one sign: w >= 0

    body = {"parent_frame": ex["parent_frame"], "camera_frame": ex["camera_frame"],
            "camera_link": entry(np.asarray(ex["T_base_link"], float)),
            "optical_frame": ex["optical_frame"], "optical": entry(np.asarray(ex["T_link_opt"], float))}
    header = "".join("# %s\n" % line for line in comment.splitlines())
    with open(path, "w") as f:
        f.write(header + yaml.safe_dump(body, sort_keys=False, default_flow_style=None))
    return Path(path)


def extrinsics_with_optical(template, T_base_opt):
    """`template` (load_extrinsics' dict) with the camera moved so that base_link ->
    optical frame is T_base_opt; the fixed camera_link -> optical rotation is kept."""
    T_base_opt = np.asarray(T_base_opt, float)
    T_base_link = T_base_opt @ np.linalg.inv(template["T_link_opt"])
    return dict(template, T_base_link=T_base_link, T_base_opt=T_base_opt)
