#!/usr/bin/env python3
"""The cost of one NN control step, in one run: (a) the Rust `ImpedanceController::step` of
the NN law alone (`Controller.time_step`, timed in Rust), (b) `Controller.step` called from
Python (with `out=`, and without), hence the call overhead, and (c) the same network step
written in NumPy (the 9-D Gaussian RBF basis over the 256 centres, the prediction
`h = M̂ Ȧ + Ĉ A + Ĝ` and the σ-modified weight update), checked against the Rust network
(`Network`) to 1e-12 first. Prints the host with every figure.

    python python/bench/bench_step.py [--quick]

Every figure is thread CPU time (`time.thread_time`, which a loaded machine's other processes
do not add to), the best of several runs. Exits non-zero if the NumPy step disagrees with
Rust.
"""

import argparse
import platform
import sys
import time
import timeit

import numpy as np

import sea_impedance as si

DT = 1e-3


def host():
    """CPU model and vector extensions, from /proc/cpuinfo."""
    model, flags = platform.processor() or "unknown CPU", set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key.strip() == "model name":
                    model = value.strip()
                elif key.strip() == "flags":
                    flags = set(value.split())
                    break
    except OSError:
        pass
    isa = ", ".join(f for f in ("avx2", "fma", "avx512f") if f in flags) or "no AVX2"
    return f"{model} ({isa}); Python {platform.python_version()}, NumPy {np.__version__}"


class NumpyNetwork:
    """The controller's network step in NumPy: `estimate` then `adapt`, as
    `impedance_ctrl::NnCompensation` (the `Ĉ` rows adapt with the `A` of the step before)."""

    def __init__(self, centres, width, gamma, sigma, scale=(1.0, 1.0, 1.0, 5.0)):
        self.centres = centres
        self.inv_b2 = 1.0 / width**2
        self.gamma, self.sigma = gamma, sigma
        self.scale = np.repeat(np.asarray(scale), 2)  # s_q, s_v, s_A, s_Ȧ for the 8 signals
        self.weights = np.zeros((10, len(centres)))
        self.previous_a = None

    def network_input(self, signals):
        """`Z = [q/s_q, q̇/s_v, A/s_A, Ȧ/s_Ȧ, 1]` of `signals` (rows `q, q̇, A, Ȧ`)."""
        return np.append(signals.ravel() / self.scale, 1.0)

    def estimate(self, signals):
        z = self.network_input(signals)
        d = self.centres - z
        self.phi = np.exp(-np.einsum("ij,ij->i", d, d) * self.inv_b2)
        y = self.weights @ self.phi
        self.a, self.a_dot = signals[2], signals[3]
        return y[0:4].reshape(2, 2) @ self.a_dot + y[4:8].reshape(2, 2) @ self.a + y[8:10]

    def adapt(self, s, dt):
        a = self.a if self.previous_a is None else self.previous_a
        rows = np.concatenate([np.outer(s, self.a_dot).ravel(), np.outer(s, a).ravel(), s])
        self.weights *= 1.0 - self.gamma * self.sigma * dt
        self.weights -= (self.gamma * dt) * np.outer(rows, self.phi)
        self.previous_a = self.a


def check_numpy_against_rust(steps=300):
    """Runs the NumPy and the Rust network side by side on a varying input; returns the
    largest relative differences of `h` and of the weights."""
    rust = si.Network()
    ours = NumpyNetwork(rust.centres, rust.width, rust.gamma, rust.sigma)
    assert not rust.exact_decay
    rng = np.random.default_rng(1)
    worst_h = worst_w = 0.0
    for k in range(steps):
        t = k * DT
        signals = np.array([[np.cos(t), np.sin(0.2 * t)], [-np.sin(t), 0.2 * np.cos(t)], [0.3, -0.2], [1.0, 2.0]])
        signals += 0.1 * rng.standard_normal((4, 2))
        assert np.allclose(ours.network_input(signals), rust.network_input(signals), rtol=1e-15, atol=0)
        h_rust, h_ours = rust.estimate(signals), ours.estimate(signals)
        s = rng.standard_normal(2)
        rust.adapt(s, DT)
        ours.adapt(s, DT)
        worst_h = max(worst_h, np.max(np.abs(h_ours - h_rust)) / (1.0 + np.max(np.abs(h_rust))))
        w = rust.weights
        worst_w = max(worst_w, np.max(np.abs(ours.weights - w)) / (1.0 + np.max(np.abs(w))))
    return worst_h, worst_w


def best(fn, number, repeat):
    """The best per-call thread CPU time (s) of `repeat` runs of `number` calls."""
    return min(timeit.Timer(fn, timer=time.thread_time).repeat(number=number, repeat=repeat)) / number


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls per figure")
    args = parser.parse_args()
    number, repeat = (2_000, 3) if args.quick else (20_000, 7)

    print(f"host: {host()}")
    worst_h, worst_w = check_numpy_against_rust()
    print(f"NumPy network step vs Rust over 300 steps: largest relative difference {worst_h:.1e} (h), {worst_w:.1e} (weights)")
    if not (worst_h <= 1e-12 and worst_w <= 1e-12):
        sys.exit("the NumPy network step disagrees with the Rust one beyond 1e-12")

    # The NN law (the default spec) on the paper's plant at rest at x = (0.85, 0.1) m.
    controller = si.Controller()
    arm = si.Arm.paper()
    q = arm.inverse([0.85, 0.1])
    x = arm.forward(q)
    state = np.array([q, [0.0, 0.0], x, [0.0, 0.0]])
    force, reference = np.zeros(2), np.array([x, [0.1, 0.2], [0.0, 0.0]])
    state[2] = controller.initial_actuator_position(state, force, reference, DT)
    out = np.empty(2)

    # The Rust loop runs on this thread: its CPU time per step is the law's own cost.
    rust = best(lambda: controller.time_step(state, force, reference, DT, number), 1, repeat) / number
    python_out = best(lambda: controller.step(state, force, reference, DT, out=out), number, repeat)
    python_new = best(lambda: controller.step(state, force, reference, DT), number, repeat)
    net = NumpyNetwork(si.Network().centres, 2.4, 100.0, 0.02)
    signals, s = np.array([q, [0.0, 0.0], [0.1, 0.2], [0.0, 0.0]]), np.array([1e-3, 2e-3])

    def numpy_step():
        net.estimate(signals)
        net.adapt(s, DT)

    numpy_nn = best(numpy_step, max(number // 10, 200), repeat)

    us = 1e6
    print(f"(a) Rust ImpedanceController::step, NN law:         {rust * us:7.2f} µs")
    print(f"(b) Controller.step from Python, out=:              {python_out * us:7.2f} µs"
          f"  (overhead {(python_out - rust) * us:.2f} µs)")
    print(f"    Controller.step from Python, new array:         {python_new * us:7.2f} µs"
          f"  (overhead {(python_new - rust) * us:.2f} µs)")
    print(f"(c) NumPy network step alone (estimate + adapt):    {numpy_nn * us:7.2f} µs"
          f"  ({numpy_nn / python_out:.1f}x Controller.step with out=)")
    verdict = {True: "met", False: "NOT met"}
    print(f"target: overhead <= 2 µs per call: {verdict[python_out - rust <= 2e-6]}; "
          f"Controller.step >= 10x faster than NumPy: {verdict[numpy_nn >= 10 * python_out]}")


if __name__ == "__main__":
    main()
