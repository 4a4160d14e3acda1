"""scipy's DOP853 on rotpend's model, for `cargo bench --bench integrators`.

The right-hand side is docs/physics.md §4 (the model's `acceleration_formula` in
crates/core/src/model/dynamics.rs) with numpy, no friction; the bench passes the model's
constants (I1, I2, B, G1, G2, A1, A2, Ω²), the start and the tolerances. For each tolerance it
prints one line: `tol seconds nfev y0 y1 y2 y3` (the best time of --repeats runs, the final
state at --t-end). With --serve it reads one tolerance per line on stdin instead and answers
each with one such line for a single run, so that the bench can alternate scipy's runs with its
own. The bench computes the errors against its own reference.
"""

import argparse
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def rhs_factory(i1, i2, b, g1, g2, a1, a2, omega2):
    def rhs(_t, y):
        th1, th2, w1, w2 = y
        s1, c1, s2, c2 = np.sin(th1), np.cos(th1), np.sin(th2), np.cos(th2)
        cos_d = c1 * c2 + s1 * s2
        sin_d = s1 * c2 - c1 * s2
        r1 = -b * sin_d * w2 * w2 - g1 * s1 + omega2 * ((i1 - a1) * s1 * c1 + b * c1 * s2)
        r2 = b * sin_d * w1 * w1 - g2 * s2 + omega2 * ((i2 - a2) * s2 * c2 + b * s1 * c2)
        m12 = b * cos_d
        inv_det = 1.0 / (i1 * i2 - m12 * m12)
        return np.array([w1, w2, (i2 * r1 - m12 * r2) * inv_det, (i1 * r2 - m12 * r1) * inv_det])

    return rhs


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--constants", type=float, nargs=8, required=True, help="I1 I2 B G1 G2 A1 A2 Omega^2")
    p.add_argument("--y0", type=float, nargs=4, required=True)
    p.add_argument("--t-end", type=float, required=True)
    p.add_argument("--tols", type=float, nargs="+")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--serve", action="store_true", help="read tolerances from stdin, one run each")
    args = p.parse_args()
    if args.serve == (args.tols is not None):
        p.error("give either --tols or --serve")
    rhs = rhs_factory(*args.constants)

    def run(tol):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, args.t_end), args.y0, method="DOP853", rtol=tol, atol=tol)
        elapsed = time.perf_counter() - start
        if not sol.success:
            raise SystemExit(f"solve_ivp failed at tol {tol}: {sol.message}")
        return elapsed, sol

    def answer(tol, seconds, sol):
        y = sol.y[:, -1]
        print(f"{tol:.3e} {seconds:.6e} {sol.nfev} " + " ".join(f"{v:.17e}" for v in y), flush=True)

    if args.serve:
        for line in sys.stdin:
            tol = float(line)
            answer(tol, *run(tol))
        return
    for tol in args.tols:
        runs = [run(tol) for _ in range(args.repeats)]
        answer(tol, min(t for t, _ in runs), runs[-1][1])


if __name__ == "__main__":
    main()
