"""The Python examples run, and the dataset is the same for any number of workers."""

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def dataset(out, workers):
    subprocess.run(
        [sys.executable, str(EXAMPLES / "dataset.py"), "--trajectories", "6", "--steps", "30",
         "--workers", str(workers), "--out", str(out), "--seed", "3"],
        check=True,
        capture_output=True,
    )
    return sorted(out.glob("*.npz"))


def test_dataset_files_and_determinism(tmp_path):
    one = dataset(tmp_path / "one", 1)
    two = dataset(tmp_path / "two", 2)
    assert [p.name for p in one] == [f"trajectory-{k:06d}.npz" for k in range(6)]
    kinds = set()
    for a, b in zip(one, two, strict=True):
        x, y = np.load(a), np.load(b)
        p = x["positions"]
        assert p.dtype == np.float32 and p.ndim == 3 and p.shape[0] == 31 and p.shape[2] == 2
        assert p.shape[1:] == x["rest_offsets"].shape
        assert np.array_equal(p, y["positions"])
        kinds.add(str(x["kind"]))
        params = json.loads(str(x["params"]))
        assert 0.05 <= params["stiffness"] <= 0.5
        # Something happened: the body moved.
        assert np.abs(p[-1] - p[0]).max() > 0.1
    assert kinds == {"drop", "drag"}
    assert not list((tmp_path / "one").glob("*.partial"))


def test_dataset_refuses_bad_arguments(tmp_path):
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "dataset.py"), "--trajectories", "0", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0 and "--trajectories" in r.stderr


def test_plot_draws_a_picture(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "energy.png"
    subprocess.run(
        [sys.executable, str(EXAMPLES / "plot.py"), str(ROOT / "scenes" / "human.json"), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    assert out.read_bytes().startswith(b"\x89PNG")
