#!/usr/bin/env python3
"""Side-by-side timing of the two-foot contact-wrench QP: daqp and
quadprog (PyPI) and our dense Goldfarb-Idnani solver through its Python
binding (``humanoid_balance.optimize.DenseQp``) on identical problem data
exported from Rust, with our solver also timed natively in the same run.

    python3 -m venv venv && venv/bin/pip install numpy daqp quadprog maturin
    venv/bin/pip install .          # builds humanoid_balance (release)
    venv/bin/python benches/qp_peers.py [--problems 2000] [--sequence realistic|stress] [--no-build]

The script runs `cargo run --release --example export_wrench_qp` (which
exports the strict QPs of a 1 kHz control sequence and prints our native
timings on them), loads the data, solves every problem with daqp, quadprog
and ours (``DenseQp.solve`` with all the data per call, like the peers; and
``solve_rhs`` with the constant matrices cached, what a control loop
would call), checks that they agree, and prints a table.

Two comparisons, as the issue asks: through Python (equal call overhead:
every solver is called with numpy arrays from the same loop), and natively,
our native time versus each peer's Python-side time minus its measured
empty-call overhead (the same binding on a 1-variable, 1-constraint QP; a
trivial Python -> C call is reported beside).
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(path):
    raw = np.fromfile(path, dtype="<f8")
    count, n, me, mi = (int(v) for v in raw[:4])
    off = 4
    h = raw[off : off + n * n].reshape(n, n)
    off += n * n
    probs = []
    for _ in range(count):
        g = raw[off : off + n]
        off += n
        aeq = raw[off : off + me * n].reshape(me, n)
        off += me * n
        beq = raw[off : off + me]
        off += me
        ain = raw[off : off + mi * n].reshape(mi, n)
        off += mi * n
        bin_ = raw[off : off + mi]
        off += mi
        x = raw[off : off + n]
        off += n
        probs.append((g, aeq, beq, ain, bin_, x))
    return h, probs


def stats(times_us):
    v = sorted(times_us)
    q = lambda f: v[int((len(v) - 1) * f)]
    return q(0.5), q(0.99), v[-1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", type=int, default=2000)
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--sequence", default="realistic", choices=["realistic", "stress"])
    ap.add_argument("--data", default=None)
    ap.add_argument("--no-build", action="store_true", help="reuse exported data, skip native timing")
    args = ap.parse_args()
    if args.data is None:
        args.data = os.path.join(ROOT, "out", f"wrench_qp_{args.sequence}.bin")

    import daqp
    import quadprog

    from humanoid_balance.optimize import DenseQp

    native = {}
    if not args.no_build:
        out = subprocess.run(
            ["cargo", "run", "--quiet", "--release", "--example", "export_wrench_qp", "--",
             args.data, str(args.problems), args.sequence],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
        print(out)
        for line in out.splitlines():
            m = re.match(r"(\S.*?)\s+median ([\d.]+) us\s+p99 ([\d.]+) us\s+max ([\d.]+) us", line)
            if m:
                native[m.group(1)] = tuple(float(m.group(i)) for i in (2, 3, 4))
    h, probs = load(args.data)
    n = h.shape[0]
    me = probs[0][1].shape[0]
    mi = probs[0][3].shape[0]

    # daqp: blower <= A x <= bupper, equality rows with sense 5 (active |
    # immutable); quadprog: C^T x >= b with the first meq rows equalities.
    inf = 1e30
    sense = np.array([5] * me + [0] * mi, dtype=np.int32)
    daqp_in, qp_in = [], []
    for g, aeq, beq, ain, bin_, _ in probs:
        a = np.ascontiguousarray(np.vstack([aeq, ain]))
        bu = np.concatenate([beq, bin_])
        bl = np.concatenate([beq, np.full(mi, -inf)])
        daqp_in.append((np.ascontiguousarray(h), np.ascontiguousarray(g), a, bu, bl, sense))
        c = np.ascontiguousarray(np.vstack([aeq, -ain]).T)
        b = np.concatenate([beq, -bin_])
        qp_in.append((np.ascontiguousarray(h), -g, c, b, me))

    def time_daqp(inputs):
        t, xs = [], []
        for _ in range(args.passes):
            xs = []
            for hh, f, a, bu, bl, s in inputs:
                t0 = time.perf_counter_ns()
                x, fval, flag, info = daqp.solve(hh, f, a, bu, bl, s)
                t.append((time.perf_counter_ns() - t0) * 1e-3)
                xs.append(x if flag >= 1 else None)
        return t, xs

    def time_quadprog(inputs):
        t, xs = [], []
        for _ in range(args.passes):
            xs = []
            for hh, a, c, b, meq in inputs:
                t0 = time.perf_counter_ns()
                try:
                    x = quadprog.solve_qp(hh, a, c, b, meq)[0]
                except ValueError:  # "constraints are inconsistent, no solution"
                    x = None
                t.append((time.perf_counter_ns() - t0) * 1e-3)
                xs.append(x)
        return t, xs

    ours_in = [tuple(np.ascontiguousarray(v) for v in p[:5]) for p in probs]

    def time_ours(inputs, warm, rhs_only):
        t, xs = [], []
        for _ in range(args.passes):
            xs = []
            s = DenseQp(n, me, mi, warm_start=warm)
            s.set_hessian(h)
            s.set_constraints(inputs[0][1], inputs[0][3])
            solve, solve_rhs = s.solve, s.solve_rhs
            for g, aeq, beq, ain, bin_ in inputs:
                if rhs_only:
                    t0 = time.perf_counter_ns()
                    x, status = solve_rhs(g, beq, bin_)
                else:
                    t0 = time.perf_counter_ns()
                    x, status = solve(g, aeq, beq, ain, bin_)
                t.append((time.perf_counter_ns() - t0) * 1e-3)
                xs.append(x)
        return t, xs

    t_daqp, x_daqp = time_daqp(daqp_in)
    t_qp, x_qp = time_quadprog(qp_in)
    t_ours, x_ours = time_ours(ours_in, True, False)
    t_ours_cold, _ = time_ours(ours_in, False, False)
    t_ours_rhs, x_ours_rhs = time_ours(ours_in, True, True)

    # Empty-call overheads: the same bindings on a 1-variable QP, and a
    # trivial Python -> C call.
    h1 = np.array([[1.0]])
    f1 = np.array([0.0])
    a1 = np.array([[1.0]])
    b1 = np.array([1.0])
    bl1 = np.array([-inf])
    s1 = np.array([0], dtype=np.int32)
    reps = 20000
    t1 = []
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        daqp.solve(h1, f1, a1, b1, bl1, s1)
        t1.append((time.perf_counter_ns() - t0) * 1e-3)
    t2 = []
    c1 = np.array([[1.0]])
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        quadprog.solve_qp(h1, f1, c1, -b1, 0)
        t2.append((time.perf_counter_ns() - t0) * 1e-3)
    t3 = []
    fn = np.float64(1.0).__abs__
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        fn()
        t3.append((time.perf_counter_ns() - t0) * 1e-3)
    t4 = []
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        t4.append((time.perf_counter_ns() - t0) * 1e-3)
    t5 = []
    ours1 = DenseQp(1, 0, 1)
    ours1.set_hessian(h1)
    for _ in range(reps):
        t0 = time.perf_counter_ns()
        ours1.solve(f1, np.zeros((0, 1)), np.zeros(0), a1, b1)
        t5.append((time.perf_counter_ns() - t0) * 1e-3)
    over_ours = statistics.median(t5)
    over_daqp = statistics.median(t1)
    over_qp = statistics.median(t2)
    over_c = statistics.median(t3)
    over_timer = statistics.median(t4)

    # Agreement with our solution.
    def agree(xs):
        d, both, only_ours, only_theirs = 0.0, 0, 0, 0
        for x, p in zip(xs, probs):
            ours = p[5]
            ok_ours = not np.isnan(ours).any()
            if x is not None and ok_ours:
                both += 1
                d = max(d, float(np.max(np.abs(x - ours)) / (1.0 + np.max(np.abs(ours)))))
            elif ok_ours:
                only_ours += 1
            elif x is not None:
                only_theirs += 1
        return d, both, only_ours, only_theirs

    print(f"problems: {len(probs)} ({n} variables, {me} equalities, {mi} inequalities), "
          f"{args.passes} passes; load average {os.getloadavg()}")
    for name, xs in (("daqp", x_daqp), ("quadprog", x_qp), ("ours (Python)", x_ours), ("ours (Python, rhs)", x_ours_rhs)):
        d, both, oo, ot = agree(xs)
        print(f"{name}: solved by both {both}, only by ours {oo}, only by {name} {ot}, "
              f"max relative difference {d:.2e}")
    print(f"empty-call overheads (median): daqp 1-variable QP {over_daqp:.3f} us, "
          f"quadprog 1-variable QP {over_qp:.3f} us, ours 1-variable QP {over_ours:.3f} us, "
          f"trivial Python->C call {over_c:.3f} us, timer {over_timer:.3f} us")
    print()
    rows = [
        ("daqp (Python)", stats(t_daqp), over_daqp),
        ("quadprog (Python)", stats(t_qp), over_qp),
    ]
    our_rows = [
        ("ours (Python, warm)", stats(t_ours), over_ours),
        ("ours (Python, cold)", stats(t_ours_cold), over_ours),
        ("ours (Python, rhs, warm)", stats(t_ours_rhs), over_ours),
    ]
    ours = native.get("bare dense, warm")
    ours_cold = native.get("bare dense, cold")
    print(f"{'solver':<28}{'median us':>11}{'p99 us':>10}{'max us':>10}{'median - overhead':>20}")
    for name, (m, p99, mx), over in rows + our_rows:
        print(f"{name:<28}{m:>11.3f}{p99:>10.3f}{mx:>10.3f}{m - over:>20.3f}")
    for name, v in (("ours, native, cold", ours_cold), ("ours, native, warm", ours)):
        if v:
            print(f"{name:<28}{v[0]:>11.3f}{v[1]:>10.3f}{v[2]:>10.3f}{v[0]:>20.3f}")
    best = min(rows, key=lambda r: r[1][0])
    print()
    print(f"faster peer through Python: {best[0]} (median {best[1][0]:.3f} us)")
    for name, (m, _, _), _ in our_rows:
        print(f"through Python: {best[0]} / {name} = {best[1][0] / m:.1f}x")
    if ours:
        for name, (m, _, _), over in rows:
            print(f"natively: ({name} - its 1-variable-QP overhead) / ours (warm, native) = "
                  f"{(m - over) / ours[0]:.1f}x (raw {m / ours[0]:.1f}x, "
                  f"minus the trivial-call overhead {(m - over_c) / ours[0]:.1f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
