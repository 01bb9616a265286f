"""Solve the instances recorded by the Marmot `nmpc` bench with CasADi + IPOPT.

Same problem as Marmot: RK4 with the same step and substeps, piecewise-constant
inputs, the same costs, bounds, distance constraints and terminal set, read
from the JSON the bench writes. CasADi uses the multiple-shooting form (the
usual one for IPOPT; the optimum is the same as single shooting), exact
Hessians, tol = constr_viol_tol = the Marmot tolerance. Cold start: inputs at
the reference (as Marmot), states simulated from them. Warm start: IPOPT's own
previous solution, shifted. Each solve is timed REPS times, keeping the
minimum, as the Marmot bench does.

Prints a Markdown table: median / p95 solve times of both, their ratio, and
the agreement of the optimal costs.
"""

import json
import statistics
import sys
import time

import casadi as ca
import numpy as np

REPS = 3
COST_RTOL = 1e-4


def model_rhs(name):
    if name == "agent44":
        def f(x, u):
            e = ca.exp(-x[1])
            return ca.vertcat(
                (0.1 - 0.1 * e) / (1 + e) + 0.25 * x[0] ** 2 + 2 * u[0],
                0.25 * x[0] ** 2 + u[1] + 0.1 * u[1] ** 3,
            )
        return f
    if name == "drag_vehicle":
        def f(x, u):
            s2 = x[2] ** 2 + x[3] ** 2
            return ca.vertcat(x[2], x[3], u[0] - 0.1 * s2 * x[2], u[1] - 0.1 * s2 * x[3])
        return f
    raise ValueError(name)


def period_map(pb):
    n, m, h, sub = pb["n"], pb["m"], pb["h"], pb["substeps"]
    f = model_rhs(pb["model"])
    x, u = ca.SX.sym("x", n), ca.SX.sym("u", m)
    dt = h / sub
    z = x
    for _ in range(sub):
        k1 = f(z, u)
        k2 = f(z + 0.5 * dt * k1, u)
        k3 = f(z + 0.5 * dt * k2, u)
        k4 = f(z + dt * k3, u)
        z = z + dt / 6 * (k1 + 2 * (k2 + k3) + k4)
    return ca.Function("F", [x, u], [z])


class Ipopt:
    def __init__(self, pb):
        self.pb = pb
        n, m, N = pb["n"], pb["m"], pb["steps"]
        nb = len(pb["instances"][0]["neighbours"])
        self.F = period_map(pb)
        Q, R, P = (ca.DM(pb[k]) for k in ("q", "r", "p"))
        xd, ur = ca.DM(pb["target"]), ca.DM(pb["input_reference"])
        X = ca.SX.sym("X", n, N + 1)
        U = ca.SX.sym("U", m, N)
        Y = ca.SX.sym("Y", 2 * nb, N + 1)  # neighbour positions (parameters)
        J = 0
        g, lbg, ubg = [], [], []
        for k in range(N):
            dx, du = X[:, k] - xd, U[:, k] - ur
            J += ca.mtimes([dx.T, Q, dx]) + ca.mtimes([du.T, R, du])
            g.append(X[:, k + 1] - self.F(X[:, k], U[:, k]))
            lbg += [0.0] * n
            ubg += [0.0] * n
        dN = X[:, N] - xd
        J += ca.mtimes([dN.T, P, dN])
        pos = pb["position"]
        for k in range(1, N + 1):
            for j in range(nb):
                d2 = sum((X[pos[c], k] - Y[2 * j + c, k]) ** 2 for c in range(len(pos)))
                if pb["min_distance"] is not None:
                    g.append(d2)
                    lbg.append(pb["min_distance"] ** 2)
                    ubg.append(ca.inf)
                if pb["max_distance"] is not None:
                    g.append(d2)
                    lbg.append(-ca.inf)
                    ubg.append(pb["max_distance"] ** 2)
        if pb["terminal_level"] is not None:
            g.append(ca.mtimes([dN.T, P, dN]))
            lbg.append(-ca.inf)
            ubg.append(pb["terminal_level"])
        self.lbg, self.ubg = lbg, ubg
        w = ca.vertcat(ca.vec(X), ca.vec(U))
        nlp = {"x": w, "f": J, "g": ca.vertcat(*g), "p": ca.vec(Y)}
        tol = pb["tolerance"]
        opts = {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.tol": tol,
            "ipopt.constr_viol_tol": tol,
            "ipopt.max_iter": 3000,
        }
        self.solver = ca.nlpsol("dfhocp", "ipopt", nlp, opts)
        self.n, self.m, self.N, self.nb = n, m, N, nb

    def bounds(self, x0):
        pb, n, m, N = self.pb, self.n, self.m, self.N
        xl = np.tile(pb["x_lower"], (N + 1, 1))
        xu = np.tile(pb["x_upper"], (N + 1, 1))
        xl[0], xu[0] = x0, x0
        ul = np.tile(pb["u_lower"], (N, 1))
        uu = np.tile(pb["u_upper"], (N, 1))
        return np.concatenate([xl.ravel(), ul.ravel()]), np.concatenate([xu.ravel(), uu.ravel()])

    def cold_guess(self, x0):
        pb, N = self.pb, self.N
        u = np.clip(pb["input_reference"], pb["u_lower"], pb["u_upper"])
        U = np.tile(u, (N, 1))
        X = [np.array(x0)]
        for k in range(N):
            X.append(np.array(self.F(X[-1], U[k])).ravel())
        return np.concatenate([np.array(X).ravel(), U.ravel()])

    def shifted(self, w):
        n, m, N = self.n, self.m, self.N
        X = w[: n * (N + 1)].reshape(N + 1, n)
        U = w[n * (N + 1):].reshape(N, m)
        U2 = np.vstack([U[1:], U[-1:]])
        X2 = np.vstack([X[1:], np.array(self.F(X[-1], U[-1])).ravel()])
        return np.concatenate([X2.ravel(), U2.ravel()])

    def solve(self, inst, guess):
        lbx, ubx = self.bounds(inst["x0"])
        Y = np.zeros((2 * self.nb, self.N + 1))
        for j, traj in enumerate(inst["neighbours"]):
            Y[2 * j: 2 * j + 2, :] = np.array(traj).reshape(self.N + 1, 2).T
        p = Y.ravel(order="F")
        best = None
        for _ in range(REPS):
            t = time.perf_counter()
            sol = self.solver(x0=guess, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg, p=p)
            dt = time.perf_counter() - t
            if best is None or dt < best[0]:
                best = (dt, sol)
        dt, sol = best
        ok = self.solver.stats()["success"]
        return dt * 1e3, float(sol["f"]), np.array(sol["x"]).ravel(), ok


def q(v, p):
    v = sorted(v)
    return v[round((len(v) - 1) * p)]


def main(path):
    data = json.load(open(path))
    rows, notes = [], []
    for pb in data["problems"]:
        ip = Ipopt(pb)
        res = {"cold": [], "warm": []}
        prev = None
        for s, inst in enumerate(pb["instances"]):
            cold = ip.solve(inst, ip.cold_guess(inst["x0"]))
            guess = ip.cold_guess(inst["x0"]) if prev is None else ip.shifted(prev)
            warm = ip.solve(inst, guess)
            prev = warm[2]
            res["cold"].append(cold)
            res["warm"].append(warm)
        for start in ("cold", "warm"):
            m_t = [i[start]["time_ms"] for i in pb["instances"]]
            m_c = [i[start]["cost"] for i in pb["instances"]]
            i_t = [r[0] for r in res[start]]
            i_c = [r[1] for r in res[start]]
            i_ok = sum(r[3] for r in res[start])
            rel = [abs(a - b) / max(1.0, abs(b)) for a, b in zip(m_c, i_c)]
            agree = sum(r <= COST_RTOL for r in rel)
            lower = sum(a < b - COST_RTOL * max(1.0, abs(b)) for a, b in zip(m_c, i_c))
            for s_idx, (r, a, b) in enumerate(zip(rel, m_c, i_c)):
                if r > COST_RTOL:
                    other = "warm" if start == "cold" else "cold"
                    notes.append(
                        f"{pb['name']} {start} instant {s_idx}: Marmot {a:.6f}, IPOPT {b:.6f} "
                        f"(with {other} starts: Marmot {pb['instances'][s_idx][other]['cost']:.6f}, "
                        f"IPOPT {res[other][s_idx][1]:.6f})"
                    )
            rows.append(
                f"| {pb['name']} | {start} | {len(m_t)} | {statistics.median(m_t):.3f} | {q(m_t, 0.95):.3f} "
                f"| {statistics.median(i_t):.3f} | {q(i_t, 0.95):.3f} | {statistics.median(i_t) / statistics.median(m_t):.1f} "
                f"| {i_ok} | {agree} | {lower} | {max(rel):.1e} |"
            )
    print()
    print("| problem | start | solves | Marmot median ms | Marmot p95 ms | IPOPT median ms | IPOPT p95 ms "
          "| median ratio | IPOPT success | costs agree (rtol 1e-4) | Marmot lower | max rel. cost diff |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(r)
    if notes:
        print("\ncost disagreements (different local minima of the nonconvex problem):")
        for n in notes:
            print("- " + n)
    print(f"\ncasadi {ca.__version__}")


if __name__ == "__main__":
    main(sys.argv[1])
