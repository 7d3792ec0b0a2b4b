"""What stepping from Python costs: the bench's body stepped by `Body.step`, beside Rust.

The body is `softbody bench`'s own (a square lattice of 2^20 points, spacing 8, each displaced by
the thesis's pseudo-random offsets; α 0.02, δ 0.02, h 10), built here from the same points and
parameters, reset and released before each timed repetition as the bench does. Two Rust
references: the `softbody` binary's bench (`softbody bench --json`, its median over its
repetitions), and one plain Rust call of the same steps from the same compiled extension
(`softbody._softbody._step_in_rust`: no GIL release, no stretches), which leaves out how the
compiler happened to arrange each program's code. Rounds alternate between the three, so that
all see the same machine. A ratio is Python's time per step over Rust's; 1.00 is no cost at all.

    python examples/python/bench.py --softbody target/release/softbody
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import threading
import time

import numpy as np

import softbody

ALPHA, DAMPING, H, LATTICE = 0.02, 0.02, 10.0, 8.0
ROOT = pathlib.Path(__file__).resolve().parents[2]


def lattice(n):
    """The bench's goals and displaced starting positions (its LCG, seed 12345)."""
    side = int(np.ceil(np.sqrt(n)))
    i = np.arange(n)
    goals = np.stack([i % side, i // side], axis=1).astype(np.float32) * np.float32(LATTICE)
    offsets = np.empty(2 * n, dtype=np.float32)
    seed = 12345
    for k in range(2 * n):
        seed = (seed * 1_103_515_245 + 12345) & 0xFFFFFFFF
        offsets[k] = np.float32(((seed >> 16) % 1000)) / np.float32(50.0) - np.float32(10.0)
    return goals, goals + offsets.reshape(n, 2)


def python_rate(body, displaced, steps, repeats, step=None):
    step = step or (lambda: body.step(H, steps))
    rates = []
    for _ in range(repeats + 1):  # the first is a warm-up, as the bench's
        body.positions = displaced
        body.release()
        t = time.perf_counter()
        step()
        rates.append(len(body) * steps / (time.perf_counter() - t))
        assert not body.is_at_rest, "came to rest: fewer steps"
    return statistics.median(rates[1:])


def rust_rate(exe, n, mode, steps, repeats):
    out = subprocess.run(
        [str(exe), "bench", "--sizes", str(n), "--modes", mode, "--threads", "all", "--steps", str(steps),
         "--repeats", str(repeats), "--no-render", "--no-world", "--json"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)["measurements"][0]["particle_steps_per_second"]


def two_threads(rounds):
    """Two bodies of 16 384 particles (each stepped on its own thread: under the core's parallel
    threshold) stepped one after the other, then on two Python threads at once; the speed-up
    is what releasing the GIL buys."""
    def make():
        return softbody.Body.grid(128, 128, spacing=2.0, mode="continuous")

    a, b = make(), make()
    steps = 400

    def serial():
        a.step(0.01, steps)
        b.step(0.01, steps)

    def threaded():
        ts = [threading.Thread(target=x.step, args=(0.01, steps)) for x in (a, b)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    times = {"serial": [], "threaded": []}
    for _ in range(rounds):
        for name, run in (("serial", serial), ("threaded", threaded)):
            t = time.perf_counter()
            run()
            times[name].append(time.perf_counter() - t)
    s, t = statistics.median(times["serial"]), statistics.median(times["threaded"])
    print(f"two bodies, {steps} steps each: one after the other {s * 1e3:.0f} ms, on two threads {t * 1e3:.0f} ms ({s / t:.2f}x)")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--softbody", default=str(ROOT / "target" / "release" / "softbody"), help="the softbody command")
    p.add_argument("--particles", type=int, default=1 << 20)
    p.add_argument("--modes", default="release,continuous")
    p.add_argument("--steps", type=int, default=50)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args(argv)
    goals, displaced = lattice(args.particles)
    print(f"{args.particles} particles, {args.steps} steps a repetition, {args.repeats} repetitions, {args.rounds} rounds")
    print(
        f"{'mode':<12} {'binary (M/s)':>13} {'extension (M/s)':>16} {'Python (M/s)':>13}"
        f" {'Python/binary':>14} {'Python/extension':>17}"
    )
    for mode in args.modes.split(","):
        body = softbody.Body.from_points(
            goals, spacing=LATTICE, stiffness=ALPHA, damping=DAMPING, mode=mode,
            rest_position_tolerance=1e-4, rest_velocity_tolerance=1e-4,
        )
        in_rust = lambda: softbody._softbody._step_in_rust(body, H, args.steps)  # noqa: E731
        binary, extension, python = [], [], []
        for _ in range(args.rounds):
            binary.append(rust_rate(args.softbody, args.particles, mode, args.steps, args.repeats))
            extension.append(python_rate(body, displaced, args.steps, args.repeats, in_rust))
            python.append(python_rate(body, displaced, args.steps, args.repeats))
        b, e, q = (statistics.median(x) for x in (binary, extension, python))
        print(f"{mode:<12} {b / 1e6:>13.1f} {e / 1e6:>16.1f} {q / 1e6:>13.1f} {b / q:>14.3f} {e / q:>17.3f}")
    two_threads(args.rounds)


if __name__ == "__main__":
    main()
