#!/usr/bin/python3
"""Peak coupler stress of the seed four-bar over crank speed x coupler thickness.

The seed scene (input/vesal_fourbar.yaml) with a rectangular steel coupler 6 mm wide whose in-plane
height h is varied (its mass follows from the density: 7800 kg/m^3 x 6 mm x h x 0.8 m), driven up
to a constant speed by a smooth spin-up over 0.25 s and run for 1 s. Writes the frame as CSV and a
plot of the coupler's peak stress:

    /usr/bin/python3 examples/coupler_study.py [output directory, default out/coupler_study]

Runs on all cores (flexlink.study with executor=None); pass --dask host:port to use a running Dask
scheduler instead.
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
    mech["drive"] = {"law": "spin_up", "theta0_deg": 30, "speed": 20.0, "ramp_time": 0.25}
    coupler = mech["links"]["coupler"]
    del coupler["mass"]  # from density x area x length
    coupler["section"] = {"rectangle": {"width": 0.006, "height": 0.0074}}
    tree["time"] = {"end": 1.0, "steps": 2000}
    tree["output"] = {"fields": ["deflection", "stress"]}
    return flexlink.Scene.from_dict(tree, name="coupler_study")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="out/coupler_study")
    parser.add_argument("--dask", metavar="ADDRESS", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    speeds = np.linspace(5.0, 30.0, 11)           # rad/s (above ~35 rad/s some thin-section runs blow up)
    heights = np.linspace(0.004, 0.012, 9)        # m
    grid = {"mechanism.drive.speed": speeds,
            "mechanism.links.coupler.section.rectangle.height": heights}
    executor = None
    if args.dask:
        import distributed
        executor = distributed.Client(args.dask)
    start = time.perf_counter()
    frame = flexlink.study(base_scene(), grid, executor=executor)
    wall = time.perf_counter() - start
    frame.to_csv(out / "coupler_study.csv", index=False)
    failed = frame["error"].notna().sum()
    print(f"{len(frame)} cases in {wall:.2f} s ({len(frame) / wall:.1f} cases/s), {failed} failed")

    table = frame.pivot(index="mechanism.links.coupler.section.rectangle.height",
                        columns="mechanism.drive.speed", values="coupler.max_abs_stress")
    stress = table.to_numpy(dtype=float, na_value=np.nan) * 1e-6  # MPa; a failed case stays blank
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    mesh = ax.pcolormesh(table.columns.to_numpy(), table.index.to_numpy() * 1e3, stress, shading="nearest",
                         cmap="viridis", norm=matplotlib.colors.LogNorm())
    fig.colorbar(mesh, ax=ax, label="peak coupler stress (MPa, log scale)")
    ax.set_xlabel("crank speed after spin-up (rad/s)")
    ax.set_ylabel("coupler height h (mm), width 6 mm")
    ax.set_title("Seed four-bar: peak coupler stress over 1 s")
    fig.savefig(out / "coupler_stress.png", dpi=120)
    print(f"wrote {out / 'coupler_study.csv'} and {out / 'coupler_stress.png'}")


if __name__ == "__main__":
    main()
