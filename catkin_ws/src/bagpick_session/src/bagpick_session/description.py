"""Reads the session description (config/session.yaml) and expands it, for a list of
methods, into the session's nodes: each one `rosrun` line (no ROS import here).

A method is any object with `.name .label .reads .fusion_frames .parameters .path`
(bag_perception's method files; `reads` is "shared" or a Preprocess of its own)."""
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

DEFAULT_PATH = Path(__file__).resolve().parents[2] / "config" / "session.yaml"
NODE_KINDS = ("run", "manager", "nodelet")
CONDITIONS = ("own_preprocess", "any_reads_shared", "any_takes_boxes")
NODE_KEYS = {"name", *NODE_KINDS, "ns", "params", "remaps", "note", "when", "scene_params"}
SHARED = "shared"
WHOLE_VALUE = re.compile(r"^\{(\w+)\}$")


class DescriptionError(ValueError):
    """The description (or a method list) cannot make a session; the message says where."""


@dataclass(frozen=True)
class Node:
    """One session node: its name in the session, its rosrun line, and for a nodelet the
    manager it is loaded into."""
    name: str
    argv: tuple
    manager: str = ""
    note: str = ""
    nodelet: str = ""   # the nodelet type, for a nodelet
    methods: tuple = ()  # the methods a per-method node serves
    preprocess: str = ""  # for a per-method node: the Preprocess node of its unit
    camera_cloud: bool = False  # a per-method node whose unit reads the camera's cloud, no Preprocess
    params: tuple = ()  # (name, value) of each private parameter the line sets, in order
    remaps: tuple = ()  # (from, to) of each remap the line sets

    def parameters(self):
        """{name: value} the node reads from its line (`_name:=value`), values as given."""
        return dict(self.params)

    def remapped(self, name):
        """What topic `name` of the node resolves to (its own name when not remapped)."""
        return dict(self.remaps).get(name, name)

    def line(self):
        return " ".join(self.argv)


@dataclass
class Unit:
    """Methods that run on one Grasp nodelet (same parameters, inputs and fused frames)."""
    name: str
    path: str
    slug: str
    reads: str
    fusion_frames: int
    parameters: dict
    methods: list = field(default_factory=list)
    extra_output: bool = False
    camera_cloud: bool = False  # reads the camera's organized cloud, no Preprocess

    @property
    def own_preprocess(self):
        return self.reads != SHARED and not self.camera_cloud

    @property
    def reads_shared(self):
        return self.reads == SHARED and not self.camera_cloud

    def preprocess(self):
        """The Preprocess node of its session (for a camera-cloud unit, the shared one's name)."""
        return f"preprocess_{self.slug}" if self.own_preprocess else "preprocess"

    def inputs(self):
        return f"/{self.preprocess()}" + (f"/{self.name}" if self.extra_output else "")


def load(path=None):
    """The description at `path` (default: this package's config/session.yaml), checked."""
    path = Path(path or DEFAULT_PATH)
    data = yaml.safe_load(path.read_text()) or {}
    for key in ("nodes", "shared_extra_output_keys", "takes_boxes", "reads_camera_cloud"):
        if key not in data:
            raise DescriptionError(f"{path}: no {key!r}")
    for node in data["nodes"]:
        for entry in node.get("per_method", [node]):
            _check_node(entry, path)
    return data


def _check_node(entry, path):
    name = entry.get("name", "?")
    unknown = set(entry) - NODE_KEYS
    kinds = [k for k in NODE_KINDS if k in entry and (k != "manager" or entry[k] is True)]
    if unknown:
        raise DescriptionError(f"{path}: node {name}: unknown keys {sorted(unknown)}")
    if "name" not in entry or len(kinds) != 1:
        raise DescriptionError(f"{path}: node {name}: needs a name and exactly one of {NODE_KINDS}")
    if kinds == ["nodelet"] and not isinstance(entry.get("manager"), str):
        raise DescriptionError(f"{path}: nodelet {name}: no manager")
    if entry.get("when", CONDITIONS[0]) not in CONDITIONS:
        raise DescriptionError(f"{path}: node {name}: unknown condition {entry['when']!r}; known: {CONDITIONS}")


def slug(label):
    return re.sub(r"[^a-z0-9]+", "_", str(label).lower()).strip("_")


def _perception_key(method):
    return (method.reads == SHARED, int(method.fusion_frames), yaml.safe_dump(dict(method.parameters), sort_keys=True))


def perception_units(methods, description):
    """The Grasp nodelets `methods` need, in the order of their first method."""
    units = {}
    for method in methods:
        key = _perception_key(method)
        if key not in units:
            reads = SHARED if method.reads == SHARED else "own"
            extra = reads == SHARED and any(k in method.parameters for k in description["shared_extra_output_keys"])
            camera = method.parameters.get("strategy") in description["reads_camera_cloud"]
            units[key] = Unit(method.name, str(method.path), slug(method.label), reads, int(method.fusion_frames),
                              dict(method.parameters), extra_output=extra and not camera, camera_cloud=camera)
        units[key].methods.append(method.name)
    found = list(units.values())
    clashes = {u.slug for u in found if sum(v.slug == u.slug for v in found) > 1}
    if clashes:
        raise DescriptionError(f"methods with different perception share the label slug {sorted(clashes)}")
    return found


def _format(value):
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(str(v) for v in value) + "]"
    return str(value)


def _substitute(value, values):
    if not isinstance(value, str):
        return value
    whole = WHOLE_VALUE.match(value)
    if whole and whole.group(1) in values:
        return values[whole.group(1)]
    try:
        return value.format(**values)
    except KeyError as e:
        raise DescriptionError(f"session description: no value for {{{e.args[0]}}} in {value!r}") from None


def _build(entry, values, scene, unit=None):
    sub = lambda v: _substitute(v, values)  # noqa: E731
    name, ns = sub(entry["name"]), sub(entry.get("ns", ""))
    if "run" in entry:
        argv, manager = ["rosrun", *map(sub, entry["run"])], ""
    elif "manager" in entry and entry["manager"] is True:
        argv, manager = ["rosrun", "nodelet", "nodelet", "manager", f"__name:={name}"], ""
    else:
        manager = sub(entry["manager"])
        argv = ["rosrun", "nodelet", "nodelet", "load", sub(entry["nodelet"]), manager, f"__name:={name}"]
    if ns:
        argv.append(f"__ns:={ns}")
    params = {k: sub(v) for k, v in (entry.get("params") or {}).items()}
    if entry.get("scene_params"):
        params.update(scene)
    params = {k: v for k, v in params.items() if v not in ([], (), None, "")}
    argv += [f"_{k}:={_format(v)}" for k, v in params.items()]
    prefix = f"/{ns}/" if ns else "/"
    remaps = {source: sub(target) for source, target in (entry.get("remaps") or {}).items()}
    remaps = {source: target for source, target in remaps.items() if target != prefix + source}
    argv += [f"{source}:={target}" for source, target in remaps.items()]
    return Node(name, tuple(argv), manager, entry.get("note", ""), sub(entry.get("nodelet", "")),
                tuple(unit.methods) if unit else (), unit.preprocess() if unit else "", bool(unit and unit.camera_cloud),
                tuple(params.items()), tuple(remaps.items()))


def _wanted(entry, unit, units, methods, description):
    when = entry.get("when")
    if when == "own_preprocess":
        return unit is not None and unit.own_preprocess
    if when == "any_reads_shared":
        return any(u.reads_shared for u in units)
    if when == "any_takes_boxes":
        return any(m.parameters.get("strategy") in description["takes_boxes"] for m in methods)
    return True


def expand(methods, time_scale=1, oracle_timeout=30.0, scene_parameters=None, description=None):
    """The session's nodes for `methods`, in start order. scene_parameters(unit name) gives
    the parameters set on top of a unit's own (default none)."""
    description = description or load()
    methods = list(methods)
    units = perception_units(methods, description)
    values = {"time_scale": time_scale, "oracle_timeout": oracle_timeout,
              "shared_extra_outputs": [u.name for u in units if u.extra_output]}
    nodes = []
    for node in description["nodes"]:
        if "per_method" not in node:
            if _wanted(node, None, units, methods, description):
                nodes.append(_build(node, values, {}))
            continue
        for unit in units:
            unit_values = dict(values, name=unit.name, path=unit.path, slug=unit.slug,
                               preprocess=unit.preprocess(), inputs=unit.inputs())
            scene = dict(scene_parameters(unit.name)) if scene_parameters else {}
            nodes += [_build(e, unit_values, scene, unit) for e in node["per_method"]
                      if _wanted(e, unit, units, methods, description)]
    names = [n.name for n in nodes]
    if len(set(names)) != len(names):
        raise DescriptionError(f"session nodes named twice: {sorted({n for n in names if names.count(n) > 1})}")
    return nodes



def rosrun_session(nodes):
    """The session as a user types it: `roscore`, then one rosrun line per node (its note as
    a comment). The top README shows exactly these lines."""
    return ["roscore"] + [n.line() + (f"  # {n.note}" if n.note else "") for n in nodes]
