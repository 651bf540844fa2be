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
from functools import lru_cache

import numpy as np

from . import film, tubing
from .config import declared_ranges, load_physics
from .geometry import grid_mesh, mesh_volume, mesh_centroid, tube_mesh, rest_rotation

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


# The legacy body's port-end layout (the film body draws its layout from physics.yaml `bag`).
LEGACY_PORTS = dict(port_count=(2, 3), port_radius=(0.0032, 0.0042), port_protrusion=(0.012, 0.022))


def _legacy_body(rng, P, resolution):
    """The earlier body: superellipse profile with exponents, thickness scaled to the volume
    (the film is not checked). Kept draw for draw so results made with it reproduce."""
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
    return dict(X=X, Y=Y, xs=xs, ys=ys, top=top, bot=bot, in_flange=prof <= 0.0, Lx=Lx, Ly=Ly,
                box=(x0, x1, y0, y1), xc=xc, a=a, b=b, volume_target=V_target, ports=LEGACY_PORTS,
                extra={})


@lru_cache(maxsize=1)
def _declared():
    """physics.yaml's declared ranges (parsed once)."""
    return declared_ranges()


def _draw(rng, declared, key):
    """One bag's value of a physics.yaml parameter, uniform over its declared range."""
    d = declared[key]
    return float(rng.uniform(d.low, d.high))


def _film_body(seed, size, resolution, physics):
    """The film body (film.py) of one bag: outline, fill and freezing drawn per bag from the
    declared ranges of physics.yaml `bag`."""
    B, D = physics["bag"], _declared()
    rng = np.random.default_rng([int(seed), 7919 if size == "big" else 104729, 2])
    scale = B["outline_scale"]  # the population's outline against the nominal one (calibratable)
    outline = dict(half_length=_draw(rng, D, "bag.%s_body_length" % size) * scale / 2,
                   half_width=_draw(rng, D, "bag.%s_body_width" % size) * scale / 2,
                   exponent=_draw(rng, D, "bag.body_corner_exponent"),
                   flange=_draw(rng, D, "bag.side_flange"), port_flange=_draw(rng, D, "bag.port_flange"))
    liquid = B["volumes"][size] * (1.0 + _draw(rng, D, "bag.fill_deviation") + B["fill_shift"])
    ice = liquid * B["freeze_expansion"]
    shape = "shelf" if rng.uniform() < B["flat_underside_fraction"] else "free"
    g = film.fit_body(shape, outline, ice, resolution)
    xs, ys = g["xs"], g["ys"]
    X, Y = np.meshgrid(xs, ys)
    on = np.isfinite(g["top"])
    fz = np.broadcast_to(g["flange_z"], X.shape)
    top = np.where(on, g["top"], fz) + FILM_HALF
    bot = np.where(on, g["bot"], fz) - FILM_HALF
    yb = float(np.max(np.abs(Y[on])))
    x0, x1 = g["body_x"]
    head = g["elastic_length"] ** 2 * B["liquid_density"] * physics["hold"]["gravity"]
    ports = {k: (D["bag." + k].low, D["bag." + k].high) for k in LEGACY_PORTS}
    extra = dict(shape=shape, liquid_volume=liquid, flat_outline=outline, flat_width=g["flat_width"],
                 centre_thickness=g["centre_thickness"], capped_sections=g["capped"],
                 film_tension=head, film_strain=head / (B["film_modulus"] * FILM_HALF),  # one 0.4 mm film
                 x_half=g["x_half"])
    return dict(X=X, Y=Y, xs=xs, ys=ys, top=top, bot=bot, in_flange=~on, Lx=xs[-1] - xs[0],
                Ly=ys[-1] - ys[0], box=(x0, x1, -yb, yb), xc=(x0 + x1) / 2, a=(x1 - x0) / 2, b=yb,
                volume_target=ice, ports=ports, extra=extra, rng=rng)


def _closed_mesh(top, bot, X, Y):
    """Top grid, bottom grid (reversed winding) and the side strip on the border: one closed
    mesh. Returns V, F, the three face blocks' sizes and the signed volume made positive."""
    ny, nx = X.shape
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
        vol = -vol
    return V, F, len(Ft), vol


def _ports(rng, layout, x1, Lx, b, tube_for):
    """Port tubes on the port-end flange (+x); `tube_for(k, tip, rng)` adds the tubing at the
    first port. Returns the meshes [(V, F, part)] and the port axis points."""
    lo, hi = layout["port_count"]
    n_ports = int(lo) if rng.uniform() < 0.5 else int(hi)
    ys_p = np.linspace(-0.45 * b, 0.45 * b, n_ports) + rng.uniform(-0.08, 0.08) * b
    meshes, tips = [], []
    for k, yp in enumerate(ys_p):
        rp = rng.uniform(*layout["port_radius"])
        xa, xb = x1 - 0.004, Lx / 2 + rng.uniform(*layout["port_protrusion"])
        path = np.array([[xa, yp, FILM_HALF + rp], [xb, yp, FILM_HALF + rp]])
        pv, pf = tube_mesh(path, rp, n=12)
        meshes.append((pv, pf, PART_PORT))
        tips.append([(xa + xb) / 2, yp, FILM_HALF + rp])
        if k == 0:
            meshes += tube_for(np.array([xb, yp, FILM_HALF + rp]), rng)
    return meshes, np.array(tips)


def _legacy_tube(tip, rng):
    """The earlier tubing: a stiff curve leaving the first port in the bag plane."""
    xb, yp = tip[0], tip[1]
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
    return [(tv, tf, PART_TUBE)]


def make_bag(size="big", colour="red", seed=0, resolution=0.0025, density_ice=917.0,
             density_film=1380.0, flange=None, flange_droop=-1.0, physics=None):
    """Builds one frozen bag. Same (size, colour, seed, resolution, flange) -> identical bytes.
    flange: {sag, wave_amplitude, wrinkle_amplitude} (physics.yaml `flange`; None = a flat
    strip); flange_droop: -1 droops towards local -z (the bag lies label side up), +1 towards +z.
    physics: physics.yaml's values (None: load_physics()); `bag.shape_model` picks the body:
    `film` (solved from the inextensible film, tubing draped onto the support) or `legacy`."""
    if size not in SIZES:
        raise ValueError("bag size must be one of %s, got %r" % (list(SIZES), size))
    if colour not in COLOURS:
        raise ValueError("bag colour must be one of %s, got %r" % (list(COLOURS), colour))
    if physics is None:

        physics = load_physics()
    model = physics["bag"].get("shape_model", "film")
    if model not in ("film", "legacy"):
        raise ValueError("bag.shape_model must be film or legacy, got %r" % (model,))
    rng = np.random.default_rng([int(seed), 7919 if size == "big" else 104729])
    body = _legacy_body(rng, SIZES[size], resolution) if model == "legacy" else _film_body(seed, size, resolution, physics)
    if model == "film":
        rng = body["rng"]
    X, Y, top, bot = body["X"], body["Y"], body["top"], body["bot"]
    Lx, Ly, (x0, x1, y0, y1) = body["Lx"], body["Ly"], body["box"]
    xc, a, b = body["xc"], body["a"], body["b"]
    if flange is not None:
        # own stream: the flange shape does not move any other draw of the bag
        frng = np.random.default_rng([int(seed), 7013])
        bend = _flange_deformation(frng, X, Y, Lx, Ly, x1, body["in_flange"], flange, flange_droop)
        top, bot = top + bend, bot + bend
    ny, nx = X.shape
    N = nx * ny
    V, F, nt, vol = _closed_mesh(top, bot, X, Y)
    film_volume = 2 * FILM_HALF * Lx * Ly
    ice_volume = vol - film_volume
    com = mesh_centroid(V, F)
    # parts per face: body where the ice is thicker than ~1 mm over the film
    body_v = (top - bot).ravel() > 2 * FILM_HALF + 1.0e-3
    parts = np.full(len(F), PART_SEAM, np.uint8)
    Ft, Fb = F[:nt], F[nt:2 * nt]
    parts[:nt][body_v[Ft].all(1)] = PART_BODY
    parts[nt:2 * nt][body_v[Fb - N].all(1)] = PART_BODY
    # label on the label side (+z), centred a little towards the bottom end (-x)
    lw, lh = 0.42 * 2 * a, 0.55 * 2 * b
    lcx = xc - 0.12 * a + rng.uniform(-0.05, 0.05) * a
    lab = (lcx - lw / 2, lcx + lw / 2, -lh / 2, lh / 2)
    cen = V[Ft].mean(1)
    in_lab = (cen[:, 0] > lab[0]) & (cen[:, 0] < lab[1]) & (cen[:, 1] > lab[2]) & (cen[:, 1] < lab[3])
    parts[:nt][in_lab & (parts[:nt] == PART_BODY)] = PART_LABEL
    tex = V[:, :2].copy()
    n_body_faces = len(F)
    extra = dict(body["extra"], nx=nx, ny=ny, peak_thickness=float((top - bot).max()), shape_model=model)
    tube_spec = {}

    def film_tube(tip, trng):
        D = _declared()
        tube_spec.update(tip=tip, length=_draw(trng, D, "tubing.length"), turn=_draw(trng, D, "tubing.turn"))
        return []
    meshes, port_tips = _ports(rng, body["ports"], x1, Lx, b, _legacy_tube if model == "legacy" else film_tube)
    Vs, Fs, Ps = [V], [F], [parts]
    nv = len(V)
    for mv, mf, part in meshes:
        Vs.append(mv)
        Fs.append(mf + nv)
        Ps.append(np.full(len(mf), part, np.uint8))
        nv += len(mv)
    mass = density_ice * ice_volume + density_film * film_volume
    bag = BagMesh(size=size, colour=colour, seed=int(seed), V=np.vstack(Vs), F=np.vstack(Fs).astype(np.int32),
                  parts=np.concatenate(Ps), tex=np.vstack([tex] + [m[0][:, :2] for m in meshes]),
                  volume_target=body["volume_target"], ice_volume=ice_volume, film_volume=film_volume,
                  mass=float(mass), com=com, outer=(Lx, Ly), body_box=(x0, x1, y0, y1),
                  label_box=lab, port_tips=port_tips, n_body_faces=n_body_faces, extra=extra)
    if model == "film":
        tube_spec.update(tubing=dict(physics["tubing"], length=tube_spec["length"], turn=tube_spec["turn"]),
                         density_wall=density_film, density_contents=density_ice, gravity=physics["hold"]["gravity"])
        extra.update(tube_spec=tube_spec, n_before_tube=len(bag.F), v_before_tube=len(bag.V))
        _drape_tube(bag)
    return bag


def _drape_tube(bag):
    """(Re)places the film bag's tubing: draped from its port onto the support the bag rests on
    (the rest of the body on a level plane, the same rest rotation the scene uses)."""
    spec, e = bag.extra["tube_spec"], bag.extra
    nf, nv = e["n_before_tube"], e["v_before_tube"]
    V, F, parts, tex = bag.V[:nv], bag.F[:nf], bag.parts[:nf], bag.tex[:nv]
    body_v = V[:2 * e["nx"] * e["ny"]]
    R = rest_rotation(body_v, bag.com)
    t = spec["tubing"]
    EI = tubing.bending_stiffness(t)
    q = tubing.weight_per_length(t, spec["density_wall"], spec["density_contents"], spec["gravity"])
    tip = spec["tip"] if e.get("facing", "up") == "up" else FLIP @ spec["tip"]
    tv, tf, path = tubing.tube_on_support(tip, np.array([1.0, 0.0, 0.0]), R, body_v, t, EI, q)
    bag.V = np.vstack([V, tv])
    bag.F = np.vstack([F, tf + nv]).astype(np.int32)
    bag.parts = np.concatenate([parts, np.full(len(tf), PART_TUBE, np.uint8)])
    bag.tex = np.vstack([tex, tv[:, :2]])
    e["tube_path"], e["tube_EI"], e["tube_q"], e["rest_rotation"] = path, EI, q, R


FLIP = np.diag([1.0, -1.0, -1.0])  # label side down: 180 deg about the bag's x axis


def flipped(bag):
    """The same bag lying label-side down (rotated 180 deg about its x axis); a film bag's
    tubing drapes again, onto the support on that side."""
    R = FLIP
    out = BagMesh(**{k: getattr(bag, k) for k in bag.__dataclass_fields__})
    out.V = bag.V @ R.T
    out.com = R @ bag.com
    out.port_tips = bag.port_tips @ R.T
    out.extra = dict(bag.extra, facing="down")
    if "tube_spec" in out.extra:
        _drape_tube(out)  # the tubing falls onto the support on the other side
    return out
