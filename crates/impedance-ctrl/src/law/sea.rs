//! What the SEA laws share: the actuator model `M_p ϑ̈ + K_p(ϑ − q_a) = τ`, the gains `K_2`,
//! `β_ϑ`, the command filter on `ϑ_d`, and the actuator errors `ϑ̃`, `η` ([`docs/math.md`](crate::math) §3).

use alloc::{format, string::ToString};
use nalgebra::{SMatrix, SVector};
use sea_dynamics::Sea;

use crate::ControlError;
use crate::command_filter::CommandFilter;
use crate::config::FilterConfig;
use crate::impedance::ImpedanceTarget;
use crate::matrix_spec::{MatrixSpec, positive};
use crate::signals::ActuatorState;

/// The SEA as the law knows it: `M_p`, `K_p` and `K_p⁻¹`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaModel<const N: usize> {
    /// The actuator parameters.
    pub sea: Sea<N>,
    /// `K_p⁻¹`.
    pub stiffness_inv: SMatrix<f64, N, N>,
}

/// The SEA's parameters in a law config: `M_p` and `K_p` (the paper: 1 and 60).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct SeaConfig {
    /// Actuator inertia `M_p`; the paper: 1.
    pub inertia: MatrixSpec,
    /// Spring stiffness `K_p`; the paper: 60.
    pub stiffness: MatrixSpec,
}

impl Default for SeaConfig {
    /// The paper's SEA (Appendix C): `M_p = I`, `K_p = 60 I`.
    fn default() -> Self {
        Self {
            inertia: 1.0.into(),
            stiffness: 60.0.into(),
        }
    }
}

impl SeaConfig {
    /// An SEA of inertia `M_p` and spring stiffness `K_p`.
    pub fn new(inertia: impl Into<MatrixSpec>, stiffness: impl Into<MatrixSpec>) -> Self {
        Self {
            inertia: inertia.into(),
            stiffness: stiffness.into(),
        }
    }

    /// `M_p`, `K_p` checked SPD, and `K_p⁻¹`.
    pub fn validate<const N: usize>(&self) -> Result<SeaModel<N>, ControlError> {
        let sea = Sea::new(
            self.inertia.spd::<N>("actuator.inertia")?,
            self.stiffness.spd::<N>("actuator.stiffness")?,
        )
        .map_err(|e| ControlError::config("actuator", e.to_string()))?;
        let stiffness_inv = sea
            .stiffness()
            .try_inverse()
            .ok_or_else(|| ControlError::config("actuator.stiffness", "must be invertible"))?;
        Ok(SeaModel { sea, stiffness_inv })
    }
}

/// The validated actuator part of an SEA law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeaTerms<const N: usize> {
    pub(crate) model: SeaModel<N>,
    pub(crate) k2: SMatrix<f64, N, N>,
    pub(crate) beta: f64,
    /// The command filter, configured and not started.
    pub(crate) filter: CommandFilter<N>,
}

/// The actuator settings as an SEA law config writes them.
pub(crate) struct SeaSettings<'a> {
    pub(crate) actuator: &'a SeaConfig,
    pub(crate) k2: &'a MatrixSpec,
    pub(crate) beta: f64,
    pub(crate) command_filter: &'a FilterConfig,
    pub(crate) expected_wall_stiffness: Option<f64>,
}

impl SeaSettings<'_> {
    /// Validates the settings for a law with impedance `target`.
    pub(crate) fn validate<const N: usize>(
        &self,
        target: &ImpedanceTarget<N>,
    ) -> Result<SeaTerms<N>, ControlError> {
        let model = self.actuator.validate::<N>()?;
        let k2 = self.k2.spd::<N>("gains.k2")?;
        let beta = positive("gains.beta", self.beta)?;
        let filter = self.command_filter.validate()?;
        // The linear filter must outrun the contact pole (docs/math.md §3.4). The time-optimal
        // filter follows its input's rate, so this bound does not apply to it; its stability
        // in contact is what the wall-stiffness sweep of `cargo xtask validate` measures.
        if let (Some(kw), None) = (
            self.expected_wall_stiffness,
            self.command_filter.acceleration_limit,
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
        let mut command_filter = CommandFilter::new(filter.omega, filter.zeta);
        if let Some(a) = filter.acceleration_limit {
            command_filter = command_filter
                .with_acceleration_limit(a)
                .with_acceleration_feedforward(filter.acceleration_feedforward);
            if let Some(j) = filter.jerk_limit {
                command_filter = command_filter.with_jerk_limit(j);
            }
        }
        Ok(SeaTerms {
            model,
            k2,
            beta,
            filter: command_filter,
        })
    }
}

/// The evolving state of an SEA law, replaced as a whole when a step commits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ActuatorLoop<const N: usize> {
    /// The command filter once started (at the first step, on `ϑ_d(0)`).
    pub(crate) filter: Option<CommandFilter<N>>,
    /// `e(0)`, captured at the first step (A9).
    pub(crate) e0: Option<SVector<f64, N>>,
    /// `∫(e − ϑ̃) dt` of A9.
    pub(crate) integral_e: SVector<f64, N>,
    /// `∫(z − η) dt` of the literal Lyapunov function A1.
    pub(crate) integral_z: SVector<f64, N>,
}

impl<const N: usize> Default for ActuatorLoop<N> {
    fn default() -> Self {
        Self {
            filter: None,
            e0: None,
            integral_e: SVector::zeros(),
            integral_z: SVector::zeros(),
        }
    }
}

/// The actuator errors of one sample (actuator coordinates).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ActuatorSignals<const N: usize> {
    /// `ϑ_d`.
    pub(crate) theta_d: SVector<f64, N>,
    /// `ϑ̃ = ϑ − ϑ_d`.
    pub(crate) theta_tilde: SVector<f64, N>,
    /// `ϑ̃̇ = ϑ̇ − ϑ̇_d`.
    pub(crate) theta_tilde_dot: SVector<f64, N>,
    /// `η = ϑ̃̇ + β_ϑ ϑ̃`.
    pub(crate) eta: SVector<f64, N>,
}

impl<const N: usize> SeaTerms<N> {
    /// The errors against the loop's command filter `filter`, started first, at the first
    /// step, at `start` (the actuator's `ϑ_d(0)`, computed only then), and the filter, for
    /// the law to advance ([`CommandFilter::step`]).
    pub(crate) fn errors<'f>(
        &self,
        act: &ActuatorState<N>,
        filter: &'f mut Option<CommandFilter<N>>,
        start: impl FnOnce() -> SVector<f64, N>,
    ) -> (ActuatorSignals<N>, &'f mut CommandFilter<N>) {
        let filter = filter.get_or_insert_with(|| self.filter.started_at(&start()));
        (self.errors_against(act, filter), filter)
    }

    /// `η` of the step, where it is known before the link compensation: against the running
    /// filter of `state` (from the second step on; `None` at the first, whose `ϑ_d(0)` needs
    /// `h`). The same bits as [`SeaTerms::errors`] give.
    pub(crate) fn running_eta(
        &self,
        act: &ActuatorState<N>,
        state: &ActuatorLoop<N>,
    ) -> Option<SVector<f64, N>> {
        state
            .filter
            .as_ref()
            .map(|filter| self.errors_against(act, filter).eta)
    }

    /// The errors against `filter`.
    fn errors_against(
        &self,
        act: &ActuatorState<N>,
        filter: &CommandFilter<N>,
    ) -> ActuatorSignals<N> {
        let (theta_d, theta_d_dot) = filter
            .current()
            .unwrap_or((SVector::zeros(), SVector::zeros()));
        let theta_tilde = act.theta - theta_d;
        let theta_tilde_dot = act.theta_dot - theta_d_dot;
        ActuatorSignals {
            theta_d,
            theta_tilde,
            theta_tilde_dot,
            eta: theta_tilde_dot + theta_tilde * self.beta,
        }
    }

    /// `½ ηᵀ M_p η`, the actuator's part of either Lyapunov function.
    pub(crate) fn actuator_energy(&self, eta: &SVector<f64, N>) -> f64 {
        0.5 * eta.dot(&(self.model.sea.inertia() * eta))
    }
}

impl FilterConfig {
    /// The filter's settings checked: `ω_n, ζ > 0`, a positive acceleration limit, `κ ∈ [0, 1]`
    /// and a positive jerk limit only with the limit, and `ζ = 1` with it.
    pub(crate) fn validate(&self) -> Result<FilterConfig, ControlError> {
        let filter = FilterConfig {
            omega: positive("command_filter.omega", self.omega)?,
            zeta: positive("command_filter.zeta", self.zeta)?,
            acceleration_limit: self
                .acceleration_limit
                .map(|a| positive("command_filter.acceleration_limit", a))
                .transpose()?,
            acceleration_feedforward: self.acceleration_feedforward,
            jerk_limit: self
                .jerk_limit
                .map(|j| positive("command_filter.jerk_limit", j))
                .transpose()?,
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
        if filter.jerk_limit.is_some() && filter.acceleration_limit.is_none() {
            return Err(ControlError::config(
                "command_filter.jerk_limit",
                "needs acceleration_limit (only the time-optimal filter limits its jerk)",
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
        Ok(filter)
    }
}
