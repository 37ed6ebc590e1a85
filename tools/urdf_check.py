#!/usr/bin/env python3
"""Loads both URDF exports of the paper's arm (`sea-sim model urdf [--point-masses]`) in MuJoCo
and Pinocchio, unchanged, and compares Pinocchio's M, C, G and tip position, and MuJoCo's M and
C q̇ + G, with `sea-sim model eval` at a set of states. Given the folder of the MJCF exports
(`arm.xml`, `arm-point.xml`, written by `sea_dynamics::mjcf::to_mjcf` in the test
`paper_arm_files` of crates/sea-dynamics/tests/mjcf.rs), it also loads those in MuJoCo, with
the gravity, integrator and joints they declare, and compares M (mj_fullM), C q̇ + G
(qfrc_bias) and the tip site's position the same way.

    python tools/urdf_check.py path/to/sea-sim [path/to/mjcf-folder]

Tolerances, on max |a − b| / (1 + max |b|) per quantity: 1e-13 for the uniform rods (the
export's planar inertias are the model's); for the point masses 1e-11 on M, which is larger in
the export by the 1 µm spheres' 2/5 m ρ² (≈ 1e-12 kg m², `sea_dynamics::urdf`), 1e-13 on the
rest; 1e-12 on C q̇ + G from MuJoCo; 1e-15 absolute on the tip's z. The same for the MJCF,
whose inertials are the URDF's. Exits non-zero, naming the quantity, on any disagreement or
refused file.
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
    return {"M": full_inertia(model, data), "Cqd+G": data.qfrc_bias.copy()}


def full_inertia(model, data):
    m = np.zeros((model.nv, model.nv))
    if hasattr(data, "qM"):  # MuJoCo 3: mj_fullM(model, dst, qM)
        mujoco.mj_fullM(model, m, data.qM)
    else:  # MuJoCo 4: mj_fullM(model, data, dst)
        mujoco.mj_fullM(model, data, m)
    return m


def mjcf_model(xml):
    """The MJCF export loaded as it is (gravity, integrator and joints its own), after checking
    that MuJoCo read what `sea_dynamics::mjcf` documents."""
    model = mujoco.MjModel.from_xml_string(xml)

    def require(ok, what):
        if not ok:
            sys.exit(f"MJCF export as MuJoCo read it: {what}")

    require(model.nq == 2 and model.nv == 2 and model.nbody == 3, f"nq, nv, nbody {model.nq, model.nv, model.nbody}")
    require(np.array_equal(model.opt.gravity, GRAVITY), f"gravity {model.opt.gravity}")
    require(model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4, f"integrator {model.opt.integrator}")
    require(model.opt.timestep == 1e-3, f"timestep {model.opt.timestep}")
    require(np.all(model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE), f"joint types {model.jnt_type}")
    require(not np.any(model.jnt_limited), f"joint limits {model.jnt_limited}")
    for field in ("dof_damping", "dof_armature", "dof_frictionloss", "jnt_stiffness"):
        require(not np.any(getattr(model, field)), f"{field} {getattr(model, field)}")
    require(not np.any(model.geom_contype) and not np.any(model.geom_conaffinity), "geoms with contacts")
    return model


def mjcf_terms(model, q, qd):
    data = mujoco.MjData(model)
    data.qpos[:] = q
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    tip = data.site("end_effector").xpos
    return {"M": full_inertia(model, data), "Cqd+G": data.qfrc_bias.copy(), "x": tip[:2].copy(), "tip_z": tip[2]}


def relative_error(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    return float(np.max(np.abs(got - want)) / (1.0 + np.max(np.abs(want))))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    binary = sys.argv[1]
    mjcf_dir = Path(sys.argv[2]) if len(sys.argv) == 3 else None
    print(f"mujoco {mujoco.__version__}, pinocchio {pin.__version__}")
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for flags, m_tol in (([], 1e-13), (["--point-masses"], 1e-11)):
            name = "point masses" if flags else "uniform rods"
            path = Path(tmp) / f"arm{'-point' if flags else ''}.urdf"
            path.write_text(sea_sim(binary, "model", "urdf", *flags))
            mjcf = None
            if mjcf_dir is not None:
                mjcf_path = mjcf_dir / f"arm{'-point' if flags else ''}.xml"
                mjcf = mjcf_model(mjcf_path.read_text())
            print(f"{name} ({path.name}{f', {mjcf_path.name}' if mjcf is not None else ''}), {len(STATES)} states:")
            worst = {}
            for q, qd in STATES:
                ref = json.loads(
                    sea_sim(binary, "model", "eval", f"--q={q[0]},{q[1]}", f"--qd={qd[0]},{qd[1]}", *flags)
                )
                q, qd = np.array(q), np.array(qd)
                p = pinocchio_terms(path, q, qd)
                mj = mujoco_terms(path, q, qd)
                bias = np.array(ref["C"]) @ qd + np.array(ref["G"])
                checks = [
                    ("Pinocchio M", p["M"], ref["M"], m_tol),
                    ("Pinocchio C", p["C"], ref["C"], 1e-13),
                    ("Pinocchio G", p["G"], ref["G"], 1e-13),
                    ("Pinocchio tip x, y", p["x"], ref["x"], 1e-13),
                    ("Pinocchio tip z", p["tip_z"], 0.0, 1e-15),
                    ("MuJoCo M", mj["M"], ref["M"], m_tol),
                    ("MuJoCo C q̇ + G", mj["Cqd+G"], bias, 1e-12),
                ]
                if mjcf is not None:
                    x = mjcf_terms(mjcf, q, qd)
                    checks += [
                        ("MJCF M", x["M"], ref["M"], m_tol),
                        ("MJCF C q̇ + G", x["Cqd+G"], bias, 1e-12),
                        ("MJCF tip x, y", x["x"], ref["x"], 1e-13),
                        ("MJCF tip z", x["tip_z"], 0.0, 1e-15),
                    ]
                for key, got, want, tol in checks:
                    err = relative_error(got, want)
                    worst[key] = (max(err, worst.get(key, (0.0,))[0]), tol)
                    if err > tol:
                        ok = False
                        print(f"  FAILED {key} at q={tuple(q.tolist())}, q̇={tuple(qd.tolist())}: {err:.1e} > {tol:.0e}")
            for key, (err, tol) in worst.items():
                print(f"  {key:<20} largest relative error {err:.1e} (tolerance {tol:.0e})")
    if not ok:
        sys.exit("the exports disagree with `sea-sim model eval`")
    print("both URDF exports load in MuJoCo and Pinocchio and agree with `sea-sim model eval`")
    if mjcf_dir is not None:
        print("both MJCF exports load in MuJoCo and agree with `sea-sim model eval`")


if __name__ == "__main__":
    main()
