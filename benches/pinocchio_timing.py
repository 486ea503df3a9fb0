#!/usr/bin/env python3
"""Times Pinocchio (PyPI `pin`, C++ -O3) on the inputs of `benches/dynamics.rs`.

`cargo bench --bench dynamics` writes the URDF paths and the seeded q, v, a it
used to `target/dynamics_bench_inputs.json`; this script loads the same URDFs
with a free-flyer base and times, per robot:

    fk_frames       pin.framesForwardKinematics(model, data, q)
    crba            pin.crba(model, data, q)          (upper triangle, as pin does)
    rnea            pin.rnea(model, data, q, v, a)
    centroidal_map  pin.computeCentroidalMap(model, data, q)
    forward_dynamics pin.aba(model, data, q, v, a)    (ours: CRBA + Cholesky)

Each call is timed from Python (`timeit`: 7 repeats of 20000 calls; the
median, maximum and best of the 7 per-call means are reported, comparable
to criterion's median and maximum of its per-sample means). The
Python-binding overhead is estimated by the same call on a one-joint model
(fixed base, nv = 1: the C++ work is a few tens of ns; best of 7) and
subtracted from every Pinocchio figure. If `criterion` output exists under
`$CARGO_TARGET_DIR/criterion` (or the second argument), our median and
maximum and the ratio of the medians ours / Pinocchio are printed, and, as
a figure less sensitive to other load on the machine, the ratio of our best
sample mean to Pinocchio's best repeat.

    /work/main/.venv/bin/python benches/pinocchio_timing.py [inputs.json] [criterion_dir]
"""
import json
import os
import sys
import tempfile
import timeit

import numpy as np
import pinocchio as pin

ONE_JOINT_URDF = """<robot name="one">
<link name="base"/>
<link name="arm"><inertial><origin xyz="0 0 -0.1"/><mass value="1"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
<axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="10"/></joint>
</robot>"""


def calls(model, data, q, v, a):
    return {
        "fk_frames": lambda: pin.framesForwardKinematics(model, data, q),
        "crba": lambda: pin.crba(model, data, q),
        "rnea": lambda: pin.rnea(model, data, q, v, a),
        "centroidal_map": lambda: pin.computeCentroidalMap(model, data, q),
        "forward_dynamics": lambda: pin.aba(model, data, q, v, a),
    }


def time_call(f, number=20000, repeat=7):
    """Per-call seconds over `repeat` runs of `number` calls: best, median, max."""
    ts = np.array(timeit.repeat(f, number=number, repeat=repeat)) / number
    return float(np.min(ts)), float(np.median(ts)), float(np.max(ts))


def criterion_estimate(cdir, group, bench):
    """Median, max and min of criterion's per-sample means (ns), if any."""
    path = os.path.join(cdir, group, bench, "new", "sample.json")
    est = os.path.join(cdir, group, bench, "new", "estimates.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        s = json.load(f)
    per = np.array(s["times"]) / np.array(s["iters"])
    with open(est) as f:
        e = json.load(f)
    return float(e["median"]["point_estimate"]), float(np.max(per)), float(np.min(per))


def main():
    inputs = sys.argv[1] if len(sys.argv) > 1 else "target/dynamics_bench_inputs.json"
    cdir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
        os.environ.get("CARGO_TARGET_DIR", "target"), "criterion")
    with open(inputs) as f:
        robots = json.load(f)

    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(ONE_JOINT_URDF)
        one_path = f.name
    one = pin.buildModelFromUrdf(one_path)
    od = one.createData()
    oq, ov, oa = np.zeros(1), np.zeros(1), np.zeros(1)
    overhead = {k: time_call(fn)[0] for k, fn in calls(one, od, oq, ov, oa).items()}

    print(f"Pinocchio {pin.__version__}; binding overhead (1-DoF model, best of 7): "
          + ", ".join(f"{k} {1e9 * t:.0f} ns" for k, t in overhead.items()))
    header = ("| robot | algorithm | ours median (ns) | ours max (ns) | pin median (ns) "
              "| pin max (ns) | ratio ours/pin (medians) | ours best (ns) | pin best (ns) "
              "| ratio (bests) |")
    print(header)
    print("|" + "---|" * 10)
    for name, r in robots.items():
        model = pin.buildModelFromUrdf(r["urdf"], pin.JointModelFreeFlyer())
        assert model.nq == r["nq"] and model.nv == r["nv"], name
        data = model.createData()
        q, v, a = (np.array(r[k]) for k in ("q", "v", "a"))
        group = f"{name}_{model.nv}dof"
        for k, fn in calls(model, data, q, v, a).items():
            best, median, worst = (1e9 * max(t - overhead[k], 1e-12) for t in time_call(fn))
            ours = criterion_estimate(cdir, group, k)
            if ours is None:
                o_med = o_max = o_min = ratio = ratio_best = "n/a"
            else:
                o_med, o_max, o_min = (f"{x:.0f}" for x in ours)
                ratio = f"{ours[0] / median:.2f}"
                ratio_best = f"{ours[2] / best:.2f}"
            print(f"| {group} | {k} | {o_med} | {o_max} | {median:.0f} | {worst:.0f} "
                  f"| {ratio} | {o_min} | {best:.0f} | {ratio_best} |")
    os.unlink(one_path)


if __name__ == "__main__":
    main()
