#!/usr/bin/env python3
"""Reference values from Pinocchio (PyPI `pin`) for `tests/model_pinocchio.rs`.

Loads real humanoid URDFs (example-robot-data) with a free-flyer base, draws
seeded random configurations, and writes q, v, a, M(q), RNEA tau, nonlinear
effects, gravity, CoM, CoM Jacobian, centroidal map A_G, kinetic energy and a
few frame placements / world-aligned frame Jacobians to
`target/pinocchio_reference.json` (or the path given as argv[1]).

    python3 -m venv .venv-pin && .venv-pin/bin/pip install pin
    .venv-pin/bin/python benches/pinocchio_compare.py
    BALANCE_PINOCCHIO_REFERENCE=target/pinocchio_reference.json \
        cargo test -p humanoid-balance --test model_pinocchio
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin

ROBOTS = os.environ.get(
    "BALANCE_TEST_ROBOTS",
    os.path.expanduser(
        "~/.cache/humanoid-balance/example-robot-data/cmeel.prefix/share/example-robot-data/robots"
    ),
)
MODELS = {
    "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "talos": "talos_data/robots/talos_reduced.urdf",
}
N_CONFIGS = 4


def random_state(model, rng):
    q = pin.neutral(model)
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    lo = np.where(np.isfinite(lo), lo, -1.0)
    hi = np.where(np.isfinite(hi), hi, 1.0)
    q[7:] = rng.uniform(lo, hi)
    v = rng.normal(size=model.nv)
    a = rng.normal(size=model.nv)
    return q, v, a


def main():
    out_path = sys.argv[1] if len(sys.argv) > 1 else "target/pinocchio_reference.json"
    rng = np.random.default_rng(20240607)
    result = {"pinocchio_version": pin.__version__, "robots": {}}
    for key, rel in MODELS.items():
        path = os.path.join(ROBOTS, rel)
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
        data = model.createData()
        link_frames = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        pick = link_frames[:: max(1, len(link_frames) // 6)][:6]
        samples = []
        for _ in range(N_CONFIGS):
            q, v, a = random_state(model, rng)
            M = pin.crba(model, data, q)
            M = np.triu(M) + np.triu(M, 1).T
            tau = pin.rnea(model, data, q, v, a).copy()
            nle = pin.nonLinearEffects(model, data, q, v).copy()
            g = pin.computeGeneralizedGravity(model, data, q).copy()
            com = pin.centerOfMass(model, data, q, v).copy()
            vcom = data.vcom[0].copy()
            jcom = pin.jacobianCenterOfMass(model, data, q).copy()
            ag = pin.ccrba(model, data, q, v).copy()
            ke = pin.computeKineticEnergy(model, data, q, v)
            pin.forwardKinematics(model, data, q, v, a)
            pin.updateFramePlacements(model, data)
            frames = {}
            for name in pick:
                fid = model.getFrameId(name, pin.FrameType.BODY)
                jac = pin.computeFrameJacobian(
                    model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
                )
                frames[name] = {
                    "placement": data.oMf[fid].homogeneous.tolist(),
                    "jacobian": jac.tolist(),
                }
            samples.append(
                {
                    "q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
                    "mass_matrix": M.tolist(), "rnea": tau.tolist(),
                    "nle": nle.tolist(), "gravity": g.tolist(),
                    "com": com.tolist(), "com_velocity": vcom.tolist(),
                    "com_jacobian": jcom.tolist(),
                    "centroidal_momentum_matrix": ag.tolist(),
                    "kinetic_energy": ke, "frames": frames,
                }
            )
        result["robots"][key] = {
            "urdf": rel,
            "nq": model.nq,
            "nv": model.nv,
            "joint_names": [n for n in model.names[2:]],
            "mass": float(sum(i.mass for i in model.inertias)),
            "samples": samples,
        }
    os.makedirs(os.path.dirname(out_path) or ".", exist_ok=True)
    with open(out_path, "w") as f:
        json.dump(result, f)
    print(f"wrote {out_path}")


if __name__ == "__main__":
    main()
