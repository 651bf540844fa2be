"""build_scene reuses the bags it built (scene._built_bag): a table rebuilt with one bag fewer
is the same bytes as one built from scratch, and a scene's meshes are its own."""
from bag_sim import scene as scenemod
from bag_sim.config import physics_overrides
from bag_sim.scene import build_scene, random_spec


def _bytes(scene):
    return [(o.kind, o.V.tobytes(), o.F.tobytes(), o.parts.tobytes()) for o in scene.objects] + \
        [(b.mesh.V.tobytes(), sorted(b.mesh.extra)) for b in scene.bags]


def test_a_table_rebuilt_after_a_pick_equals_one_built_afresh():
    spec = random_spec(4_500_001, n_bags=3, sizes=("small", "big"), colour="red", support="table")
    scenemod._BAG_CACHE.clear()
    first = build_scene(spec)
    fewer = dict(spec, bags=spec["bags"][1:])
    reused = build_scene(fewer)
    scenemod._BAG_CACHE.clear()
    assert _bytes(build_scene(fewer)) == _bytes(reused)
    assert _bytes(build_scene(spec)) == _bytes(first)


def test_a_scene_cannot_change_the_cached_bag():
    spec = random_spec(7, size="small")
    scenemod._BAG_CACHE.clear()
    first = build_scene(spec)
    first.bags[0].mesh.V[:] = 0.0
    first.bags[0].mesh.extra.clear()
    assert _bytes(build_scene(spec)) != _bytes(first)
    scenemod._BAG_CACHE.clear()
    assert _bytes(build_scene(spec)) == _bytes(build_scene(spec))


def test_other_physics_build_the_bag_anew():
    spec = random_spec(7, size="small")
    scenemod._BAG_CACHE.clear()
    plain = _bytes(build_scene(spec))
    with physics_overrides({"bag.outline_scale": 1.02}):
        scaled = _bytes(build_scene(spec))
    assert scaled != plain
    assert _bytes(build_scene(spec)) == plain
