"""The ring model's push, hold and transport (after bag_sim.oracle's contact has sealed).

 1. Push (before the vacuum holds): the retractable cup's spring pushes with
    spring_rate * overtravel along the approach. The bag slides on its support
    (friction_bag_support, the platform's stop strip / stones hold the downhill
    direction) or rocks on its curved underside (moment balance of push and weight about
    the rolling contact, evaluated on the true mesh of body and seams: the tubing bends and
    is no rocker) beyond the bellows' remaining tilt
    -> push_off.
 2. Hold (vacuum on, lift): suction force = vacuum * sealed area; load = m (g + a) with
    the true mass and centre of mass, a the declared transport_acceleration when no
    trajectory is given. Given the executed carry (bag_sim.carry), the load is m g at rest,
    then m (g - a_k) at each of its samples, turned into the cup's frame at the lift; a
    sample that peels or slips a seal that holds at rest -> carry_shear at its time. Pull-off or bending moment above the ring's
    no-tension limit (F_s - F_pull) r / 2 -> peel; tangential load or twist beyond the
    lip's friction mu (F_s - F_pull) -> slip. mu is drawn (with `rng`) for the surface the
    lip touches at the pick (bag_sim.thermal): frosted/dry PVC film, or a water film.
 3. Transport: without a water film nothing melts under the lip and the seal holds. With
    one, the seal breaks with a hazard reference_hazard * (film / reference_layer) * load
    utilisation, the film growing over the transport; a break time inside transport_time
    -> melting (seal_lost_after = that time).
"""
from dataclasses import dataclass, field

import numpy as np

from .bag import PART_TUBE
from .geometry import axis_angle_R
from .thermal import SurfaceState

TRANSPORT_STEPS = 200  # the hazard is integrated over the transport in this many steps


@dataclass
class GraspResult:
    sealed: bool
    vacuum_pressure: float      # Pa below ambient (0 without seal)
    success: bool
    cause: str                  # "" on success, else one of oracle.CAUSES
    detail: str
    seal_lost_after: float      # s after the lift starts; -1 if the seal holds
    bag_index: int = -1
    numbers: dict = field(default_factory=dict)


def fail(cause, detail, bag=-1, sealed=False, vac=0.0, lost=-1.0, **nums):
    return GraspResult(sealed=sealed, vacuum_pressure=float(vac), success=False, cause=cause, detail=detail,
                       seal_lost_after=float(lost), bag_index=bag, numbers=nums)


def push_hold_transport(scene, bag_index, contact, a, overtravel, area, angle_margin_deg, transport_time, rng, P,
                        nums, conditions, carry=None):
    """After a seal: the push, the hold under load and the transport; conditions: the
    scene's thermal inputs (bag_sim.conditions); carry: the executed carry (bag_sim.carry)
    or None (the declared hold.transport_acceleration)."""
    cup, vac, hold = P["cup"], P["vacuum"], P["hold"]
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
        return fail("push_off", why_push, bag=cand, **nums)
    dP = float(vac["pump_max_vacuum"])
    F_s = dP * area
    c = binst.com_world
    # without a trajectory: the declared static worst case; with one: at rest, then along it
    a_static = 0.0 if carry is not None else float(hold["transport_acceleration"])
    load = np.array([0, 0, -m * (g + a_static)])
    surface = SurfaceState(P["melt"], conditions)
    t_pick = float(conditions["time_out"])
    state = surface.state(t_pick)
    mu_mean = float(hold["friction_cup_wet_mean"] if state == "wet" else hold["friction_cup_frosted_mean"])
    mu = float(max(0.02, rng.normal(mu_mean, mu_mean * float(hold["friction_relative_std"]))))
    lever = float(np.linalg.norm((c - p0) - ((c - p0) @ a) * a))
    ring = _RingLoad(F_s, r, mu, c - p0, a)
    cause, why, lnums = ring.verdict(load)
    util = lnums.pop("utilisation", 1.0)
    nums.update(suction_force=F_s, sealed_area=area, **lnums, mu=mu, com_lever=lever, mass=m,
                surface_temperature=surface.surface_temperature(t_pick), water_film=surface.water_film(t_pick),
                time_to_wet=surface.t_zero, time_out_of_freezer=t_pick)
    sealed = dP >= vac["seal_detect_vacuum"]
    if not sealed:
        return fail("no_seal", "vacuum %.0f Pa below the seal switch %.0f Pa" % (dP, vac["seal_detect_vacuum"]), bag=cand,
                     **nums)
    if cause == "peel" and why == "pull":
        return fail("peel", "pull %.1f N exceeds suction %.1f N" % (lnums["pull"], F_s), bag=cand, sealed=True, vac=dP,
                     lost=0.0, **nums)
    if cause == "peel":
        return fail("peel", "bending moment %.2f N m (mass %.2f kg, centre of mass %.0f mm off the cup axis) exceeds "
                     "the rim's %.2f N m" % (lnums["bending_moment"], m, lever * 1e3, lnums["moment_capacity"]), bag=cand,
                     sealed=True, vac=dP, lost=0.0, **nums)
    if cause == "slip":
        N_lip = F_s - max(lnums["pull"], 0.0)
        return fail("slip", "tangential load %.1f N / twist %.3f N m beyond the lip's friction on a %s surface (mu %.2f, %.1f N / %.3f N m)"
                     % (lnums["tangential"], lnums["twist"], state, mu, mu * N_lip, r * mu * N_lip), bag=cand, sealed=True,
                     vac=dP, lost=0.0, **nums)
    if carry is not None:
        worst = _carry_hold(ring, carry, m, g)
        util = max(util, worst["utilisation"])
        nums.update(carry_utilisation=worst["utilisation"], carry_peak_time=worst["time"])
        if worst["cause"]:
            return fail("carry_shear", "the carry %ss the seal %.2f s after the lift starts: cup acceleration %s m/s^2, "
                        "utilisation %.0f %% (%s)" % (worst["cause"], worst["time"], np.round(worst["acceleration"], 2),
                                                     worst["utilisation"] * 100, worst["why"]), bag=cand, sealed=True,
                        vac=dP, lost=worst["time"], **nums)
    t_break = _melt_break(surface, P["melt"], util, t_pick, transport_time, rng)
    nums.update(utilisation=util, t_break=float(t_break), water_film_end=surface.water_film(t_pick + transport_time))
    if t_break < transport_time:
        return fail("melting", "seal broke %.1f s into the transport on a %.2f mm water film (%.0f s out of a %.0f degC "
                    "freezer, wet after %.0f s), seal load %.0f %%" % (
                        t_break, surface.water_film(t_pick + t_break) * 1e3, t_pick, surface.t_i, surface.t_zero,
                        util * 100), bag=cand, sealed=True, vac=dP, lost=t_break, **nums)
    return GraspResult(sealed=True, vacuum_pressure=dP, success=True, cause="",
                       detail="sealed at %.0f kPa: suction %.0f N, load %.1f N, moment %.2f/%.2f N m, mu %.2f (%s)" %
                       (dP / 1e3, F_s, np.linalg.norm(load), nums["bending_moment"], nums["moment_capacity"], mu, state),
                       seal_lost_after=-1.0, bag_index=cand, numbers=nums)


class _RingLoad:
    """The ring's no-tension and friction limits for a load (N) on the cup, in the grasp's
    frame: pull-off above the suction or a bending moment above (F_s - F_pull) r / 2 peels,
    tangential load or twist beyond mu (F_s - F_pull) slips."""

    def __init__(self, F_s, r, mu, com_arm, a):
        self.F_s, self.r, self.mu, self.arm, self.a = F_s, r, mu, com_arm, a

    def verdict(self, load):
        """(cause, which limit, numbers): cause "" when the ring holds."""
        a = self.a
        P_n = float(load @ a)
        F_t = float(np.linalg.norm(load - (load @ a) * a))
        M = np.cross(self.arm, load)
        M_ax = float(abs(M @ a))
        M_b = float(np.linalg.norm(M - (M @ a) * a))
        N_lip = self.F_s - max(P_n, 0.0)
        M_cap = max(N_lip, 0.0) * self.r / 2
        nums = dict(pull=P_n, tangential=F_t, bending_moment=M_b, moment_capacity=M_cap, twist=M_ax)
        if P_n >= self.F_s:
            return "peel", "pull", nums
        if M_b > M_cap:
            return "peel", "bending", nums
        if F_t > self.mu * N_lip or M_ax > self.r * self.mu * N_lip:
            return "slip", "friction", nums
        nums["utilisation"] = max(max(P_n, 0) / self.F_s, M_b / M_cap if M_cap > 0 else 1.0, F_t / (self.mu * N_lip))
        return "", "", nums


def _carry_hold(ring, carry, m, g):
    """The ring along the carry: the load m (g - a_k) turned into the grasp's frame at each
    sample. The first sample that peels or slips, else the most utilised one."""
    worst = dict(cause="", why="", time=0.0, utilisation=0.0, acceleration=np.zeros(3))
    gravity = np.array([0.0, 0.0, -g])
    for t, acc, R in zip(carry.time, carry.acceleration, carry.rotation):
        cause, why, nums = ring.verdict(R.T @ (m * (gravity - acc)))
        if cause:
            return dict(cause=cause, why=why, time=float(t), utilisation=1.0, acceleration=acc)
        if nums["utilisation"] > worst["utilisation"]:
            worst.update(time=float(t), utilisation=nums["utilisation"], acceleration=acc)
    return worst


def _melt_break(surface, melt, util, t_pick, transport_time, rng):
    """Time into the transport (s) at which the seal breaks on the water film, inf if it holds:
    the cumulative hazard reference_hazard * util * film / reference_layer reaches an Exp(1) draw."""
    E = rng.exponential(1.0)
    if transport_time <= 0 or surface.water_film(t_pick + transport_time) <= 0.0:
        return np.inf
    t = np.linspace(0.0, transport_time, TRANSPORT_STEPS + 1)
    film = np.array([surface.water_film(t_pick + x) for x in t])
    rate = float(melt["reference_hazard"]) * util * film / float(melt["reference_layer"])
    H = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    if H[-1] < E:
        return np.inf
    return float(np.interp(E, H, t))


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
    # rocking on the curved underside: rotate about the horizontal axis of the push moment.
    # The bag rocks on its body and seams; the tubing bends (draped past a platform's edge it
    # hangs below the support plane, where it would read as the lowest point: no rocker).
    obj = scene.objects[b.object_index]
    V = obj.V[np.unique(obj.F[obj.parts != PART_TUBE])]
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


