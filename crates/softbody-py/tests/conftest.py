"""Shared fixtures: the repository's scenes and the `softbody` command they are checked against."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENES = ROOT / "scenes"


def _softbody_binary() -> pathlib.Path:
    """The `softbody` command: $SOFTBODY_BIN, else the workspace's build (made if missing)."""
    named = os.environ.get("SOFTBODY_BIN")
    if named:
        path = pathlib.Path(named)
        if not path.is_file():
            raise RuntimeError(f"SOFTBODY_BIN={named} is not a file")
        return path
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "softbody"
        if path.is_file():
            return path
    subprocess.run(
        ["cargo", "build", "--locked", "-p", "softbody-app"], cwd=ROOT, check=True
    )
    return ROOT / "target" / "debug" / "softbody"


@pytest.fixture(scope="session")
def softbody_bin() -> pathlib.Path:
    return _softbody_binary()


@pytest.fixture(scope="session")
def scenes() -> pathlib.Path:
    return SCENES
