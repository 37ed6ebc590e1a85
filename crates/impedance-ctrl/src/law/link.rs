//! What every law shares: the target impedance, the link gain `K_1`, the link signals
//! `e, ė, A, Ȧ, z` ([`docs/math.md`](crate::math) §2) and the options of the link loop.

use nalgebra::{SMatrix, SVector};

use crate::ControlError;
use crate::compensation::CompensationInput;
use crate::config::{ImpedanceConfig, RobustConfig, RobustShape};
use crate::impedance::ImpedanceTarget;
use crate::matrix_spec::{MatrixSpec, non_negative, positive};
use crate::signals::{Measurement, Reference};

/// The validated link settings of a law (the same in every law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkTerms<const N: usize> {
    pub(crate) target: ImpedanceTarget<N>,
    pub(crate) k1: SMatrix<f64, N, N>,
    pub(crate) force_rate_time_constant: f64,
    pub(crate) robust: Option<RobustConfig>,
    pub(crate) output_limit: Option<f64>,
    pub(crate) output_slew_limit: Option<f64>,
    pub(crate) start_blend: Option<f64>,
    pub(crate) force_feedback: bool,
}

/// The link settings as a config writes them (fields of every law config, named as there).
pub(crate) struct LinkSettings<'a> {
    pub(crate) impedance: &'a ImpedanceConfig,
    pub(crate) k1: &'a MatrixSpec,
    pub(crate) force_rate_time_constant: f64,
    pub(crate) robust: Option<RobustConfig>,
    pub(crate) output_limit: Option<f64>,
    pub(crate) output_slew_limit: Option<f64>,
    pub(crate) start_blend: Option<f64>,
    pub(crate) force_feedback: bool,
}

impl LinkSettings<'_> {
    /// Validates the settings; each failure names its field.
    pub(crate) fn validate<const N: usize>(&self) -> Result<LinkTerms<N>, ControlError> {
        let stiffness = self.impedance.stiffness.spd::<N>("impedance.stiffness")?;
        let damping = self.impedance.damping.spd::<N>("impedance.damping")?;
        let target = ImpedanceTarget::new(stiffness, damping)
            .ok_or_else(|| ControlError::config("impedance.damping", "must be invertible"))?;
        let k1 = self.k1.spd::<N>("gains.k1")?;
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
        Ok(LinkTerms {
            target,
            k1,
            force_rate_time_constant: positive(
                "force_rate_time_constant",
                self.force_rate_time_constant,
            )?,
            robust,
            output_limit: self
                .output_limit
                .map(|l| positive("output_limit", l))
                .transpose()?,
            output_slew_limit: self
                .output_slew_limit
                .map(|l| positive("output_slew_limit", l))
                .transpose()?,
            start_blend: self
                .start_blend
                .map(|d| positive("start_blend", d))
                .transpose()?,
            force_feedback: self.force_feedback,
        })
    }
}

/// A command after the output limits of [`LinkTerms::limit_output`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LimitedOutput<const N: usize> {
    pub(crate) command: SVector<f64, N>,
    pub(crate) saturated: bool,
    pub(crate) slew_limited: bool,
}

impl<const N: usize> LinkTerms<N> {
    /// The output limits on the request `c` after the command `last` of the step before, `dt`
    /// earlier: `τ_i = clamp(clamp(c_i, last_i − ρΔt, last_i + ρΔt), −τ_max, τ_max)` per
    /// entry, with `ρ` the slew limit and `τ_max` the level limit (each infinite when unset).
    pub(crate) fn limit_output(
        &self,
        c: &SVector<f64, N>,
        last: &SVector<f64, N>,
        dt: f64,
    ) -> LimitedOutput<N> {
        let step = self.output_slew_limit.map_or(f64::INFINITY, |r| r * dt);
        let level = self.output_limit.unwrap_or(f64::INFINITY);
        let slewed = c.zip_map(last, |c, l| c.clamp(l - step, l + step));
        let command = slewed.map(|v| v.clamp(-level, level));
        LimitedOutput {
            command,
            saturated: command != slewed,
            slew_limited: slewed != *c,
        }
    }
}

/// The link-side signals of one step ([`docs/math.md`](crate::math) §2).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinkSignals<const N: usize> {
    /// `e = x − x_d`.
    pub(crate) e: SVector<f64, N>,
    /// `ė`.
    pub(crate) e_dot: SVector<f64, N>,
    /// `z = ẋ − A`.
    pub(crate) z: SVector<f64, N>,
    /// `Z = [x, ẋ, A, Ȧ]`, where the compensation is evaluated.
    pub(crate) input: CompensationInput<N>,
}

impl<const N: usize> LinkTerms<N> {
    /// `e, ė`, `A = ẋ_d − T e + τ_rl`, `Ȧ = ẍ_d − T ė + τ̇_rl`, `z = ẋ − A`, with `τ̇_rl`
    /// from the force rate `rate` (the estimation stage's `τ̇_f`).
    pub(crate) fn signals(
        &self,
        m: &Measurement<N>,
        r: &Reference<N>,
        rate: &SVector<f64, N>,
    ) -> LinkSignals<N> {
        let target = &self.target;
        let e = m.x - r.x;
        let e_dot = m.x_dot - r.x_dot;
        let a = r.x_dot - target.t * e + target.tau_rl(&m.force);
        let a_dot = r.x_ddot - target.t * e_dot + target.tau_rl(rate);
        LinkSignals {
            e,
            e_dot,
            z: m.x_dot - a,
            input: CompensationInput {
                q: m.x,
                q_dot: m.x_dot,
                a,
                a_dot,
            },
        }
    }

    /// The robust term `−K_q ψ(s)` (B5), zero without one.
    pub(crate) fn robust(&self, s: &SVector<f64, N>) -> SVector<f64, N> {
        self.robust.map_or_else(SVector::zeros, |r| r.term(s))
    }
}
