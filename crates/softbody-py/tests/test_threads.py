"""Stepping releases the GIL: other Python threads run while a body or a world steps."""

import sys
import threading
import time

import softbody


def count_during(step):
    """How many times another thread ran Python code while `step()` ran.

    The interpreter is told not to take the GIL from a running thread for a minute, so the other
    thread runs only where the main thread lets the GIL go (it sleeps between counts, so the
    main thread gets it back at once): a step that holds the GIL lets it count nothing.
    """
    count = 0
    stop = False

    def counter():
        nonlocal count
        while not stop:
            count += 1
            time.sleep(0.0005)

    old = sys.getswitchinterval()
    sys.setswitchinterval(60.0)
    try:
        t = threading.Thread(target=counter)
        t.start()
        time.sleep(0.01)  # the counter is running
        before = count
        step()
        during = count - before
        stop = True
        t.join()
    finally:
        sys.setswitchinterval(old)
    return during


def test_body_step_releases_the_gil():
    body = softbody.Body.grid(256, 256, mode="continuous")
    assert count_during(lambda: body.step(0.01, 40)) > 0


def test_world_step_and_scene_run_release_the_gil():
    world = softbody.World(gravity=(0, -98), bounds=((0, 0), (4096, 4096)), dt=0.01)
    world.add(softbody.Body.grid(128, 128, origin=(1000, 1000), mode="continuous"))
    assert count_during(lambda: world.step(30)) > 0
    scene = softbody.Scene.from_dict(
        {"mode": "continuous", "bodies": [{"blueprint": {"builtin": "rectangle", "width": 200, "height": 200}}], "steps": 40}
    )
    assert count_during(scene.run) > 0


def test_a_held_gil_counts_nothing():
    # The measure itself: pure Python work that never lets the GIL go counts nothing.
    def busy():
        t = time.perf_counter()
        while time.perf_counter() - t < 0.05:
            pass

    assert count_during(busy) == 0


def test_two_threads_step_two_bodies_to_the_same_result_as_one_after_the_other():
    def make():
        b = softbody.Body.builtin("glass", spacing=2.0, origin=(256.0, 256.0), mode="continuous")
        b.drag(len(b) // 3, (30.0, 10.0))
        return b

    a, b = make(), make()
    threads = [threading.Thread(target=x.step, args=(0.02, 300)) for x in (a, b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    alone = make()
    alone.step(0.02, 300)
    assert (a.positions == alone.positions).all() and (b.positions == alone.positions).all()
