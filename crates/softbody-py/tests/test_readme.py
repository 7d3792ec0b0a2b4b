"""The README's Python example runs as written."""

import os
import re

import pytest

from conftest import ROOT


def test_readme_python_example(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README has a Python example"
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        for code in blocks:
            exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(here)
    assert (tmp_path / "glass.png").read_bytes().startswith(b"\x89PNG")
