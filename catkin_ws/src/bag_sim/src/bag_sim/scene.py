"""Scenes of the paper's experiment cell, all in the UR5 `base_link` frame.

Cell geometry (also in config/camera_extrinsics.yaml and the README):
  * base_link z is up; the robot stands on the table, the table top is the plane z = 0.
  * the workspace centre is (0.50, 0.00, 0) m; bags are placed within +-0.15 m of it.
  * the tilting platform: a wooden board (0.8 x the bag outline, so that the bag hides
    most of it, as the paper describes) lying on the table, hinged on its -x edge
    (local frame), raised by a metal bar under its +x end to the tilt angle, with a
    low stop strip along the hinged edge that keeps the frozen bag from sliding down.
    Orientation rotates board and bag together about the table normal (the paper).
  * the bag lies on the board with its ports towards the raised (+x) end or, 50/50 per
    scene (the paper does not say which), towards the hinge.

A scene is fully described by a JSON-serialisable `spec` dict; `build_scene(spec)` is
deterministic, so the ground-truth topic only needs to carry the spec.
"""
import copy
import json
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from . import bag as bagmod
from . import tubing
from .config import load_physics

# Board edge length as a fraction of the bag outline it carries (see build_scene).
PLATFORM_FRACTION = 0.8
# Bags kept built (bag meshes of the last few scenes): a multi-bag table rebuilt after each
# pick, with one bag fewer, builds none of its bags again.
BAG_CACHE_SIZE = 16
_BAG_CACHE = OrderedDict()
from .bag import (PART_TABLE, PART_PLATFORM, PART_DISTRACTOR, PART_STONE, COLOURS)
from .geometry import (rot_x, rot_y, rot_z, make_T, apply_T, box_mesh, ellipsoid_mesh,
                       cylinder_mesh, face_normals, rest_rotation)

WORKSPACE_CENTER = (0.50, 0.0)
TILTS_DEG = (0, 10, 20, 30)
ORIENTATIONS_DEG = (0, 90, 180, 270)
BAG_COLOURS = ("red", "pink", "blue", "transparent", "yellow")

# "Locations": background + lighting sets for the detector data (and the experiment).
LOCATIONS = [
    dict(name="lab_grey", table=(0.55, 0.56, 0.58), tex="speckle", tex_amp=0.08,
         light_dir=(0.3, -0.2, 1.0), light=0.85, ambient=0.30, tint=(1.0, 1.0, 1.0)),
    dict(name="white_bench", table=(0.85, 0.85, 0.83), tex="speckle", tex_amp=0.04,
         light_dir=(-0.2, 0.3, 1.0), light=0.75, ambient=0.40, tint=(1.0, 0.98, 0.94)),
    dict(name="steel", table=(0.40, 0.42, 0.45), tex="brushed", tex_amp=0.12,
         light_dir=(0.5, 0.1, 1.0), light=0.95, ambient=0.25, tint=(0.95, 0.98, 1.0)),
    dict(name="wood_desk", table=(0.55, 0.36, 0.20), tex="wood", tex_amp=0.18,
         light_dir=(0.0, -0.5, 1.0), light=0.8, ambient=0.30, tint=(1.0, 0.93, 0.82)),
    dict(name="green_mat", table=(0.15, 0.38, 0.22), tex="grid", tex_amp=0.15,
         light_dir=(-0.4, -0.1, 1.0), light=0.9, ambient=0.25, tint=(1.0, 1.0, 1.0)),
    dict(name="blue_cloth", table=(0.20, 0.27, 0.45), tex="speckle", tex_amp=0.15,
         light_dir=(0.2, 0.6, 1.0), light=0.7, ambient=0.35, tint=(0.92, 0.95, 1.0)),
    dict(name="dark_lab", table=(0.12, 0.12, 0.13), tex="speckle", tex_amp=0.10,
         light_dir=(0.6, 0.4, 1.0), light=1.0, ambient=0.15, tint=(1.0, 0.96, 0.9)),
    dict(name="freezer_room", table=(0.70, 0.74, 0.78), tex="brushed", tex_amp=0.06,
         light_dir=(0.0, 0.0, 1.0), light=0.65, ambient=0.45, tint=(0.9, 0.95, 1.0)),
]
WOOD = (0.62, 0.45, 0.27)


@dataclass
class SceneObject:
    kind: str                 # table, platform, bag, stone, distractor
    V: np.ndarray             # world vertices
    F: np.ndarray
    parts: np.ndarray         # per face
    albedo: np.ndarray        # (3,) base colour
    tex: np.ndarray           # per-vertex texture coordinates (m)
    gloss: float = 0.0
    transparency: float = 0.0
    bag_index: int = -1       # index into Scene.bags, -1 if not a bag
    T: np.ndarray = None      # local -> world


@dataclass
class BagInstance:
    mesh: bagmod.BagMesh      # local geometry
    T: np.ndarray             # bag local -> base_link
    com_world: np.ndarray
    support: str
    support_normal: np.ndarray  # unit normal of the surface it rests on (world)
    contact_world: np.ndarray   # lowest point of the underside on the support
    tilt_deg: float
    orientation_deg: float
    facing: str
    colour: str
    object_index: int = -1


@dataclass
class Scene:
    spec: dict
    objects: list
    bags: list
    location: dict
    # concatenated arrays over all objects (built by _combine)
    V: np.ndarray = None
    F: np.ndarray = None
    face_obj: np.ndarray = None
    face_part: np.ndarray = None
    face_normal: np.ndarray = None
    tex: np.ndarray = None
    _rc: object = None
    _rc_opaque: object = None
    _opaque_faces: np.ndarray = None
    cache: dict = field(default_factory=dict)

    def raycaster(self, opaque_only=False):
        """Open3D RaycastingScene over the whole scene (one geometry), built once."""
        import open3d as o3d
        if opaque_only:
            if self._rc_opaque is None:
                transp = np.array([o.transparency > 0 for o in self.objects])
                keep = np.nonzero(~transp[self.face_obj])[0]
                self._opaque_faces = keep
                self._rc_opaque = _make_rc(o3d, self.V, self.F[keep])
            return self._rc_opaque, self._opaque_faces
        if self._rc is None:
            self._rc = _make_rc(o3d, self.V, self.F)
        return self._rc

    def to_json(self):
        return json.dumps(self.spec, sort_keys=True)


def _make_rc(o3d, V, F):
    rc = o3d.t.geometry.RaycastingScene()
    rc.add_triangles(o3d.core.Tensor(V.astype(np.float32)), o3d.core.Tensor(F.astype(np.uint32)))
    return rc


def _combine(scene):
    Vs, Fs, fo, fp, tx = [], [], [], [], []
    n = 0
    for i, o in enumerate(scene.objects):
        Vs.append(o.V)
        Fs.append(o.F + n)
        fo.append(np.full(len(o.F), i, np.int32))
        fp.append(o.parts)
        tx.append(o.tex)
        n += len(o.V)
    scene.V = np.vstack(Vs)
    scene.F = np.vstack(Fs).astype(np.int32)
    scene.face_obj = np.concatenate(fo)
    scene.face_part = np.concatenate(fp).astype(np.uint8)
    scene.tex = np.vstack(tx)
    scene.face_normal = face_normals(scene.V, scene.F)


def _rest_rotation(bm):
    """Stable rest of a bag on a level plane: a film bag rests on its body (bag.py found that
    rest when it draped the tubing onto the support), a legacy bag on its whole mesh."""
    if bm.extra.get("shape_model") == "film":
        return bm.extra["rest_rotation"]
    return rest_rotation(bm.V, bm.com)


def _place_on_plane(bm, T_plane, xy, yaw, R_rest=None):
    """Pose of a bag resting (stable) on the plane z=0 of frame T_plane at local xy."""
    if R_rest is None:
        R_rest = _rest_rotation(bm)
    R = rot_z(yaw) @ R_rest
    z = (bm.V @ R.T)[:, 2]
    zmin = z.min()
    contact_local = bm.V[np.argmin(z)]
    T_local = make_T(R, [xy[0], xy[1], -zmin])
    T = T_plane @ T_local
    return T, apply_T(T, contact_local[None])[0]


def _table_object(loc):
    V, F = box_mesh(2.4, 2.4, 0.04)
    V = V + [0.5, 0.0, -0.02]
    return SceneObject(kind="table", V=V, F=F, parts=np.full(len(F), PART_TABLE, np.uint8),
                       albedo=np.array(loc["table"]), tex=V[:, :2].copy())


def _box_object(kind, part, dims, T, albedo, gloss=0.0):
    V, F = box_mesh(*dims)
    V = apply_T(T, V)
    return SceneObject(kind=kind, V=V, F=F, parts=np.full(len(F), part, np.uint8),
                       albedo=np.array(albedo, float), tex=V[:, :2].copy(), gloss=gloss, T=T)


def random_spec(seed, size="big", tilt_deg=0.0, orientation_deg=0.0, colour="red",
                support="platform", facing="up", n_bags=1, distractors=0, location=0,
                random_tilt=False, time_out_s=None, jitter=0.05, resolution=0.0025,
                sizes=None, colours=None):
    """Draws a scene specification from `seed`. With n_bags > 1 bags are spread over
    the camera's view (detector data); otherwise one bag near the workspace centre."""
    rng = np.random.default_rng([int(seed), 31337])
    if random_tilt:
        support = "stones"
    spec = dict(version=2, seed=int(seed), location=int(location), resolution=resolution,
                time_out_of_freezer_s=float(rng.uniform(30, 900) if time_out_s is None else time_out_s),
                bags=[], distractors=[])
    placed = []
    for k in range(n_bags):
        sz = size if sizes is None else sizes[rng.integers(len(sizes))]
        col = colour if colours is None else colours[rng.integers(len(colours))]
        rad = 0.16 if sz == "big" else 0.12
        for _ in range(50):
            if n_bags == 1:
                x = WORKSPACE_CENTER[0] + rng.uniform(-jitter, jitter)
                y = WORKSPACE_CENTER[1] + rng.uniform(-jitter, jitter)
            else:
                x = WORKSPACE_CENTER[0] + rng.uniform(-0.22, 0.22)
                y = WORKSPACE_CENTER[1] + rng.uniform(-0.40, 0.40)
            if all(np.hypot(x - px, y - py) > rad + pr for px, py, pr in placed):
                break
        placed.append((x, y, rad))
        b = dict(size=sz, colour=col, seed=int(rng.integers(1 << 30)), facing=facing,
                 support=support, x=float(x), y=float(y))
        if support == "platform":
            # the paper does not say which end the ports faced: either, 50/50 (own stream)
            ends = np.random.default_rng([int(seed), 4243, k])
            b.update(tilt_deg=float(tilt_deg), orientation_deg=float(orientation_deg),
                     yaw_jitter_deg=float(rng.uniform(-4, 4)), ports_at_raised_end=bool(ends.uniform() < 0.5))
        elif support == "stones":
            b.update(tilt_deg=float(rng.uniform(5, 30) if random_tilt else tilt_deg),
                     tilt_axis_deg=float(rng.uniform(0, 360)),
                     orientation_deg=float(rng.uniform(0, 360) if random_tilt else orientation_deg))
        else:
            b.update(tilt_deg=0.0, orientation_deg=float(orientation_deg if n_bags == 1
                                                          else rng.uniform(0, 360)))
        spec["bags"].append(b)
    for k in range(distractors):
        kind = ["box", "cylinder", "sphere"][rng.integers(3)]
        for _ in range(50):
            x = WORKSPACE_CENTER[0] + rng.uniform(-0.25, 0.25)
            y = WORKSPACE_CENTER[1] + rng.uniform(-0.45, 0.45)
            if all(np.hypot(x - px, y - py) > 0.06 + pr for px, py, pr in placed):
                break
        placed.append((x, y, 0.05))
        dims = [float(v) for v in rng.uniform([0.03, 0.03, 0.02], [0.10, 0.08, 0.08])]
        spec["distractors"].append(dict(kind=kind, x=float(x), y=float(y),
                                        yaw_deg=float(rng.uniform(0, 360)), dims=dims,
                                        colour=[float(c) for c in rng.uniform(0.05, 0.95, 3)]))
    return spec


def make_scene(seed=0, size="big", tilt_deg=0.0, orientation_deg=0.0, **kw):
    """Convenience: random_spec(...) then build_scene(spec)."""
    return build_scene(random_spec(seed, size=size, tilt_deg=tilt_deg,
                                   orientation_deg=orientation_deg, **kw))


def _built_bag(size, colour, seed, resolution, flange, flange_droop):
    """bagmod.make_bag, reused: the same arguments under the same physics give identical bytes
    (make_bag's contract), so the key holds both. A deep copy is handed out because the scene
    reassigns the mesh's arrays (tubing settling)."""
    key = json.dumps([size, colour, int(seed), resolution, flange, flange_droop, load_physics()],
                     sort_keys=True, default=str)
    if key not in _BAG_CACHE:
        _BAG_CACHE[key] = bagmod.make_bag(size, colour, seed, resolution=resolution, flange=flange,
                                          flange_droop=flange_droop)
        while len(_BAG_CACHE) > BAG_CACHE_SIZE:
            _BAG_CACHE.popitem(last=False)
    _BAG_CACHE.move_to_end(key)
    return copy.deepcopy(_BAG_CACHE[key])


def build_scene(spec):
    """Deterministic scene from a spec (dict or JSON string)."""
    if isinstance(spec, str):
        spec = json.loads(spec)
    loc = LOCATIONS[int(spec.get("location", 0)) % len(LOCATIONS)]
    objs = [_table_object(loc)]
    bags = []
    res = float(spec.get("resolution", 0.0025))
    # version 1 specs (older rosbags) were built with a flat seam strip
    flange = load_physics()["flange"] if int(spec.get("version", 1)) >= 2 else None
    for bi, b in enumerate(spec["bags"]):
        facing_up = b.get("facing", "up") != "down"
        bm = _built_bag(b["size"], b["colour"], b["seed"], res, flange, -1.0 if facing_up else 1.0)
        if b.get("facing", "up") == "down":
            bm = bagmod.flipped(bm)
        colour = COLOURS[b["colour"]]
        tilt = np.radians(b.get("tilt_deg", 0.0))
        ori = np.radians(b.get("orientation_deg", 0.0))
        support = b.get("support", "table")
        boards = []
        if support == "platform":
            # The paper (Bag Orientation-Tilt Angles): "most part of the platform is
            # hidden behind the bag"; a board smaller than the bag's outline is what the
            # camera above then sees: bag, and the board only at a steep enough tilt.
            Lp = PLATFORM_FRACTION * bm.outer[0]
            Wp = PLATFORM_FRACTION * bm.outer[1]
            th = 0.018
            # platform frame: origin at the board centre on its top face
            T_ori = make_T(rot_z(ori), [b["x"], b["y"], 0.0])
            hinge = make_T(None, [-Lp / 2, 0, 0])
            T_top = T_ori @ hinge @ make_T(rot_y(-tilt)) @ make_T(None, [Lp / 2, 0, th])
            objs.append(_box_object("platform", PART_PLATFORM, (Lp, Wp, th),
                                    T_top @ make_T(None, [0, 0, -th / 2]), WOOD))
            boards.append((T_top, Lp / 2, Wp / 2))
            objs.append(_box_object("platform", PART_PLATFORM, (0.012, Wp, 0.012),
                                    T_top @ make_T(None, [-Lp / 2 + 0.006, 0, 0.006]), WOOD))
            if tilt > 1e-3:
                hbar = 0.9 * Lp * np.sin(tilt)
                objs.append(_box_object("platform", PART_PLATFORM, (0.02, Wp, hbar),
                                        T_ori @ make_T(None, [-Lp / 2 + 0.9 * Lp * np.cos(tilt), 0, hbar / 2]),
                                        (0.6, 0.6, 0.62), gloss=0.3))
            # ports at the raised (+x) end or, turned half a turn, at the hinge end
            port_turn = 0.0 if b.get("ports_at_raised_end", True) else np.pi
            T, contact = _place_on_plane(bm, T_top, (0.0, 0.0),
                                         np.radians(b.get("yaw_jitter_deg", 0.0)) + port_turn)
            n_sup = T_top[:3, 2].copy()
        elif support == "stones":
            T_ori = make_T(rot_z(ori), [b["x"], b["y"], 0.0])
            ax = np.radians(b.get("tilt_axis_deg", 0.0))
            R_tilt = rot_z(ax) @ rot_x(tilt) @ rot_z(-ax)
            R_rest = _rest_rotation(bm)
            R = R_tilt @ R_rest
            z = (bm.V @ R.T)[:, 2]
            T = T_ori @ make_T(R, [0, 0, -z.min()])
            contact = apply_T(T, bm.V[np.argmin(z)][None])[0]
            # stones under the raised side, touching the underside
            nb = bm.extra["nx"] * bm.extra["ny"]
            bottom = apply_T(T, bm.V[nb:2 * nb])
            c = apply_T(T, bm.com[None])[0]
            up_dir = np.array([np.cos(ax + ori + np.pi / 2), np.sin(ax + ori + np.pi / 2)])
            d = (bottom[:, :2] - c[:2]) @ up_dir
            cand = np.nonzero((d > np.percentile(d, 70)) & (d < np.percentile(d, 85)))[0]
            srng = np.random.default_rng([int(b["seed"]), 5])
            for si in srng.choice(cand, size=min(2, len(cand)), replace=False) if tilt > 0.02 else []:
                pz = bottom[si, 2]
                if pz < 0.004:
                    continue
                sv, sf = ellipsoid_mesh(pz * srng.uniform(0.8, 1.3), pz * srng.uniform(0.7, 1.1), pz / 2, n=8)
                sv = sv + [bottom[si, 0], bottom[si, 1], pz / 2]
                objs.append(SceneObject(kind="stone", V=sv, F=sf,
                                        parts=np.full(len(sf), PART_STONE, np.uint8),
                                        albedo=np.array([0.45, 0.43, 0.40]) * srng.uniform(0.7, 1.2),
                                        tex=sv[:, :2].copy()))
            n_sup = np.array([0, 0, 1.0])
        else:
            T, contact = _place_on_plane(bm, make_T(None, [b["x"], b["y"], 0.0]), (0, 0), ori)
            n_sup = np.array([0, 0, 1.0])
        Vw = apply_T(T, bm.V)
        if "tube_path" in bm.extra:
            Vw = tubing.settle_bag_tubing(bm, T, Vw, boards)
        obj = SceneObject(kind="bag", V=Vw, F=bm.F, parts=bm.parts, albedo=np.array(colour["albedo"]),
                          tex=bm.tex, gloss=colour["gloss"], transparency=colour["transparency"],
                          bag_index=bi, T=T)
        objs.append(obj)
        bags.append(BagInstance(mesh=bm, T=T, com_world=apply_T(T, bm.com[None])[0], support=support,
                                support_normal=n_sup, contact_world=contact,
                                tilt_deg=float(b.get("tilt_deg", 0.0)),
                                orientation_deg=float(b.get("orientation_deg", 0.0)),
                                facing=b.get("facing", "up"), colour=b["colour"],
                                object_index=len(objs) - 1))
    for d in spec.get("distractors", []):
        dims = d["dims"]
        T = make_T(rot_z(np.radians(d["yaw_deg"])), [d["x"], d["y"], 0.0])
        if d["kind"] == "box":
            o = _box_object("distractor", PART_DISTRACTOR, dims, T @ make_T(None, [0, 0, dims[2] / 2]),
                            d["colour"], gloss=0.2)
        else:
            if d["kind"] == "cylinder":
                v, f = cylinder_mesh(dims[0] / 2, dims[2], n=20)
            else:
                r = dims[0] / 2
                v, f = ellipsoid_mesh(r, r, r, n=10)
                v = v + [0, 0, r]
            v = apply_T(T, v)
            o = SceneObject(kind="distractor", V=v, F=f, parts=np.full(len(f), PART_DISTRACTOR, np.uint8),
                            albedo=np.array(d["colour"]), tex=v[:, :2].copy(), gloss=0.3, T=T)
        objs.append(o)
    sc = Scene(spec=spec, objects=objs, bags=bags, location=loc)
    _combine(sc)
    return sc


def experiment_scenes(size, seed0=0, trials=3, random_trials=10, colour="red"):
    """The paper's protocol for one bag size: 4 orientations x 4 tilts x `trials`, plus
    `random_trials` random orientation-tilt (stones). Yields (spec, meta)."""
    k = 0
    for tilt in TILTS_DEG:
        for ori in ORIENTATIONS_DEG:
            for t in range(trials):
                yield random_spec(seed0 + k, size=size, tilt_deg=tilt, orientation_deg=ori,
                                  colour=colour), dict(tilt_deg=tilt, orientation_deg=ori, trial=t)
                k += 1
    for t in range(random_trials):
        yield random_spec(seed0 + k, size=size, colour=colour, random_tilt=True), dict(random=True, trial=t)
        k += 1
