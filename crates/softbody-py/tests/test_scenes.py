"""Scenes from Python give what `softbody simulate` writes, bit for bit."""

import json
import subprocess

import numpy as np
import pytest

import softbody

from conftest import SCENES

SCENE_FILES = sorted(SCENES.glob("*.json"))


def test_every_example_scene_is_checked():
    # The list is read from the folder: a scene added there is checked here.
    assert len(SCENE_FILES) >= 30


@pytest.mark.parametrize("path", SCENE_FILES, ids=[p.stem for p in SCENE_FILES])
def test_scene_equals_the_command_line_bit_for_bit(path, softbody_bin):
    cli = subprocess.run(
        [str(softbody_bin), "simulate", "--quiet", str(path)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    result = softbody.Scene.load(path).run()
    # The same JSON text: every number, every field.
    assert result.to_json() == cli
    written = json.loads(cli)
    assert result.steps == written["steps"]
    assert result.at_rest == written["at_rest"]
    for ours, theirs in zip(result.bodies, written["bodies"], strict=True):
        expected = np.array(theirs["positions"], dtype=np.float32)
        assert ours.positions.dtype == np.float32
        assert ours.positions.shape == expected.shape
        # Bit for bit: the float32 patterns are equal (NaN-free, so == would do, but the bits
        # are what is promised).
        assert np.array_equal(ours.positions.view(np.uint32), expected.view(np.uint32))
        velocities = np.array(theirs["velocities"], dtype=np.float32)
        assert np.array_equal(ours.velocities.view(np.uint32), velocities.view(np.uint32))
        assert ours.rest_step == theirs["rest_step"]


def test_trace_matches_the_command_line(softbody_bin):
    path = SCENES / "human.json"
    cli = subprocess.run(
        [str(softbody_bin), "simulate", "--quiet", "--trace", str(path)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    result = softbody.Scene.load(path).run(trace=True)
    assert result.to_json() == cli
    body = result.bodies[0]
    energy = body.kinetic_energy
    assert energy.dtype == np.float64 and energy.shape == (result.steps,)
    assert body.max_goal_distance.dtype == np.float32
    # The release settles: energy at the end is a small part of its peak.
    assert energy[-1] < 1e-3 * energy.max()


def test_runs_are_repeatable_and_leave_the_scene_as_it_was():
    scene = softbody.Scene.load(SCENES / "continuous.json")
    first = scene.run()
    second = scene.run()
    assert first.to_json() == second.to_json()
    assert np.array_equal(scene.bodies[0].positions, softbody.Scene.load(SCENES / "continuous.json").bodies[0].positions)


def test_from_dict_equals_the_same_text():
    spec = {
        "bodies": [
            {
                "blueprint": {"builtin": "rectangle", "width": 6, "height": 4},
                "origin": [256, 256],
                "drags": [{"at": [271, 265], "by": [20, 10]}],
            }
        ],
        "until_rest": True,
    }
    a = softbody.Scene.from_dict(spec).run()
    b = softbody.Scene.from_json(json.dumps(spec)).run()
    assert a.to_json() == b.to_json()
    assert a.at_rest and a.bodies[0].at_rest
    d = a.to_dict()
    assert d["bodies"][0]["particles"] == 24


def test_result_arrays_are_made_once_without_a_copy():
    result = softbody.Scene.load(SCENES / "human.json").run()
    body = result.bodies[0]
    a = body.positions
    # Read twice, the same array: the run's numbers, taken over once.
    assert body.positions is a
    # Not a copy of a NumPy buffer: NumPy holds the run's own memory.
    assert not a.flags.owndata and a.base is not None
    assert a.flags.c_contiguous


def test_scene_world_can_be_stepped_by_hand_to_the_same_result():
    path = SCENES / "human.json"
    scene = softbody.Scene.load(path)
    result = scene.run()
    world = scene.world
    world.step(result.steps)
    assert np.array_equal(world.bodies[0].positions, result.bodies[0].positions)
