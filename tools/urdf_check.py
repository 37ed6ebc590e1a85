#!/usr/bin/env python3
"""Loads both URDF exports of the paper's arm (`sea-sim model urdf [--point-masses]`) in MuJoCo
and Pinocchio, unchanged, and compares Pinocchio's M, C, G and tip position, and MuJoCo's M and
C q̇ + G, with `sea-sim model eval` at a set of states.

    python tools/urdf_check.py path/to/sea-sim

Tolerances, on max |a − b| / (1 + max |b|) per quantity: 1e-13 for the uniform rods (the
export's planar inertias are the model's); for the point masses 1e-11 on M, which is larger in
the export by the 1 µm spheres' 2/5 m ρ² (≈ 1e-12 kg m², `sea_dynamics::urdf`), 1e-13 on the
rest. Exits non-zero, naming the quantity, on any disagreement or refused file.
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

GRAVITY = np.array([0.0, -9.81, 0.0])
STATES = [
    ((0.0, 0.5), (0.0, 0.0)),
    ((0.3, 1.1), (-0.5, 2.0)),
    ((-2.0, -0.7), (1.5, -0.25)),
    ((2.9, 3.0), (-3.0, 0.7)),
    ((0.8, -2.4), (0.1, 0.1)),
]


def sea_sim(binary, *args):
    return subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout


def pinocchio_terms(path, q, qd):
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = GRAVITY
    data = model.createData()
    # Continuous joints take (cos θ, sin θ) as configuration.
    q_pin = np.array([np.cos(q[0]), np.sin(q[0]), np.cos(q[1]), np.sin(q[1])])
    m = pin.crba(model, data, q_pin)
    m = np.triu(m) + np.triu(m, 1).T
    c = pin.computeCoriolisMatrix(model, data, q_pin, qd)
    g = pin.computeGeneralizedGravity(model, data, q_pin)
    pin.framesForwardKinematics(model, data, q_pin)
    tip = data.oMf[model.getFrameId("end_effector")].translation
    return {"M": m, "C": c, "G": g, "x": tip[:2], "tip_z": tip[2]}


def mujoco_terms(path, q, qd):
    model = mujoco.MjModel.from_xml_path(str(path))
    model.opt.gravity[:] = GRAVITY
    data = mujoco.MjData(model)
    assert model.nq == 2 and model.nv == 2, (model.nq, model.nv)
    data.qpos[:] = q
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    m = np.zeros((2, 2))
    if hasattr(data, "qM"):  # MuJoCo 3: mj_fullM(model, dst, qM)
        mujoco.mj_fullM(model, m, data.qM)
    else:  # MuJoCo 4: mj_fullM(model, data, dst)
        mujoco.mj_fullM(model, data, m)
    return {"M": m, "Cqd+G": data.qfrc_bias.copy()}


def relative_error(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    return float(np.max(np.abs(got - want)) / (1.0 + np.max(np.abs(want))))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    binary = sys.argv[1]
    print(f"mujoco {mujoco.__version__}, pinocchio {pin.__version__}")
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for flags, m_tol in (([], 1e-13), (["--point-masses"], 1e-11)):
            name = "point masses" if flags else "uniform rods"
            path = Path(tmp) / f"arm{'-point' if flags else ''}.urdf"
            path.write_text(sea_sim(binary, "model", "urdf", *flags))
            print(f"{name} ({path.name}), {len(STATES)} states:")
            worst = {}
            for q, qd in STATES:
                ref = json.loads(
                    sea_sim(binary, "model", "eval", f"--q={q[0]},{q[1]}", f"--qd={qd[0]},{qd[1]}", *flags)
                )
                q, qd = np.array(q), np.array(qd)
                p = pinocchio_terms(path, q, qd)
                mj = mujoco_terms(path, q, qd)
                bias = np.array(ref["C"]) @ qd + np.array(ref["G"])
                for key, got, want, tol in (
                    ("Pinocchio M", p["M"], ref["M"], m_tol),
                    ("Pinocchio C", p["C"], ref["C"], 1e-13),
                    ("Pinocchio G", p["G"], ref["G"], 1e-13),
                    ("Pinocchio tip x, y", p["x"], ref["x"], 1e-13),
                    ("Pinocchio tip z", p["tip_z"], 0.0, 1e-15),
                    ("MuJoCo M", mj["M"], ref["M"], m_tol),
                    ("MuJoCo C q̇ + G", mj["Cqd+G"], bias, 1e-12),
                ):
                    err = relative_error(got, want)
                    worst[key] = (max(err, worst.get(key, (0.0,))[0]), tol)
                    if err > tol:
                        ok = False
                        print(f"  FAILED {key} at q={tuple(q)}, q̇={tuple(qd)}: {err:.1e} > {tol:.0e}")
            for key, (err, tol) in worst.items():
                print(f"  {key:<20} largest relative error {err:.1e} (tolerance {tol:.0e})")
    if not ok:
        sys.exit("the URDF exports disagree with `sea-sim model eval`")
    print("both exports load in MuJoCo and Pinocchio and agree with `sea-sim model eval`")


if __name__ == "__main__":
    main()
