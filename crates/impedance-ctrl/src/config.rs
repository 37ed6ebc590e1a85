//! Controller configuration as written in TOML, and its validated form.

use nalgebra::SMatrix;
use sea_dynamics::Sea;
use serde::{Deserialize, Serialize};

use crate::ControlError;
use crate::contact_onset::ContactOnset;
use crate::impedance::ImpedanceTarget;
use crate::matrix_spec::{MatrixSpec, non_negative, positive};

/// Which reading of the paper's laws to implement ([`docs/math.md`](crate::math) §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Form {
    /// The consistent backstepping law: `ϑ_d = q + K_p⁻¹(h + τ_f − K_1 z)`,
    /// `τ = K_p(ϑ − q) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃`; NN updates driven by `z`.
    Consistent,
    /// The paper as printed: A9 (with its integral) and A15; NN updates driven by `η`.
    Literal,
}

/// The coefficient of `z` in A15 (literal form only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ZTerm {
    /// `− z`, as A15 is printed.
    #[default]
    Printed,
    /// `− K_1 z`, as substituting A9 into A13–A14 gives.
    Derived,
}

/// The target impedance `D_d ė + K_d e = −τ_f`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpedanceConfig {
    /// Desired stiffness `K_d` (N/m); the paper: 20.
    pub stiffness: MatrixSpec,
    /// Desired damping `D_d` (N s/m); not given by the paper.
    pub damping: MatrixSpec,
}

/// Feedback gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterConfig {
    /// Natural frequency `ω_n` (rad/s).
    pub omega: f64,
    /// Damping ratio `ζ` of the linear filter; must be 1 with an acceleration limit.
    pub zeta: f64,
    /// Limit on each entry of `ϑ̈_d` (none by default): bounds the effort `M_p ϑ̈_d` and makes
    /// the filter the time-optimal tracker.
    #[serde(default)]
    pub acceleration_limit: Option<f64>,
    /// `κ ∈ [0, 1]`: the fraction of the input's acceleration the time-optimal tracker feeds
    /// forward ([`crate::CommandFilter::with_acceleration_feedforward`]); 0 by default, and
    /// only with an acceleration limit.
    #[serde(default)]
    pub acceleration_feedforward: f64,
}

/// The contact-onset gain schedule of the consistent laws ([`ContactOnset`]): `K_1` drops to
/// `k1` when the measured force first exceeds `force_threshold` and returns to the nominal
/// gain over `recovery` seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactOnsetConfig {
    /// `K_1,o`, the link gain at onset (SPD).
    pub k1: MatrixSpec,
    /// `T_r` (s, > 0).
    pub recovery: f64,
    /// `f_th` (N, ≥ 0): the force norm above which the robot is in contact; 0 by default.
    #[serde(default)]
    pub force_threshold: f64,
}

/// Shape of the robust term `−K_q ψ(s)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustConfig {
    /// Gain `K_q ≥ 0`.
    pub gain: f64,
    /// Shape `ψ`.
    pub shape: RobustShape,
}

/// Everything a law needs besides its link compensation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Consistent or literal.
    pub form: Form,
    /// The `z` coefficient of the literal A15.
    #[serde(default)]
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
    #[serde(default)]
    pub robust: Option<RobustConfig>,
    /// Symmetric limit `|τ_i| ≤ limit` on each command entry; none by default.
    #[serde(default)]
    pub output_limit: Option<f64>,
    /// Soft start over this many seconds: the law tracks a reference that begins on the
    /// robot and blends into `q_d` ([`crate::StartBlend`]); none by default.
    #[serde(default)]
    pub start_blend: Option<f64>,
    /// Feed the measured force back (the impedance law as designed). `false` gives a
    /// controller that does not expect contact: `τ_f` is taken as 0 in every term, a plain
    /// position law, for the first-impact comparison ([`docs/math.md`](crate::math) §5).
    #[serde(default = "default_true")]
    pub force_feedback: bool,
    /// Stiffness of the stiffest wall the robot is expected to meet (N/m): when given, the
    /// command filter must be faster than the contact pole `(K_d + k_w)/D_d`.
    #[serde(default)]
    pub expected_wall_stiffness: Option<f64>,
    /// For SEAs acting in joint coordinates (measurements with a [`crate::Transmission`]): a
    /// bound `b ≥ ‖J⁻ᵀ K_p‖₂` over the workspace. The consistent law's condition then reads
    /// `β_ϑ P > ½ b² λ_min(K_1)⁻¹ I` and is checked so ([`docs/math.md`](crate::math) §3.2). `None` (the
    /// default): the condition of the task-level SEA, `J = I`, `β_ϑ P > ½ K_p K_1⁻¹ K_p`,
    /// which says nothing about a joint-space SEA.
    #[serde(default)]
    pub coupling_gain_bound: Option<f64>,
    /// The contact-onset schedule of `K_1` (consistent laws only; the literal laws keep A9
    /// and A15 as printed); none by default.
    #[serde(default)]
    pub contact_onset: Option<ContactOnsetConfig>,
}

fn default_true() -> bool {
    true
}

/// The SEA as the law knows it: `M_p`, `K_p` and `K_p⁻¹`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaModel<const N: usize> {
    /// The actuator parameters.
    pub sea: Sea<N>,
    /// `K_p⁻¹`.
    pub stiffness_inv: SMatrix<f64, N, N>,
}

/// A validated [`ControllerConfig`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams<const N: usize> {
    /// Consistent or literal.
    pub form: Form,
    /// The literal `z` coefficient (`I` or `K_1`), as a matrix.
    pub literal_z_gain: SMatrix<f64, N, N>,
    /// The target impedance.
    pub target: ImpedanceTarget<N>,
    /// `K_1`.
    pub k1: SMatrix<f64, N, N>,
    /// `K_2`.
    pub k2: SMatrix<f64, N, N>,
    /// `β_ϑ`.
    pub beta: f64,
    /// `P`.
    pub p: SMatrix<f64, N, N>,
    /// The SEA; `None` for a rigid actuator.
    pub sea: Option<SeaModel<N>>,
    /// Command filter settings.
    pub filter: FilterConfig,
    /// Force-rate filter time constant.
    pub force_rate_time_constant: f64,
    /// Robust term.
    pub robust: Option<RobustConfig>,
    /// Output limit.
    pub output_limit: Option<f64>,
    /// Whether the measured force is fed back.
    pub force_feedback: bool,
    /// Soft-start duration (s).
    pub start_blend: Option<f64>,
    /// The contact-onset schedule of `K_1` (applied by the consistent laws).
    pub contact_onset: Option<ContactOnset<N>>,
}

impl ControllerConfig {
    /// Validates the config for `N` link coordinates. Each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<ControllerParams<N>, ControlError> {
        let stiffness = self.impedance.stiffness.spd::<N>("impedance.stiffness")?;
        let damping = self.impedance.damping.spd::<N>("impedance.damping")?;
        let target = ImpedanceTarget::new(stiffness, damping)
            .ok_or_else(|| ControlError::config("impedance.damping", "must be invertible"))?;
        let k1 = self.gains.k1.spd::<N>("gains.k1")?;
        let k2 = self.gains.k2.spd::<N>("gains.k2")?;
        let beta = positive("gains.beta", self.gains.beta)?;
        let p = self.gains.p.spd::<N>("gains.p")?;
        let sea = match &self.actuator {
            ActuatorConfig::Rigid => None,
            ActuatorConfig::Sea { inertia, stiffness } => {
                let sea = Sea::new(
                    inertia.spd::<N>("actuator.inertia")?,
                    stiffness.spd::<N>("actuator.stiffness")?,
                )
                .map_err(|e| ControlError::config("actuator", e.to_string()))?;
                let stiffness_inv = sea.stiffness().try_inverse().ok_or_else(|| {
                    ControlError::config("actuator.stiffness", "must be invertible")
                })?;
                Some(SeaModel { sea, stiffness_inv })
            }
        };
        let contact_onset = self
            .contact_onset
            .as_ref()
            .map(|c| -> Result<_, ControlError> {
                Ok(ContactOnset {
                    k1: c.k1.spd::<N>("contact_onset.k1")?,
                    recovery: positive("contact_onset.recovery", c.recovery)?,
                    force_threshold: non_negative(
                        "contact_onset.force_threshold",
                        c.force_threshold,
                    )?,
                })
            })
            .transpose()?;
        if let (Some(s), Form::Consistent) = (&sea, self.form) {
            // Both ends of the schedule: the bound then holds along it (`contact_onset`).
            self.check_coupling(s, &k1, beta, &p, "gains.p")?;
            if let Some(c) = &contact_onset {
                self.check_coupling(s, &c.k1, beta, &p, "contact_onset.k1")?;
            }
        }
        let filter = FilterConfig {
            omega: positive("command_filter.omega", self.command_filter.omega)?,
            zeta: positive("command_filter.zeta", self.command_filter.zeta)?,
            acceleration_limit: self
                .command_filter
                .acceleration_limit
                .map(|a| positive("command_filter.acceleration_limit", a))
                .transpose()?,
            acceleration_feedforward: self.command_filter.acceleration_feedforward,
        };
        let kappa = filter.acceleration_feedforward;
        if !(0.0..=1.0).contains(&kappa) {
            return Err(ControlError::config(
                "command_filter.acceleration_feedforward",
                format!("must be in [0, 1], got {kappa}"),
            ));
        }
        if kappa != 0.0 && filter.acceleration_limit.is_none() {
            return Err(ControlError::config(
                "command_filter.acceleration_feedforward",
                "needs acceleration_limit (only the time-optimal filter feeds forward)",
            ));
        }
        if filter.acceleration_limit.is_some() && filter.zeta != 1.0 {
            return Err(ControlError::config(
                "command_filter.zeta",
                format!(
                    "must be 1 with an acceleration limit (the time-optimal filter is critically damped), got {}",
                    filter.zeta
                ),
            ));
        }
        // The linear filter must outrun the contact pole (docs/math.md §3.4). The time-optimal
        // filter follows its input's rate, so this bound does not apply to it; its stability
        // in contact is what the wall-stiffness sweep of `cargo xtask validate` measures.
        if let (Some(kw), Some(_), None) = (
            self.expected_wall_stiffness,
            &sea,
            filter.acceleration_limit,
        ) {
            let pole = target.contact_pole(positive("expected_wall_stiffness", kw)?);
            if filter.omega < pole {
                return Err(ControlError::config(
                    "command_filter.omega",
                    format!(
                        "must be at least the contact pole (K_d + k_w)/D_d = {pole:.1} rad/s, got {}",
                        filter.omega
                    ),
                ));
            }
        }
        let robust = match self.robust {
            None => None,
            Some(r) => {
                non_negative("robust.gain", r.gain)?;
                if let RobustShape::Saturation { width } | RobustShape::Tanh { width } = r.shape {
                    positive("robust.shape.width", width)?;
                }
                Some(r)
            }
        };
        let output_limit = self
            .output_limit
            .map(|l| positive("output_limit", l))
            .transpose()?;
        Ok(ControllerParams {
            form: self.form,
            literal_z_gain: match self.literal_z_term {
                ZTerm::Printed => SMatrix::identity(),
                ZTerm::Derived => k1,
            },
            target,
            k1,
            k2,
            beta,
            p,
            sea,
            filter,
            force_rate_time_constant: positive(
                "force_rate_time_constant",
                self.force_rate_time_constant,
            )?,
            robust,
            output_limit,
            force_feedback: self.force_feedback,
            start_blend: self
                .start_blend
                .map(|d| positive("start_blend", d))
                .transpose()?,
            contact_onset,
        })
    }

    /// The consistent SEA law's coupling condition for the link gain `k1` ([`docs/math.md`](crate::math)
    /// §3.2): `β_ϑ P − ½ K_p K_1⁻¹ K_p ≻ 0` (task-level SEA, `J = I`), or with
    /// [`Self::coupling_gain_bound`] `b`, `β_ϑ P − ½ b² λ_min(K_1)⁻¹ I ≻ 0`. A failure is
    /// reported on `field`.
    fn check_coupling<const N: usize>(
        &self,
        s: &SeaModel<N>,
        k1: &SMatrix<f64, N, N>,
        beta: f64,
        p: &SMatrix<f64, N, N>,
        field: &str,
    ) -> Result<(), ControlError> {
        let (cross, rule) = match self.coupling_gain_bound {
            None => {
                let kp = s.sea.stiffness();
                let k1_inv = k1.try_inverse().expect("SPD is invertible");
                (
                    kp * k1_inv * kp * 0.5,
                    "β_ϑ P − ½ K_p K_1⁻¹ K_p must be positive-definite",
                )
            }
            Some(b) => {
                let b = positive("coupling_gain_bound", b)?;
                // Construction time: a dynamic copy for the eigen-solver (any N).
                let k1_min = nalgebra::DMatrix::from_column_slice(N, N, k1.as_slice())
                    .symmetric_eigenvalues()
                    .min();
                (
                    SMatrix::identity() * (0.5 * b * b / k1_min),
                    "β_ϑ P − ½ b² λ_min(K_1)⁻¹ I (b = coupling_gain_bound) must be positive-definite",
                )
            }
        };
        let m = p * beta - cross;
        let sym = (m + m.transpose()) * 0.5;
        if sym.cholesky().is_none() {
            return Err(ControlError::config(field, rule));
        }
        Ok(())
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
                    RobustShape::Tanh { width } => (v / width).tanh(),
                }
        })
    }
}
