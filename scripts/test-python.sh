#!/usr/bin/env bash
# The Python package's tests: a fresh virtual environment (target/py-venv), the package built and
# installed into it by pip (maturin, the workspace's Cargo.lock), then pytest. The scene tests
# compare with the `softbody` command: $SOFTBODY_BIN, else target/{release,debug}/softbody
# (built when neither exists).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/py-venv
python3 -m venv --clear "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check numpy pytest matplotlib
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check ./crates/softbody-py
# From another folder, so that `import softbody` finds the installed package, not the source.
cd crates/softbody-py/tests
"../../../$venv/bin/python" -m pytest -q -p no:cacheprovider .
