"""Seal-and-hold oracle: what a suction grasp does to the TRUE bag mesh.

This is the primary ("ring") model; bag_sim.lip_model is the second, independent one, and
bag_sim.judge runs both on the executed pose. Sequence (every number from
config/physics.yaml):
 1. Contact: the 50 mm rim (a ring of `rim_samples` points) and `interior_rings` rings
    inside it are projected along the approach axis onto the true scene mesh.
    Nothing of a bag under the cup, or the cup stopping short of the surface -> no_contact.
 2. Where the rim lands: any sample on a port/tubing -> port (a tube under the lip is a
    leak channel); any rim sample off the grasped bag (table, platform, another object,
    nothing) or a hole inside -> edge. The welded flange is surface like any other: a rim
    partly on it is decided by the geometry below.
 3. Seal geometry after the overtravel (the paper's bellows cup, pushed 1 cm past the
    surface): the bellows is compressed by the overtravel d and the lip then follows a rim
    deviation from its least-squares plane of lip_deflection_rest + (lip_conformity_full
    - lip_deflection_rest) * min(d / bellows_stroke, 1); perimeter segments stretched <
    perimeter_stretch_max; no interior point rising above the rim plane by more than
    interior_clearance (the cup's interior depth); approach within angle_tolerance of the
    true normal and of the rim plane. A failure with rim samples on the steep body wall
    -> edge, else with rim samples on the flange -> seam, else no_seal.
 4. Push (before the vacuum holds): the retractable cup's spring pushes with
    spring_rate * overtravel along the approach. The bag slides on its support
    (friction_bag_support, the platform's stop strip / stones hold the downhill
    direction) or rocks on its curved underside (moment balance of push and weight about
    the rolling contact, evaluated on the true mesh) beyond the cup's angle tolerance
    -> push_off.
 5. Hold (vacuum on, lift): suction force = vacuum * sealed area; load = m (g + a) with
    the true mass and centre of mass. Pull-off or bending moment above the ring's
    no-tension limit (F_s - F_pull) r / 2 -> peel; tangential load or twist beyond wet
    friction mu (F_s - F_pull) -> slip (mu drawn from N(mean, std) with `rng`).
 6. Transport: the surface melts at heat_flux / (rho_ice L) m/s; the seal breaks with a
    hazard reference_hazard * (melt layer / reference_layer) * load utilisation; a break
    time inside transport_time -> melting (seal_lost_after = that time).
"""
from dataclasses import dataclass, field

import numpy as np

from .bag import PART_PORT, PART_TUBE, PART_SEAM, SEALABLE_PARTS, PART_NAMES
from .config import load_physics
from .geometry import axis_angle_R

CAUSES = ("edge", "seam", "port", "no_seal", "peel", "slip", "push_off", "melting", "no_contact")


@dataclass
class GraspResult:
    sealed: bool
    vacuum_pressure: float      # Pa below ambient (0 without seal)
    success: bool
    cause: str                  # "" on success, else one of CAUSES
    detail: str
    seal_lost_after: float      # s after the lift starts; -1 if the seal holds
    bag_index: int = -1
    numbers: dict = field(default_factory=dict)


def _basis(a):
    ref = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(a, ref)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


def _rng(rng):
    if isinstance(rng, np.random.Generator):
        return rng
    return np.random.default_rng(rng)


def _fail(cause, detail, bag=-1, sealed=False, vac=0.0, lost=-1.0, **nums):
    return GraspResult(sealed=sealed, vacuum_pressure=float(vac), success=False, cause=cause, detail=detail,
                       seal_lost_after=float(lost), bag_index=bag, numbers=nums)


def check_grasp(scene, cup_center, approach, push_depth=0.01, transport_time=5.0, rng=0, physics=None):
    """Seal and hold of a suction grasp on `scene` (base_link, SI). Returns GraspResult.
    cup_center: centre of the rim at the commanded contact pose; approach: unit vector
    from the cup into the surface; the cup is driven push_depth further along approach."""
    P = physics or load_physics()
    cup = P["cup"]
    rng = _rng(rng)
    c0 = np.asarray(cup_center, float).reshape(3)
    a = np.asarray(approach, float).reshape(3)
    if not np.isfinite(c0).all() or not np.isfinite(a).all() or np.linalg.norm(a) < 1e-9:
        raise ValueError("cup_center and approach must be finite and approach non-zero")
    if not (np.isfinite(push_depth) and push_depth >= 0 and np.isfinite(transport_time) and transport_time >= 0):
        raise ValueError("push_depth and transport_time must be finite and >= 0")
    a = a / np.linalg.norm(a)
    u, v = _basis(a)
    r = float(cup["radius"])
    n_rim = int(cup["rim_samples"])
    phi = np.linspace(0, 2 * np.pi, n_rim, endpoint=False)
    offs = [r * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v)]
    n_in = int(cup["interior_rings"])
    for k in range(n_in, 0, -1):
        rk = r * k / (n_in + 1)
        m = max(6, int(n_rim * k / (n_in + 1)))
        ph = np.linspace(0, 2 * np.pi, m, endpoint=False) + 0.3 * k
        offs.append(rk * (np.cos(ph)[:, None] * u + np.sin(ph)[:, None] * v))
    offs.append(np.zeros((1, 3)))
    offs = np.vstack(offs)
    back = 0.20
    origins = c0 + offs - back * a
    import open3d as o3d
    rays = np.hstack([origins, np.repeat(a[None], len(origins), 0)]).astype(np.float32)
    ans = scene.raycaster().cast_rays(o3d.core.Tensor(rays))
    t = ans["t_hit"].numpy().astype(float)
    hit = np.isfinite(t)
    prim = np.where(hit, ans["primitive_ids"].numpy().astype(np.int64), 0)
    obj = np.where(hit, scene.face_obj[prim], -1)
    part = np.where(hit, scene.face_part[prim], 0)
    bag_of_obj = np.array([o.bag_index for o in scene.objects])
    bag = np.where(hit, bag_of_obj[np.maximum(obj, 0)], -1)
    rim = slice(0, n_rim)
    inner = slice(n_rim, len(offs))
    # which bag: the one under the centre, else the one most of the rim lands on
    cand = bag[-1] if bag[-1] >= 0 else (np.bincount(bag[bag >= 0]).argmax() if (bag >= 0).any() else -1)
    if cand < 0:
        return _fail("no_contact", "no bag under the cup (centre ray hits %s)" %
                     (PART_NAMES[int(part[-1])] if hit[-1] else "nothing"))
    binst = scene.bags[cand]
    on_bag = bag == cand
    # first contact along the axis and the overtravel the push gives
    t_first = np.min(t[on_bag])
    overtravel = back + push_depth - t_first
    if overtravel < 0:
        return _fail("no_contact", "the cup stops %.1f mm short of the bag surface" % (-overtravel * 1e3), bag=cand,
                     overtravel=overtravel)
    pts = origins + t[:, None] * a
    pr = part[rim]
    if np.isin(part, (PART_PORT, PART_TUBE)).any():
        k = int(np.isin(part, (PART_PORT, PART_TUBE)).sum())
        return _fail("port", "%d of %d cup samples land on the inlet/outlet ports or tubing" % (k, len(part)), bag=cand)
    off = ~on_bag[rim]
    hole = ~on_bag[inner]
    if off.any() or hole.any():
        return _fail("edge", "%d of %d rim samples lie off the bag (%s)%s" % (
            int(off.sum()), n_rim, ", ".join(sorted({PART_NAMES[int(x)] if x else "nothing" for x in pr[off]})) or "-",
            "; %d interior samples off the bag" % int(hole.sum()) if hole.any() else ""), bag=cand)
    if not np.isin(part, SEALABLE_PARTS + (PART_SEAM,)).all():
        return _fail("no_seal", "cup samples on non-sealable parts", bag=cand)
    # seal geometry after the overtravel
    R_pts = pts[rim]
    cen = R_pts.mean(0)
    _, _, Vt = np.linalg.svd(R_pts - cen)
    pn = Vt[2]
    if pn @ a > 0:
        pn = -pn
    res = (R_pts - cen) @ pn
    dev = float(np.abs(res).max())
    seg = np.linalg.norm(np.roll(R_pts, -1, 0) - R_pts, axis=1)
    l0 = 2 * r * np.sin(np.pi / n_rim)
    stretch = float(np.abs(seg / l0 - 1).max())
    rise = float(((pts[inner] - cen) @ pn).max())  # towards the cup (pn points against a)
    fn = scene.face_normal[prim]
    fn = np.where((fn @ a)[:, None] > 0, -fn, fn)
    n_true = fn.mean(0)
    n_true /= np.linalg.norm(n_true)
    ang_normal = float(np.degrees(np.arccos(np.clip(-a @ n_true, -1, 1))))
    ang_plane = float(np.degrees(np.arccos(np.clip(-a @ pn, -1, 1))))
    up_bag = binst.T[:3, 2] * (1 if binst.facing == "up" else -1)
    slope = np.degrees(np.arccos(np.clip(np.abs(fn[rim] @ up_bag), 0, 1)))
    steep = int((slope > cup["steep_edge_deg"]).sum())
    on_seam = int((pr == PART_SEAM).sum())
    tol = float(cup["angle_tolerance_deg"])
    conformity = lip_conformity(cup, overtravel)
    nums = dict(rim_deviation=dev, perimeter_stretch=stretch, interior_rise=rise, angle_to_normal_deg=ang_normal,
                angle_to_rim_plane_deg=ang_plane, overtravel=overtravel, steep_rim_samples=steep,
                seam_rim_samples=on_seam, lip_conformity=conformity)
    why = []
    if dev > conformity:
        why.append("rim deviates %.1f mm from a plane (the lip follows %.1f mm at %.1f mm of bellows compression)"
                   % (dev * 1e3, conformity * 1e3, overtravel * 1e3))
    if stretch > cup["perimeter_stretch_max"]:
        why.append("perimeter stretched %.0f %% (limit %.0f %%)" % (stretch * 100, cup["perimeter_stretch_max"] * 100))
    if rise > cup["interior_clearance"]:
        why.append("surface inside the rim rises %.1f mm (clearance %.1f mm)" % (rise * 1e3, cup["interior_clearance"] * 1e3))
    if ang_normal > tol or ang_plane > tol:
        why.append("approach %.1f deg off the true normal, %.1f deg off the rim plane (tolerance %.0f deg)" %
                   (ang_normal, ang_plane, tol))
    if why:
        cause = "edge" if steep > 0 else ("seam" if on_seam > 0 else "no_seal")
        where = ("; %d rim samples on the steep body edge" % steep if steep else "") + \
                ("; %d rim samples on the seam flange" % on_seam if on_seam else "")
        return _fail(cause, "; ".join(why) + where, bag=cand, **nums)
    # rim polygon in the rim plane: the sealed area
    e1 = np.cross(pn, u)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(pn, e1)
    q = np.stack([(R_pts - cen) @ e1, (R_pts - cen) @ e2], 1)
    area = 0.5 * abs(np.dot(q[:, 0], np.roll(q[:, 1], -1)) - np.dot(q[:, 1], np.roll(q[:, 0], -1)))
    return push_hold_transport(scene, cand, cen, a, overtravel, area, tol - ang_normal, transport_time, rng, P, nums)


def lip_conformity(cup, compression):
    """Rim deviation from a plane that the bellows cup's lip follows at `compression` (m)."""
    rest, full = float(cup["lip_deflection_rest"]), float(cup["lip_conformity_full"])
    return rest + (full - rest) * min(max(compression, 0.0) / float(cup["bellows_stroke"]), 1.0)


def push_hold_transport(scene, bag_index, contact, a, overtravel, area, angle_margin_deg, transport_time, rng, P,
                        nums):
    """After a seal: the push, the hold under load and the transport (shared by both seal models)."""
    cup, vac, hold, melt = P["cup"], P["vacuum"], P["hold"], P["melt"]
    rng = _rng(rng)
    binst = scene.bags[bag_index]
    cand, r = bag_index, float(cup["radius"])
    g = float(hold["gravity"])
    m = binst.mesh.mass
    W = m * g
    F_push = float(cup["spring_rate"]) * overtravel
    p0 = contact
    ok, why_push, pnums = _push_off(scene, binst, p0, a, F_push, W, P, angle_margin_deg)
    nums.update(pnums)
    nums["push_force"] = F_push
    if not ok:
        return _fail("push_off", why_push, bag=cand, **nums)
    dP = float(vac["pump_max_vacuum"])
    F_s = dP * area
    load = np.array([0, 0, -m * (g + float(hold["transport_acceleration"]))])
    c = binst.com_world
    P_n = float(load @ a)
    F_t = float(np.linalg.norm(load - (load @ a) * a))
    M = np.cross(c - p0, load)
    M_ax = float(abs(M @ a))
    M_b = float(np.linalg.norm(M - (M @ a) * a))
    N_lip = F_s - max(P_n, 0.0)
    M_cap = max(N_lip, 0.0) * r / 2
    mu = float(max(0.02, rng.normal(hold["friction_cup_wet_ice_mean"], hold["friction_cup_wet_ice_std"])))
    lever = float(np.linalg.norm((c - p0) - ((c - p0) @ a) * a))
    nums.update(suction_force=F_s, sealed_area=area, pull=P_n, tangential=F_t, bending_moment=M_b,
                moment_capacity=M_cap, twist=M_ax, mu=mu, com_lever=lever, mass=m)
    sealed = dP >= vac["seal_detect_vacuum"]
    if not sealed:
        return _fail("no_seal", "vacuum %.0f Pa below the seal switch %.0f Pa" % (dP, vac["seal_detect_vacuum"]), bag=cand,
                     **nums)
    if P_n >= F_s:
        return _fail("peel", "pull %.1f N exceeds suction %.1f N" % (P_n, F_s), bag=cand, sealed=True, vac=dP,
                     lost=0.0, **nums)
    if M_b > M_cap:
        return _fail("peel", "bending moment %.2f N m (mass %.2f kg, centre of mass %.0f mm off the cup axis) exceeds "
                     "the rim's %.2f N m" % (M_b, m, lever * 1e3, M_cap), bag=cand, sealed=True, vac=dP, lost=0.0, **nums)
    if F_t > mu * N_lip or M_ax > r * mu * N_lip:
        return _fail("slip", "tangential load %.1f N / twist %.3f N m beyond wet-ice friction (mu %.2f, %.1f N / %.3f N m)"
                     % (F_t, M_ax, mu, mu * N_lip, r * mu * N_lip), bag=cand, sealed=True, vac=dP, lost=0.0, **nums)
    util = max(max(P_n, 0) / F_s, M_b / M_cap if M_cap > 0 else 1.0, F_t / (mu * N_lip))
    # melting during transport
    rate = float(melt["heat_flux"]) / (float(P["bag"]["density_ice"]) * float(melt["latent_heat"]))
    t_out = float(scene.spec.get("time_out_of_freezer_s", 0.0))
    K = float(melt["reference_hazard"]) * util * rate / float(melt["reference_layer"])
    E = rng.exponential(1.0)
    t_break = -t_out + np.sqrt(t_out ** 2 + 2 * E / K) if K > 0 else np.inf
    nums.update(utilisation=util, melt_layer=rate * (t_out + transport_time), t_break=float(t_break),
                time_out_of_freezer=t_out)
    if t_break < transport_time:
        return _fail("melting", "seal broke %.1f s into the transport: %.2f mm melt layer after %.0f s out of the "
                     "freezer, seal load %.0f %%" % (t_break, rate * (t_out + t_break) * 1e3, t_out, util * 100),
                     bag=cand, sealed=True, vac=dP, lost=t_break, **nums)
    return GraspResult(sealed=True, vacuum_pressure=dP, success=True, cause="",
                       detail="sealed at %.0f kPa: suction %.0f N, load %.1f N, moment %.2f/%.2f N m, mu %.2f" %
                       (dP / 1e3, F_s, np.linalg.norm(load), M_b, M_cap, mu),
                       seal_lost_after=-1.0, bag_index=cand, numbers=nums)


def _push_off(scene, b, p0, a, F_push, W, P, angle_margin_deg):
    """Does the push slide or rock the bag? Returns (ok, reason, numbers)."""
    mu_s = float(P["hold"]["friction_bag_support"])
    n_s = b.support_normal / np.linalg.norm(b.support_normal)
    Fv = F_push * a
    Fn = -(Fv @ n_s)  # pressing into the support
    Ft = Fv + Fn * n_s
    gdir = np.array([0, 0, -1.0])
    g_t = gdir - (gdir @ n_s) * n_s
    tilt = np.linalg.norm(g_t)
    T = Ft + W * g_t
    held = b.support in ("platform", "stones") and tilt > 1e-6
    if held:
        d = g_t / tilt
        if T @ d > 0:
            T = T - (T @ d) * d
    N = max(Fn, 0.0) + W * abs(gdir @ n_s)
    nums = dict(push_tangential=float(np.linalg.norm(T)), support_normal_force=float(N))
    if np.linalg.norm(T) > mu_s * N:
        return False, "push slides the bag on its support: %.2f N tangential > %.2f x %.2f N" % (
            np.linalg.norm(T), mu_s, N), nums
    if b.support == "stones":
        return True, "", nums
    # rocking on the curved underside: rotate about the horizontal axis of the push moment
    V = scene.objects[b.object_index].V
    sub = V[:: max(1, len(V) // 3000)]
    cz = sub @ n_s
    ci = np.argmin(cz)
    contact = sub[ci]
    M0 = np.cross(p0 - contact, Fv)
    k = M0 - (M0 @ n_s) * n_s
    if np.linalg.norm(k) < 1e-6:
        return True, "", nums
    k /= np.linalg.norm(k)
    com = b.com_world
    Wv = W * gdir

    def moments(phi):
        R = axis_angle_R(k, phi)
        s = (sub - contact) @ R.T
        c_i = np.argmin(s @ n_s)
        cp = s[c_i]
        pc = R @ (p0 - contact)
        cm = R @ (com - contact)
        Fr = R @ Fv  # the cup follows the surface it pushes on
        return np.cross(pc - cp, Fr) @ k, np.cross(cm - cp, Wv) @ k

    mp0, mg0 = moments(0.0)
    phis = np.radians(np.arange(0.5, 30.01, 0.5))
    phi_eq = None
    for ph in phis:
        mp, mg = moments(ph)
        if mp + (mg - mg0) <= 0:
            phi_eq = float(np.degrees(ph))
            break
    nums.update(rock_deg=phi_eq if phi_eq is not None else 30.0, push_moment=float(mp0))
    if phi_eq is None:
        return False, "push of %.1f N tips the bag over its curved underside (no equilibrium within 30 deg)" % F_push, nums
    if phi_eq > angle_margin_deg:
        return False, "push of %.1f N rocks the bag %.1f deg on its curved underside; the cup's remaining angle " \
                      "tolerance is %.1f deg" % (F_push, phi_eq, angle_margin_deg), nums
    return True, "", nums


def bag_surface_point(scene, bag_index, local_xy, from_dir=(0.0, 0.0, -1.0)):
    """Point and true outward normal of bag `bag_index` seen along `from_dir` (base_link)
    above the bag-local (x, y) position (m, bag frame: x towards the ports).
    Returns (point, normal) or (None, None) if that ray misses the bag."""
    import open3d as o3d
    b = scene.bags[bag_index]
    d = np.asarray(from_dir, float)
    d /= np.linalg.norm(d)
    side = 1.0 if b.facing == "up" else -1.0
    p_loc = np.array([local_xy[0], side * local_xy[1], 0.0])
    p_w = b.T[:3, :3] @ p_loc + b.T[:3, 3]
    o = p_w - 0.5 * d
    ans = scene.raycaster().cast_rays(o3d.core.Tensor(np.hstack([o, d])[None].astype(np.float32)))
    t = float(ans["t_hit"].numpy()[0])
    if not np.isfinite(t):
        return None, None
    prim = int(ans["primitive_ids"].numpy()[0])
    if scene.objects[scene.face_obj[prim]].bag_index != bag_index:
        return None, None
    n = scene.face_normal[prim]
    if n @ d > 0:
        n = -n
    return o + t * d, n


def body_center_local(bag_mesh):
    """Bag-local (x, y) of the centre of the ice body rectangle."""
    x0, x1, y0, y1 = bag_mesh.body_box
    return np.array([(x0 + x1) / 2, (y0 + y1) / 2])
