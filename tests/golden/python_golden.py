"""The Python module's in-memory results (run, steady, modes, sweep) on two scenes as JSON files,
for tests/golden/compare.py. python_golden.py SOURCE_DIR OUT_DIR"""
import json
import math
import sys
from pathlib import Path

import numpy as np
import flexlink

src, out = Path(sys.argv[1]), Path(sys.argv[2])


def plain(x):
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items() if k != "wall_seconds"}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, float) and not math.isfinite(x):
        return repr(x)
    if hasattr(x, "item"):
        return plain(x.item())
    return x


def dump(name, value):
    (out / f"{name}.json").write_text(json.dumps(plain(value), indent=1, sort_keys=True) + "\n")


def frame(f):
    return {"columns": list(map(str, f.columns)),
            "rows": [[None if v is None or (not isinstance(v, str) and v != v) else
                      (str(v) if isinstance(v, str) else float(v)) for v in row]
                     for row in f.astype(object).where(f.notna(), None).itertuples(index=False)]}


for scene_file, cs in (("vesal_fourbar.yaml", False), ("slider_crank_ellenbroek.yaml", True)):
    tag = scene_file[:-5]
    s = flexlink.load(src / "input" / scene_file).set("time.steps", 120)
    r = flexlink.run(s)
    dump(f"{tag}.run", {"summary": r.summary, "columns": r.columns,
                        **{k: getattr(r, k) for k in ("time", "deflection", "moment", "stress", "reactions", "torque")}})
    if not cs:
        s = s.set("mechanism.drive", {"law": "constant_speed", "omega": 20})
    st = flexlink.steady(s, steps_per_rev=48)
    dump(f"{tag}.steady", {"summary": st.summary, "columns": st.columns, "crank_deg": st.crank_deg,
                           **{k: getattr(st, k) for k in ("time", "deflection", "moment", "stress", "reactions")}})
    m = flexlink.modes(s, modes=2, angles=6)
    dump(f"{tag}.modes", {"frame": frame(m), "summary": m.attrs["summary"]})
    sw = flexlink.sweep(s, [140.0, 145.0, 150.0], jobs=2, steps_per_rev=48, modes=2, angles=6)
    dump(f"{tag}.sweep", {"frame": frame(sw), "attrs": {k: v for k, v in sw.attrs.items() if isinstance(v, dict)}})
print("ok")
