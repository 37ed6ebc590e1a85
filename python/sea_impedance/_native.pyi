"""Adaptive NN impedance control for SEA-driven robots (after Yu et al., 2020), from Python.

The Rust controller (`impedance-ctrl`), the two-link arm model (`sea-dynamics`) and the
closed-loop scenarios (`sea-sim`), with NumPy arrays in and out. Every error of the Rust
library is raised as :class:`Error`, with its message.
"""

from collections.abc import Mapping, Sequence
from os import PathLike
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
"""Anything NumPy turns into a float64 array; a float64 array is read without a copy."""
Vector = npt.NDArray[np.float64]
"""A float64 array of shape (2,) (or (9,) for a network input)."""
Matrix = npt.NDArray[np.float64]
"""A float64 array of shape (2, 2) (or the shape the method names)."""
Config = Union[str, Mapping[str, Any], None]
"""A configuration: TOML text, a dict of the same tables, or None for the defaults."""

class Error(ValueError):
    """An error of the Rust library: a bad configuration (TOML, values), a bad shape, input
    the controller rejects (non-finite values, `dt <= 0`) or a failed step; the message is
    the Rust one."""

class Arm:
    """The planar two-link arm in a vertical plane (gravity along -y), SI units: `q1` from
    +x, `q2` relative to link 1, the end effector at the tip of link 2."""

    def __init__(
        self,
        m1: float = 2.0,
        m2: float = 0.85,
        l1: float = 1.40,
        l2: float = 1.24,
        gravity: float = 9.81,
        mass_distribution: str = "uniform-rods",
    ) -> None:
        """An arm with these masses (kg), lengths (m) and gravity (m/s²); the masses as
        `"uniform-rods"` or `"distal-point-masses"`. The defaults are the paper's arm."""
    @staticmethod
    def paper() -> Arm:
        """The paper's arm (Appendix C): m = (2.0, 0.85) kg, l = (1.40, 1.24) m,
        g = 9.81 m/s², uniform rods."""
    def params(self) -> dict[str, Union[float, str]]:
        """The parameters: `m1`, `m2`, `l1`, `l2`, `gravity`, `mass_distribution`."""
    def dynamics(self, q: ArrayLike, qd: ArrayLike) -> tuple[Matrix, Matrix, Vector]:
        """The joint-space terms `(M, C, G)` of `M q̈ + C q̇ + G = τ` at `(q, q̇)`; `C` in
        the Christoffel form (`Ṁ − 2C` skew-symmetric)."""
    def forward(self, q: ArrayLike, *, out: Optional[Vector] = None) -> Vector:
        """The end-effector position `x = f(q)`, written into `out` when given."""
    def jacobian(self, q: ArrayLike) -> Matrix:
        """The Jacobian `J(q)` (`ẋ = J q̇`)."""
    def jacobian_dot(self, q: ArrayLike, qd: ArrayLike) -> Matrix:
        """Its rate `J̇(q, q̇)`."""
    def inverse(self, x: ArrayLike, elbow: str = "positive") -> Vector:
        """The joint angles that put the end effector at `x` on the elbow branch `elbow`
        (`"positive"`: `q2 ∈ [0, π]`, or `"negative"`); :class:`Error` out of reach."""
    def task_space(self, q: ArrayLike, qd: ArrayLike, elbow: str = "positive") -> dict[str, npt.NDArray[np.float64]]:
        """The task-space view at the joint state `(q, q̇)`: `x`, `xd` (`J q̇`), `J`,
        `jdot_qd` (`J̇ q̇`), and the task-space `Mx`, `Cx`, `Gx`; :class:`Error` near a
        singularity."""
    def urdf(self, robot_name: str = "planar_two_link") -> str:
        """The arm as a URDF document (load it with gravity (0, -g, 0)); the frame of the
        end effector is `end_effector`."""

class Controller:
    """An impedance controller on the two-link arm, built from the TOML of the Rust
    `ControllerSpec` (`compensation`, `[controller]`, `[nn]`), stepped on joint-space
    states. `step` reads float64 arrays in place (any strides) into stack vectors and, with
    `out=`, makes no Rust allocation and no new array; other array-likes (lists, other
    dtypes) are converted by NumPy first, which allocates."""

    def __init__(
        self,
        spec: Config = None,
        *,
        plant: str = "task-sea",
        arm: Optional[Arm] = None,
        elbow: str = "positive",
    ) -> None:
        """The controller of `spec` (TOML text, a dict of the same tables, or None for the
        default: the NN law, consistent form, with the settings validated on the paper's
        SEA) driving `arm` (the paper's by default) as `plant`: `"task-sea"` (the paper's
        task-level SEA), `"rigid"` or `"joint-sea"` (one SEA per joint). `elbow` is the
        branch the task-space model and a joint-space network invert the kinematics on."""
    def step(
        self,
        state: ArrayLike,
        force: ArrayLike,
        reference: ArrayLike,
        dt: float,
        *,
        out: Optional[Vector] = None,
    ) -> Vector:
        """One control step: the joint-space `state` (shape (4, 2): rows `q`, `q̇`, `ϑ`,
        `ϑ̇`; (2, 2) for a rigid plant), the end-effector `force` (2,), the `reference`
        (3, 2): rows `x_d`, `ẋ_d`, `ẍ_d`) and the sample time `dt` → the command (2,),
        written into `out` (a writeable float64 array of shape (2,), checked before the
        step; :class:`Error` if it is read-only) when given. On error the controller is
        unchanged."""
    def initial_actuator_position(
        self, state: ArrayLike, force: ArrayLike, reference: ArrayLike, dt: float
    ) -> Optional[Vector]:
        """Where an SEA's actuators should start so that the actuator error is zero at the
        first step; None for a rigid law. The arguments as for `step` (the state's `ϑ`,
        `ϑ̇` are not read). Changes nothing."""
    def diagnostics(self) -> dict[str, Any]:
        """The signals of the last successful step: `e`, `e_dot`, `z`,
        `impedance_residual`, `eta`, `theta_d`, `theta_d_raw`, `theta_tilde`,
        `command_unsaturated` (arrays (2,)), `lyapunov` (float or None), `saturated`,
        `slew_limited` (bool), `weight_norms` (`[M, C, G]` of the network, or None)."""
    def time_step(
        self, state: ArrayLike, force: ArrayLike, reference: ArrayLike, dt: float, repeat: int
    ) -> float:
        """Runs `step` `repeat` times in Rust on the same arguments (the state moves on as in
        real steps) and returns the mean time of one Rust step, in seconds."""

class Network:
    """The controller's adaptive RBF network alone, on two link coordinates: input
    `Z = [q, q̇, A, Ȧ, 1]` scaled into the centre box, the weights of `M̂`, `Ĉ`, `Ĝ`
    stacked in 10 rows, zero at the start."""

    def __init__(self, nn: Config = None) -> None:
        """The network of the `[nn]` table `nn` (TOML text, a dict, or None for the
        default: 2 levels on [-1, 1], width 2.4, Γ = 100, σ = 0.02)."""
    def estimate(self, input: ArrayLike, *, out: Optional[Vector] = None) -> Vector:
        """`h = M̂ Ȧ + Ĉ A + Ĝ` at `input` (shape (4, 2): rows `q`, `q̇`, `A`, `Ȧ`); the
        point the next `adapt` adapts at."""
    def adapt(self, signal: ArrayLike, dt: float) -> None:
        """One step of `ẇ = −Γ(φ s + σ w)` over `dt` with the driving signal `signal` (2,)
        at the point of the last `estimate` (the `Ĉ` rows with the `A` of the estimate
        before, as in the controller)."""
    def network_input(self, input: ArrayLike) -> Vector:
        """The scaled network input `Z` (9,) of `input`."""
    @property
    def weights(self) -> Matrix:
        """The weights (10, nodes): rows of `M̂` (entry (i, j) at row 2 i + j), `Ĉ`, `Ĝ`."""
    @property
    def centres(self) -> Matrix:
        """The centres (nodes, 9)."""
    @property
    def width(self) -> float:
        """The Gaussian width `b` of `φ_k = exp(−‖Z − c_k‖² / b²)`."""
    @property
    def gamma(self) -> float:
        """The adaptation gain Γ."""
    @property
    def sigma(self) -> float:
        """The σ-modification σ."""
    @property
    def exact_decay(self) -> bool:
        """Whether the σ term is integrated exactly (else by forward Euler)."""

class Scenario:
    """A closed-loop scenario of `sea-sim`: arm, wall, trajectory, the controller of every
    variant and the rig."""

    @staticmethod
    def paper() -> Scenario:
        """The embedded paper scenario (`crates/sea-sim/scenarios/paper.toml`)."""
    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> Scenario:
        """The scenario in the TOML document `text`; `origin` names it in errors."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scenario:
        """The scenario in the TOML file at `path`."""
    @staticmethod
    def variants() -> list[str]:
        """The names of all variants, in run order."""
    @property
    def name(self) -> str:
        """The scenario's name."""
    @property
    def duration(self) -> float:
        """The simulated duration (s)."""
    def set_duration(self, seconds: float) -> None:
        """Sets the simulated duration (s), as `sea-sim run --duration`."""
    def set_sensors(self, preset: str) -> None:
        """Puts the scenario on the rig `preset` (`"exact"`, `"lab"`, `"harsh"`), as
        `sea-sim run --sensors`."""
    def run(self, variants: Optional[Sequence[str]] = None) -> dict[str, Any]:
        """Runs the variants named (all by default) in parallel, as `sea-sim run`:
        `{"summary": dict, "traces": {variant: {column: array}}}`, the summary as in
        `summary.json` (the provenance's command line is `sys.argv`), the trace columns
        named as in the CSV files (`t`, `x`, `y`, `x_d`, …, `w_G`; NaN for an empty
        cell)."""

class SweepPlan:
    """A checked `sea-sim` sweep (its spec as `sea-sim sweep --print-spec` writes it): `len()`
    runs numbered in the order of the CSV, each run's record computed from its index alone,
    the same on any thread or machine."""

    @staticmethod
    def from_toml(text: str, origin: str = "<sweep spec>") -> "SweepPlan":
        """The plan of the sweep spec in the TOML document `text`; `origin` names it in
        errors. An unknown key, variant, parameter or scenario, a parameter twice or without
        values, or more runs than `max_runs` raise :class:`Error`."""
    def __len__(self) -> int:
        """The number of runs."""
    def len(self) -> int:
        """The number of runs (as `len(plan)`)."""
    @property
    def header(self) -> list[str]:
        """The CSV header."""
    @property
    def spec_hash(self) -> str:
        """The spec's hash (64-bit FNV-1a of its canonical TOML, hex), the `spec_hash` cell
        of every row."""
    def run(self, index: int) -> list[str]:
        """Runs `index` (the GIL released meanwhile) and returns its CSV record, in the order
        of `header`; an index beyond the sweep raises :class:`Error`."""
    def csv(self, records: Sequence[Sequence[str]]) -> str:
        """The CSV text of the header and `records`, in the order given, exactly as
        `sea-sim sweep` writes them."""

def _rust_allocations() -> int:
    """The number of Rust heap allocations the extension has made since it was loaded. Only
    in a build with the cargo feature `count-allocations` (a counting global allocator, for
    python/tests/test_allocations.py; CI builds with it); absent otherwise."""
