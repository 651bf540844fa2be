"""The lip model's push, hold and transport, written apart from the ring model's
(bag_sim.ring_hold) with its own parameters (physics.yaml `lip_hold`) and its own surface
state (bag_sim.lip_thermal).

 1. Push: the cup's spring presses with spring_rate * overtravel along the approach. The
    bag slides when the push's and the weight's share along the support exceed the support
    friction (the platform's stop strip and the stones hold the downhill direction); it
    tips when the centre of pressure of push and weight on the support plane leaves the
    patch where the bag rests (the vertices of its body and seams within support_patch_gap
    of the support plane) -> push_off.
 2. Hold: the lip's line load, (F_s - F_n) / (2 pi r) + M cos(phi) / (pi r^2), must stay
    positive all round (else peel); the tangential load and the twist must stay within the
    lip's friction on the surface it touches: frosted/dry film or water -> slip. The load is
    m (g + transport_acceleration) straight down when no trajectory is given; given the
    executed carry (bag_sim.carry), m g at rest, then m (g - a_k) at each sample in the cup's
    frame: the first sample that breaks a lip that holds at rest -> carry_shear.
 3. Transport: a water film under the lip lets air in once it is thicker than
    film_leak_thickness * (1 - load utilisation); the time into the transport it first is
    -> melting. Without water nothing changes.
"""
from dataclasses import dataclass, field

import numpy as np

from .bag import PART_TUBE
from .lip_thermal import lip_surface


@dataclass
class LipResult:
    sealed: bool
    vacuum_pressure: float      # Pa below ambient (0 without seal)
    success: bool
    cause: str                  # "" on success, else one of lip_model.CAUSES
    detail: str
    seal_lost_after: float      # s after the lift starts; -1 if the seal holds
    bag_index: int = -1
    numbers: dict = field(default_factory=dict)


def lip_fails(cause, detail, bag, numbers, sealed=False, vacuum=0.0, lost=-1.0):
    return LipResult(sealed, float(vacuum), False, cause, detail, float(lost), int(bag), numbers)


def support_patch(scene, bag, gap):
    """Vertices where the bag rests: body and seams within `gap` of the support plane on
    either side. Tubing bends and props nothing; draped past a platform's edge it hangs far
    below the plane, where it would widen the patch."""
    obj = scene.objects[bag.object_index]
    V = obj.V[np.unique(obj.F[obj.parts != PART_TUBE])]
    n = bag.support_normal / np.linalg.norm(bag.support_normal)
    return V[np.abs((V - bag.contact_world) @ n) < gap]


def _push(scene, bag, contact, axis, force, h):
    """(ok, reason, numbers) of the cup's push on the bag resting on its support."""
    n = bag.support_normal / np.linalg.norm(bag.support_normal)
    weight = bag.mesh.mass * h["gravity"] * np.array([0.0, 0.0, -1.0])
    push = force * axis
    total = push + weight
    pressing = -(total @ n)
    along = total - (total @ n) * n
    downhill = weight - (weight @ n) * n
    if bag.support in ("platform", "stones") and np.linalg.norm(downhill) > 1e-9:
        d = downhill / np.linalg.norm(downhill)
        along = along - max(along @ d, 0.0) * d      # the stop strip / stones take the downhill share
    nums = dict(push_along_support=float(np.linalg.norm(along)), push_pressing=float(pressing))
    if np.linalg.norm(along) > h["friction_bag_support"] * max(pressing, 0.0):
        return False, "the push slides the bag on its support (%.2f N along it, friction %.2f x %.2f N)" % (
            np.linalg.norm(along), h["friction_bag_support"], pressing), nums
    if bag.support == "stones":
        return True, "", nums
    patch = support_patch(scene, bag, h["support_patch_gap"])
    e1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)

    def on_plane(point, direction):
        s = ((point - bag.contact_world) @ n) / (direction @ n)
        x = point - s * direction - bag.contact_world
        return np.array([x @ e1, x @ e2])

    w_n, p_n = -(weight @ n), -(push @ n)
    cop = (w_n * on_plane(bag.com_world, weight / np.linalg.norm(weight)) + p_n * on_plane(contact, axis)) / (w_n + p_n)
    inside = _inside_hull(np.stack([(patch - bag.contact_world) @ e1, (patch - bag.contact_world) @ e2], 1), cop)
    nums["support_patch_points"] = int(len(patch))
    if not inside:
        return False, "the push tips the bag: push and weight act outside the patch it rests on", nums
    return True, "", nums


def _inside_hull(pts, q):
    if len(pts) < 3:
        return False
    from scipy.spatial import ConvexHull, QhullError
    try:
        hull = ConvexHull(pts)
    except QhullError:
        return False
    return bool(np.all(hull.equations[:, :2] @ q + hull.equations[:, 2] <= 1e-9))


def _lip_load(load, contact, com, axis, F_s, r, mu):
    """The lip under a load (N, the grasp's frame): (failure or "", numbers). The line load
    (F_s - F_n) / (2 pi r) - M_b / (pi r^2) must stay positive (else peel), shear and twist
    within mu times the pressing force (else slip)."""
    pull = float(load @ axis)
    shear = float(np.linalg.norm(load - pull * axis))
    moment = np.cross(com - contact, load)
    twist = float(abs(moment @ axis))
    bending = float(np.linalg.norm(moment - (moment @ axis) * axis))
    press = F_s - max(pull, 0.0)
    line_min = press / (2 * np.pi * r) - bending / (np.pi * r ** 2)
    nums = dict(pull=pull, shear=shear, bending_moment=bending, twist=twist, lip_line_load_min=line_min)
    if pull >= F_s or line_min < 0:
        return "peel", nums
    if shear > mu * press or twist > mu * press * r:
        return "slip", nums
    nums["use"] = max(max(pull, 0.0) / F_s, bending / (press * r / 2), shear / (mu * press))
    return "", nums


def _along_carry(carry, mass, g, contact, com, axis, F_s, r, mu):
    """(failure, time, acceleration, peak use) of the lip along the carry: each sample's load
    m (g - a) seen from the cup, i.e. turned back by the cup's rotation since the lift."""
    peak = 0.0
    down = np.array([0.0, 0.0, -g])
    for k in range(len(carry)):
        world = mass * (down - carry.acceleration[k])
        failure, nums = _lip_load(carry.rotation[k].T @ world, contact, com, axis, F_s, r, mu)
        if failure:
            return failure, float(carry.time[k]), carry.acceleration[k], 1.0
        peak = max(peak, nums["use"])
    return "", -1.0, None, peak


def hold_and_carry(scene, bag_index, contact, axis, overtravel, area, transport_time, rng, physics, numbers,
                   conditions, carry=None):
    """Push, hold and transport after the lip sealed; returns a LipResult. carry: the executed
    carry (bag_sim.carry) the hold is judged along; None = the declared transport_acceleration
    as a static worst case."""
    h = {k: v for k, v in physics["lip_hold"].items()}
    bag = scene.bags[bag_index]
    ok, why, pnums = _push(scene, bag, contact, axis, float(h["spring_rate"]) * overtravel, h)
    numbers.update(pnums)
    if not ok:
        return lip_fails("push_off", why, bag_index, numbers)
    vac = float(h["generator_vacuum"])
    F_s = vac * area
    extra = 0.0 if carry is not None else h["transport_acceleration"]
    load = bag.mesh.mass * (h["gravity"] + extra) * np.array([0.0, 0.0, -1.0])
    r = float(physics["lip_model"]["radius"])
    t_pick = float(conditions["time_out"])
    surface = lip_surface(scene, physics["lip_thermal"], conditions, t_pick + transport_time)
    wet = surface.water_film(t_pick) > 0.0
    mu_mean = float(h["friction_wet"] if wet else h["friction_frosted"])
    mu = float(max(0.02, rng.normal(mu_mean, h["friction_spread"] * mu_mean)))
    failure, lnums = _lip_load(load, contact, bag.com_world, axis, F_s, r, mu)
    use = lnums.pop("use", 1.0)
    pull, shear, bending, twist, line_min = (lnums[k] for k in ("pull", "shear", "bending_moment", "twist",
                                                                "lip_line_load_min"))
    numbers.update(suction_force=F_s, **lnums,
                   mu=mu, surface_temperature=surface.surface_temperature(t_pick), water_film=surface.water_film(t_pick),
                   time_to_wet=surface.first_wet())
    if vac < h["seal_detect_vacuum"]:
        return lip_fails("no_seal", "vacuum %.0f Pa below the switch" % vac, bag_index, numbers)
    if failure == "peel":
        return lip_fails("peel", "the lip's line load falls to %.1f N/m (pull %.1f N, bending %.2f N m, suction %.0f N)"
                         % (line_min, pull, bending, F_s), bag_index, numbers, True, vac, 0.0)
    if failure == "slip":
        return lip_fails("slip", "shear %.1f N / twist %.3f N m beyond friction %.2f on a %s surface" % (
            shear, twist, mu, "wet" if wet else "frosted/dry"), bag_index, numbers, True, vac, 0.0)
    if carry is not None:
        failure, t_fail, acc, peak = _along_carry(carry, bag.mesh.mass, h["gravity"], contact, bag.com_world, axis,
                                                  F_s, r, mu)
        numbers["carry_peak_use"] = peak
        if failure:
            return lip_fails("carry_shear", "the carry's inertial load %ss the lip %.2f s after the lift starts (cup "
                             "acceleration %.1f m/s^2)" % (failure, t_fail, np.linalg.norm(acc)), bag_index, numbers,
                             True, vac, t_fail)
        use = max(use, peak)
    leak = float(h["film_leak_thickness"]) * (1.0 - use)
    numbers.update(utilisation=use, leak_film=leak)
    steps = np.linspace(0.0, transport_time, 101)
    films = np.array([surface.water_film(t_pick + s) for s in steps])
    over = np.nonzero(films > leak)[0]
    if transport_time > 0 and len(over):
        t_break = float(steps[over[0]])
        return lip_fails("melting", "a %.2f mm water film under the lip leaks %.1f s into the transport (%.0f s out of "
                         "the freezer)" % (films[over[0]] * 1e3, t_break, t_pick), bag_index, numbers, True, vac, t_break)
    return LipResult(True, vac, True, "", "sealed: suction %.0f N, line load >= %.0f N/m, mu %.2f" % (F_s, line_min, mu),
                     -1.0, int(bag_index), numbers)
