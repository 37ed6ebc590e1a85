//! The consistent backstepping law on an SEA ([`docs/math.md`](crate::math) §3.2):
//!
//! ```text
//! ϑ_d = q_a + K_p⁻¹ Jᵀ(h + τ_f − K_1 z + r_z)
//! τ   = K_p(ϑ − q_a) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃
//! ```
//!
//! with `q_a` where the spring meets the link in actuator coordinates and `Jᵀ` the map of task
//! forces to actuator forces ([`Measurement::sea_link_position`],
//! [`Measurement::sea_actuator_force`]): `q_a = x`, `Jᵀ = I` for the paper's task-level SEA;
//! `q_a = q`, the arm's `Jᵀ` for one SEA per joint. NN weights adapt on `z`; with a
//! contact-onset schedule `K_1(t)` replaces `K_1` ([`docs/math.md`](crate::math) §3.5).

use nalgebra::{SMatrix, SVector};

use super::sea::{ActuatorLoop, SeaConfig, SeaModel, SeaSettings, SeaTerms};
use super::{LawStep, LinkSettings, LinkTerms, Signals};
use crate::ControlError;
use crate::compensation::Estimate;
use crate::config::{ContactOnsetConfig, FilterConfig, ImpedanceConfig, RobustConfig};
use crate::contact_onset::ContactOnset;
use crate::matrix_spec::{MatrixSpec, positive};
use crate::signals::{ActuatorState, Diagnostics, Measurement};

/// The gains of the consistent SEA law.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ConsistentSeaGains {
    /// Link gain `K_1`; the paper: 30.
    pub k1: MatrixSpec,
    /// Actuator gain `K_2`; the paper: 40.
    pub k2: MatrixSpec,
    /// Actuator error gain `β_ϑ` (> 0).
    pub beta: f64,
    /// Coupling gain `P` (SPD); `β_ϑ P > ½ K_p K_1⁻¹ K_p` is required (for SEAs in joint
    /// coordinates, see [`ConsistentSeaConfig::coupling_gain_bound`]).
    pub p: MatrixSpec,
}

/// The consistent SEA law's settings, and only those (an unknown key is an error).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ConsistentSeaConfig {
    /// The target impedance.
    pub impedance: ImpedanceConfig,
    /// Gains.
    pub gains: ConsistentSeaGains,
    /// The SEA.
    pub actuator: SeaConfig,
    /// The command filter on `ϑ_d`.
    pub command_filter: FilterConfig,
    /// Time constant `τ_c` of the force-rate filter (s).
    pub force_rate_time_constant: f64,
    /// The robust term; none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub robust: Option<RobustConfig>,
    /// Symmetric limit `|τ_i| ≤ limit` on each command entry; none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub output_limit: Option<f64>,
    /// Symmetric rate limit on each command entry (per s), applied before `output_limit`
    /// ([`crate::ControllerConfig::output_slew_limit`]); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub output_slew_limit: Option<f64>,
    /// Soft start over this many seconds ([`crate::StartBlend`]); none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub start_blend: Option<f64>,
    /// Feed the measured force back (`false`: a plain position law, [`docs/math.md`](crate::math) §5).
    #[cfg_attr(feature = "serde", serde(default = "crate::default_true"))]
    pub force_feedback: bool,
    /// Stiffness of the stiffest wall expected (N/m): the linear command filter must then be
    /// faster than the contact pole `(K_d + k_w)/D_d`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub expected_wall_stiffness: Option<f64>,
    /// For SEAs in joint coordinates: a bound `b ≥ ‖J⁻ᵀ K_p‖₂` over the workspace; the
    /// coupling condition then reads `β_ϑ P > ½ b² λ_min(K_1)⁻¹ I` ([`docs/math.md`](crate::math) §3.2).
    /// `None`: the task-level condition `β_ϑ P > ½ K_p K_1⁻¹ K_p`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub coupling_gain_bound: Option<f64>,
    /// The contact-onset schedule of `K_1`; none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact_onset: Option<ContactOnsetConfig>,
}

/// The validated consistent SEA law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistentSea<const N: usize> {
    pub(crate) link: LinkTerms<N>,
    pub(crate) sea: SeaTerms<N>,
    p: SMatrix<f64, N, N>,
    contact_onset: Option<ContactOnset<N>>,
}

impl ConsistentSeaConfig {
    /// Validates the settings for `N` coordinates; each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<ConsistentSea<N>, ControlError> {
        let link = LinkSettings {
            impedance: &self.impedance,
            k1: &self.gains.k1,
            force_rate_time_constant: self.force_rate_time_constant,
            robust: self.robust,
            output_limit: self.output_limit,
            output_slew_limit: self.output_slew_limit,
            start_blend: self.start_blend,
            force_feedback: self.force_feedback,
        }
        .validate::<N>()?;
        let sea = SeaSettings {
            actuator: &self.actuator,
            k2: &self.gains.k2,
            beta: self.gains.beta,
            command_filter: &self.command_filter,
            expected_wall_stiffness: self.expected_wall_stiffness,
        }
        .validate::<N>(&link.target)?;
        let p = self.gains.p.spd::<N>("gains.p")?;
        let contact_onset = self
            .contact_onset
            .as_ref()
            .map(ContactOnsetConfig::validate::<N>)
            .transpose()?;
        // Both ends of the schedule: the bound then holds along it (`contact_onset`).
        self.check_coupling(&sea, &link.k1, &p, "gains.p")?;
        if let Some(c) = &contact_onset {
            self.check_coupling(&sea, &c.k1, &p, "contact_onset.k1")?;
        }
        Ok(ConsistentSea {
            link,
            sea,
            p,
            contact_onset,
        })
    }

    /// The coupling condition for the link gain `k1` ([`docs/math.md`](crate::math) §3.2):
    /// `β_ϑ P − ½ K_p K_1⁻¹ K_p ≻ 0` (task-level SEA, `J = I`), or with
    /// [`Self::coupling_gain_bound`] `b`, `β_ϑ P − ½ b² λ_min(K_1)⁻¹ I ≻ 0`. A failure is
    /// reported on `field`.
    fn check_coupling<const N: usize>(
        &self,
        s: &SeaTerms<N>,
        k1: &SMatrix<f64, N, N>,
        p: &SMatrix<f64, N, N>,
        field: &str,
    ) -> Result<(), ControlError> {
        let (cross, rule) = match self.coupling_gain_bound {
            None => {
                let kp = s.model.sea.stiffness();
                let k1_inv = k1
                    .try_inverse()
                    .ok_or_else(|| ControlError::config(field, "K_1 must be invertible"))?;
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
        let m = p * s.beta - cross;
        let sym = (m + m.transpose()) * 0.5;
        if sym.cholesky().is_none() {
            return Err(ControlError::config(field, rule));
        }
        Ok(())
    }
}

/// The actuator-side signals of the SEA laws at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorErrors<const N: usize> {
    /// Measured actuator coordinates `ϑ`.
    pub theta: SVector<f64, N>,
    /// `ϑ̃ = ϑ − ϑ_d`.
    pub theta_tilde: SVector<f64, N>,
    /// `ϑ̃̇ = ϑ̇ − ϑ̇_d`.
    pub theta_tilde_dot: SVector<f64, N>,
    /// `ϑ̈_d`.
    pub theta_d_ddot: SVector<f64, N>,
}

/// Virtual control of the consistent law in actuator coordinates, `ϑ_d = q_a + K_p⁻¹ u_a`
/// ([`docs/math.md`](crate::math) §3.2). `q_a` is where the spring meets the link and `u_a` the actuator-side
/// force the link should receive: `u_a = Jᵀ u_x` with `u_x = h + τ_f − K_1 z` (plus the robust
/// term), exactly the command of the rigid law. For the paper's task-level SEA `q_a = x` and
/// `u_a = u_x`; for one SEA per joint `q_a = q` and `J` the arm's Jacobian
/// ([`Measurement::sea_link_position`], [`Measurement::sea_actuator_force`]). With `ϑ = ϑ_d`
/// the springs deliver `K_p(ϑ_d − q_a) = u_a`: the SEA law reduces to the rigid law.
pub fn consistent_virtual_control<const N: usize>(
    sea: &SeaModel<N>,
    q_a: &SVector<f64, N>,
    u_a: &SVector<f64, N>,
) -> SVector<f64, N> {
    q_a + sea.stiffness_inv * u_a
}

impl<const N: usize> ConsistentSea<N> {
    /// The SEA.
    pub fn sea(&self) -> &SeaModel<N> {
        &self.sea.model
    }

    /// The contact-onset schedule, if any.
    pub fn contact_onset(&self) -> Option<&ContactOnset<N>> {
        self.contact_onset.as_ref()
    }

    /// The command `τ = K_p(ϑ − q_a) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃` with
    /// `η = ϑ̃̇ + β ϑ̃`, which gives `M_p η̇ = −K_2 η − P ϑ̃` on the actuator
    /// `M_p ϑ̈ + K_p(ϑ − q_a) = τ` ([`docs/math.md`](crate::math) §3.2); `q_a` is the link position in
    /// actuator coordinates (`x` for the task-level SEA, `q` for joint SEAs).
    pub fn command(&self, a: &ActuatorErrors<N>, q_a: &SVector<f64, N>) -> SVector<f64, N> {
        let (sea, beta) = (&self.sea.model.sea, self.sea.beta);
        let eta = a.theta_tilde_dot + a.theta_tilde * beta;
        sea.stiffness() * (a.theta - q_a)
            + sea.inertia() * (a.theta_d_ddot - a.theta_tilde_dot * beta)
            - self.sea.k2 * eta
            - self.p * a.theta_tilde
    }

    /// One step of the law.
    pub(crate) fn step(
        &self,
        s: &Signals<'_, N>,
        act: &ActuatorState<N>,
        estimate: &Estimate<N>,
        state: &mut ActuatorLoop<N>,
        diagnostics: &mut Diagnostics<N>,
    ) -> LawStep<N> {
        let (m, link) = (s.m, &s.link);
        let (a, filter) = self.sea.errors(act, &mut state.filter, || {
            initial_position(&self.sea.model, m, &estimate.h, s)
        });
        let link_position = m.sea_link_position();
        let raw = consistent_virtual_control(
            &self.sea.model,
            &link_position,
            &m.sea_actuator_force(
                &(estimate.h + m.force - s.k1 * link.z + self.link.robust(&link.z)),
            ),
        );
        let out = filter.step(&raw, s.dt);
        let command = self.command(
            &ActuatorErrors {
                theta: act.theta,
                theta_tilde: a.theta_tilde,
                theta_tilde_dot: a.theta_tilde_dot,
                theta_d_ddot: out.acceleration,
            },
            &link_position,
        );
        let lyapunov = estimate.inertia.map(|inertia| {
            0.5 * link.z.dot(&(inertia * link.z))
                + self.sea.actuator_energy(&a.eta)
                + 0.5 * a.theta_tilde.dot(&(self.p * a.theta_tilde))
        });
        diagnostics.eta = a.eta;
        diagnostics.theta_d = a.theta_d;
        diagnostics.theta_d_raw = raw;
        diagnostics.theta_tilde = a.theta_tilde;
        diagnostics.lyapunov = lyapunov;
        LawStep {
            command,
            adaptation: link.z,
        }
    }
}

/// `ϑ_d(0)`, where an SEA's actuator should start so that `ϑ̃(0) = 0`: the consistent virtual
/// control at the first sample without the robust term. At `t = 0` both forms agree (A9 gives
/// `K_p⁻¹(…) + x_d + e(0) = x + K_p⁻¹(…)`), with the link gain of the first step.
pub(crate) fn initial_position<const N: usize>(
    sea: &SeaModel<N>,
    m: &Measurement<N>,
    h: &SVector<f64, N>,
    s: &Signals<'_, N>,
) -> SVector<f64, N> {
    consistent_virtual_control(
        sea,
        &m.sea_link_position(),
        &m.sea_actuator_force(&(h + m.force - s.k1 * s.link.z)),
    )
}
