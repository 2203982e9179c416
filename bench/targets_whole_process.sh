#!/usr/bin/env bash
# Whole-process comparison of the issue-13 targets: each configuration runs alone in its own
# process (work_precision --single: scene, model, integration, no reference) and the process is
# timed as a whole (CPU time of the child, user + system), medians of interleaved repetitions.
# Settings: the cheapest run of each side reaching 1e-4 and 1e-6 in docs/bench/targets/.
#   bench/targets_whole_process.sh [BUILD_DIR] [REPEATS]   -> prints a Markdown table
set -euo pipefail
build=${1:-build} repeats=${2:-11}
/usr/bin/python3 - "$build/bench/work_precision" "$repeats" <<'PY'
import resource, statistics, subprocess, sys
wp, repeats = sys.argv[1], int(sys.argv[2])
# (scene, level, flexlink method, steps, CVODE method, rtol): from docs/bench/targets/work_precision.md
runs = [
    ("undamped", "1e-4", "modal_exponential_4", "300", "cvode_adams_band", "1e-07"),
    ("undamped", "1e-6", "modal_exponential_4", "900", "cvode_adams_band", "1e-09"),
    ("damped", "1e-4", "modal_exponential_4", "300", "cvode_bdf_band", "1e-06"),
    ("damped", "1e-6", "modal_exponential_4", "300", "cvode_bdf_band", "1e-08"),
]
def cpu(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
print("| scene | error <= | flexlink | CPU s (process) | CVODE | CPU s (process) | ratio |")
print("|---|---|---|---:|---|---:|---:|")
for scene, level, fm, fs, cm, cs in runs:
    extra = ["--damped"] if scene == "damped" else []
    tf, tc = [], []
    for _ in range(repeats):
        tf.append(cpu([wp, "--single", fm, fs] + extra))
        tc.append(cpu([wp, "--single", cm, cs] + extra))
    f, c = statistics.median(tf), statistics.median(tc)
    print(f"| {scene} | {level} | {fm} {fs} steps | {f:.4f} | {cm} rtol {cs} | {c:.4f} | {c / f:.1f} |")
PY
