"""Bodies: building, arrays in and out, dragging, releasing and the spring back."""

import numpy as np
import pytest

import softbody


def glass():
    return softbody.Body.builtin("glass", spacing=6.0, origin=(256.0, 256.0))


def test_the_readme_example_springs_back_to_its_shape():
    body = glass()
    rest = body.positions
    i = body.pick((322.0, 320.0), radius=12.0)
    assert i is not None
    body.drag(i, (40.0, 20.0))
    dragged = body.positions
    assert np.abs(dragged - rest).max() >= 39.0
    body.release()
    steps = 0
    while not body.is_at_rest and steps < 20_000:
        body.step(0.1, 100)
        steps += 100
    assert body.is_at_rest
    # Recovery of shape: the final particles are the rest shape moved rigidly (pairwise
    # distances kept to a small part of the spacing).
    final = body.positions
    d_rest = np.linalg.norm(rest[:, None] - rest[None], axis=-1)
    d_final = np.linalg.norm(final[:, None] - final[None], axis=-1)
    assert np.abs(d_final - d_rest).max() < 0.05 * body.spacing
    assert np.abs(final - body.goals).max() < 0.05 * body.spacing


def test_arrays_have_shape_and_dtype():
    body = glass()
    n = len(body)
    for a in (body.positions, body.velocities, body.goals, body.rest_offsets):
        assert a.shape == (n, 2) and a.dtype == np.float32
    box = softbody.Body.builtin("box", width=3, height=4, depth=5)
    assert box.dimensions == 3 and len(box) == 60
    assert box.positions.shape == (60, 3)


def test_live_arrays_are_copies_that_do_not_change_the_body():
    body = glass()
    a = body.positions
    a[:] = 0.0
    assert np.abs(body.positions).max() > 100.0
    assert body.positions is not body.positions


def test_positions_accept_writable_arrays_of_any_float_type_and_layout():
    body = glass()
    p = body.positions.astype(np.float64)
    p[:, 0] += 10.0
    body.positions = p
    assert np.array_equal(body.positions, p.astype(np.float32))
    wide = np.zeros((len(body), 4), dtype=np.float32)
    wide[:, ::2] = body.positions + 1.0
    body.positions = wide[:, ::2]  # strided, not contiguous
    assert np.array_equal(body.positions, (p + 1.0).astype(np.float32))
    v = np.ones((len(body), 2), dtype=np.float32)
    v.setflags(write=True)
    body.velocities = v
    assert np.array_equal(body.velocities, v)


def test_copy_positions_to_fills_an_array_of_ours():
    body = glass()
    out = np.empty((len(body), 2), dtype=np.float32)
    body.copy_positions_to(out)
    assert np.array_equal(out, body.positions)
    with pytest.raises(ValueError, match="out"):
        body.copy_positions_to(np.empty((len(body), 3), dtype=np.float32))


def test_bad_arrays_are_refused_and_leave_the_body_as_it_was():
    body = glass()
    before = body.positions
    with pytest.raises(ValueError, match=r"positions: an array of shape \(3, 2\)"):
        body.positions = np.zeros((3, 2), dtype=np.float32)
    nan = before.copy()
    nan[5, 1] = np.nan
    with pytest.raises(ValueError):
        body.positions = nan
    assert np.array_equal(body.positions, before)


def test_constructors_agree_with_each_other():
    grid = softbody.Body.grid(6, 4, spacing=5.0, origin=(100, 100))
    rect = softbody.Body.builtin("rectangle", width=6, height=4, spacing=5.0, origin=(100, 100))
    rows = softbody.Body.blueprint(["111111"] * 4, spacing=5.0, origin=(100, 100))
    text = softbody.Body.blueprint("111111\n111111\n111111\n111111", spacing=5.0, origin=(100, 100))
    pts = softbody.Body.from_points(rect.positions, spacing=5.0)
    for b in (rect, rows, text, pts):
        assert np.array_equal(b.positions, grid.positions)
    spec = softbody.Body.from_dict(
        {"blueprint": {"builtin": "rectangle", "width": 6, "height": 4}, "spacing": 5.0, "origin": [100, 100]}
    )
    assert np.array_equal(spec.positions, grid.positions)
    voxels = softbody.Body.blueprint("11\n11\n---\n11\n10", spacing=2.0)
    assert voxels.dimensions == 3 and len(voxels) == 7


def test_from_file_and_from_image(tmp_path, scenes):
    path = tmp_path / "t.txt"
    path.write_text("010\n111\n010\n")
    assert len(softbody.Body.from_file(path)) == 5
    image = np.zeros((40, 40, 4), dtype=np.uint8)
    image[10:30, 10:30] = (0, 0, 0, 255)  # an opaque square on a clear ground
    body = softbody.Body.from_image(image, columns=8)
    assert len(body) == 16
    png = tmp_path / "square.png"
    softbody.render(softbody.Body.grid(4, 4), png, width=64, height=64)
    assert len(softbody.Body.from_image(png, columns=16)) > 0


def test_parameters_are_read_and_set_with_the_scene_formats_ranges():
    body = softbody.Body.builtin("human", stiffness=0.3, damping=0.2, mode="continuous")
    assert body.stiffness == pytest.approx(0.3) and body.damping == pytest.approx(0.2)
    assert body.mode == "continuous"
    body.stiffness = 0.5
    assert body.stiffness == 0.5
    with pytest.raises(ValueError, match="stiffness"):
        body.stiffness = 1.5
    assert body.stiffness == 0.5


@pytest.mark.parametrize(
    "params, named",
    [
        ({"stiffness": 2.0}, "stiffness"),
        ({"stiffness": float("nan")}, "stiffness"),
        ({"damping": -0.1}, "damping"),
        ({"spacing": 0.0}, "spacing"),
        ({"origin": (1.0, 2.0, 3.0)}, "origin"),
        ({"deformation": "cubic"}, "deformation"),
        ({"rotation": "guess"}, "rotation"),
        ({"stiffness": "stiff"}, "stiffness"),
        ({"plasticity": {"yield": 0.1}}, "plasticity"),  # release mode: needs continuous
        ({"plasticity": {"creep": 5000.0}, "mode": "continuous"}, "plasticity"),
        ({"regions": 0, "mode": "continuous"}, "regions"),
        ({"masses": [1.0, 2.0]}, "masses"),
        ({"mode": "sometimes"}, "mode"),
    ],
)
def test_a_bad_value_raises_value_error_naming_it(params, named):
    with pytest.raises(ValueError, match=named):
        softbody.Body.builtin("human", **params)


def test_an_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="stifness"):
        softbody.Body.builtin("human", stifness=0.2)


def test_huge_and_degenerate_bodies_are_refused():
    with pytest.raises(ValueError, match="width"):
        softbody.Body.grid(1 << 20, 1 << 20)
    with pytest.raises(ValueError):
        softbody.Body.blueprint(["000", "000"])
    with pytest.raises(ValueError, match="points"):
        softbody.Body.from_points(np.zeros((4, 5)))
    with pytest.raises(ValueError, match="unknown"):
        softbody.Body.builtin("teapot")


def test_a_python_body_steps_as_the_scene_runs_it():
    drag_at, drag_by = (322.0, 320.0), (40.0, 20.0)
    body = glass()
    body.drag(body.pick(drag_at), drag_by)
    body.release()
    body.step(0.1, 150)
    scene = softbody.Scene.from_dict(
        {
            "bodies": [
                {
                    "blueprint": {"builtin": "glass"},
                    "spacing": 6.0,
                    "origin": [256.0, 256.0],
                    "drags": [{"at": list(drag_at), "by": list(drag_by)}],
                }
            ],
            "steps": 150,
        }
    ).run()
    assert np.array_equal(body.positions, scene.bodies[0].positions)


def test_falloffs():
    stiff = glass()
    alone = glass()
    i = stiff.pick((322.0, 320.0))
    stiff.drag(i, (30.0, 0.0))
    alone.drag(i, (30.0, 0.0), falloff="individual")
    moved = lambda b: int((np.abs(b.positions - glass().positions).max(axis=1) > 1e-3).sum())  # noqa: E731
    assert moved(alone) == 1
    assert moved(stiff) == len(stiff)
    g = glass()
    g.drag(i, (30.0, 0.0), falloff={"gaussian": {"radius": 20.0}})
    assert 1 < moved(g) < len(g)
    with pytest.raises(ValueError, match="falloff"):
        g.drag(i, (1.0, 0.0), falloff="sideways")
    with pytest.raises(ValueError):
        g.drag(10_000, (1.0, 0.0))


def test_bad_steps_are_refused():
    body = glass()
    with pytest.raises(ValueError):
        body.step(-0.1)
    with pytest.raises(ValueError):
        body.step(float("nan"))


def test_docstrings_on_everything():
    for cls in (softbody.Body, softbody.World, softbody.Scene, softbody.Result, softbody.BodyResult):
        assert cls.__doc__ and len(cls.__doc__) > 20, cls
        for name in dir(cls):
            if name.startswith("_"):
                continue
            assert getattr(cls, name).__doc__, f"{cls.__name__}.{name} has no docstring"
    assert softbody.render.__doc__ and softbody.params.__doc__
    keys = {p["key"] for p in softbody.params()}
    assert {"stiffness", "damping", "dt"} <= keys


def test_the_package_docstring_example_runs():
    import doctest

    result = doctest.testmod(softbody)
    assert result.attempted > 0 and result.failed == 0


def test_a_trajectory_is_the_steps_recorded():
    a, b = glass(), glass()
    for x in (a, b):
        x.drag(x.pick((322.0, 320.0)), (40.0, 20.0))
        x.release()
    path = a.trajectory(0.1, 10, every=3)
    assert path.shape == (4, len(a), 2) and path.dtype == np.float32
    assert path.flags.c_contiguous and not path.flags.owndata
    frames = [b.positions]
    for k in range(1, 11):
        b.step(0.1)
        if k % 3 == 0:
            frames.append(b.positions)
    assert np.array_equal(path, np.stack(frames))
    # All ten steps were taken, the last frame after the ninth.
    assert a.steps == b.steps == 10 and np.array_equal(a.positions, b.positions)
    with pytest.raises(ValueError, match="every"):
        a.trajectory(0.1, 10, every=0)
    big = softbody.Body.grid(1024, 1024)
    with pytest.raises(ValueError, match="limit"):
        big.trajectory(0.1, 10_000)
    assert big.steps == 0
