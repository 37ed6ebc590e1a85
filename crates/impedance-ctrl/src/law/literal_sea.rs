//! The paper's SEA law as printed (A9 with its integral, A15; [`docs/math.md`](crate::math) §3.1):
//!
//! ```text
//! ϑ_d = K_p⁻¹(−K_1 z + τ_f + h) + x_d + e(0) − β ∫(e − ϑ̃)
//! τ   = −K_2 η + M_p(ϑ̈_d − β ϑ̃̇) − c z + τ_f + h + r_η
//! ```
//!
//! with `c = I` (A15 as printed) or `K_1` (derived). NN weights adapt on `η`. Defined for the
//! task-level SEA only (A9 mixes task and actuator coordinates).

use nalgebra::SMatrix;

use super::consistent_sea::initial_position;
use super::sea::{ActuatorLoop, SeaConfig, SeaModel, SeaSettings, SeaTerms};
use super::{LawStep, LinkSettings, LinkTerms, Signals};
use crate::ControlError;
use crate::compensation::Estimate;
use crate::config::{FilterConfig, ImpedanceConfig, RobustConfig, ZTerm};
use crate::matrix_spec::MatrixSpec;
use crate::signals::{ActuatorState, Diagnostics};

/// The gains of the literal SEA law.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct LiteralSeaGains {
    /// Link gain `K_1`; the paper: 30.
    pub k1: MatrixSpec,
    /// Actuator gain `K_2`; the paper: 40.
    pub k2: MatrixSpec,
    /// Actuator error gain `β_ϑ` (> 0).
    pub beta: f64,
}

/// The literal SEA law's settings, and only those (an unknown key, e.g. a contact-onset
/// schedule, is an error).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct LiteralSeaConfig {
    /// The target impedance.
    pub impedance: ImpedanceConfig,
    /// Gains.
    pub gains: LiteralSeaGains,
    /// The SEA.
    pub actuator: SeaConfig,
    /// The command filter on `ϑ_d`.
    pub command_filter: FilterConfig,
    /// The `z` coefficient of A15.
    #[cfg_attr(feature = "serde", serde(default))]
    pub literal_z_term: ZTerm,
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
}

/// The validated literal SEA law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiteralSea<const N: usize> {
    pub(crate) link: LinkTerms<N>,
    pub(crate) sea: SeaTerms<N>,
    z_gain: SMatrix<f64, N, N>,
}

impl LiteralSeaConfig {
    /// Validates the settings for `N` coordinates; each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<LiteralSea<N>, ControlError> {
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
        Ok(LiteralSea {
            z_gain: self.literal_z_term.gain(&link.k1),
            link,
            sea,
        })
    }
}

impl<const N: usize> LiteralSea<N> {
    /// The SEA.
    pub fn sea(&self) -> &SeaModel<N> {
        &self.sea.model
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
        let (m, r, link) = (s.m, s.r, &s.link);
        let (sea, beta, k1) = (&self.sea.model, self.sea.beta, &self.link.k1);
        let (a, filter) = self.sea.errors(act, &mut state.filter, || {
            initial_position(sea, m, &estimate.h, s)
        });
        let e0 = state.e0.unwrap_or(link.e);
        let raw = sea.stiffness_inv * (estimate.h + m.force - k1 * link.z) + r.x + e0
            - state.integral_e * beta;
        let out = filter.step(&raw, s.dt);
        let command = sea.sea.inertia() * (out.acceleration - a.theta_tilde_dot * beta)
            - self.sea.k2 * a.eta
            - self.z_gain * link.z
            + m.force
            + estimate.h
            + self.link.robust(&a.eta);
        let kp = sea.sea.stiffness();
        let lyapunov = estimate.inertia.map(|inertia| {
            0.5 * link.z.dot(&(inertia * link.z))
                + self.sea.actuator_energy(&a.eta)
                + 0.5 * state.integral_z.dot(&(kp * state.integral_z))
        });
        state.e0 = Some(e0);
        state.integral_e += (link.e - a.theta_tilde) * s.dt;
        state.integral_z += (link.z - a.eta) * s.dt;
        diagnostics.eta = a.eta;
        diagnostics.theta_d = a.theta_d;
        diagnostics.theta_d_raw = raw;
        diagnostics.theta_tilde = a.theta_tilde;
        diagnostics.lyapunov = lyapunov;
        LawStep {
            command,
            adaptation: a.eta,
        }
    }
}
