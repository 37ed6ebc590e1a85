"""The bindings give the Rust programs' numbers bit for bit: a scenario run against
`sea-sim run`'s trace files and summary, and the controller stepped on a recorded sequence
against `sea-impedance-replay` (python/replay: impedance-ctrl alone)."""

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import sea_impedance as si

# Short runs: the SEA and rigid plants, both laws, and one SEA per joint.
VARIANTS = ["model-consistent-sea", "nn-consistent-sea", "nn-literal-rigid", "nn-consistent-joint-sea"]
DURATION = 0.5


def read_trace(path):
    """A `sea-sim` trace CSV as columns of floats (NaN for an empty cell)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) if r[i] else math.nan for r in body]) for i, name in enumerate(header)}


def same_bits(a, b):
    """Equal as float64 bit patterns (so NaN equals NaN, and 0.0 differs from -0.0)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def deterministic(summary):
    """The summary without what differs between two runs: wall times and the command line."""
    summary = json.loads(json.dumps(summary))
    summary["provenance"].pop("command_line")
    for v in summary["variants"]:
        v.pop("wall_time_s")
    return summary


def test_scenario_matches_sea_sim_run(rust_programs, tmp_path):
    out = tmp_path / "run"
    cmd = [str(rust_programs["sea-sim"]), "run", "--out", str(out), "--duration", str(DURATION)]
    for v in VARIANTS:
        cmd += ["--variant", v]
    subprocess.run(cmd, check=True, capture_output=True)

    scenario = si.Scenario.paper()
    scenario.set_duration(DURATION)
    result = scenario.run(VARIANTS)

    assert sorted(result["traces"]) == sorted(VARIANTS)
    for v in VARIANTS:
        want = read_trace(out / f"{v}.csv")
        got = result["traces"][v]
        assert list(got) == list(want), v
        assert len(want["t"]) > 10, v
        for column in want:
            assert same_bits(got[column], want[column]), f"{v}: column {column}"
    want = json.loads((out / "summary.json").read_text())
    assert deterministic(result["summary"]) == deterministic(want)


SPEC = """
compensation = "network"

[controller]
law = "consistent-sea"
force_rate_time_constant = 0.2
start_blend = 1.5
expected_wall_stiffness = 500.0
impedance = { stiffness = 20.0, damping = 4.0 }
gains = { k1 = 30.0, k2 = 40.0, beta = 10.0, p = 10.0 }
actuator = { inertia = 1.0, stiffness = 60.0 }
command_filter = { omega = 500.0, zeta = 1.0 }

[nn]
levels = 2
bound = 1.0
width = 2.2
gamma = 100.0
sigma = 0.02
scale = { position_offset = [0.0, 0.0], position = 1.0, velocity = 1.0, reference_velocity = 1.0, reference_acceleration = 5.0 }
"""
DT = 1e-3


def recorded_sequence(steps=2000):
    """A joint-space sample sequence of the paper's arm along the paper's path with a lag,
    the actuators off the link by a few millimetres, against a 500 N/m wall at y = 0.4 m:
    rows of `q, q̇, ϑ, ϑ̇, force, x_d, ẋ_d, ẍ_d` (two numbers each)."""
    arm = si.Arm.paper()
    rows = []
    for k in range(steps):
        t = k * DT
        x_d = np.array([0.1 * np.sin(t) + np.cos(t), np.sin(0.2 * t)])
        v_d = np.array([0.1 * np.cos(t) - np.sin(t), 0.2 * np.cos(0.2 * t)])
        a_d = np.array([-0.1 * np.sin(t) - np.cos(t), -0.04 * np.sin(0.2 * t)])
        lag = 0.3
        x = np.array([0.1 * np.sin(t - lag) + np.cos(t - lag), np.sin(0.2 * (t - lag)) + 0.42])
        xd = np.array([0.1 * np.cos(t - lag) - np.sin(t - lag), 0.2 * np.cos(0.2 * (t - lag))])
        q = arm.inverse(x)
        qd = np.linalg.solve(arm.jacobian(q), xd)
        theta = x + 0.005 * np.array([np.sin(3 * t), np.cos(2 * t)])
        theta_dot = xd + 0.005 * np.array([3 * np.cos(3 * t), -2 * np.sin(2 * t)])
        force = np.array([0.0, 500.0 * max(x[1] - 0.4, 0.0)])
        rows.append(np.concatenate([q, qd, theta, theta_dot, force, x_d, v_d, a_d]))
    return np.array(rows)


def test_controller_matches_rust_replay(rust_programs, tmp_path):
    samples = recorded_sequence()
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    text = "".join(",".join(repr(float(v)) for v in row) + "\n" for row in samples)
    run = subprocess.run(
        [str(rust_programs["replay"]), str(spec), repr(DT)], input=text, capture_output=True, text=True, check=True
    )
    want = np.array([[float(v) for v in line.split(",")] for line in run.stdout.splitlines()])

    controller = si.Controller(SPEC)
    got = np.empty_like(want)
    for k, row in enumerate(samples):
        controller.step(row[:8].reshape(4, 2), row[8:10], row[10:].reshape(3, 2), DT, out=got[k])
    assert want.shape == (len(samples), 2)
    assert np.abs(want).max() > 1.0  # the law is doing something
    assert same_bits(got, want)
