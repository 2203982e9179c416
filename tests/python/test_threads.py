"""Runs in parallel threads (the GIL is released during a run) give the serial results."""
import threading

import flexlink
from conftest import SEED, same_bits


def test_two_threads_equal_serial_runs():
    a = flexlink.load(SEED).set("time.steps", 4000)
    b = flexlink.load(SEED).update({"time.steps": 3000, "mechanism.drive.alpha": 1.5,
                                    "solver.type": "cholmod"})
    serial = [flexlink.run(a), flexlink.run(b)]
    threaded = [None, None]

    def work(i, scene):
        threaded[i] = flexlink.run(scene)

    threads = [threading.Thread(target=work, args=(0, a)), threading.Thread(target=work, args=(1, b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, t in zip(serial, threaded):
        for field in ("time", "deflection", "moment", "stress", "reactions", "torque"):
            assert same_bits(getattr(s, field), getattr(t, field)), field


def test_one_scene_object_in_two_threads():
    scene = flexlink.load(SEED).set("time.steps", 2000)
    serial = flexlink.run(scene)
    out = []
    threads = [threading.Thread(target=lambda: out.append(flexlink.run(scene))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 2 and all(same_bits(serial.deflection, r.deflection) for r in out)
