#!/usr/bin/python3
"""Throughput of flexlink.study against the baseline a user has without the Python package: a
shell loop over the CLI (serial, and `xargs -P` with one process per core), each case a
`flexlink run --set ...` writing its CSV files. Also: the Dask LocalCluster's overhead per case, and
two runs in two threads against the same two runs one after the other.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_study.py [--build build] [--cases 64]
        [--steps 30,3000] [--repeats 3]

Every configuration runs the same cases, interleaved in each repeat; medians over the repeats.
One-time costs (starting the process pool, starting the Dask cluster) are reported apart: the
study rows include starting the pool (a study pays it once per call); "warm" rows reuse a pool or
cluster that is already running. Prints Markdown tables.
"""
import argparse
import concurrent.futures as cf
import multiprocessing
import os
from pathlib import Path
import shutil
import statistics
import subprocess
import tempfile
import threading
import time

import flexlink
from flexlink.study import _ignore_sigint

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "input" / "vesal_fourbar.yaml"


def alphas(n):
    return [round(0.5 + 1.0 * i / max(1, n - 1), 6) for i in range(n)]


def shell_loop(cli, steps, values, out, parallel):
    """The cases as CLI runs from a shell: `for a in ...; do flexlink run ...; done` or xargs -P."""
    lines = "\n".join(f"{i} {a}" for i, a in enumerate(values))
    script = (f'while read i a; do {cli} run {SEED} -q --out {out}/$i --set time.steps={steps} '
              f'--set mechanism.drive.alpha=$a; done')
    if parallel > 1:
        script = (f'xargs -P {parallel} -L 1 sh -c \'{cli} run {SEED} -q --out {out}/$0 --set time.steps={steps} '
                  f'--set mechanism.drive.alpha=$1\'')
    start = time.perf_counter()
    subprocess.run(["bash", "-c", script], input=lines, text=True, check=True)
    return time.perf_counter() - start


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--steps", default="30,3000")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    cli = str(Path(args.build) / "flexlink")
    workers = len(os.sched_getaffinity(0))
    values = alphas(args.cases)
    grid = {"mechanism.drive.alpha": values}
    print(f"{args.cases} cases of the seed scene (mechanism.drive.alpha varied), {workers} cores, "
          f"medians of {args.repeats} repeats\n")

    client = cluster = None
    cluster_start = None
    if not args.no_dask:
        import distributed
        cluster_start, cluster = timed(lambda: distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
            dashboard_address=None, worker_dashboard_address=None))
        client = distributed.Client(cluster)
        flexlink.study(flexlink.load(SEED), {"time.steps": [30] * workers}, executor=client)  # import flexlink there

    pool = cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("forkserver"),
                                  initializer=_ignore_sigint)
    pool_start, _ = timed(lambda: list(pool.map(abs, range(workers))))

    for steps in [int(s) for s in args.steps.split(",")]:
        scene = flexlink.load(SEED).set("time.steps", steps)
        times = {}

        def add(name, seconds):
            times.setdefault(name, []).append(seconds)

        case_seconds = []
        for _ in range(args.repeats):
            tmp = Path(tempfile.mkdtemp(prefix="flexlink_bench_"))
            try:
                add("shell loop over the CLI (serial)", shell_loop(cli, steps, values, tmp / "s", 1))
                add(f"xargs -P {workers} over the CLI", shell_loop(cli, steps, values, tmp / "p", workers))
            finally:
                shutil.rmtree(tmp)
            t, f = timed(lambda: flexlink.study(scene, grid, workers=1))
            add("study, in this process (workers=1)", t)
            case_seconds.append(f["seconds"].sum())
            add(f"study, executor=None ({workers} processes, pool start included)",
                timed(lambda: flexlink.study(scene, grid))[0])
            add(f"study, a running process pool ({workers})", timed(lambda: flexlink.study(scene, grid, executor=pool))[0])
            if client is not None:
                add(f"study, Dask LocalCluster ({workers} workers), default chunks",
                    timed(lambda: flexlink.study(scene, grid, executor=client))[0])
                add(f"study, Dask LocalCluster ({workers} workers), one case a task",
                    timed(lambda: flexlink.study(scene, grid, executor=client, chunksize=1))[0])
        print(f"### time.steps = {steps}\n")
        print("| configuration | median wall (s) | cases/s | vs serial CLI loop | vs xargs -P |")
        print("|---|---|---|---|---|")
        base = statistics.median(times["shell loop over the CLI (serial)"])
        par = statistics.median(times[f"xargs -P {workers} over the CLI"])
        for name, v in times.items():
            m = statistics.median(v)
            print(f"| {name} | {m:.3f} | {args.cases / m:.0f} | {base / m:.1f}x | {par / m:.1f}x |")
        run_s = statistics.median(case_seconds) / args.cases
        print(f"\nOne case's own run (its `seconds`, median over repeats): {1e3 * run_s:.3f} ms.")
        if client is not None:
            for label in ("default chunks", "one case a task"):
                d = statistics.median(times[f"study, Dask LocalCluster ({workers} workers), {label}"])
                w = statistics.median(times[f"study, a running process pool ({workers})"])
                print(f"Dask overhead per case ({label}), against the running process pool: "
                      f"{1e3 * (d - w) / args.cases:.3f} ms")
        print()

    # Threads: two runs at once against the two one after the other.
    a = flexlink.load(SEED).update({"time.steps": 200000, "output.every": 100})
    b = flexlink.load(SEED).update({"time.steps": 200000, "output.every": 100, "mechanism.drive.alpha": 1.5})
    serial, threaded = [], []
    for _ in range(max(3, args.repeats)):
        serial.append(timed(lambda: (flexlink.run(a), flexlink.run(b)))[0])
        ts = [threading.Thread(target=flexlink.run, args=(s,)) for s in (a, b)]
        start = time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        threaded.append(time.perf_counter() - start)
    s, t = statistics.median(serial), statistics.median(threaded)
    print("### Two runs of 200000 steps in two threads\n")
    print("| | median wall (s) |\n|---|---|")
    print(f"| serial (one after the other) | {s:.3f} |\n| two threads | {t:.3f} |")
    print(f"\nserial / threads = {s / t:.2f}\n")
    print(f"One-time costs: process pool start {pool_start:.3f} s"
          + (f", Dask LocalCluster start {cluster_start:.3f} s" if cluster_start else ""))
    pool.shutdown()
    if client is not None:
        client.close()
        cluster.close()


if __name__ == "__main__":
    main()
