#!/usr/bin/env python3
"""Speed of the Python package, one run, one machine: `python crates/python/bench.py`.

Prints one line per figure, `NAME: VALUE UNIT`:
- `simulate(preset 3, 20 s)` from Python against the same run timed inside Rust (target: within
  1.5x), and
- against scipy's `solve_ivp` (DOP853, a numpy right-hand side of the same equations, the same
  2001 output times) at equal or better final error (target: at least 100x faster).
The final error is against a run of rotpend's DOP853 at rtol = atol = 1e-14.
"""

import math
import time

import numpy as np

import rotpend

REPEATS = 30


def best_time(call, repeats=REPEATS):
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - t)
    return best


def final_state(run):
    return np.array([run.theta1[-1], run.theta2[-1], run.theta1_dot[-1], run.theta2_dot[-1]])


def numpy_rhs(sc):
    """The equations of motion (docs/physics.md §4) for the scenario's links, no damping, in numpy."""
    g = sc.get("model.g")
    omega = sc.get("model.pole_rate")
    m1, l1, a1, j1, ax1 = (sc.get(f"model.link1.{k}") for k in ("m", "l", "a", "j", "axial"))
    m2, a2, j2, ax2 = (sc.get(f"model.link2.{k}") for k in ("m", "a", "j", "axial"))
    i1 = m1 * a1**2 + m2 * l1**2 + j1
    i2 = m2 * a2**2 + j2
    b = m2 * l1 * a2
    g1 = (m1 * a1 + m2 * l1) * g
    g2 = m2 * a2 * g

    def rhs(t, y):
        th1, th2, w1, w2 = y
        s1, c1, s2, c2 = np.sin(th1), np.cos(th1), np.sin(th2), np.cos(th2)
        d = th1 - th2
        cd, sd = np.cos(d), np.sin(d)
        mass = np.array([[i1, b * cd], [b * cd, i2]])
        f1 = -b * sd * w2**2 - g1 * s1 + omega**2 * ((i1 - ax1) * s1 * c1 + b * c1 * s2)
        f2 = b * sd * w1**2 - g2 * s2 + omega**2 * ((i2 - ax2) * s2 * c2 + b * s1 * c2)
        acc = np.linalg.solve(mass, np.array([f1, f2]))
        return np.array([w1, w2, acc[0], acc[1]])

    return rhs


def main():
    from scipy.integrate import solve_ivp

    sc = rotpend.Scenario.preset(3)
    reference = final_state(rotpend.simulate(sc, rtol=1e-14, atol=1e-14))
    run = rotpend.simulate(sc)
    ours_error = np.abs(final_state(run) - reference).max()
    python_time = best_time(lambda: rotpend.simulate(sc))
    rust_time = rotpend._rotpend.time_simulate_in_rust(sc, REPEATS)
    print(f"python_simulate_preset3_20s: {python_time * 1e3:.3f} ms")
    print(f"rust_simulate_preset3_20s: {rust_time * 1e3:.3f} ms")
    print(f"python_over_rust: {python_time / rust_time:.2f} x (target <= 1.5)")
    print(f"rotpend_final_error: {ours_error:.2e} rad")

    rhs = numpy_rhs(sc)
    y0 = [sc.get("initial.theta1"), sc.get("initial.theta2"), sc.get("initial.theta1_dot"), sc.get("initial.theta2_dot")]
    t_eval = run.t
    for tol in (1e-10, 3e-11, 1e-11, 3e-12, 1e-12, 3e-13, 1e-13):
        started = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, 20.0), y0, method="DOP853", rtol=tol, atol=tol, t_eval=t_eval)
        scipy_time = time.perf_counter() - started
        scipy_error = np.abs(sol.y[:, -1] - reference).max()
        if scipy_error <= ours_error:
            break
    print(f"scipy_dop853_tolerance: {tol:.0e} (first with final error <= rotpend's)")
    print(f"scipy_final_error: {scipy_error:.2e} rad")
    print(f"scipy_dop853_preset3_20s: {scipy_time * 1e3:.1f} ms")
    print(f"scipy_over_python: {scipy_time / python_time:.0f} x (target >= 100)")


if __name__ == "__main__":
    main()
