"""Frozen blood-bag meshes.

A bag is built in its own frame: origin at the centre of the outer flange outline on
the weld mid-plane, x along the length with the inlet/outlet ports at +x, z out of the
label side. The ice body is a pair of height fields (top and bottom) over a regular
grid that covers the whole outline; outside the (irregular) body outline both fields
sit at +-film thickness, which is the welded seam flange. The two fields are joined
along the outer border by a thin side strip, so the body mesh is closed and its
volume is exact by the divergence theorem.
"""
from dataclasses import dataclass, field

import numpy as np

from .geometry import grid_mesh, mesh_volume, mesh_centroid, tube_mesh

PART_NONE = 0
PART_TABLE = 1
PART_PLATFORM = 2
PART_BODY = 3
PART_SEAM = 4
PART_PORT = 5
PART_LABEL = 6
PART_TUBE = 7
PART_DISTRACTOR = 8
PART_STONE = 9
PART_NAMES = {PART_NONE: "none", PART_TABLE: "table", PART_PLATFORM: "platform",
              PART_BODY: "body", PART_SEAM: "seam", PART_PORT: "port", PART_LABEL: "label",
              PART_TUBE: "tube", PART_DISTRACTOR: "distractor", PART_STONE: "stone"}
SEALABLE_PARTS = (PART_BODY, PART_LABEL)

# Geometry of the two bag sizes. Outline sizes are those of common 500 ml / 1000 ml
# blood-component bags (flat outline); the profile exponents make the small bag bulge
# more (the paper: ice expands more in the smaller volume -> larger curvature).
SIZES = {
    "small": dict(volume=500e-6, outer=(0.190, 0.120), flange=0.009, port_flange=0.024,
                  p=2.6, m=2.2, q=0.55, top_frac=0.62),
    "big": dict(volume=1000e-6, outer=(0.260, 0.160), flange=0.010, port_flange=0.026,
                p=3.6, m=3.5, q=0.5, top_frac=0.60),
}
COLOURS = {
    # albedo (linear rgb), gloss (wet specular weight), transparency (0 opaque .. 1 clear)
    "red": dict(albedo=(0.42, 0.03, 0.05), gloss=0.55, transparency=0.0),
    "pink": dict(albedo=(0.90, 0.45, 0.55), gloss=0.55, transparency=0.0),
    "blue": dict(albedo=(0.12, 0.25, 0.75), gloss=0.55, transparency=0.0),
    "transparent": dict(albedo=(0.86, 0.90, 0.93), gloss=0.8, transparency=0.75),
    "yellow": dict(albedo=(0.92, 0.78, 0.22), gloss=0.55, transparency=0.0),
}
FILM_HALF = 0.0004  # m, half of the welded two-film seam (2 x 0.4 mm PVC)


@dataclass
class BagMesh:
    size: str
    colour: str
    seed: int
    V: np.ndarray            # (N,3) local vertices
    F: np.ndarray            # (M,3) triangles
    parts: np.ndarray        # (M,) part id per triangle
    tex: np.ndarray          # (N,2) texture coordinates = local x, y (m)
    volume_target: float     # m^3
    ice_volume: float        # m^3, closed body mesh volume minus the film slab
    film_volume: float       # m^3
    mass: float              # kg
    com: np.ndarray          # (3,) local centre of mass
    outer: tuple             # (Lx, Ly) outline, m
    body_box: tuple          # (x0, x1, y0, y1) body rectangle, m
    label_box: tuple         # (x0, x1, y0, y1)
    port_tips: np.ndarray    # (k,3) local port axis points (mid-length)
    n_body_faces: int = 0    # faces [0, n_body_faces) form the closed body mesh
    extra: dict = field(default_factory=dict)


def _smooth_noise(rng, X, Y, n_waves, wavelength, amp):
    out = np.zeros_like(X)
    for _ in range(n_waves):
        th = rng.uniform(0, 2 * np.pi)
        lam = wavelength * rng.uniform(0.6, 1.6)
        ph = rng.uniform(0, 2 * np.pi)
        out += np.cos((np.cos(th) * X + np.sin(th) * Y) * 2 * np.pi / lam + ph)
    return amp * out / np.sqrt(max(n_waves, 1))


def _flange_deformation(rng, X, Y, Lx, Ly, x_port, in_flange, flange, droop):
    """Out-of-plane shape of the welded seam strip (m, bag-local z): it droops by `sag`
    towards its free outer edge (quadratic, like a cantilevered strip), waves along its
    length and wrinkles near the weld. The across-strip coordinate s runs from 0 at the
    strip's widest inner edge to 1 at the outer border, so where a narrower side strip
    meets the ice body it is already displaced (up to ~3 mm, median under 1 mm): a kink
    at the weld line, not a zero. The port end is held flat by the stiff port tubes."""
    width = np.maximum(np.minimum.reduce([X + Lx / 2, Lx / 2 - X, Y + Ly / 2, Ly / 2 - Y]), 0.0)
    # s: 1 at the outer border, 0 at the widest strip's inner edge
    edge_dist = np.where(in_flange, width, np.inf)
    reach = np.max(np.where(in_flange, width, 0.0))
    s = np.where(in_flange, 1.0 - np.clip(edge_dist / max(reach, 1e-6), 0, 1), 0.0)
    theta = np.arctan2(Y / Ly, X / Lx)
    k = rng.integers(5, 10)
    wave = flange["wave_amplitude"] * np.sin(k * theta + rng.uniform(0, 2 * np.pi))
    wrinkle = _smooth_noise(rng, X, Y, 6, 0.012, flange["wrinkle_amplitude"])
    shape = droop * flange["sag"] * s ** 2 + (wave + wrinkle) * s
    return np.where(in_flange & (X < x_port), shape, 0.0)


def make_bag(size="big", colour="red", seed=0, resolution=0.0025, density_ice=917.0,
             density_film=1380.0, flange=None, flange_droop=-1.0):
    """Builds one frozen bag. Same (size, colour, seed, resolution, flange) -> identical bytes.
    flange: {sag, wave_amplitude, wrinkle_amplitude} (physics.yaml `flange`; None = a flat
    strip); flange_droop: -1 droops towards local -z (the bag lies label side up), +1 towards +z."""
    if size not in SIZES:
        raise ValueError("bag size must be one of %s, got %r" % (list(SIZES), size))
    if colour not in COLOURS:
        raise ValueError("bag colour must be one of %s, got %r" % (list(COLOURS), colour))
    P = SIZES[size]
    rng = np.random.default_rng([int(seed), 7919 if size == "big" else 104729])
    Lx, Ly = P["outer"]
    Lx *= rng.uniform(0.97, 1.03)
    Ly *= rng.uniform(0.97, 1.03)
    fl, pfl = P["flange"], P["port_flange"]
    x0, x1 = -Lx / 2 + fl, Lx / 2 - pfl
    y0, y1 = -Ly / 2 + fl, Ly / 2 - fl
    xc, a, b = (x0 + x1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    nx = int(np.ceil(Lx / resolution)) + 1
    ny = int(np.ceil(Ly / resolution)) + 1
    xs = np.linspace(-Lx / 2, Lx / 2, nx)
    ys = np.linspace(-Ly / 2, Ly / 2, ny)
    X, Y = np.meshgrid(xs, ys)
    # irregular outline: superellipse radius with a smooth angular wobble
    U, Vv = (X - xc) / a, Y / b
    ang = np.arctan2(Vv, U)
    wob = np.zeros_like(ang)
    for k in (2, 3, 5):
        wob += rng.normal(0, 0.012) * np.cos(k * ang + rng.uniform(0, 2 * np.pi))
    p = P["p"] * rng.uniform(0.9, 1.1)
    r = (np.abs(U) ** p + np.abs(Vv) ** p) ** (1.0 / p) / (0.985 + wob)
    prof = np.clip(1.0 - np.clip(r, 0, 1) ** P["m"], 0, 1) ** P["q"]
    # asymmetric peak and low-frequency irregularity of the frozen body
    shift = rng.uniform(-0.15, 0.15) * a
    prof *= np.clip(1.0 + 0.15 * (X - xc - shift) / a * rng.uniform(-1, 1), 0.6, 1.4)
    irr_t = 1.0 + _smooth_noise(rng, X, Y, 5, 0.08, 0.10)
    irr_b = 1.0 + _smooth_noise(rng, X, Y, 4, 0.10, 0.08)
    top_frac = P["top_frac"] * rng.uniform(0.95, 1.05)
    top_shape = top_frac * prof * irr_t
    bot_shape = (1 - top_frac) * prof * irr_b
    # random bumps (ice crystals, folds of the film), vanishing at the outline
    bumps = np.zeros_like(X)
    for _ in range(rng.integers(6, 14)):
        cx, cy = xc + rng.uniform(-0.8, 0.8) * a, rng.uniform(-0.8, 0.8) * b
        s = rng.uniform(0.005, 0.014)
        bumps += rng.uniform(-1.0, 2.5) * 1e-3 * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / (2 * s * s))
    bumps *= np.sqrt(prof)
    # trapezoid weights on the grid = exact integral of the triangulated height fields
    w = np.ones((ny, nx))
    w[0, :] *= 0.5
    w[-1, :] *= 0.5
    w[:, 0] *= 0.5
    w[:, -1] *= 0.5
    dA = (xs[1] - xs[0]) * (ys[1] - ys[0])
    V_target = P["volume"]
    shape_int = ((top_shape + bot_shape) * w).sum() * dA
    bump_int = (bumps * w).sum() * dA
    scale = (V_target - bump_int) / shape_int
    top = FILM_HALF + scale * top_shape + np.maximum(bumps, -scale * top_shape)
    bot = -FILM_HALF - scale * bot_shape
    if flange is not None:
        # own stream: the flange shape does not move any other draw of the bag
        frng = np.random.default_rng([int(seed), 7013])
        bend = _flange_deformation(frng, X, Y, Lx, Ly, x1, prof <= 0.0, flange, flange_droop)
        top, bot = top + bend, bot + bend
    # mesh: top grid, bottom grid (reversed winding), side strip on the border
    N = nx * ny
    Vt = np.stack([X.ravel(), Y.ravel(), top.ravel()], 1)
    Vb = np.stack([X.ravel(), Y.ravel(), bot.ravel()], 1)
    Ft = grid_mesh(nx, ny)
    Fb = Ft[:, [0, 2, 1]] + N
    border = np.concatenate([np.arange(nx), np.arange(1, ny) * nx + nx - 1,
                             (ny - 1) * nx + np.arange(nx - 2, -1, -1),
                             np.arange(ny - 2, 0, -1) * nx])
    bn = np.roll(border, -1)
    Fs = np.concatenate([np.stack([border, bn + N, bn], 1), np.stack([border, border + N, bn + N], 1)])
    V = np.vstack([Vt, Vb])
    F = np.vstack([Ft, Fb, Fs]).astype(np.int32)
    vol = mesh_volume(V, F)
    if vol < 0:
        F = F[:, [0, 2, 1]]
        Ft, Fb, Fs = F[:len(Ft)], F[len(Ft):len(Ft) + len(Fb)], F[len(Ft) + len(Fb):]
        vol = -vol
    film_volume = 2 * FILM_HALF * Lx * Ly
    ice_volume = vol - film_volume
    com = mesh_centroid(V, F)
    # parts per face: body where the ice is thicker than ~1 mm over the film
    thick = (top - bot).ravel()
    body_v = thick > 2 * FILM_HALF + 1.0e-3
    parts = np.full(len(F), PART_SEAM, np.uint8)
    nt = len(Ft)
    fb_top = body_v[Ft].all(1)
    fb_bot = body_v[Fb - N].all(1)
    parts[:nt][fb_top] = PART_BODY
    parts[nt:nt + len(Fb)][fb_bot] = PART_BODY
    # label on the label side (+z), centred a little towards the bottom end (-x)
    lw, lh = 0.42 * 2 * a, 0.55 * 2 * b
    lcx = xc - 0.12 * a + rng.uniform(-0.05, 0.05) * a
    lab = (lcx - lw / 2, lcx + lw / 2, -lh / 2, lh / 2)
    cen = V[Ft].mean(1)
    in_lab = (cen[:, 0] > lab[0]) & (cen[:, 0] < lab[1]) & (cen[:, 1] > lab[2]) & (cen[:, 1] < lab[3])
    parts[:nt][in_lab & fb_top] = PART_LABEL
    tex = np.vstack([Vt[:, :2], Vb[:, :2]])
    n_body_faces = len(F)
    # ports and tubing at +x: short stiff port tubes lying on the flange, one tube out
    Vs, Fs_, Ps, Ts = [V], [F], [parts], [tex]
    nv = len(V)
    n_ports = 2 if rng.uniform() < 0.5 else 3
    ys_p = np.linspace(-0.45 * b, 0.45 * b, n_ports) + rng.uniform(-0.08, 0.08) * b
    port_tips = []
    for k, yp in enumerate(ys_p):
        rp = rng.uniform(0.0032, 0.0042)
        xa, xb = x1 - 0.004, Lx / 2 + rng.uniform(0.012, 0.022)
        path = np.array([[xa, yp, FILM_HALF + rp], [xb, yp, FILM_HALF + rp]])
        pv, pf = tube_mesh(path, rp, n=12)
        Vs.append(pv)
        Fs_.append(pf + nv)
        Ps.append(np.full(len(pf), PART_PORT, np.uint8))
        Ts.append(pv[:, :2])
        nv += len(pv)
        port_tips.append([(xa + xb) / 2, yp, FILM_HALF + rp])
        if k == 0:
            # the collection tubing: a curve leaving the first port, in the bag plane
            L = rng.uniform(0.07, 0.14)
            s = np.linspace(0, 1, 14)
            bend = rng.uniform(-1.3, 1.3)
            th = bend * s ** 1.5
            pts = np.zeros((len(s), 3))
            ds = L / (len(s) - 1)
            pos = np.array([xb, yp])
            for i in range(len(s)):
                pts[i, :2] = pos
                pos = pos + ds * np.array([np.cos(th[i]), np.sin(th[i])])
            rt = 0.0022
            pts[:, 2] = FILM_HALF + rt
            tv, tf = tube_mesh(pts, rt, n=8)
            Vs.append(tv)
            Fs_.append(tf + nv)
            Ps.append(np.full(len(tf), PART_TUBE, np.uint8))
            Ts.append(tv[:, :2])
            nv += len(tv)
    V = np.vstack(Vs)
    F = np.vstack(Fs_).astype(np.int32)
    parts = np.concatenate(Ps)
    tex = np.vstack(Ts)
    mass = density_ice * ice_volume + density_film * film_volume
    return BagMesh(size=size, colour=colour, seed=int(seed), V=V, F=F, parts=parts, tex=tex,
                   volume_target=V_target, ice_volume=ice_volume, film_volume=film_volume,
                   mass=float(mass), com=com, outer=(Lx, Ly), body_box=(x0, x1, y0, y1),
                   label_box=lab, port_tips=np.array(port_tips), n_body_faces=n_body_faces,
                   extra=dict(nx=nx, ny=ny, peak_thickness=float((top - bot).max())))


def flipped(bag):
    """The same bag lying label-side down (rotated 180 deg about its x axis)."""
    R = np.diag([1.0, -1.0, -1.0])
    out = BagMesh(**{k: getattr(bag, k) for k in bag.__dataclass_fields__})
    out.V = bag.V @ R.T
    out.com = R @ bag.com
    out.port_tips = bag.port_tips @ R.T
    out.extra = dict(bag.extra, facing="down")
    return out
