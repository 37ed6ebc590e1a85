"""The arm model against Pinocchio: the URDF that `Arm.urdf` exports (the export
`tools/urdf_check.py` checks against `sea-sim model eval`) loaded unchanged, then M, C q̇ + G
and the tip position compared at random states."""

import numpy as np
import pinocchio as pin
import pytest

import sea_impedance as si

GRAVITY = np.array([0.0, -9.81, 0.0])


def relative_error(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    return float(np.max(np.abs(got - want)) / (1.0 + np.max(np.abs(want))))


# Tolerances as in tools/urdf_check.py: the point-mass export's 1 µm spheres add
# about 1e-12 kg m² to M.
@pytest.mark.parametrize(("mass_distribution", "m_tol"), [("uniform-rods", 1e-13), ("distal-point-masses", 1e-11)])
def test_model_matches_pinocchio(tmp_path, mass_distribution, m_tol):
    arm = si.Arm(mass_distribution=mass_distribution)
    path = tmp_path / "arm.urdf"
    path.write_text(arm.urdf())
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = GRAVITY
    data = model.createData()
    frame = model.getFrameId("end_effector")
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, qd = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-3.0, 3.0, 2)
        # Continuous joints take (cos θ, sin θ) as their configuration.
        q_pin = np.array([np.cos(q[0]), np.sin(q[0]), np.cos(q[1]), np.sin(q[1])])
        m_pin = pin.crba(model, data, q_pin)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        bias_pin = pin.nonLinearEffects(model, data, q_pin, qd)
        pin.framesForwardKinematics(model, data, q_pin)
        tip = data.oMf[frame].translation

        m, c, g = arm.dynamics(q, qd)
        assert relative_error(m, m_pin) <= m_tol, (q, qd)
        assert relative_error(c @ qd + g, bias_pin) <= 1e-12, (q, qd)
        assert relative_error(arm.forward(q), tip[:2]) <= 1e-13, (q, qd)
        assert abs(tip[2]) <= 1e-15


def test_task_space_is_the_joint_space_seen_through_the_jacobian():
    arm = si.Arm.paper()
    q, qd = np.array([0.3, 1.1]), np.array([-0.5, 2.0])
    m, c, g = arm.dynamics(q, qd)
    s = arm.task_space(q, qd)
    j = arm.jacobian(q)
    np.testing.assert_allclose(s["J"], j, rtol=0, atol=0)
    np.testing.assert_allclose(s["xd"], j @ qd, rtol=1e-15)
    np.testing.assert_allclose(s["jdot_qd"], arm.jacobian_dot(q, qd) @ qd, rtol=1e-14)
    # τ = Jᵀ F: M = Jᵀ Mx J, G = Jᵀ Gx.
    np.testing.assert_allclose(j.T @ s["Mx"] @ j, m, rtol=1e-12)
    np.testing.assert_allclose(j.T @ s["Gx"], g, rtol=1e-12)
    np.testing.assert_allclose(arm.forward(arm.inverse(arm.forward(q))), arm.forward(q), rtol=1e-14)
