#!/usr/bin/python3
"""SciPy solve_ivp peer for bench/work_precision: the undamped seed scene through the independent
NumPy moment-form model of tests/crosscheck/seed_moment_form.py (agrees with flexlink to 1e-13),
first-order form y = (v, v'), y' = (v', M(t)^-1 (F(t) - K(t) v)).

  scipy_peer.py METHOD RTOL OUT.csv
writes the deflections at t = 0.01, 0.02, ..., 3.0 s (one row per sample, DOFs as columns) and
prints "cpu_seconds nfev" (CPU seconds of the integration alone, right-hand-side evaluations).
"""
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "crosscheck"))
import seed_moment_form as seed  # noqa: E402


def main():
    method, rtol, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    n = sum(seed.NPTS)

    def rhs(t, y):
        M, K, F = seed.system(t)
        u, v = y[:n], y[n:]
        return np.concatenate([v, np.linalg.solve(M, F - K @ u)])

    atol = np.concatenate([np.full(n, rtol * 1e-5), np.full(n, rtol * 1e-3)])
    t_eval = np.arange(1, 301) * (seed.T_END / 300)
    t_eval[-1] = seed.T_END
    start = time.process_time()
    sol = solve_ivp(rhs, (0.0, seed.T_END), np.zeros(2 * n), method=method, rtol=rtol, atol=atol,
                    t_eval=t_eval)
    cpu = time.process_time() - start
    if sol.status != 0:
        print(f"failed {sol.message}")
        return 1
    np.savetxt(out, sol.y[:n].T, delimiter=",")
    print(f"{cpu:.6g} {sol.nfev}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
