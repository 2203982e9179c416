#!/usr/bin/python3
"""Throughput of flexlink.study against the baseline a user has without the Python package: a
shell loop over the CLI (serial, and `xargs -P` with one process per core), each case a
`flexlink run --set ...` writing its CSV files. Also: the Dask LocalCluster's overhead per case, and
two runs in two threads against the same two runs one after the other.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_study.py [--build build] [--cases 64]
        [--steps 30,3000] [--repeats 3] [--threads-only]

Every configuration runs the same cases, interleaved in each repeat; medians over the repeats.
One-time costs (starting the process pool, starting the Dask cluster) are reported apart: the
study rows include starting the pool (a study pays it once per call); "warm" rows reuse a pool or
cluster that is already running. Prints Markdown tables. --threads-only: only the thread
measurements (runs, steady analyses, a sweep's jobs), with the load average.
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


def pair(fn, scenes, repeats):
    """fn over the scenes one after the other and in one thread each, interleaved; medians of the
    wall times and of the process's CPU times."""
    wall_s, wall_t, cpu_s, cpu_t = [], [], [], []
    for _ in range(repeats):
        c = time.process_time()
        wall_s.append(timed(lambda: [fn(s) for s in scenes])[0])
        cpu_s.append(time.process_time() - c)
        ts = [threading.Thread(target=fn, args=(s,)) for s in scenes]
        c, start = time.process_time(), time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        wall_t.append(time.perf_counter() - start)
        cpu_t.append(time.process_time() - c)
    return [statistics.median(x) for x in (wall_s, wall_t, cpu_s, cpu_t)]


def threads(repeats):
    """Two runs (and two steady analyses, a sweep on 1 and 2 threads) at once against one after the
    other: the GIL is released during the C++ work. Prints the load average: on a loaded machine a
    ratio above 1 can be two scheduler shares rather than two cores."""
    print(f"Load average before the thread measurements: {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print("| two of | serial wall (s) | threads wall (s) | serial / threads | CPU serial (s) | CPU threads (s) |")
    print("|---|---|---|---|---|---|")
    a = flexlink.load(SEED).update({"time.steps": 200000, "output.every": 100})
    b = flexlink.load(SEED).update({"time.steps": 200000, "output.every": 100, "mechanism.drive.alpha": 1.5})
    s, t, cs, ct = pair(flexlink.run, [a, b], repeats)
    print(f"| run, 200000 steps | {s:.3f} | {t:.3f} | {s / t:.2f} | {cs:.3f} | {ct:.3f} |")
    damped = {"mechanism.drive": {"law": "constant_speed", "theta0_deg": 30, "omega": 20},
              "damping.rayleigh_mass": 30, "damping.rayleigh_stiffness": 1e-5}
    c = flexlink.load(SEED).update(damped)
    d = flexlink.load(SEED).update(damped).set("mechanism.drive.omega", 30.0)
    s, t, cs, ct = pair(lambda sc: flexlink.steady(sc, steps_per_rev=20000), [c, d], repeats)
    print(f"| steady, 20000 steps/rev | {s:.3f} | {t:.3f} | {s / t:.2f} | {cs:.3f} | {ct:.3f} |")

    def sweep(jobs):
        return timed(lambda: flexlink.sweep(c, flexlink.speed_range("10:40:2"), jobs=jobs, steps_per_rev=400,
                                            angles=36))[0]
    one, two = [], []
    for _ in range(repeats):
        one.append(sweep(1))
        two.append(sweep(2))
    s, t = statistics.median(one), statistics.median(two)
    print(f"\nsweep of 16 speeds: jobs=1 {s:.3f} s, jobs=2 {t:.3f} s, ratio {s / t:.2f}")
    print(f"Load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--steps", default="30,3000")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--threads-only", action="store_true", help="only the thread measurements")
    args = ap.parse_args()
    if args.threads_only:
        threads(max(3, args.repeats))
        return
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

    threads(max(3, args.repeats))
    print(f"One-time costs: process pool start {pool_start:.3f} s"
          + (f", Dask LocalCluster start {cluster_start:.3f} s" if cluster_start else ""))
    pool.shutdown()
    if client is not None:
        client.close()
        cluster.close()


if __name__ == "__main__":
    main()
