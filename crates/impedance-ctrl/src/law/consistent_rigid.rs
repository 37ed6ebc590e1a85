//! The consistent law on a rigid actuator: `τ = h + τ_f − K_1 z + r_z` ([`docs/math.md`](crate::math) §3.3),
//! the command of the consistent SEA law's virtual control; NN weights adapt on `z`. With a
//! contact-onset schedule `K_1(t)` replaces `K_1` ([`docs/math.md`](crate::math) §3.5).

use super::{LawStep, LinkSettings, LinkTerms, RigidGains, Signals, rigid_step};
use crate::ControlError;
use crate::compensation::Estimate;
use crate::config::{ContactOnsetConfig, ImpedanceConfig, RobustConfig};
use crate::contact_onset::ContactOnset;
use crate::signals::Diagnostics;

/// The consistent rigid law's settings, and only those (an unknown key is an error).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct ConsistentRigidConfig {
    /// The target impedance.
    pub impedance: ImpedanceConfig,
    /// Gains.
    pub gains: RigidGains,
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
    /// The contact-onset schedule of `K_1`; none by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact_onset: Option<ContactOnsetConfig>,
}

/// The validated consistent rigid law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistentRigid<const N: usize> {
    pub(crate) link: LinkTerms<N>,
    contact_onset: Option<ContactOnset<N>>,
}

impl ConsistentRigidConfig {
    /// Validates the settings for `N` coordinates; each failure names the field and rule.
    pub fn validate<const N: usize>(&self) -> Result<ConsistentRigid<N>, ControlError> {
        Ok(ConsistentRigid {
            link: LinkSettings {
                impedance: &self.impedance,
                k1: &self.gains.k1,
                force_rate_time_constant: self.force_rate_time_constant,
                robust: self.robust,
                output_limit: self.output_limit,
                output_slew_limit: self.output_slew_limit,
                start_blend: self.start_blend,
                force_feedback: self.force_feedback,
            }
            .validate::<N>()?,
            contact_onset: self
                .contact_onset
                .as_ref()
                .map(ContactOnsetConfig::validate::<N>)
                .transpose()?,
        })
    }
}

impl<const N: usize> ConsistentRigid<N> {
    /// The contact-onset schedule, if any.
    pub fn contact_onset(&self) -> Option<&ContactOnset<N>> {
        self.contact_onset.as_ref()
    }

    /// One step of the law.
    pub(crate) fn step(
        &self,
        s: &Signals<'_, N>,
        estimate: &Estimate<N>,
        diagnostics: &mut Diagnostics<N>,
    ) -> LawStep<N> {
        rigid_step(&self.link, s, estimate, &s.k1, diagnostics)
    }
}
