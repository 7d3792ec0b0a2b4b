"""Trajectories of soft bodies for learning: random drops and drags, one .npz file each.

Each trajectory is one body: a built-in shape with random spacing, stiffness and damping, either
dropped onto a floor from a random height with a random throw ("drop", a world with gravity and
walls), or dragged at a random particle and released ("drag", the thesis's spring back). Its
positions after every step go into `positions` (float32, shape (steps + 1, n, 2)), beside its rest
shape, its parameters and the kind of run.

Trajectory k depends only on (--seed, k): the same files come out for any number of workers.
Files are written whole or not at all (a temporary file, then a rename).

    python examples/python/dataset.py --trajectories 64 --steps 200 --out data/
"""

import argparse
import json
import multiprocessing
import os
import pathlib
import sys
import time

import numpy as np

import softbody

SHAPES = ["rectangle", "human", "glass"]


def trajectory(task):
    """Runs trajectory `index` and writes it to `out`; returns (index, particles)."""
    index, seed, steps, out = task
    rng = np.random.default_rng([seed, index])
    shape = SHAPES[rng.integers(len(SHAPES))]
    params = {
        "spacing": float(rng.uniform(4.0, 8.0)),
        "stiffness": float(rng.uniform(0.05, 0.5)),
        "damping": float(rng.uniform(0.02, 0.3)),
    }
    size = {"width": int(rng.integers(4, 12)), "height": int(rng.integers(3, 9))} if shape == "rectangle" else {}
    kind = "drop" if rng.random() < 0.5 else "drag"
    if kind == "drop":
        dt = 0.02
        world = softbody.World(gravity=(0.0, -98.0), bounds=((0.0, 0.0), (512.0, 512.0)), dt=dt)
        origin = (float(rng.uniform(150, 350)), float(rng.uniform(150, 400)))
        throw = (float(rng.uniform(-40, 40)), float(rng.uniform(-20, 40)))
        body = softbody.Body.builtin(shape, origin=origin, velocity=throw, mode="continuous", **size, **params)
        body = world.add(body)
        positions = world.trajectory(steps)  # (steps + 1, n, 2), filled in Rust
        params.update(origin=origin, velocity=throw)
    else:
        dt = 0.1
        origin = (256.0, 256.0)
        body = softbody.Body.builtin(shape, origin=origin, **size, **params)
        grabbed = int(rng.integers(len(body)))
        by = (float(rng.uniform(-40, 40)), float(rng.uniform(-40, 40)))
        body.drag(grabbed, by)
        body.release()
        positions = body.trajectory(dt, steps)
        params.update(origin=origin, grabbed=grabbed, by=by)
    path = pathlib.Path(out) / f"trajectory-{index:06d}.npz"
    partial = path.with_suffix(".npz.partial")
    with open(partial, "wb") as f:
        np.savez_compressed(
            f,
            positions=positions,
            rest_offsets=body.rest_offsets,
            dt=np.float32(dt),
            kind=kind,
            shape=shape,
            params=json.dumps(params),
        )
    os.replace(partial, path)
    return index, len(body)


def progress(done, total, started):
    """A one-line progress bar on standard error."""
    width = 30
    filled = width * done // total
    rate = done / max(time.monotonic() - started, 1e-9)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total}  {rate:.1f}/s")
    sys.stderr.flush()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--trajectories", type=int, default=16, help="how many (default 16)")
    p.add_argument("--steps", type=int, default=200, help="steps per trajectory (default 200)")
    p.add_argument("--out", default="dataset", help="folder for the .npz files (default dataset/)")
    p.add_argument("--seed", type=int, default=0, help="the dataset's seed (default 0)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes (default: every core)")
    args = p.parse_args(argv)
    if args.trajectories < 1 or args.steps < 1 or args.workers < 1:
        p.error("--trajectories, --steps and --workers must be at least 1")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    tasks = [(k, args.seed, args.steps, str(out)) for k in range(args.trajectories)]
    started = time.monotonic()
    done = 0
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for _ in pool.imap_unordered(trajectory, tasks):
            done += 1
            progress(done, len(tasks), started)
    sys.stderr.write("\n")
    print(f"{done} trajectories of {args.steps} steps in {out}/ ({time.monotonic() - started:.1f} s)")


if __name__ == "__main__":
    main()
