"""The paper's trial protocol ("Bag Orientation-Tilt Angles"): per method and bag size,
4 orientations x 4 tilt angles x 3 trials + 10 random orientation-tilt combinations = 58;
232 per size over the paper's four methods, 464 in all (the methods: methods.py).

Methods are compared on the same scenes (a paired design): trial k of a cell is one
scene, picked once by every method, each pick on the untouched scene.
"""
from dataclasses import dataclass, asdict

ORIENTATIONS_DEG = (0, 90, 180, 270)
TILTS_DEG = (0, 10, 20, 30)
SIZES = ("small", "big")


@dataclass(frozen=True)
class Trial:
    size: str
    orientation_deg: float
    tilt_deg: float
    random: bool
    seed: int
    repeat: int = 0

    @property
    def scene_id(self):
        kind = "rand" if self.random else f"o{int(self.orientation_deg):03d}_t{int(self.tilt_deg):02d}"
        return f"{self.size}_{kind}_s{self.seed:06d}"

    def as_dict(self):
        return asdict(self)


# Disjoint seed ranges. dev: anything that tunes or fits (strategy parameters,
# seal_aware_check, make calibrate); report: the figures we publish (make experiment, the
# ensemble, multibag). A tool refuses a grid outside its purpose's range.
SEED_RANGES = {"dev": (0, 5_000_000), "report": (5_000_000, 10_000_000)}


# make calibrate's dev grids start here (ensemble --dev judges the first of them, sharing its
# perception cache).
DEV_CALIBRATION_OFFSET = 1_000_000


def purpose_base(purpose, offset=0):
    """First seed of `purpose`'s range, moved by `offset` (make experiment's SEED)."""
    return SEED_RANGES[purpose][0] + int(offset)


def check_purpose(trials, purpose):
    """Raises ValueError unless every trial's scene seed lies in `purpose`'s range."""
    lo, hi = SEED_RANGES[purpose]
    bad = [t.seed for t in trials if not lo <= t.seed < hi]
    if bad:
        raise ValueError("%d scene seeds (e.g. %d) lie outside the %s seed range [%d, %d)" % (len(bad), bad[0], purpose, lo, hi))
    return trials


def trial_seed(base_seed, repeat, size_index, cell_index, k):
    """Distinct, reproducible seed per scene (no two scenes share one)."""
    return base_seed + 100000 * repeat + 10000 * size_index + 100 * cell_index + k


def paper_grid(base_seed=0, repeats=1, trials_per_cell=3, random_trials=10, sizes=SIZES):
    """All scenes of the protocol, `repeats` times over with fresh seeds."""
    trials = []
    for r in range(repeats):
        for si, size in enumerate(sizes):
            cell = 0
            for tilt in TILTS_DEG:
                for orientation in ORIENTATIONS_DEG:
                    for k in range(trials_per_cell):
                        trials.append(Trial(size, orientation, tilt, False, trial_seed(base_seed, r, si, cell, k), r))
                    cell += 1
            for k in range(random_trials):
                # Random orientation and 5-30 deg tilt come from bag_sim's stones support.
                trials.append(Trial(size, 0.0, 0.0, True, trial_seed(base_seed, r, si, 99, k), r))
    return trials


def quick_grid(base_seed=0):
    """A reduced grid for quick checks: every tilt once per size at orientation 0/180, 2 random."""
    trials = []
    for si, size in enumerate(SIZES):
        for ci, tilt in enumerate(TILTS_DEG):
            trials.append(Trial(size, 180.0 if ci % 2 else 0.0, tilt, False, trial_seed(base_seed, 0, si, ci, 0)))
        for k in range(2):
            trials.append(Trial(size, 0.0, 0.0, True, trial_seed(base_seed, 0, si, 99, k)))
    return trials


def scene_spec(trial, colour="red"):
    """bag_sim scene spec of a trial (bag_sim draws placement, bumps, melt time from the seed)."""
    from bag_sim.scene import random_spec
    return random_spec(trial.seed, size=trial.size, tilt_deg=trial.tilt_deg,
                       orientation_deg=trial.orientation_deg, colour=colour, random_tilt=trial.random)


@dataclass(frozen=True)
class MultiBagTrial:
    """A table with 2-4 bags of mixed sizes, cleared one bag after another."""
    n_bags: int
    seed: int

    @property
    def scene_id(self):
        return f"multi{self.n_bags}_s{self.seed:06d}"


def multibag_grid(count=50, base_seed=SEED_RANGES["report"][0] + 4_500_000):
    """`count` scenes, 2, 3 and 4 bags in turn, each from its own (report) seed."""
    return [MultiBagTrial(2 + k % 3, base_seed + k) for k in range(count)]


def multibag_spec(trial, colour="red"):
    from bag_sim.scene import random_spec
    return random_spec(trial.seed, n_bags=trial.n_bags, sizes=SIZES, colour=colour, support="table")
