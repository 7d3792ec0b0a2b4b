"""A body's energy over a run, and one frame of it, drawn with matplotlib.

Runs a scene (default: the thesis's human figure, dragged and released) with a trace of every
step, then plots each body's kinetic energy against time beside its particles at the end.

    python examples/python/plot.py scenes/human.json --out human-energy.png
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no window: draw to a file
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import softbody  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", nargs="?", default=str(ROOT / "scenes" / "human.json"))
    p.add_argument("--out", default="energy.png", help="the picture to write (default energy.png)")
    args = p.parse_args(argv)
    scene = softbody.Scene.load(args.scene)
    start = [b.positions for b in scene.bodies]
    result = scene.run(trace=True)
    dt = result.simulated_seconds / max(result.steps, 1)
    fig, (energy, frame) = plt.subplots(1, 2, figsize=(11, 4.5))
    for k, body in enumerate(result.bodies):
        t = dt * np.arange(1, len(body.kinetic_energy) + 1)
        energy.semilogy(t, np.maximum(body.kinetic_energy, 1e-12), label=f"body {k}")
        if scene.dimensions == 2:
            frame.scatter(*start[k].T, s=6, c="0.75", label="released" if k == 0 else None)
            frame.scatter(*body.positions.T, s=6, label=f"body {k} at the end")
    energy.set_xlabel("time (s)")
    energy.set_ylabel("kinetic energy ½ Σ m |v|²")
    energy.set_title(f"{pathlib.Path(args.scene).name}: {result.steps} steps")
    energy.legend()
    frame.set_aspect("equal")
    frame.set_title("particles" if scene.dimensions == 2 else "(a 3D scene: energy only)")
    frame.legend(loc="upper right", fontsize="small")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
