"""Ray casting and shading of a bag_sim scene for the D435 model: the noise-free colour,
depth, normals and labels of a frame (`clean_frame`, cached per camera pose), and the
display gamma the colour image is written with."""
import numpy as np

from .bag import PART_LABEL, PART_PORT, PART_SEAM, PART_TUBE
from .labels import boxes_from_labels

_TEX_CACHE = {}
GAMMA_LUT = (np.linspace(0, 1, 4096) ** (1 / 2.2) * 255 + 0.5).astype(np.uint8)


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


def clean_frame(scene, cam, shadows):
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
