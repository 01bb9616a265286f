"""Overhead of the Python layer on an NMPC solve (docs/benchmarks.md).

The Section 4.4 agent's DFHOCP (4.17), the problem of
``crates/marmot-py/examples/nmpc_solve.rs``, solved cold ``--repeat`` times
by ``marmot.Nmpc.solve`` (NumPy in and out, each call timed in Python) and
by its peer, the example binary calling the same Rust object directly (each
call timed in Rust), side by side, alternating ``--rounds`` times; the
medians, their ratio, and the first inputs compared equal.

Usage: python bench/python/nmpc.py --example target/release/examples/nmpc_solve [--repeat 2000]
"""

import argparse
import json
import statistics
import subprocess
import time

import numpy as np

import marmot

# The example's problem: the tube-nmpc template's model, weights, tightened
# boxes and third agent (docs/tube-nmpc.md).
F = ["(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1", "0.25*x1^2 + u2 + 0.1*u2^3"]
X0 = np.array([-2.9, -4.0])


def python_median(repeat: int) -> tuple[float, dict]:
    solver = marmot.Nmpc(F, horizon=10, dt=0.1, Q=0.5, R=0.5, P=0.5, u_min=[-1.075] * 2,
                         u_max=[1.075] * 2, x_min=[-4.7] * 2, x_max=[4.7] * 2, target=[0.9, -2.8])
    times, first = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        s = solver.solve(X0)
        times.append(time.perf_counter() - start)
        first = first or s
    return statistics.median(times), first


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--example", required=True, help="the nmpc_solve example binary (release)")
    parser.add_argument("--repeat", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    py_medians, rust_medians = [], []
    for _ in range(args.rounds):
        py, first = python_median(args.repeat)
        py_medians.append(py)
        shown = subprocess.run([args.example, "--repeat", str(args.repeat)],
                               capture_output=True, text=True, check=True)
        rust = json.loads(shown.stdout)
        rust_medians.append(rust["median_s"])
        assert list(first["inputs"][0]) == rust["u0"], "the two solve different problems"
        assert first["iterations"] == rust["iterations"]
    py_t, rust_t = statistics.median(py_medians), statistics.median(rust_medians)
    print(f"NMPC solve (Section 4.4 agent, N = 10, cold, {first['iterations']} inner iterations, "
          f"{first['status']}): python {py_t * 1e6:.1f} us, rust {rust_t * 1e6:.1f} us, "
          f"ratio python/rust {py_t / rust_t:.3f}, overhead {(py_t - rust_t) * 1e6:.1f} us per solve; "
          f"per round python {[round(t * 1e6, 1) for t in py_medians]} rust "
          f"{[round(t * 1e6, 1) for t in rust_medians]}")


if __name__ == "__main__":
    main()
