//! The laws, one type each: a serde-tagged [`LawConfig`] whose variants carry only their own
//! settings (a setting that does not apply to a law is an unknown key, an error), validated
//! into a [`Law`] whose laws keep their fields private.
//!
//! | law | virtual control `ϑ_d` (raw) | command `τ` | adapts on |
//! |---|---|---|---|
//! | [`ConsistentSea`] | `q_a + K_p⁻¹ Jᵀ(h + τ_f − K_1 z + r_z)` | `K_p(ϑ − q_a) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃` | `z` |
//! | [`LiteralSea`] (A9, A15) | `K_p⁻¹(−K_1 z + τ_f + h) + x_d + e(0) − β ∫(e − ϑ̃)` | `−K_2 η + M_p(ϑ̈_d − β ϑ̃̇) − c z + τ_f + h + r_η` | `η` |
//! | [`ConsistentRigid`] | — | `h + τ_f − K_1 z + r_z` | `z` |
//! | [`LiteralRigid`] | — | `h + τ_f − c z + r_z` | `z` |
//!
//! with `h = M Ȧ + C A + G` from the compensation (model or NN), `c = I` (A15 as printed) or
//! `K_1` (derived), `r_s = −K_q ψ(s)` the robust term, and `ϑ_d, ϑ̇_d, ϑ̈_d` from the command
//! filter ([`docs/math.md`](crate::math) §3–§4).

mod consistent_rigid;
mod consistent_sea;
mod link;
mod literal_rigid;
mod literal_sea;
mod sea;

pub use consistent_rigid::{ConsistentRigid, ConsistentRigidConfig};
pub use consistent_sea::{
    ActuatorErrors, ConsistentSea, ConsistentSeaConfig, ConsistentSeaGains,
    consistent_virtual_control,
};
pub use literal_rigid::{LiteralRigid, LiteralRigidConfig};
pub use literal_sea::{LiteralSea, LiteralSeaConfig, LiteralSeaGains};
pub use sea::{SeaConfig, SeaModel};

pub(crate) use link::{LinkSettings, LinkSignals, LinkTerms};
pub(crate) use sea::ActuatorLoop;

use nalgebra::{SMatrix, SVector};

use crate::ControlError;
use crate::compensation::Estimate;
use crate::config::Form;
use crate::contact_onset::ContactOnset;
use crate::impedance::ImpedanceTarget;
use crate::matrix_spec::MatrixSpec;
use crate::signals::{Diagnostics, Measurement, Reference};

/// A law and its settings, as written in a config file: `law = "consistent-sea"` (or
/// `"literal-sea"`, `"consistent-rigid"`, `"literal-rigid"`) beside the law's own keys.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "law", rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum LawConfig {
    /// The consistent backstepping law on an SEA ([`docs/math.md`](crate::math) §3.2).
    ConsistentSea(ConsistentSeaConfig),
    /// The paper's SEA law as printed, A9 and A15 ([`docs/math.md`](crate::math) §3.1).
    LiteralSea(LiteralSeaConfig),
    /// The consistent law on a rigid actuator.
    ConsistentRigid(ConsistentRigidConfig),
    /// The literal law on a rigid actuator.
    LiteralRigid(LiteralRigidConfig),
}

impl LawConfig {
    /// Validates the law's settings for `N` coordinates; each failure names the field and
    /// the rule.
    pub fn validate<const N: usize>(&self) -> Result<Law<N>, ControlError> {
        Ok(match self {
            Self::ConsistentSea(c) => Law::ConsistentSea(c.validate()?),
            Self::LiteralSea(c) => Law::LiteralSea(c.validate()?),
            Self::ConsistentRigid(c) => Law::ConsistentRigid(c.validate()?),
            Self::LiteralRigid(c) => Law::LiteralRigid(c.validate()?),
        })
    }
}

/// The gains of a rigid law: the link gain alone.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct RigidGains {
    /// Link gain `K_1`; the paper: 30.
    pub k1: MatrixSpec,
}

/// A validated law ([`LawConfig::validate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Law<const N: usize> {
    /// See [`ConsistentSea`].
    ConsistentSea(ConsistentSea<N>),
    /// See [`LiteralSea`].
    LiteralSea(LiteralSea<N>),
    /// See [`ConsistentRigid`].
    ConsistentRigid(ConsistentRigid<N>),
    /// See [`LiteralRigid`].
    LiteralRigid(LiteralRigid<N>),
}

/// What the law stage reads: the measurement as the law sees it, the reference it tracks,
/// the link signals and this sample's link gain.
pub(crate) struct Signals<'a, const N: usize> {
    pub(crate) m: &'a Measurement<N>,
    pub(crate) r: &'a Reference<N>,
    pub(crate) link: LinkSignals<N>,
    /// `K_1`, or `K_1(t)` under a contact-onset schedule.
    pub(crate) k1: SMatrix<f64, N, N>,
    pub(crate) dt: f64,
}

/// What the law stage gives the commit: the command before the output limit and the signal
/// the adaptation is driven by. (The actuator state after the step and the law's diagnostics
/// it writes in place, into the step's copies.)
pub(crate) struct LawStep<const N: usize> {
    pub(crate) command: SVector<f64, N>,
    pub(crate) adaptation: SVector<f64, N>,
}

/// The rigid laws' step: `τ = h + τ_f − K z` (plus the robust term) with the law's gain `K`
/// (`K_1(t)` for the consistent law, the literal law's `z` gain), adapting on `z`; the
/// Lyapunov function `½ zᵀ M z` where the inertia is known.
fn rigid_step<const N: usize>(
    link: &LinkTerms<N>,
    s: &Signals<'_, N>,
    estimate: &Estimate<N>,
    gain: &SMatrix<f64, N, N>,
    diagnostics: &mut Diagnostics<N>,
) -> LawStep<N> {
    let z = s.link.z;
    diagnostics.lyapunov = estimate.inertia.map(|inertia| 0.5 * z.dot(&(inertia * z)));
    LawStep {
        command: estimate.h + s.m.force - gain * z + link.robust(&z),
        adaptation: z,
    }
}

impl<const N: usize> Law<N> {
    /// The link settings every law has.
    pub(crate) fn link(&self) -> &LinkTerms<N> {
        match self {
            Self::ConsistentSea(l) => &l.link,
            Self::LiteralSea(l) => &l.link,
            Self::ConsistentRigid(l) => &l.link,
            Self::LiteralRigid(l) => &l.link,
        }
    }

    /// The target impedance `D_d ė + K_d e = −τ_f`.
    pub fn target(&self) -> &ImpedanceTarget<N> {
        &self.link().target
    }

    /// The SEA the law drives; `None` for a rigid law.
    pub fn sea(&self) -> Option<&SeaModel<N>> {
        match self {
            Self::ConsistentSea(l) => Some(l.sea()),
            Self::LiteralSea(l) => Some(l.sea()),
            Self::ConsistentRigid(_) | Self::LiteralRigid(_) => None,
        }
    }

    /// The bound on each component of the command, if the law clips its output.
    pub fn output_limit(&self) -> Option<f64> {
        self.link().output_limit
    }

    /// The bound on each component's rate (per s), if the law limits its output's slew.
    pub fn output_slew_limit(&self) -> Option<f64> {
        self.link().output_slew_limit
    }

    /// Consistent or literal.
    pub fn form(&self) -> Form {
        match self {
            Self::ConsistentSea(_) | Self::ConsistentRigid(_) => Form::Consistent,
            Self::LiteralSea(_) | Self::LiteralRigid(_) => Form::Literal,
        }
    }

    /// The measurement checks of the law: an SEA law needs the actuator state; the literal
    /// SEA law (A9 is defined in task coordinates only, [`docs/math.md`](crate::math) §3.1) refuses a joint
    /// transmission.
    pub(crate) fn check(&self, m: &Measurement<N>) -> Result<(), ControlError> {
        match self {
            Self::ConsistentSea(_) | Self::LiteralSea(_) if m.actuator.is_none() => {
                Err(ControlError::MissingActuatorState)
            }
            Self::LiteralSea(_) if m.transmission().is_some() => {
                Err(ControlError::LiteralNeedsTaskLevelSea)
            }
            _ => Ok(()),
        }
    }

    /// The contact-onset schedule of `K_1` (the consistent laws only: the literal laws keep
    /// A9 and A15 as printed).
    pub fn contact_onset(&self) -> Option<&ContactOnset<N>> {
        match self {
            Self::ConsistentSea(l) => l.contact_onset(),
            Self::ConsistentRigid(l) => l.contact_onset(),
            Self::LiteralSea(_) | Self::LiteralRigid(_) => None,
        }
    }

    /// The law stage of one step: the command and the adaptation signal; an SEA law advances
    /// its loop `actuator` (the step's copy of it) in place, and every law writes its own
    /// fields of `diagnostics`. An SEA law reads the actuator state (present: see
    /// [`Law::check`]); without it the error leaves both untouched.
    pub(crate) fn step(
        &self,
        s: &Signals<'_, N>,
        estimate: &Estimate<N>,
        actuator: &mut ActuatorLoop<N>,
        diagnostics: &mut Diagnostics<N>,
    ) -> Result<LawStep<N>, ControlError> {
        let act = || {
            s.m.actuator
                .as_ref()
                .ok_or(ControlError::MissingActuatorState)
        };
        Ok(match self {
            Self::ConsistentSea(l) => l.step(s, act()?, estimate, actuator, diagnostics),
            Self::LiteralSea(l) => l.step(s, act()?, estimate, actuator, diagnostics),
            Self::ConsistentRigid(l) => l.step(s, estimate, diagnostics),
            Self::LiteralRigid(l) => l.step(s, estimate, diagnostics),
        })
    }

    /// The signal the weights adapt on (update (17), [`docs/math.md`](crate::math) §4), where
    /// it is known before the compensation: `z` (every law but the literal SEA law) is a link
    /// signal; `η` of the literal SEA law is known from the second step on, against the
    /// command filter of the step before (`None` at the first step, whose `ϑ_d(0)` needs `h`,
    /// and without the actuator state). The same bits as [`LawStep::adaptation`], so that the
    /// compensation can stage the update with its estimate.
    pub(crate) fn early_adaptation(
        &self,
        s: &Signals<'_, N>,
        actuator: &ActuatorLoop<N>,
    ) -> Option<SVector<f64, N>> {
        match self {
            Self::LiteralSea(l) => {
                s.m.actuator
                    .as_ref()
                    .and_then(|act| l.sea.running_eta(act, actuator))
            }
            Self::ConsistentSea(_) | Self::ConsistentRigid(_) | Self::LiteralRigid(_) => {
                Some(s.link.z)
            }
        }
    }

    /// `ϑ_d(0)` for an SEA law (`None` for a rigid one).
    pub(crate) fn initial_actuator_position(
        &self,
        s: &Signals<'_, N>,
        h: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        self.sea()
            .map(|sea| consistent_sea::initial_position(sea, s.m, h, s))
    }
}
