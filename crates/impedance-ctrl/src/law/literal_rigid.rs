//! The literal law on a rigid actuator: `τ = h + τ_f − c z + r_z` with `c = I` (A15 as
//! printed) or `K_1` (derived), [`docs/math.md`](crate::math) §3.3; NN weights adapt on `z`.

use nalgebra::SMatrix;

use super::{LawStep, LinkSettings, LinkTerms, RigidGains, Signals, rigid_step};
use crate::ControlError;
use crate::compensation::Estimate;
use crate::config::{ImpedanceConfig, RobustConfig, ZTerm};
use crate::signals::Diagnostics;

/// The literal rigid law's settings, and only those (an unknown key is an error).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct LiteralRigidConfig {
    /// The target impedance.
    pub impedance: ImpedanceConfig,
    /// Gains.
    pub gains: RigidGains,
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
}

/// The validated literal rigid law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiteralRigid<const N: usize> {
    pub(crate) link: LinkTerms<N>,
    z_gain: SMatrix<f64, N, N>,
}

impl LiteralRigidConfig {
    /// Validates the settings for `N` coordinates; each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<LiteralRigid<N>, ControlError> {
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
        Ok(LiteralRigid {
            z_gain: self.literal_z_term.gain(&link.k1),
            link,
        })
    }
}

impl<const N: usize> LiteralRigid<N> {
    /// One step of the law.
    pub(crate) fn step(
        &self,
        s: &Signals<'_, N>,
        estimate: &Estimate<N>,
        diagnostics: &mut Diagnostics<N>,
    ) -> LawStep<N> {
        rigid_step(&self.link, s, estimate, &self.z_gain, diagnostics)
    }
}
