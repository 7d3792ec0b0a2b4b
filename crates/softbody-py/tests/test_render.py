"""Pictures: arrays and PNG files."""

import numpy as np
import pytest

import softbody


def test_render_to_an_array_shows_the_body():
    body = softbody.Body.grid(10, 10, spacing=6.0, origin=(256, 256))
    img = softbody.render(body, width=320, height=200)
    assert img.shape == (200, 320, 4) and img.dtype == np.uint8
    background = img[0, 0]
    drawn = (img != background).any(axis=2)
    assert drawn.sum() > 100
    # Seen whole and centred: drawn pixels on both halves of the picture.
    ys, xs = np.nonzero(drawn)
    assert xs.min() < 160 < xs.max() and ys.min() < 100 < ys.max()


def test_render_3d_and_worlds_and_scenes(scenes):
    box = softbody.Body.builtin("box", width=4, height=4, depth=4)
    assert softbody.render(box, width=64, height=64).shape == (64, 64, 4)
    world = softbody.World(gravity=(0, -98), bounds=((0, 0), (512, 512)))
    world.add(softbody.Body.builtin("human", mode="continuous", origin=(256, 300)))
    assert softbody.render(world).shape == (512, 512, 4)
    scene = softbody.Scene.load(scenes / "3d-drop.json")
    assert (softbody.render(scene, width=100, height=80) != 0).any()


def test_render_to_png_is_atomic(tmp_path):
    out = tmp_path / "body.png"
    assert softbody.render(softbody.Body.builtin("human"), out) is None
    assert out.read_bytes().startswith(b"\x89PNG")
    out.write_bytes(b"old")
    with pytest.raises(ValueError):
        softbody.render(softbody.Body.builtin("human"), out, width=0)
    assert out.read_bytes() == b"old"
    with pytest.raises(OSError):
        softbody.render(softbody.Body.builtin("human"), tmp_path / "no" / "such" / "dir.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["body.png"]
