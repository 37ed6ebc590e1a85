"""Errors of the Rust library arrive as `sea_impedance.Error` (a ValueError) with its message,
and a failed step leaves the controller as it was."""

import numpy as np
import pytest

import sea_impedance as si
from test_bits import SPEC

DT = 1e-3


def at_rest(controller):
    """A state at rest at x = (0.85, 0.1) m with the actuators where the law starts them, no
    force, and a reference there."""
    arm = si.Arm.paper()
    q = arm.inverse([0.85, 0.1])
    x = arm.forward(q)
    reference = np.array([x, [0.1, 0.2], [0.0, 0.0]])
    state = np.array([q, [0.0, 0.0], x, [0.0, 0.0]])
    state[2] = controller.initial_actuator_position(state, np.zeros(2), reference, DT)
    return state, np.zeros(2), reference


def test_error_is_a_value_error():
    assert issubclass(si.Error, ValueError)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("compensation = 'bogus'", "unknown variant `bogus`, expected `model` or `network`"),
        ("[controller]\nlaw = 'consistent-sea'\nbogus = 1", "unknown field `bogus`"),
        ("[nn]\nlevels = 2\nbound = 1.0\nwidth = -1.0\ngamma = 100.0\nsigma = 0.02\n"
         "scale = { position_offset = [0.0, 0.0], position = 1.0, velocity = 1.0, "
         "reference_velocity = 1.0, reference_acceleration = 5.0 }", "invalid config `nn.width`"),
        ("compensation = ", "TOML parse error"),
        ({"compensation": "network", "nn": {"levels": 0}}, "missing field"),
        (42, "a configuration is a TOML string, a dict or None, not int"),
    ],
)
def test_bad_configuration(spec, message):
    with pytest.raises(si.Error, match=message):
        si.Controller(spec)


def test_validation_names_the_field():
    spec = SPEC.replace("k1 = 30.0", "k1 = -30.0")
    assert spec != SPEC
    with pytest.raises(si.Error, match="invalid config `gains.k1`"):
        si.Controller(spec)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda s, f, r: (s[:2], f, r), r"`state` must have shape \[4, 2\], got \[2, 2\]"),
        (lambda s, f, r: (s, f[:1], r), r"`force` must have shape \[2\], got \[1\]"),
        (lambda s, f, r: (s, f, r.T), r"`reference` must have shape \[3, 2\], got \[2, 3\]"),
        (lambda s, f, r: (s, np.array([np.nan, 0.0]), r), "non-finite or invalid input `measurement.force`"),
        (lambda s, f, r: (np.where(np.arange(8).reshape(4, 2) == 7, np.inf, s), f, r), "non-finite or invalid input"),
        (lambda s, f, r: (s, f, np.full((3, 2), np.nan)), "non-finite or invalid input `reference"),
    ],
)
def test_bad_step_input_changes_nothing(change, message):
    controller = si.Controller()
    state, force, reference = at_rest(controller)
    twin = si.Controller()
    twin.step(state, force, reference, DT)
    controller.step(state, force, reference, DT)
    with pytest.raises(si.Error, match=message):
        controller.step(*change(state, force, reference), DT)
    # The failed step changed nothing: both controllers give the same next command.
    assert np.array_equal(controller.step(state, force, reference, DT), twin.step(state, force, reference, DT))


def test_bad_sample_time():
    controller = si.Controller()
    state, force, reference = at_rest(controller)
    for dt in (0.0, -1e-3, float("nan")):
        with pytest.raises(si.Error, match="non-finite or invalid input `dt`"):
            controller.step(state, force, reference, dt)


def test_out_array():
    controller = si.Controller()
    state, force, reference = at_rest(controller)
    out = np.empty(2)
    assert controller.step(state, force, reference, DT, out=out) is out
    with pytest.raises(si.Error, match=r"`out` must have shape \(2,\)"):
        controller.step(state, force, reference, DT, out=np.empty(3))
    with pytest.raises(TypeError):
        controller.step(state, force, reference, DT, out=np.empty(2, dtype=np.float32))


def test_model_errors():
    arm = si.Arm.paper()
    with pytest.raises(si.Error, match="out of reach|unreachable|reach"):
        arm.inverse([10.0, 0.0])
    with pytest.raises(si.Error, match="[Ss]ingular"):
        arm.task_space([0.3, 0.0], [0.0, 0.0])
    with pytest.raises(si.Error, match="m1"):
        si.Arm(m1=-1.0)
    with pytest.raises(si.Error, match="elbow `up`"):
        arm.inverse([0.85, 0.1], elbow="up")


def test_scenario_errors():
    with pytest.raises(si.Error, match="unknown variant `nn-bogus`; valid variants: model-consistent-sea"):
        si.Scenario.paper().run(["nn-bogus"])
    with pytest.raises(si.Error, match="--duration"):
        si.Scenario.paper().set_duration(-1.0)
    with pytest.raises(si.Error, match="unknown preset; valid presets: exact, lab, harsh"):
        si.Scenario.paper().set_sensors("moon")
    with pytest.raises(si.Error, match="<mine>"):
        si.Scenario.from_toml("name = 1", origin="<mine>")
