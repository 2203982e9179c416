#!/usr/bin/python3
"""Independent reference of the seed elastic four-bar model, MOMENT form.

Written only from the seed paper (Vesal, concentrated-mass four-bar) and its errata
(SEED-NOTES.md).  Per link: EI (D2 v)_i = M_i  (seed 31, 35-40), with the bending
moment M_i from statics of the lumped d'Alembert loads, collected into
    M v'' + K(t) v = F(t)        (dense per link, block diagonal globally)
and integrated with incremental Newmark average acceleration.

  --steps K      number of time steps on [0, 3] s (default 30)
  --out FILE     CSV: t, crank.1..5, coupler.1..13, rocker.1..10 (stdout if omitted)
  --compare FILE compare with another CSV of the same format (exit 1 if rel. diff > 1e-8)
  --summary      print T(0) and the max |v| per link (point, time) to stderr
  --self-test    check kinematics, rigid free bodies and the collected matrices
"""
import argparse
import sys
import numpy as np

# ---------------------------------------------------------------- scene (seed table)
EI = 200e9 * 2e-10
LEN = (0.3, 0.8, 0.6)               # crank O1->A, coupler A->B, rocker O2->B
L4 = 0.7                            # ground O1=(0,0) -> O2=(L4,0)
MASS = (0.118, 0.314, 0.235)
NPTS = (5, 13, 10)
NAMES = ("crank", "coupler", "rocker")
TH0, OM0, ALPHA = np.radians(30.0), 0.1, 0.85   # theta1 = TH0 + OM0 t + ALPHA t^2/2
T_END = 3.0
BETA, GAMMA = 0.25, 0.5


def unit(th):
    return np.array([np.cos(th), np.sin(th)])


def perp(u):                         # u rotated by +90 deg
    return np.array([-u[1], u[0]])


def cross(a, b):                     # z-component of a x b
    return a[0] * b[1] - a[1] * b[0]


# ---------------------------------------------------------------- rigid kinematics
def kinematics(t):
    """Positions, angles, rates of the rigid linkage at time t."""
    L1, L2, L3 = LEN
    th1, w1, a1 = TH0 + OM0 * t + 0.5 * ALPHA * t * t, OM0 + ALPHA * t, ALPHA
    O1, O2 = np.zeros(2), np.array([L4, 0.0])
    A = L1 * unit(th1)
    # B = intersection of circle(A, L2) and circle(O2, L3), LEFT of the directed line A->O2.
    d = np.hypot(*(O2 - A))
    u = (O2 - A) / d
    s = (L2 * L2 - L3 * L3 + d * d) / (2.0 * d)      # distance from A along u
    B = A + s * u + np.sqrt(L2 * L2 - s * s) * perp(u)
    th2 = np.arctan2(*(B - A)[::-1])
    th3 = np.arctan2(*(B - O2)[::-1])
    e = [unit(th1), unit(th2), unit(th3)]
    n = [perp(ek) for ek in e]
    # Loop closure L1 e1 + L2 e2 - L3 e3 = (L4, 0), with d/dt(L e) = L w n and
    # d2/dt2(L e) = L (a n - w^2 e):
    #   velocity:      [L2 n2 | -L3 n3] (w2, w3) = -L1 w1 n1
    #   acceleration:  [L2 n2 | -L3 n3] (a2, a3) = -L1 a1 n1 + L1 w1^2 e1 + L2 w2^2 e2 - L3 w3^2 e3
    J = np.column_stack((L2 * n[1], -L3 * n[2]))
    w2, w3 = np.linalg.solve(J, -L1 * w1 * n[0])
    a2, a3 = np.linalg.solve(J, -L1 * a1 * n[0] + L1 * w1**2 * e[0]
                             + L2 * w2**2 * e[1] - L3 * w3**2 * e[2])
    Add = L1 * (a1 * n[0] - w1 * w1 * e[0])          # acceleration of A (seed 72-73 corrected)
    return dict(t=t, O1=O1, O2=O2, A=A, B=B, e=e, n=n,
                th=(th1, th2, th3), w=(w1, w2, w3), al=(a1, a2, a3),
                origin=(O1, A, O2), origin_acc=(np.zeros(2), Add, np.zeros(2)))


def mass_points(k):
    """x_j = (2j-1) l with 2l = L/N, and the lumped mass m/N (seed 1-3)."""
    N, Lk = NPTS[k], LEN[k]
    return (2.0 * np.arange(1, N + 1) - 1.0) * Lk / (2.0 * N), MASS[k] / N


def rigid_loads(k, kin):
    """Chord components of the rigid d'Alembert loads D = -m a (seed 4-7 with v = 0):
    a_x = R''.e - x w^2,  a_y = R''.n + x alpha."""
    x, m = mass_points(k)
    R, e, n, w, al = kin["origin_acc"][k], kin["e"][k], kin["n"][k], kin["w"][k], kin["al"][k]
    return -m * (R @ e - x * w * w), -m * (R @ n + x * al)


# ---------------------------------------------------------------- rigid hinge forces and T
def rigid_reactions(kin):
    """Free bodies of the three RIGID links (9 equations, 9 unknowns):
       F1 : ground -> crank at O1,   FA : coupler -> crank at A (coupler gets -FA),
       FB : rocker -> coupler at B (rocker gets -FB),   F4 : ground -> rocker at O2,
       T  : counter-clockwise drive torque on the crank.
    Load resultants: S_k = sum_j D_j (global), moments about the start hinge
    Mo_k = sum_j x_j Dy_j.  Equations:
       crank   F1 + FA + S0 = 0,    A x FA + Mo0 + T = 0                 (about O1)
       coupler -FA + FB + S1 = 0,   (B-A) x FB + Mo1 = 0                 (about A)
       rocker  -FB + F4 + S2 = 0,   (B-O2) x (-FB) + Mo2 = 0             (about O2)
    The two moment equations of coupler and rocker give FB (2x2, det = L2 L3 sin(th3-th2));
    the force balances then give FA, F4, F1, and the crank moment gives T."""
    S, Mo = [], []
    for k in range(3):
        Dx, Dy = rigid_loads(k, kin)
        S.append(Dx.sum() * kin["e"][k] + Dy.sum() * kin["n"][k])
        Mo.append(mass_points(k)[0] @ Dy)
    c, r = kin["B"] - kin["A"], kin["B"] - kin["O2"]
    FB = np.linalg.solve(np.array([[-c[1], c[0]], [-r[1], r[0]]]), np.array([-Mo[1], Mo[2]]))
    FA = FB + S[1]
    F4 = FB - S[2]
    F1 = -FA - S[0]
    T = -cross(kin["A"], FA) - Mo[0]
    start = (F1, -FA, F4)                     # force on each link at its start hinge
    Q = tuple(start[k] @ kin["e"][k] for k in range(3))   # axial components Q_O
    return dict(F1=F1, FA=FA, FB=FB, F4=F4, T=T, S=S, Mo=Mo, start=start, Q=Q)


# ---------------------------------------------------------------- moment-form link equations
def second_difference(x, L):
    """Seed (34) on the points 0, x_1..x_N, L with v(0) = v(L) = 0  ->  N x N matrix."""
    p = np.concatenate(([0.0], x, [L]))
    N = len(x)
    D = np.zeros((N, N + 2))
    for i in range(1, N + 1):
        h0, h1 = p[i] - p[i - 1], p[i + 1] - p[i]
        D[i - 1, i - 1:i + 2] = 2.0 / (h0 * h1 * (h0 + h1)) * np.array([h1, -(h0 + h1), h0])
    return D[:, 1:-1]


def link_system(k, kin, rig):
    """Collect EI (D2 v)_i = M_i into  Mk v'' + Kk v = Fk.
    Loads:  Dy_j = Dy0_j - m v_j'' + m w^2 v_j  (seed 5,7; no Coriolis),  Dx_j = Dx0_j (rigid).
    Start reaction (moment of the link about its far hinge, corrected seed 11/13/15):
        P_O = sum_j (x_j/L - 1) Dy_j - sum_j (v_j/L) Dx_j + T/L
    Moment at x_i (seed 38-40, loads left of the section, T on the crank's start):
        M_i = x_i P_O - v_i Q_O + sum_{j<i} [(x_i - x_j) Dy_j - (v_i - v_j) Dx_j] - T
            = sum_j G_ij Dy_j + T (x_i/L - 1) + sum_j H_ij v_j
    with G_ij = x_i (x_j/L - 1) + [j<i](x_i - x_j) = -min(x_i,x_j)(L - max(x_i,x_j))/L
    (minus the pinned-beam Green's function) and
        H_ij = -(x_i/L) Dx_j + [j<i] Dx_j - delta_ij (Q_O + sum_{l<i} Dx_l).
    Hence (sign flipped so the mass matrix is positive definite)
        Mk = -m G,   Kk = -EI D2 + m w^2 G + H,   Fk = -(G Dy0 + T (x/L - 1))."""
    x, m = mass_points(k)
    L, w = LEN[k], kin["w"][k]
    T = rig["T"] if k == 0 else 0.0
    Dx0, Dy0 = rigid_loads(k, kin)
    G = -np.minimum.outer(x, x) * (L - np.maximum.outer(x, x)) / L
    low = np.tri(len(x), k=-1)                # low[i, j] = 1 if j < i
    H = -np.outer(x / L, Dx0) + low * Dx0[None, :] - np.diag(rig["Q"][k] + low @ Dx0)
    Mk = -m * G
    Kk = -EI * second_difference(x, L) + m * w * w * G + H
    Fk = -(G @ Dy0 + T * (x / L - 1.0))
    return Mk, Kk, Fk


def literal_moment(k, kin, rig, v, vdd):
    """Seed (38-40) evaluated literally with explicit sums (self-test only); also returns
    the moment at the far hinge x = L, which must vanish."""
    x, m = mass_points(k)
    L, w = LEN[k], kin["w"][k]
    T = rig["T"] if k == 0 else 0.0
    Q = rig["Q"][k]
    Dx, Dy0 = rigid_loads(k, kin)
    Dy = Dy0 - m * vdd + m * w * w * v
    P = np.sum((x / L - 1.0) * Dy) - np.sum(v / L * Dx) + T / L
    xs, vs = np.append(x, L), np.append(v, 0.0)
    M = np.zeros(len(xs))
    for i in range(len(xs)):
        M[i] = xs[i] * P - vs[i] * Q - T
        for j in range(min(i, len(x))):
            M[i] += (xs[i] - x[j]) * Dy[j] - (vs[i] - v[j]) * Dx[j]
    return M[:-1], M[-1]


def system(t):
    """Global block-diagonal M, K and F at time t."""
    kin = kinematics(t)
    rig = rigid_reactions(kin)
    n = sum(NPTS)
    M, K, F = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    o = 0
    for k in range(3):
        Mk, Kk, Fk = link_system(k, kin, rig)
        s = slice(o, o + NPTS[k])
        M[s, s], K[s, s], F[s] = Mk, Kk, Fk
        o += NPTS[k]
    return M, K, F


# ---------------------------------------------------------------- Newmark (incremental)
def simulate(steps):
    """Average acceleration Newmark, equilibrium at t_{n+1} with M, K, F at t_{n+1}:
       v1 = v + dt v' + dt^2 [(1/2 - beta) a + beta a1],  v1' = v' + dt [(1-gamma) a + gamma a1]
    => a1 = a0 dv - a1c v' - a2c a,  (a0 M + K) dv = F - K v + M (a1c v' + a2c a)."""
    dt = T_END / steps
    a0, a1c, a2c = 1.0 / (BETA * dt * dt), 1.0 / (BETA * dt), 0.5 / BETA - 1.0
    n = sum(NPTS)
    v, vd = np.zeros(n), np.zeros(n)
    M, K, F = system(0.0)
    acc = np.linalg.solve(M, F - K @ v)       # consistent initial acceleration
    ts, vs = [0.0], [v.copy()]
    for step in range(1, steps + 1):
        t = T_END * step / steps
        M, K, F = system(t)
        dv = np.linalg.solve(a0 * M + K, F - K @ v + M @ (a1c * vd + a2c * acc))
        acc_new = a0 * dv - a1c * vd - a2c * acc
        vd = vd + dt * ((1.0 - GAMMA) * acc + GAMMA * acc_new)
        v, acc = v + dv, acc_new
        ts.append(t)
        vs.append(v.copy())
    return np.array(ts), np.array(vs)


# ---------------------------------------------------------------- self-test
def self_test():
    worst = {}

    def check(name, value, tol):
        worst[name] = max(worst.get(name, 0.0), value)
        assert value <= tol, f"{name}: {value:.3e} > {tol:.1e}"

    k30 = kinematics(0.0)
    check("seed angles at 30deg [deg]", max(abs(np.degrees(k30["th"][1]) - 29.350),
                                            abs(np.degrees(k30["th"][2]) - 64.625)), 1e-3)
    rng = np.random.default_rng(1)
    for t in np.linspace(0.0, T_END, 13):
        kin = kinematics(t)
        rig = rigid_reactions(kin)
        L1, L2, L3 = LEN
        e = kin["e"]
        check("loop closure [m]", np.abs(L1 * e[0] + L2 * e[1] - L3 * e[2] - kin["O2"]).max(), 1e-14)
        check("B left of A->O2", float(cross(kin["O2"] - kin["A"], kin["B"] - kin["A"]) <= 0), 0)
        # rates against central differences of the angles
        h = 1e-4
        km, kp = kinematics(t - h), kinematics(t + h)
        for j in range(3):
            dth = np.angle(np.exp(1j * (kp["th"][j] - km["th"][j])))
            ddth = np.angle(np.exp(1j * (kp["th"][j] - kin["th"][j]))) \
                - np.angle(np.exp(1j * (kin["th"][j] - km["th"][j])))
            check("omega vs FD [rad/s]", abs(dth / (2 * h) - kin["w"][j]), 1e-6)
            check("alpha vs FD [rad/s2]", abs(ddth / h**2 - kin["al"][j]), 1e-4)
        # rigid free bodies: force and moment balance (absolute, N and N m)
        S, Mo, F1, FA, FB, F4, T = (rig[q] for q in ("S", "Mo", "F1", "FA", "FB", "F4", "T"))
        A, B, O2 = kin["A"], kin["B"], kin["O2"]
        check("rigid force balance [N]", max(np.abs(F1 + FA + S[0]).max(),
                                             np.abs(-FA + FB + S[1]).max(),
                                             np.abs(-FB + F4 + S[2]).max()), 1e-12)
        check("rigid moment balance [N m]", max(abs(cross(A, FA) + Mo[0] + T),
                                                abs(cross(B - A, FB) + Mo[1]),
                                                abs(cross(B - O2, -FB) + Mo[2])), 1e-12)
        # power balance: T w1 = d(kinetic energy)/dt = -sum_j D_j . velocity_j  (independent of hinge forces)
        Rd = (np.zeros(2), LEN[0] * kin["w"][0] * kin["n"][0], np.zeros(2))
        power = 0.0
        for k in range(3):
            Dx, Dy = rigid_loads(k, kin)
            x = mass_points(k)[0]
            power -= np.sum(Dx * (Rd[k] @ e[k])) + np.sum(Dy * (Rd[k] @ kin["n"][k] + x * kin["w"][k]))
        check("power balance T w1 [W]", abs(T * kin["w"][0] - power), 1e-12)
        # moment balance of each link about its FAR hinge (independent reference point)
        far = (A, B, B)
        for k in range(3):
            Dx, Dy = rigid_loads(k, kin)
            x = mass_points(k)[0]
            pts = kin["origin"][k][None, :] + x[:, None] * e[k][None, :]
            D = Dx[:, None] * e[k] + Dy[:, None] * kin["n"][k]
            mom = cross(kin["origin"][k] - far[k], rig["start"][k]) \
                + sum(cross(p - far[k], dj) for p, dj in zip(pts, D)) + (T if k == 0 else 0.0)
            check("rigid moment about far hinge [N m]", abs(mom), 1e-12)
            # rigid part of P_O (seed 11 corrected) = transverse start-hinge force
            P_rigid = np.sum((x / LEN[k] - 1.0) * Dy) + (T / LEN[k] if k == 0 else 0.0)
            check("P_O(rigid) vs hinge force [N]", abs(P_rigid - rig["start"][k] @ kin["n"][k]), 1e-12)
            # collected matrices against the literal seed moment (38-40) for random v, v''
            v, vdd = 1e-3 * rng.standard_normal(len(x)), rng.standard_normal(len(x))
            Mk, Kk, Fk = link_system(k, kin, rig)
            Mlit, Mfar = literal_moment(k, kin, rig, v, vdd)
            lhs = EI * second_difference(x, LEN[k]) @ v - Mlit
            rhs = -(Mk @ vdd + Kk @ v - Fk)
            check("collected vs literal moment [rel]", np.abs(lhs - rhs).max() / np.abs(lhs).max(), 1e-12)
            check("moment at far hinge [N m]", abs(Mfar), 1e-12)
            check("mass matrix asymmetry [rel]", np.abs(Mk - Mk.T).max() / np.abs(Mk).max(), 1e-15)
    l = LEN[0] / (2 * NPTS[0])
    D2 = second_difference(mass_points(0)[0], LEN[0]) * 8 * l * l
    check("D2 vs seed (35-37)", max(abs(D2[0, 0] + 8), abs(D2[0, 1] - 8 / 3), abs(D2[2, 1:4] - [2, -4, 2]).max(),
                                    abs(D2[-1, -2] - 8 / 3), abs(D2[-1, -1] + 8)), 1e-12)
    for name, val in worst.items():
        print(f"  {name:40s} max {val:.3e}")
    print("self-test passed; T(0) = %.17g N m" % rigid_reactions(kinematics(0.0))["T"])


# ---------------------------------------------------------------- I/O
def header():
    return ["t"] + [f"{NAMES[k]}.{j}" for k in range(3) for j in range(1, NPTS[k] + 1)]


def write_csv(ts, vs, fh):
    fh.write(",".join(header()) + "\n")
    for t, v in zip(ts, vs):
        fh.write(",".join("%.17g" % q for q in np.concatenate(([t], v))) + "\n")


def read_csv(path):
    with open(path) as fh:
        head = fh.readline().strip().split(",")
    return head, np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))


def compare(ts, vs, path, tol=1e-8):
    """max over all deflection entries of |a - b| / max |b|; the t column must agree too."""
    head, other = read_csv(path)
    if head != header() or other.shape != (len(ts), 1 + vs.shape[1]):
        print(f"format mismatch: header ok={head == header()}, shape {other.shape} vs {(len(ts), 1 + vs.shape[1])}")
        return 1
    dt_err = np.abs(other[:, 0] - ts).max()
    b = other[:, 1:]
    rel = np.abs(vs - b).max() / np.abs(b).max()
    print(f"max |t_a - t_b| = {dt_err:.3e};  max|a-b|/max|b| = {rel:.3e}  (tol {tol:.0e})")
    return 0 if rel <= tol and dt_err <= 1e-12 * T_END else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--out")
    ap.add_argument("--compare")
    ap.add_argument("--summary", action="store_true")
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    if args.self_test:
        self_test()
        return 0
    ts, vs = simulate(args.steps)
    if args.out:
        with open(args.out, "w") as fh:
            write_csv(ts, vs, fh)
    elif not args.compare:
        write_csv(ts, vs, sys.stdout)
    if args.summary:
        print("T(0) = %.17g N m" % rigid_reactions(kinematics(0.0))["T"], file=sys.stderr)
        o = 0
        for k in range(3):
            blk = np.abs(vs[:, o:o + NPTS[k]])
            n, j = np.unravel_index(np.argmax(blk), blk.shape)
            print(f"{NAMES[k]:8s} max|v| = {blk[n, j]:.6e} m at point {j + 1}, t = {ts[n]:.4f} s "
                  f"(v = {vs[n, o + j]:+.6e})", file=sys.stderr)
            o += NPTS[k]
    return compare(ts, vs, args.compare) if args.compare else 0


if __name__ == "__main__":
    sys.exit(main())
