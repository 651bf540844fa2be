"""Intel D435 model: ray-cast colour, depth and organized cloud with ground truth.

Depth noise is Intel's model applied in the disparity domain: disparity d = f*b/z gets
N(0, subpixel) noise, so the depth RMS is z^2 * subpixel / (f * b) to first order.
Frames: everything returned is in `camera_color_optical_frame` (x right, y down, z out
of the lens); the colour image is registered to depth (one shared intrinsic).
"""
from dataclasses import dataclass, field

import numpy as np

from .bag import PART_TUBE, PART_LABEL, PART_SEAM, PART_PORT, PART_BODY, PART_PLATFORM, PART_TABLE
from .config import load_physics, load_extrinsics


@dataclass
class Camera:
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    T_base_opt: np.ndarray           # camera_color_optical_frame -> base_link
    T_base_link: np.ndarray = None   # camera_link -> base_link
    T_link_opt: np.ndarray = None
    baseline: float = 0.05
    subpixel: float = 0.08
    min_depth: float = 0.195
    max_depth: float = 10.0
    depth_unit: float = 0.001
    frame_id: str = "camera_color_optical_frame"
    parent_frame: str = "base_link"
    link_frame: str = "camera_link"
    _dirs: np.ndarray = None
    _world_rays: tuple = None

    @property
    def K(self):
        return np.array([[self.fx, 0, self.cx], [0, self.fy, self.cy], [0, 0, 1.0]])

    def ray_dirs(self):
        """(H,W,3) camera-frame ray directions with z = 1 (so t_hit is the depth)."""
        if self._dirs is None:
            u, v = np.meshgrid(np.arange(self.width, dtype=np.float64), np.arange(self.height, dtype=np.float64))
            self._dirs = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy,
                                   np.ones_like(u)], -1)
        return self._dirs

    def world_rays(self):
        """(camera-frame float32 dirs (N,3), base_link dirs, unit view dirs), cached for
        the current pose: ~18 ms per 848x480 frame that only a camera move changes."""
        key = self.T_base_opt.tobytes()
        if self._world_rays is None or self._world_rays[0] != key:
            R32 = self.T_base_opt[:3, :3].astype(np.float32)
            dirs_c = self.ray_dirs().reshape(-1, 3).astype(np.float32)
            dirs_w = dirs_c @ R32.T
            view = dirs_w / np.sqrt(np.einsum("ij,ij->i", dirs_w, dirs_w))[:, None]
            for a in (dirs_c, dirs_w, view):
                a.flags.writeable = False
            self._world_rays = (key, dirs_c, dirs_w, view)
        return self._world_rays[1:]

    def noise_sigma(self, z):
        """Intel's depth RMS at depth z (m)."""
        return z * z * self.subpixel / (self.fx * self.baseline)

    def project(self, P_base):
        """base_link points (N,3) -> pixel (N,2) and depth (N,)."""
        R, t = self.T_base_opt[:3, :3], self.T_base_opt[:3, 3]
        Pc = (np.asarray(P_base) - t) @ R
        return np.stack([self.fx * Pc[:, 0] / Pc[:, 2] + self.cx, self.fy * Pc[:, 1] / Pc[:, 2] + self.cy], 1), Pc[:, 2]


def d435(width=848, height=480, extrinsics=None, physics=None, look_at=None):
    """D435 at `width` x `height` with the 87 deg horizontal depth FOV (square pixels:
    f = W / (2 tan(87/2)) -> 446.8 px at 848 wide, vertical FOV 56.5 deg at 848x480)."""
    phys = physics or load_physics()
    d = phys["d435"]
    ex = extrinsics if isinstance(extrinsics, dict) else load_extrinsics(extrinsics)
    f = width / (2.0 * np.tan(np.radians(d["hfov_deg"]) / 2.0))
    return Camera(width=int(width), height=int(height), fx=f, fy=f, cx=(width - 1) / 2.0,
                  cy=(height - 1) / 2.0, T_base_opt=ex["T_base_opt"], T_base_link=ex["T_base_link"],
                  T_link_opt=ex["T_link_opt"], baseline=d["baseline"], subpixel=d["subpixel"],
                  min_depth=d["min_depth"], max_depth=d["max_depth"], depth_unit=d["depth_unit"],
                  frame_id=ex["optical_frame"], parent_frame=ex["parent_frame"], link_frame=ex["camera_frame"])


@dataclass
class Frame:
    rgb: np.ndarray          # (H,W,3) uint8
    depth: np.ndarray        # (H,W) float32 metres, NaN invalid (measured)
    depth_true: np.ndarray   # (H,W) float32 metres, NaN where no surface
    points: np.ndarray       # (H,W,3) float32 in camera_color_optical_frame, NaN invalid
    bag_id: np.ndarray       # (H,W) int16, index of the bag in scene.bags, -1 none
    part: np.ndarray         # (H,W) uint8 part id (bag.PART_*)
    normal: np.ndarray       # (H,W,3) float32 true unit normal in camera frame (toward camera)
    obj_id: np.ndarray       # (H,W) int16 index into scene.objects, -1 none
    boxes: list              # [{bag_id, xmin, ymin, xmax, ymax, size, colour, pixels}]
    camera: Camera = None
    stamp: float = 0.0
    extra: dict = field(default_factory=dict)


_TEX_CACHE = {}
_GAMMA_LUT = (np.linspace(0, 1, 4096) ** (1 / 2.2) * 255 + 0.5).astype(np.uint8)


def _noise_tex(seed, n=256):
    if seed not in _TEX_CACHE:
        r = np.random.default_rng(seed)
        a = r.uniform(-1, 1, (n, n)).astype(np.float32)
        # a little blur for a natural speckle
        a = (a + np.roll(a, 1, 0) + np.roll(a, 1, 1) + np.roll(np.roll(a, 1, 0), 1, 1)) / 2.0
        _TEX_CACHE[seed] = a
    return _TEX_CACHE[seed]


def _sample_tex(tex, s, t, cell):
    n = tex.shape[0]
    i = (s * np.float32(1.0 / cell) + np.float32(1 << 20)).astype(np.int32) & (n - 1)
    j = (t * np.float32(1.0 / cell) + np.float32(1 << 20)).astype(np.int32) & (n - 1)
    return tex[j, i]


def _vertex_normals(scene):
    if "vn" not in scene.cache:
        fn = np.cross(scene.V[scene.F[:, 1]] - scene.V[scene.F[:, 0]], scene.V[scene.F[:, 2]] - scene.V[scene.F[:, 0]])
        idx = scene.F.ravel()
        nv = len(scene.V)
        vn = np.stack([np.bincount(idx, weights=np.repeat(fn[:, c], 3), minlength=nv) for c in range(3)], 1)
        vn /= np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-12)
        scene.cache["vn"] = vn.astype(np.float32)
        scene.cache["tex32"] = scene.tex.astype(np.float32)
    return scene.cache["vn"]


def _obj_arrays(scene):
    if "obj" not in scene.cache:
        o = scene.objects
        scene.cache["obj"] = dict(
            albedo=np.array([ob.albedo for ob in o], np.float32),
            face_normal=scene.face_normal.astype(np.float32),
            gloss=np.array([ob.gloss for ob in o], np.float32),
            transp=np.array([ob.transparency for ob in o], np.float32),
            bag=np.array([ob.bag_index for ob in o], np.int16),
            kind=np.array([{"table": 0, "platform": 1, "bag": 2, "stone": 3, "distractor": 4}[ob.kind] for ob in o]))
    return scene.cache["obj"]


def _cast(scene, origin, dirs, opaque=False):
    import open3d as o3d
    rays = np.empty((len(dirs), 6), np.float32)
    rays[:, :3] = origin
    rays[:, 3:] = dirs
    if opaque:
        rc, faces = scene.raycaster(opaque_only=True)
    else:
        rc, faces = scene.raycaster(), None
    ans = rc.cast_rays(o3d.core.Tensor(rays))
    t = ans["t_hit"].numpy()
    prim = ans["primitive_ids"].numpy().astype(np.int64)
    uv = ans["primitive_uvs"].numpy()
    hit = np.isfinite(t)
    prim = np.where(hit, prim, 0)
    if faces is not None and len(faces):
        prim = faces[prim]
    return t, prim, uv, hit


def _surface_colour(scene, loc, prim, uv, hit, pts_w, view_w, rng):
    """Shaded linear colour of the hit surfaces (N,3)."""
    oa = _obj_arrays(scene)
    _vertex_normals(scene)
    obj = scene.face_obj[prim]
    kind_all = oa["kind"][obj]
    # flat objects: face normal and world xy as texture; bags: smooth interpolation
    n = oa["face_normal"][prim]
    tx = pts_w[:, :2].copy()
    bi = np.nonzero(kind_all == 2)[0]
    if len(bi):
        vn = scene.cache["vn"]
        t32 = scene.cache["tex32"]
        F = scene.F[prim[bi]]
        ub = uv[bi]
        w0 = (1 - ub[:, 0] - ub[:, 1])[:, None]
        u1, u2 = ub[:, :1], ub[:, 1:2]
        nb = w0 * vn[F[:, 0]] + u1 * vn[F[:, 1]] + u2 * vn[F[:, 2]]
        nb /= np.maximum(np.sqrt(np.einsum("ij,ij->i", nb, nb)), 1e-9)[:, None]
        n[bi] = nb
        tx[bi] = w0 * t32[F[:, 0]] + u1 * t32[F[:, 1]] + u2 * t32[F[:, 2]]
    flip = np.einsum("ij,ij->i", n, view_w) > 0
    n[flip] *= -1
    part = scene.face_part[prim]
    alb = oa["albedo"][obj]
    kind = kind_all
    s, t = tx[:, 0], tx[:, 1]
    nt = _noise_tex(11)
    # table textures by location
    m = kind == 0
    if m.any():
        style = loc["tex"]
        if style == "wood":
            g = 0.5 + 0.5 * np.sin(s[m] * 90 + 6 * _sample_tex(nt, s[m], t[m] * 0.2, 0.01))
        elif style == "brushed":
            g = _sample_tex(nt, s[m] * 0.05, t[m], 0.001)
        elif style == "grid":
            g = ((np.abs(((s[m] + 1) % 0.05) - 0.025) < 0.001) | (np.abs(((t[m] + 1) % 0.05) - 0.025) < 0.001)) * 2.0 - 0.5
        else:
            g = _sample_tex(nt, s[m], t[m], 0.002)
        alb[m] *= (1 + loc["tex_amp"] * g)[:, None]
    m = kind == 1
    if m.any():
        g = 0.5 + 0.5 * np.sin(s[m] * 150 + 5 * _sample_tex(nt, s[m] * 0.3, t[m], 0.004))
        alb[m] *= (0.85 + 0.25 * g)[:, None]
    m = kind == 2
    if m.any():
        frost = np.clip(_sample_tex(_noise_tex(5), s[m], t[m], 0.003) * 0.5 + 0.1, 0, 1)
        alb[m] = alb[m] * (1 - 0.25 * frost[:, None]) + 0.25 * frost[:, None] * 0.9
        pm = part[m]
        seam = pm == PART_SEAM
        sub = alb[m]
        sub[seam] = sub[seam] * 0.6 + 0.3
        port = (pm == PART_PORT) | (pm == PART_TUBE)
        sub[port] = np.array([0.80, 0.80, 0.76])
        lab = pm == PART_LABEL
        if lab.any():
            ls, lt = s[m][lab], t[m][lab]
            bar = (np.floor(ls / 0.0012) % 3 == 0) & (np.abs(lt % 0.02 - 0.01) < 0.0035)
            txt = (_sample_tex(_noise_tex(3), ls, lt, 0.0015) > 0.3) & (np.abs(lt % 0.008) < 0.003)
            v = np.where(bar | txt, 0.08, 0.88)
            sub[lab] = np.stack([v, v, v * 0.97], 1)
        alb[m] = sub
    L = np.asarray(loc["light_dir"], np.float32)
    L = L / np.linalg.norm(L)
    diff = np.clip(n @ L, 0, None)
    gl = oa["gloss"][obj]
    spec = np.zeros(len(n), np.float32)
    g = np.nonzero(gl > 0)[0]
    if len(g):
        h = L - view_w[g]
        h /= np.sqrt(np.einsum("ij,ij->i", h, h))[:, None]
        c = np.clip(np.einsum("ij,ij->i", n[g], h), 0, 1)
        c2 = c * c
        c4 = c2 * c2
        c8 = c4 * c4
        c16 = c8 * c8
        spec[g] = gl[g] * c16 * c16 * c8 * c4  # c^44
    return alb, diff, spec, n, obj, part


def _shade(scene, loc, prim, uv, pts_w, view_w, shadows):
    alb, diff, spec, n, obj, part = _surface_colour(scene, loc, prim, uv, None, pts_w, view_w, None)
    light = np.float32(loc["light"])
    if shadows and len(prim):
        import open3d as o3d
        L = np.asarray(loc["light_dir"], float)
        L = L / np.linalg.norm(L)
        # shadow rays for every `stride`-th pixel of the list (soft enough for images)
        stride = 2 if len(prim) > 100000 else 1
        sel = slice(None, None, stride)
        ps = pts_w[sel]
        rays = np.empty((len(ps), 6), np.float32)
        rays[:, :3] = ps + n[sel] * 2e-4
        rays[:, 3:] = L
        occ = np.isfinite(scene.raycaster().cast_rays(o3d.core.Tensor(rays))["t_hit"].numpy())
        occ = np.repeat(occ, stride)[:len(prim)]
        light = np.where(occ, light * np.float32(0.15), light)
    tint = np.asarray(loc["tint"], np.float32)
    col = alb * tint * (np.float32(loc["ambient"]) + light * diff)[:, None]
    col += (light * spec)[:, None]
    return col, n, obj, part


def _clean_frame(scene, cam, shadows):
    """Noise-free ray-cast of `scene` through `cam` (colour, depth, labels, normals).
    Cached in the scene per camera pose/intrinsics: the scene is static, so every
    later frame only draws new sensor noise."""
    key = ("clean", cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.T_base_opt.tobytes(), bool(shadows))
    if key in scene.cache:
        return scene.cache[key]
    for k in [k for k in scene.cache if isinstance(k, tuple) and k[0] == "clean"][:-3]:
        del scene.cache[k]  # keep the last few camera poses only
    H, W = cam.height, cam.width
    R, o = cam.T_base_opt[:3, :3], cam.T_base_opt[:3, 3]
    R32 = R.astype(np.float32)
    dirs_c, dirs_w, view = cam.world_rays()
    t, prim, uv, hit = _cast(scene, o, dirs_w)
    N = H * W
    loc = scene.location
    pts_w = o.astype(np.float32) + dirs_w * np.where(hit, t, 0)[:, None]
    col = np.empty((N, 3), np.float32)
    col[:] = np.asarray(loc["table"], np.float32) * 0.2
    # Usually every ray hits (the table fills the view): a slice then avoids copying
    # each per-pixel array through an index list of all 400k pixels.
    hi = slice(None) if hit.all() else np.nonzero(hit)[0]
    c, n_w, obj_h, part_h = _shade(scene, loc, prim[hi], uv[hi], pts_w[hi], view[hi], shadows)
    oa = _obj_arrays(scene)
    col[hi] = c
    obj = np.full(N, -1, np.int16)
    obj[hi] = obj_h
    part = np.zeros(N, np.uint8)
    part[hi] = part_h
    normal_w = np.full((N, 3), np.nan, np.float32)
    nf = oa["face_normal"][prim[hi]]
    nf[np.einsum("ij,ij->i", nf, view[hi]) > 0] *= -1
    normal_w[hi] = nf
    z_true = np.where(hit, t, np.nan).astype(np.float32)
    transp = np.zeros(N, np.float32)
    transp[hi] = oa["transp"][obj_h]
    gloss = np.zeros(N, np.float32)
    gloss[hi] = oa["gloss"][obj_h]
    ti = np.nonzero(transp > 0)[0]
    t2 = hit2 = None
    if len(ti):
        t2, prim2, uv2, hit2 = _cast(scene, o, dirs_w[ti], opaque=True)
        c2 = np.zeros((len(ti), 3), np.float32)
        c2[:] = np.asarray(loc["table"]) * 0.2
        h2 = np.nonzero(hit2)[0]
        if len(h2):
            pw2 = o.astype(np.float32) + dirs_w[ti[h2]] * t2[h2, None]
            c2[h2], _, _, _ = _shade(scene, loc, prim2[h2], uv2[h2], pw2, view[ti[h2]], False)
        a = transp[ti][:, None]
        col[ti] = (1 - a) * col[ti] + a * c2 * oa["albedo"][obj[ti]] * 1.1
    cosi = np.abs(np.einsum("ij,ij->i", np.nan_to_num(normal_w), view))
    bag_id = np.full(N, -1, np.int16)
    bag_id[hi] = oa["bag"][obj_h]
    bag_id = bag_id.reshape(H, W)
    part = part.reshape(H, W)
    out = dict(col=col, z_true=z_true, obj=obj.reshape(H, W), part=part, bag_id=bag_id,
               normal_c=(normal_w @ R32).reshape(H, W, 3), cosi=cosi, transp=transp, gloss=gloss, ti=ti, t2=t2,
               hit2=hit2, dirs_c=dirs_c, boxes=boxes_from_labels(scene, bag_id, part))
    for v in out.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    scene.cache[key] = out
    return out


def render(scene, cam, seed=0, noise=True, physics=None, shadows=True, depth=True):
    """Renders one D435 frame of `scene` (see Frame). Same seed -> same frame.
    noise=False: ideal depth and colour; depth=False: skip the depth model (colour only,
    depth/points are then the ideal values)."""
    phys = (physics or load_physics())["d435"]
    rng = np.random.default_rng([int(seed), 2718])
    H, W = cam.height, cam.width
    N = H * W
    cl = _clean_frame(scene, cam, shadows)
    col = cl["col"].copy() if noise else cl["col"]
    z = cl["z_true"].copy()
    ti, t2, hit2 = cl["ti"], cl["t2"], cl["hit2"]
    dirs_c = cl["dirs_c"]
    if len(ti) and noise and depth:
        u = rng.random(len(ti))
        drop = u < phys["transparent_dropout"]
        through = (~drop) & (u < phys["transparent_dropout"] + phys["transparent_passthrough"])
        zt = z[ti]
        zt[drop] = np.nan
        zt[through] = np.where(hit2[through], t2[through], np.nan)
        z[ti] = zt
    if noise and depth:
        cosi = cl["cosi"]
        a0, a1 = phys["slope_dropout_start_deg"], phys["slope_dropout_full_deg"]
        u = rng.random(N, dtype=np.float32)
        drop = np.zeros(N, bool)
        st = np.nonzero(cosi < np.cos(np.radians(a0)))[0]
        if len(st):
            inc = np.degrees(np.arccos(np.clip(cosi[st], 0, 1)))
            drop[st] = u[st] < np.clip((inc - a0) / (a1 - a0), 0, 1) ** 1.5
        gl = cl["gloss"]
        gi = np.nonzero(gl > 0)[0]
        if len(gi):
            # specular saturation: blobs where a glossy surface faces the emitter, plus
            # scattered holes on the wet surface
            blob = _blob_field(rng, H, W).ravel()[gi]
            inc = np.degrees(np.arccos(np.clip(cosi[gi], 0, 1)))
            p_spec = gl[gi] * phys["specular_dropout_max"] * np.exp(-(inc / phys["specular_cone_deg"]) ** 2)
            drop[gi] |= (blob < p_spec) | (u[gi] > 1.0 - gl[gi] * phys["wet_dropout"])
        z[drop] = np.nan
        # Intel's stereo noise in the disparity domain
        fb = cam.fx * cam.baseline
        d = fb / z + cam.subpixel * rng.standard_normal(N, dtype=np.float32)
        z = fb / d
        zi = z.reshape(H, W)
        zi = _flying_pixels(zi, rng, phys["flying_pixel_edge"], phys["flying_pixel_prob"])
        z = zi.ravel()
        z = np.round(z / cam.depth_unit) * cam.depth_unit
        z[(z < cam.min_depth) | (z > cam.max_depth)] = np.nan
    if noise:
        col += phys["color_noise"] * _colour_noise(rng, N)
    rgb = _GAMMA_LUT[np.clip(col * 4095, 0, 4095).astype(np.int32)].reshape(H, W, 3)
    depth = z.reshape(H, W)
    points = (dirs_c * z[:, None]).reshape(H, W, 3)
    return Frame(rgb=rgb, depth=depth, depth_true=cl["z_true"].reshape(H, W), points=points,
                 bag_id=cl["bag_id"], part=cl["part"], normal=cl["normal_c"], obj_id=cl["obj"],
                 boxes=[dict(b) for b in cl["boxes"]], camera=cam)


def boxes_from_labels(scene, bag_id, part):
    """Exact 2D boxes of the visible pixels of each bag (tubing excluded)."""
    out = []
    m_all = (bag_id >= 0) & (part != PART_TUBE)
    for k, b in enumerate(scene.bags):
        m = m_all & (bag_id == k)
        cnt = int(m.sum())
        if cnt == 0:
            continue
        ys, xs = np.nonzero(m.any(1))[0], np.nonzero(m.any(0))[0]
        out.append(dict(bag_id=k, xmin=int(xs[0]), ymin=int(ys[0]), xmax=int(xs[-1]), ymax=int(ys[-1]),
                        size=b.mesh.size, colour=b.colour, facing=b.facing, pixels=cnt))
    return out


def _blob_field(rng, H, W, cell=6):
    h, w = H // cell + 2, W // cell + 2
    g = rng.uniform(size=(h, w)).astype(np.float32)
    g = np.repeat(np.repeat(g, cell, 0), cell, 1)[:H, :W]
    return g


def _colour_noise(rng, N):
    """Per-pixel colour noise: a cached unit-normal field read at a seeded offset."""
    if "cn" not in _TEX_CACHE:
        _TEX_CACHE["cn"] = np.random.default_rng(99).standard_normal((1 << 22) + 3 * 1024, dtype=np.float32)
    base = _TEX_CACHE["cn"]
    n = 3 * N
    if n > len(base) - 1024:
        return rng.standard_normal((N, 3), dtype=np.float32)
    off = int(rng.integers(0, len(base) - n))
    return base[off:off + n].reshape(N, 3)


def _flying_pixels(z, rng, rel, prob):
    """Mixed foreground/background depth at depth discontinuities: a pixel whose
    neighbour is farther by more than `rel`*z gets a depth between the two."""
    zz = np.nan_to_num(z, nan=0.0)
    best = np.zeros_like(zz)
    for a, b in (((slice(None), slice(0, -1)), (slice(None), slice(1, None))),
                 ((slice(None), slice(1, None)), (slice(None), slice(0, -1))),
                 ((slice(0, -1), slice(None)), (slice(1, None), slice(None))),
                 ((slice(1, None), slice(None)), (slice(0, -1), slice(None)))):
        diff = zz[b] - zz[a]
        np.maximum(best[a], np.where(zz[b] > 0, diff, 0), out=best[a])
    edge = (best > rel * zz) & (zz > 0)
    sel = edge & (rng.random(z.shape, dtype=np.float32) < prob)
    out = z.copy()
    out[sel] = zz[sel] + rng.uniform(0.1, 0.9, int(sel.sum())).astype(np.float32) * best[sel]
    return out
