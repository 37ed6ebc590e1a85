"""`Controller.step` on float64 arrays with `out=` makes no Rust heap allocation, for every
plant kind and both compensations, counted by the extension's counting global allocator
(`_rust_allocations()`, in a build with the cargo feature `count-allocations`, as CI builds
it). Without the feature the count test skips, unless `SEA_IMPEDANCE_REQUIRE_ALLOCATION_COUNT=1`
(CI's setting), when it fails. Also: the in-place read of non-contiguous, reversed and
unaligned float64 views, and a read-only `out`."""

import os

import numpy as np
import pytest

import sea_impedance as si
from sea_impedance import _native
from test_bits import SPEC

DT = 1e-3
STEPS = 1000

RIGID_SPEC = """
compensation = "network"

[controller]
law = "consistent-rigid"
force_rate_time_constant = 0.2
impedance = { stiffness = 20.0, damping = 4.0 }
gains = { k1 = 30.0 }
"""

# (plant, spec): the NN law on each plant kind, and the model compensation.
CONTROLLERS = {
    "task-sea-network": ("task-sea", SPEC),
    "rigid-network": ("rigid", RIGID_SPEC),
    "joint-sea-network": ("joint-sea", SPEC),
    "task-sea-model": ("task-sea", SPEC.replace('compensation = "network"', 'compensation = "model"')),
    "rigid-model": ("rigid", RIGID_SPEC.replace('compensation = "network"', 'compensation = "model"')),
}


def rust_allocations():
    """The counter of the counting allocator, or a skip (a failure when CI requires it)."""
    count = getattr(_native, "_rust_allocations", None)
    if count is None:
        message = "the extension was built without the `count-allocations` feature"
        if os.environ.get("SEA_IMPEDANCE_REQUIRE_ALLOCATION_COUNT") == "1":
            pytest.fail(f"{message}, and SEA_IMPEDANCE_REQUIRE_ALLOCATION_COUNT=1")
        pytest.skip(message)
    return count


def arguments(plant):
    """A state near x = (0.85, 0.1) m moving slowly (the actuators a few millimetres off where
    the law starts them), a small force, and a reference moving along a line."""
    arm = si.Arm.paper()
    q = arm.inverse([0.85, 0.1])
    qd = np.array([0.05, -0.03])
    x = arm.forward(q)
    reference = np.array([x + [0.01, 0.0], [0.1, 0.2], [0.0, 0.1]])
    force = np.array([0.5, -1.0])
    if plant == "rigid":
        return np.array([q, qd]), force, reference
    theta = q if plant == "joint-sea" else x
    return np.array([q, qd, theta + 0.003, qd]), force, reference


@pytest.mark.parametrize("name", CONTROLLERS)
def test_step_allocates_nothing_in_rust(name):
    count = rust_allocations()
    plant, spec = CONTROLLERS[name]
    controller = si.Controller(spec, plant=plant)
    state, force, reference = arguments(plant)
    out = np.empty(2)
    for _ in range(10):  # warm up: anything allocated once (the first call's caches)
        controller.step(state, force, reference, DT, out=out)
    before = count()
    for _ in range(STEPS):
        controller.step(state, force, reference, DT, out=out)
    allocations = count() - before
    assert np.all(np.isfinite(out)) and np.any(out != 0.0)
    assert allocations == 0, f"{name}: {allocations} Rust allocations in {STEPS} steps"


def test_the_count_sees_allocations():
    """The counter counts: a list argument (converted by NumPy, then borrowed by rust-numpy)
    and a new result array allocate."""
    count = rust_allocations()
    controller = si.Controller()
    state, force, reference = arguments("task-sea")
    controller.step(state, force, reference, DT)
    before = count()
    for _ in range(100):
        controller.step(state.tolist(), force.tolist(), reference.tolist(), DT)
    assert count() - before >= 100


def test_views_read_in_place():
    """Transposed, strided, reversed and unaligned float64 views are read as their values."""
    state, force, reference = arguments("task-sea")
    want = si.Controller().step(state, force, reference, DT)

    # Transposed (Fortran order), every other row of a larger array, reversed twice.
    state_t = np.asfortranarray(state)
    strided = np.zeros((8, 4))
    strided[::2, 1::2] = state
    reversed_force = force[::-1].copy()[::-1]
    assert not strided[::2, 1::2].flags.c_contiguous and reversed_force.strides[0] < 0
    got = si.Controller().step(state_t, reversed_force, reference.T.copy().T, DT)
    assert np.array_equal(got, want)
    got = si.Controller().step(strided[::2, 1::2], force, reference, DT)
    assert np.array_equal(got, want)

    # Unaligned: the float64s one byte into a buffer; and a field of a packed record, whose
    # stride (9 bytes) is no multiple of 8.
    raw = np.zeros(8 * 8 + 1, dtype=np.uint8)
    unaligned = raw[1:].view(np.float64).reshape(4, 2)
    unaligned[...] = state
    assert not unaligned.flags.aligned
    records = np.zeros(2, dtype=[("pad", "u1"), ("f", "<f8")])
    records["f"] = force
    assert records["f"].strides == (9,)
    got = si.Controller().step(unaligned, records["f"], reference, DT)
    assert np.array_equal(got, want)

    # A strided, unaligned `out`, and an `out` that is the `force` argument itself.
    out_raw = np.zeros(3 * 8 + 1, dtype=np.uint8)
    out = out_raw[1:].view(np.float64)[::-2]
    assert out.shape == (2,) and out.strides == (-16,) and not out.flags.aligned
    assert si.Controller().step(state, force, reference, DT, out=out) is out
    assert np.array_equal(out, want)
    force_out = force.copy()
    si.Controller().step(state, force_out, reference, DT, out=force_out)
    assert np.array_equal(force_out, want)


def test_read_only_out():
    """A read-only `out` (or a read-only broadcast view) is refused before the step: the array
    and the controller are unchanged."""
    controller, twin = si.Controller(), si.Controller()
    state, force, reference = arguments("task-sea")
    out = np.zeros(2)
    out.flags.writeable = False
    for bad in (out, np.broadcast_to(np.zeros(1), (2,))):
        with pytest.raises(si.Error, match=r"`out` is not writeable"):
            controller.step(state, force, reference, DT, out=bad)
    assert np.array_equal(out, np.zeros(2))
    assert np.array_equal(controller.step(state, force, reference, DT), twin.step(state, force, reference, DT))
