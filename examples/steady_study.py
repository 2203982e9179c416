#!/usr/bin/python3
"""Steady operation of the seed four-bar over crank speed x coupler height: peak coupler stress
and the Floquet verdict of the steady cycle.

The seed scene (input/vesal_fourbar.yaml) at a constant crank speed with light Rayleigh damping
and a rectangular steel coupler 6 mm wide whose in-plane height h is varied (its mass follows from
the density). Each case is flexlink.steady: the periodic cycle by shooting, no start-up transient
(docs/analyses.md). Writes the frame as CSV and a plot of the steady peak coupler stress with the
cases that are not stable marked:

    /usr/bin/python3 examples/steady_study.py [output directory, default out/steady_study]

Runs on all cores (flexlink.study with executor=None); --dask host:port uses a running Dask scheduler.
"""
import argparse
from pathlib import Path
import time

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np
import yaml

import flexlink

ROOT = Path(__file__).resolve().parents[1]


def base_scene() -> flexlink.Scene:
    tree = yaml.safe_load((ROOT / "input" / "vesal_fourbar.yaml").read_text())
    mech = tree["mechanism"]
    mech["drive"] = {"law": "constant_speed", "theta0_deg": 30, "omega": 20.0}
    coupler = mech["links"]["coupler"]
    del coupler["mass"]  # from density x area x length
    coupler["section"] = {"rectangle": {"width": 0.006, "height": 0.0074}}
    tree["damping"] = {"rayleigh_mass": 30.0, "rayleigh_stiffness": 1.0e-5}
    tree["output"] = {"fields": ["deflection", "stress"]}
    return flexlink.Scene.from_dict(tree, name="steady_study")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="out/steady_study")
    parser.add_argument("--dask", metavar="ADDRESS", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786")
    parser.add_argument("--steps-per-rev", type=int, default=200, help="time steps per revolution (default 200)")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    speeds = flexlink.rpm(np.linspace(100.0, 400.0, 13))  # rad/s
    heights = np.linspace(0.004, 0.012, 9)                 # m
    grid = {"mechanism.drive.omega": speeds,
            "mechanism.links.coupler.section.rectangle.height": heights}
    executor = None
    if args.dask:
        import distributed
        executor = distributed.Client(args.dask)
    start = time.perf_counter()
    frame = flexlink.study(base_scene(), grid, analysis="steady", executor=executor,
                           steps_per_rev=args.steps_per_rev)
    wall = time.perf_counter() - start
    frame.to_csv(out / "steady_study.csv", index=False)
    failed = frame["error"].notna().sum()
    not_stable = (frame["verdict"].fillna("") != "stable").sum()
    print(f"{len(frame)} cases in {wall:.2f} s ({len(frame) / wall:.1f} cases/s), {failed} failed, "
          f"{not_stable} not stable")

    rpm = frame["mechanism.drive.omega"] * 30 / np.pi
    table = frame.assign(rpm=rpm).pivot(index="mechanism.links.coupler.section.rectangle.height",
                                        columns="rpm", values="coupler.max_abs_stress")
    stress = table.to_numpy(dtype=float, na_value=np.nan) * 1e-6  # MPa; a failed case stays blank
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    mesh = ax.pcolormesh(table.columns.to_numpy(), table.index.to_numpy() * 1e3, stress, shading="nearest",
                         cmap="viridis", norm=matplotlib.colors.LogNorm())
    fig.colorbar(mesh, ax=ax, label="steady peak coupler stress (MPa, log scale)")
    odd = frame[frame["verdict"].fillna("") != "stable"]
    if len(odd):
        ax.scatter(odd["mechanism.drive.omega"] * 30 / np.pi,
                   odd["mechanism.links.coupler.section.rectangle.height"] * 1e3,
                   marker="x", color="red", label="not stable / no steady state")
        ax.legend(loc="upper right")
    ax.set_xlabel("crank speed (rpm)")
    ax.set_ylabel("coupler height h (mm), width 6 mm")
    ax.set_title("Seed four-bar in steady operation: peak coupler stress")
    fig.savefig(out / "steady_stress.png", dpi=120)
    print(f"wrote {out / 'steady_study.csv'} and {out / 'steady_stress.png'}")


if __name__ == "__main__":
    main()
