"""Worlds: gravity, walls, obstacles, collisions, plasticity and regions, 2D and 3D."""

import numpy as np
import pytest

import softbody


def drop(dimensions=2, **body):
    if dimensions == 2:
        world = softbody.World(gravity=(0, -98), bounds=((0, 0), (512, 512)), dt=0.02)
        b = softbody.Body.grid(8, 8, spacing=6.0, origin=(256, 200), mode="continuous", **body)
    else:
        world = softbody.World(dimensions=3, gravity=(0, -98, 0), bounds=((0, 0, 0), (200, 200, 200)), dt=0.02)
        b = softbody.Body.grid(4, 4, 4, spacing=6.0, origin=(100, 80, 100), mode="continuous", **body)
    return world, world.add(b)


@pytest.mark.parametrize("dimensions", [2, 3])
def test_a_body_falls_and_comes_to_rest_on_the_floor(dimensions):
    world, body = drop(dimensions)
    rest = body.rest_offsets
    top = body.centre_of_mass[1]
    world.step(3000)
    assert world.is_at_rest and body.is_at_rest
    p = body.positions
    # On the floor: the lowest particles one collision radius (half the spacing) above it.
    assert abs(p[:, 1].min() - 0.5 * body.spacing) < 0.05
    assert body.centre_of_mass[1] < top - 60.0
    # Its shape came through: it sags under its weight, by less than a tenth of its size.
    d = lambda q: np.linalg.norm(q[:, None] - q[None], axis=-1)  # noqa: E731
    assert np.abs(d(p) - d(rest)).max() < 0.1 * d(rest).max()


def test_a_world_body_equals_the_same_scene_bit_for_bit():
    world, body = drop(2)
    world.step(300)
    scene = softbody.Scene.from_dict(
        {
            "mode": "continuous",
            "dt": 0.02,
            "gravity": [0, -98],
            "bounds": {"min": [0, 0], "max": [512, 512]},
            "bodies": [{"blueprint": {"builtin": "rectangle", "width": 8, "height": 8}, "spacing": 6.0, "origin": [256, 200]}],
            "steps": 300,
        }
    ).run()
    assert np.array_equal(body.positions, scene.bodies[0].positions)
    assert np.array_equal(body.velocities, scene.bodies[0].velocities)


def test_obstacles_and_collisions():
    world = softbody.World(
        gravity=(0, -98),
        bounds=((0, 0), (512, 512)),
        obstacles=[{"shape": {"type": "circle", "radius": 30}, "position": [256, 60]}],
        particle_collisions=True,
        dt=0.02,
    )
    a = world.add(softbody.Body.grid(6, 6, spacing=6.0, origin=(256, 200), mode="continuous"))
    world.step(400)
    # Resting on the ball, not fallen through it: every particle outside it.
    d = np.linalg.norm(a.positions - np.array([256, 60], dtype=np.float32), axis=1)
    assert d.min() >= 30.0 + 0.5 * a.spacing - 0.5
    assert a.positions[:, 1].min() > 60.0
    assert world.obstacles[0][0] == [256.0, 60.0]


def test_plasticity_and_regions_change_the_outcome():
    def bent(**params):
        b = softbody.Body.grid(12, 4, spacing=6.0, origin=(256, 256), mode="continuous", **params)
        b.drag(b.pick((256 + 33, 256 + 9)), (0.0, 40.0))
        b.step(0.02, 800)
        return b
    elastic = bent()
    plastic = bent(plasticity={"yield": 0.01, "creep": 50.0, "max": 1.0})
    regions = bent(regions=2)
    # The elastic body comes back to its rest shape; the plastic one keeps part of the bend.
    def err(b):
        p, q = b.positions, b.rest_offsets
        return np.abs(np.linalg.norm(p[:, None] - p[None], axis=-1) - np.linalg.norm(q[:, None] - q[None], axis=-1)).max()
    assert err(elastic) < 0.05 * elastic.spacing
    assert err(plastic) > 0.3 * plastic.spacing
    assert elastic.is_at_rest and plastic.is_at_rest
    assert not np.array_equal(regions.positions, elastic.positions)


def test_world_rules():
    world = softbody.World(gravity=(0, -98))
    with pytest.raises(ValueError, match="continuous"):
        world.add(softbody.Body.builtin("human"))
    with pytest.raises(ValueError, match="3D"):
        world.add(softbody.Body.builtin("box", width=2, height=2, depth=2, mode="continuous"))
    body = world.add(softbody.Body.builtin("human", mode="continuous"))
    with pytest.raises(ValueError, match="in a world"):
        world.add(body)
    with pytest.raises(ValueError, match="World.step"):
        body.step(0.1)
    assert len(world) == 1 and world.bodies[0].positions.shape == body.positions.shape
    # A drag on the handle moves the world's body.
    before = world.bodies[0].positions
    body.drag(0, (5.0, 0.0), falloff="individual")
    assert world.bodies[0].positions[0, 0] == before[0, 0] + 5.0
    # A copy leaves the world.
    alone = body.copy()
    alone.step(0.1)
    assert world.steps == 0


@pytest.mark.parametrize(
    "params, named",
    [
        ({"gravity": (0, float("inf"))}, "gravity"),
        ({"gravity": (0, 1, 2)}, "gravity"),
        ({"dt": 0.0}, "dt"),
        ({"bounds": ((10, 10), (0, 0))}, "bounds"),
        ({"friction": -1}, "friction"),
        ({"obstacles": [{"shape": {"type": "circle", "radius": -3}}]}, "obstacles"),
        ({"substeps": 10**9}, "substeps"),
    ],
)
def test_bad_world_values_name_themselves(params, named):
    with pytest.raises(ValueError, match=named):
        softbody.World(**params)


def test_unknown_world_keyword():
    with pytest.raises(TypeError, match="gravitee"):
        softbody.World(gravitee=(0, 1))


def test_a_world_trajectory_holds_every_body():
    world = softbody.World(gravity=(0, -98), bounds=((0, 0), (512, 512)), dt=0.02)
    a = world.add(softbody.Body.grid(4, 4, spacing=6.0, origin=(100, 200), mode="continuous"))
    b = world.add(softbody.Body.grid(3, 5, spacing=6.0, origin=(300, 200), mode="continuous"))
    path = world.trajectory(20, every=5)
    assert path.shape == (5, 31, 2)
    assert np.array_equal(path[-1], np.concatenate([a.positions, b.positions]))
    # Falling: every frame lower than the one before.
    heights = path[:, :, 1].mean(axis=1)
    assert (np.diff(heights) < 0).all()
    assert world.steps == 20
