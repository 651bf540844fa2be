import numpy as np
import pytest

from bag_sim.bag import make_bag, flipped, SIZES, PART_BODY, PART_SEAM, PART_PORT, PART_LABEL, PART_TUBE
from bag_sim.config import load_physics
from bag_sim.geometry import mesh_volume


@pytest.mark.parametrize("size", ["small", "big"])
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_volume_within_5_percent(size, seed):
    b = make_bag(size, "red", seed)
    nb = b.n_body_faces
    used = np.unique(b.F[:nb])
    # closed ice-body mesh volume by the divergence theorem, minus the two PVC films
    vol = mesh_volume(b.V, b.F[:nb]) - b.film_volume
    target = SIZES[size]["volume"]
    assert abs(vol - target) / target < 0.05
    assert len(used) == b.extra["nx"] * b.extra["ny"] * 2


def test_mass_from_ice_density():
    phys = load_physics()
    b = make_bag("big", "red", 5)
    expect = phys["bag"]["density_ice"] * 1.0e-3
    assert abs(b.mass - expect) / expect < 0.06  # ice plus ~4 % PVC film
    assert b.mass > expect


def test_same_seed_identical_bytes_and_seeds_differ():
    a = make_bag("small", "blue", 42)
    b = make_bag("small", "blue", 42)
    c = make_bag("small", "blue", 43)
    assert a.V.tobytes() == b.V.tobytes()
    assert a.F.tobytes() == b.F.tobytes()
    assert a.parts.tobytes() == b.parts.tobytes()
    assert a.V.shape != c.V.shape or not np.array_equal(a.V, c.V)


def test_parts_present_and_small_bag_bulges_more():
    for size in ("small", "big"):
        b = make_bag(size, "red", 0)
        for p in (PART_BODY, PART_SEAM, PART_PORT, PART_LABEL, PART_TUBE):
            assert (b.parts == p).sum() > 0, (size, p)
    small = np.mean([make_bag("small", "red", s).extra["peak_thickness"] for s in range(3)])
    big = np.mean([make_bag("big", "red", s).extra["peak_thickness"] for s in range(3)])
    assert small > big


def test_flipped_keeps_volume_and_puts_label_down():
    b = make_bag("big", "red", 1)
    f = flipped(b)
    nb = b.n_body_faces
    assert abs(mesh_volume(f.V, f.F[:nb]) - mesh_volume(b.V, b.F[:nb])) < 1e-9
    lab = f.F[f.parts == PART_LABEL]
    assert f.V[lab].reshape(-1, 3)[:, 2].mean() < 0


def test_bad_size_names_the_parameter():
    with pytest.raises(ValueError, match="size"):
        make_bag("huge", "red", 0)
