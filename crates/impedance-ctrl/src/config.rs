//! The controller table of a scenario (one table that every variant shares, each setting its
//! `form` and `actuator`) and the settings it is made of.

use nalgebra::SMatrix;
use sea_dynamics::math::tanh;

use crate::ControlError;
use crate::contact_onset::ContactOnset;
use crate::law::{
    ConsistentRigidConfig, ConsistentSeaConfig, ConsistentSeaGains, Law, LawConfig,
    LiteralRigidConfig, LiteralSeaConfig, LiteralSeaGains, RigidGains, SeaConfig,
};
use crate::matrix_spec::{MatrixSpec, non_negative, positive};

/// Which reading of the paper's laws to implement ([`docs/math.md`](crate::math) §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Form {
    /// The consistent backstepping law: `ϑ_d = q + K_p⁻¹(h + τ_f − K_1 z)`,
    /// `τ = K_p(ϑ − q) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃`; NN updates driven by `z`.
    Consistent,
    /// The paper as printed: A9 (with its integral) and A15; NN updates driven by `η`.
    Literal,
}

/// The coefficient of `z` in A15 (literal form only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ZTerm {
    /// `− z`, as A15 is printed.
    #[default]
    Printed,
    /// `− K_1 z`, as substituting A9 into A13–A14 gives.
    Derived,
}

/// The target impedance `D_d ė + K_d e = −τ_f`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ImpedanceConfig {
    /// Desired stiffness `K_d` (N/m); the paper: 20.
    pub stiffness: MatrixSpec,
    /// Desired damping `D_d` (N s/m); not given by the paper.
    pub damping: MatrixSpec,
}

/// Feedback gains.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct GainsConfig {
    /// Link gain `K_1`; the paper: 30.
    pub k1: MatrixSpec,
    /// Actuator gain `K_2` (SEA only); the paper: 40.
    pub k2: MatrixSpec,
    /// Actuator error gain `β_ϑ` (scalar, > 0).
    pub beta: f64,
    /// Coupling gain `P` of the consistent law (SPD); `β_ϑ P > ½ K_p K_1⁻¹ K_p` is required
    /// (for SEAs in joint coordinates, see [`ControllerConfig::coupling_gain_bound`]).
    pub p: MatrixSpec,
}

/// What drives the link.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum ActuatorConfig {
    /// A series elastic actuator `M_p ϑ̈ + K_p(ϑ − q) = τ`.
    Sea {
        /// Actuator inertia `M_p`; the paper: 1.
        inertia: MatrixSpec,
        /// Spring stiffness `K_p`; the paper: 60.
        stiffness: MatrixSpec,
    },
    /// A rigid actuator: the command acts on the link directly.
    Rigid,
}

/// The second-order command filter on `ϑ_d`: linear (`ω_n`, `ζ`), or, with an acceleration
/// limit, the time-optimal tracker that is critically damped at `ω_n` near its target
/// ([`crate::CommandFilter::with_acceleration_limit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct FilterConfig {
    /// Natural frequency `ω_n` (rad/s).
    pub omega: f64,
    /// Damping ratio `ζ` of the linear filter; must be 1 with an acceleration limit.
    pub zeta: f64,
    /// Limit on each entry of `ϑ̈_d` (none by default): bounds the effort `M_p ϑ̈_d` and makes
    /// the filter the time-optimal tracker.
    #[cfg_attr(feature = "serde", serde(default))]
    pub acceleration_limit: Option<f64>,
    /// `κ ∈ [0, 1]`: the fraction of the input's acceleration the time-optimal tracker feeds
    /// forward ([`crate::CommandFilter::with_acceleration_feedforward`]); 0 by default, and
    /// only with an acceleration limit.
    #[cfg_attr(feature = "serde", serde(default))]
    pub acceleration_feedforward: f64,
    /// Limit on the rate of each entry of `ϑ̈_d` (m/s³ or rad/s³; none by default), only with
    /// an acceleration limit ([`crate::CommandFilter::with_jerk_limit`]): `M_p` times it
    /// bounds the rate of the command's `M_p ϑ̈_d` part, so that an actuator with a slew limit
    /// `ρ` can follow the tracker's switching when it is at most `ρ/M_p`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub jerk_limit: Option<f64>,
}

/// The contact-onset gain schedule of the consistent laws ([`ContactOnset`]): `K_1` drops to
/// `k1` when the measured force first exceeds `force_threshold` and returns to the nominal
/// gain over `recovery` seconds.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ContactOnsetConfig {
    /// `K_1,o`, the link gain at onset (SPD).
    pub k1: MatrixSpec,
    /// `T_r` (s, > 0).
    pub recovery: f64,
    /// `f_th` (N, ≥ 0): the force norm above which the robot is in contact; 0 by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub force_threshold: f64,
}

/// Shape of the robust term `−K_q ψ(s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum RobustShape {
    /// `ψ = sgn(s)`, as in B5 (chatters).
    Sign,
    /// `ψ = sat(s / ε)`, a boundary layer of width `ε`.
    Saturation {
        /// Boundary-layer width `ε`.
        width: f64,
    },
    /// `ψ = tanh(s / ε)`.
    Tanh {
        /// Boundary-layer width `ε`.
        width: f64,
    },
}

/// The robust term `−K_q ψ(s)` of the NN law (B5), with `K_q ≥ ‖B‖` in the proof.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct RobustConfig {
    /// Gain `K_q ≥ 0`.
    pub gain: f64,
    /// Shape `ψ`.
    pub shape: RobustShape,
}

/// Everything a law needs besides its link compensation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ControllerConfig {
    /// Consistent or literal.
    pub form: Form,
    /// The `z` coefficient of the literal A15.
    #[cfg_attr(feature = "serde", serde(default))]
    pub literal_z_term: ZTerm,
    /// The target impedance.
    pub impedance: ImpedanceConfig,
    /// Gains.
    pub gains: GainsConfig,
    /// The actuator.
    pub actuator: ActuatorConfig,
    /// The command filter (SEA only).
    pub command_filter: FilterConfig,
    /// Time constant `τ_c` of the force-rate filter (s).
    pub force_rate_time_constant: f64,
    /// The robust term (NN laws); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub robust: Option<RobustConfig>,
    /// Symmetric limit `|τ_i| ≤ limit` on each command entry; none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub output_limit: Option<f64>,
    /// Symmetric rate limit `ρ` (command units per s) on each command entry:
    /// `|τ_i(t_k) − τ_i(t_{k−1})| ≤ ρ Δt`, from a command of 0 before the first step (a drive
    /// at rest), applied before `output_limit` (a drive slews, then saturates); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub output_slew_limit: Option<f64>,
    /// Soft start over this many seconds: the law tracks a reference that begins on the
    /// robot and blends into `q_d` ([`crate::StartBlend`]); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub start_blend: Option<f64>,
    /// Feed the measured force back (the impedance law as designed). `false` gives a
    /// controller that does not expect contact: `τ_f` is taken as 0 in every term, a plain
    /// position law, for the first-impact comparison ([`docs/math.md`](crate::math) §5).
    #[cfg_attr(feature = "serde", serde(default = "crate::default_true"))]
    pub force_feedback: bool,
    /// Stiffness of the stiffest wall the robot is expected to meet (N/m): when given, the
    /// command filter must be faster than the contact pole `(K_d + k_w)/D_d`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub expected_wall_stiffness: Option<f64>,
    /// For SEAs acting in joint coordinates (measurements with a [`crate::Transmission`]): a
    /// bound `b ≥ ‖J⁻ᵀ K_p‖₂` over the workspace. The consistent law's condition then reads
    /// `β_ϑ P > ½ b² λ_min(K_1)⁻¹ I` and is checked so ([`docs/math.md`](crate::math) §3.2). `None` (the
    /// default): the condition of the task-level SEA, `J = I`, `β_ϑ P > ½ K_p K_1⁻¹ K_p`,
    /// which says nothing about a joint-space SEA.
    #[cfg_attr(feature = "serde", serde(default))]
    pub coupling_gain_bound: Option<f64>,
    /// The contact-onset schedule of `K_1` (consistent laws only; the literal laws keep A9
    /// and A15 as printed); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact_onset: Option<ContactOnsetConfig>,
}

impl Default for ControllerConfig {
    /// The paper scenario's controller table (Appendix C and the validated open settings of
    /// `docs/validation.md`): the consistent form on the paper's SEA, `K_d = 20`, `D_d = 4`,
    /// `K_1 = 30`, `K_2 = 40`, `β_ϑ = 10`, `P = 10`, `M_p = 1`, `K_p = 60`, a critically damped
    /// command filter at 1020 rad/s, `τ_c = 0.2 s`, a 1.5 s soft start, and walls up to
    /// 1000 N/m expected (the model laws' settings; the NN law's filter is faster,
    /// [`crate::ControllerSpec::default`]).
    fn default() -> Self {
        Self {
            form: Form::Consistent,
            literal_z_term: ZTerm::Printed,
            impedance: ImpedanceConfig::default(),
            gains: GainsConfig::default(),
            actuator: ActuatorConfig::Sea {
                inertia: 1.0.into(),
                stiffness: 60.0.into(),
            },
            command_filter: FilterConfig::default(),
            force_rate_time_constant: 0.2,
            robust: None,
            output_limit: None,
            output_slew_limit: None,
            start_blend: Some(1.5),
            force_feedback: true,
            expected_wall_stiffness: Some(1000.0),
            coupling_gain_bound: None,
            contact_onset: None,
        }
    }
}

impl ControllerConfig {
    /// The law this table describes for its `form` and `actuator`: the settings that apply to
    /// that law, the others left out. A scenario shares one table among its variants (each
    /// sets `form` and `actuator`), so a setting of one law (the consistent laws' `p` or
    /// contact-onset schedule, the SEA laws' filter) may sit beside a law it does not
    /// concern; a [`LawConfig`] written directly rejects it.
    pub fn law(&self) -> LawConfig {
        let c = self.clone();
        match (c.form, c.actuator.clone()) {
            (Form::Consistent, ActuatorConfig::Sea { inertia, stiffness }) => {
                LawConfig::ConsistentSea(c.consistent_sea(SeaConfig { inertia, stiffness }))
            }
            (Form::Literal, ActuatorConfig::Sea { inertia, stiffness }) => {
                LawConfig::LiteralSea(c.literal_sea(SeaConfig { inertia, stiffness }))
            }
            (Form::Consistent, ActuatorConfig::Rigid) => {
                LawConfig::ConsistentRigid(c.consistent_rigid())
            }
            (Form::Literal, ActuatorConfig::Rigid) => LawConfig::LiteralRigid(c.literal_rigid()),
        }
    }

    /// The consistent SEA law's settings of this table, on `actuator`.
    pub(crate) fn consistent_sea(self, actuator: SeaConfig) -> ConsistentSeaConfig {
        ConsistentSeaConfig {
            impedance: self.impedance,
            gains: ConsistentSeaGains {
                k1: self.gains.k1,
                k2: self.gains.k2,
                beta: self.gains.beta,
                p: self.gains.p,
            },
            actuator,
            command_filter: self.command_filter,
            force_rate_time_constant: self.force_rate_time_constant,
            robust: self.robust,
            output_limit: self.output_limit,
            output_slew_limit: self.output_slew_limit,
            start_blend: self.start_blend,
            force_feedback: self.force_feedback,
            expected_wall_stiffness: self.expected_wall_stiffness,
            coupling_gain_bound: self.coupling_gain_bound,
            contact_onset: self.contact_onset,
        }
    }

    /// The literal SEA law's settings of this table, on `actuator`.
    pub(crate) fn literal_sea(self, actuator: SeaConfig) -> LiteralSeaConfig {
        LiteralSeaConfig {
            impedance: self.impedance,
            gains: LiteralSeaGains {
                k1: self.gains.k1,
                k2: self.gains.k2,
                beta: self.gains.beta,
            },
            actuator,
            command_filter: self.command_filter,
            literal_z_term: self.literal_z_term,
            force_rate_time_constant: self.force_rate_time_constant,
            robust: self.robust,
            output_limit: self.output_limit,
            output_slew_limit: self.output_slew_limit,
            start_blend: self.start_blend,
            force_feedback: self.force_feedback,
            expected_wall_stiffness: self.expected_wall_stiffness,
        }
    }

    /// The consistent rigid law's settings of this table.
    pub(crate) fn consistent_rigid(self) -> ConsistentRigidConfig {
        ConsistentRigidConfig {
            impedance: self.impedance,
            gains: RigidGains { k1: self.gains.k1 },
            force_rate_time_constant: self.force_rate_time_constant,
            robust: self.robust,
            output_limit: self.output_limit,
            output_slew_limit: self.output_slew_limit,
            start_blend: self.start_blend,
            force_feedback: self.force_feedback,
            contact_onset: self.contact_onset,
        }
    }

    /// The literal rigid law's settings of this table.
    pub(crate) fn literal_rigid(self) -> LiteralRigidConfig {
        LiteralRigidConfig {
            impedance: self.impedance,
            gains: RigidGains { k1: self.gains.k1 },
            literal_z_term: self.literal_z_term,
            force_rate_time_constant: self.force_rate_time_constant,
            robust: self.robust,
            output_limit: self.output_limit,
            output_slew_limit: self.output_slew_limit,
            start_blend: self.start_blend,
            force_feedback: self.force_feedback,
        }
    }

    /// Validates the law of this table ([`ControllerConfig::law`]) for `N` link coordinates.
    /// Each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<Law<N>, ControlError> {
        self.law().validate()
    }
}

impl ZTerm {
    /// The coefficient of `z` in A15: `I` or `K_1`.
    pub(crate) fn gain<const N: usize>(self, k1: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
        match self {
            ZTerm::Printed => SMatrix::identity(),
            ZTerm::Derived => *k1,
        }
    }
}

impl ContactOnsetConfig {
    /// The validated schedule: `K_1,o` SPD, `T_r > 0`, `f_th ≥ 0`.
    pub fn validate<const N: usize>(&self) -> Result<ContactOnset<N>, ControlError> {
        Ok(ContactOnset {
            k1: self.k1.spd::<N>("contact_onset.k1")?,
            recovery: positive("contact_onset.recovery", self.recovery)?,
            force_threshold: non_negative("contact_onset.force_threshold", self.force_threshold)?,
        })
    }
}

impl RobustConfig {
    /// `−K_q ψ(s)` entry-wise.
    pub fn term<const N: usize>(&self, s: &nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N> {
        s.map(|v| {
            -self.gain
                * match self.shape {
                    RobustShape::Sign => {
                        if v > 0.0 {
                            1.0
                        } else if v < 0.0 {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                    RobustShape::Saturation { width } => (v / width).clamp(-1.0, 1.0),
                    RobustShape::Tanh { width } => tanh(v / width),
                }
        })
    }
}

impl Default for ImpedanceConfig {
    /// `K_d = 20 N/m` (Appendix C), `D_d = 4 N s/m` (ours: the free-space error pole
    /// `T = K_d/D_d` at 5 1/s, [`docs/math.md`](crate::math) §2).
    fn default() -> Self {
        Self {
            stiffness: 20.0.into(),
            damping: 4.0.into(),
        }
    }
}

impl Default for GainsConfig {
    /// `K_1 = 30`, `K_2 = 40` (Appendix C), `β_ϑ = 10`, `P = 10` (ours:
    /// `β_ϑ P = 100 > K_p²/(2 K_1) = 60`).
    fn default() -> Self {
        Self {
            k1: 30.0.into(),
            k2: 40.0.into(),
            beta: 10.0,
            p: 10.0.into(),
        }
    }
}

impl Default for FilterConfig {
    /// The linear filter, critically damped at 1020 rad/s: four times the contact pole of a
    /// 1000 N/m wall, 255 rad/s ([`docs/math.md`](crate::math) §3.4, §6.5).
    fn default() -> Self {
        Self {
            omega: 1020.0,
            zeta: 1.0,
            acceleration_limit: None,
            acceleration_feedforward: 0.0,
            jerk_limit: None,
        }
    }
}

impl ContactOnsetConfig {
    /// A schedule dropping `K_1` to `k1` at onset and recovering over `recovery` s, with
    /// contact counted from any non-zero force (`force_threshold = 0`).
    pub fn new(k1: impl Into<MatrixSpec>, recovery: f64) -> Self {
        Self {
            k1: k1.into(),
            recovery,
            force_threshold: 0.0,
        }
    }

    /// The same with contact counted from `‖τ_f‖ > threshold`.
    pub fn with_force_threshold(mut self, threshold: f64) -> Self {
        self.force_threshold = threshold;
        self
    }
}

impl RobustConfig {
    /// The robust term `−gain ψ(s)` of shape `shape`.
    pub fn new(gain: f64, shape: RobustShape) -> Self {
        Self { gain, shape }
    }
}

impl FilterConfig {
    /// The linear filter at `omega` (rad/s) with damping ratio `zeta`.
    pub fn linear(omega: f64, zeta: f64) -> Self {
        Self {
            omega,
            zeta,
            ..Self::default()
        }
    }

    /// The time-optimal tracker at `omega` with `|ϑ̈_d| ≤ limit` and feedforward fraction
    /// `feedforward` (`ζ = 1`).
    pub fn time_optimal(omega: f64, limit: f64, feedforward: f64) -> Self {
        Self {
            omega,
            zeta: 1.0,
            acceleration_limit: Some(limit),
            acceleration_feedforward: feedforward,
            jerk_limit: None,
        }
    }

    /// The same filter with `|d/dt ϑ̈_d| ≤ limit` per entry (time-optimal only).
    pub fn with_jerk_limit(mut self, limit: f64) -> Self {
        self.jerk_limit = Some(limit);
        self
    }
}
