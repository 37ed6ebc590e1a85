//! The estimation stage: raw samples in, the laws' signals out ([`docs/math.md`](crate::math) §6).

use nalgebra::SVector;

use super::ValueAndRate;
use super::contact::{ContactConfig, ContactDetector};
use super::error::{EstimationError, finite, period, positive, unavailable};
use super::model_observer::{LinkDrive, ModelObserver};
use super::observer::{AlphaBeta, AlphaBetaGamma};
use super::tare::BiasTare;
use crate::signals::{ActuatorState, Measurement, Transmission};
use crate::{CommandFilter, ForceRate};

/// Where the velocities `ẋ`, `ϑ̇` come from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum VelocitySource {
    /// The sample's measured velocities, passed through unchanged (and the positions too).
    Measured,
    /// The backward difference `ẏ_k = (y_k − y_{k−1})/dt` of each position (0 at the first
    /// sample, the robot starting at rest), positions passed through: the baseline a lab
    /// starts with, not the answer. On an encoder of step `δ` its noise is a count per period
    /// (`δ/dt`), and it lags by half a period ([`docs/math.md`](crate::math) §6.1).
    BackwardDifference,
    /// Estimated from the positions by the α-β-γ observer of bandwidth `ω`, which also
    /// filters the positions ([`docs/math.md`](crate::math) §6.1, §6.5: in the loop the motor
    /// side takes 3000 rad/s on `lab` encoders).
    Observed {
        /// `ω` (rad/s).
        bandwidth: f64,
    },
    /// The link's velocity from the model-driven observer of bandwidth `ω` ([`ModelObserver`]:
    /// the α-β observer predicting with the link model's acceleration for the measured
    /// actuation and contact force), positions passed through. For the link only; the stage
    /// then takes the model with each sample ([`EstimationStage::step_with_model`]), which the
    /// controller gives when its compensation has a model and its law drives an SEA
    /// ([`docs/math.md`](crate::math) §6.1, §6.5: 100 rad/s on `lab` encoders).
    Model {
        /// `ω` (rad/s).
        bandwidth: f64,
    },
}

/// Where `τ_f` and `τ̇_f` come from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum ForceSource {
    /// The (tared) force unfiltered, its rate from the first-order filtered derivative
    /// [`ForceRate`] with time constant `τ_c` (s): the laws' behaviour without the stage.
    Raw {
        /// `τ_c` (s, > 0).
        rate_time_constant: f64,
    },
    /// Force and rate from the α-β observer of this bandwidth (rad/s) ([`docs/math.md`](crate::math) §6.1;
    /// 25 rad/s suits the `lab` sensor, 10 rad/s the `harsh`).
    Observed {
        /// `ω` (rad/s).
        bandwidth: f64,
    },
    /// The (tared, gated) force through the second-order low-pass `ω²/(s² + 2ζωs + ω²)`
    /// (the linear [`CommandFilter`], discretised exactly for the force held over each
    /// sample), its rate from [`ForceRate`] with time constant `τ_c` of the *filtered* force.
    /// The laws then render the filtered target `D_d ė + K_d e = −F(s)τ_f`, and the SEA laws'
    /// virtual control carries the sensor's noise above `ω` attenuated by `(ω/s)²`. Against a
    /// wall of stiffness `k_w` that target needs `ω ≳ (k_w − 4ζ²K_d)/(2ζD_d)` with ideal inner
    /// loops, and about five times that in the measured loop ([`docs/math.md`](crate::math)
    /// §6.5).
    Filtered {
        /// `ω` (rad/s, > 0).
        bandwidth: f64,
        /// `ζ` (> 0).
        damping: f64,
        /// `τ_c` (s, > 0).
        rate_time_constant: f64,
    },
}

/// The estimation stage's configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EstimationConfig {
    /// The link's velocity `ẋ`: measured or estimated (and the actuator's, unless
    /// [`Self::actuator_velocities`] says otherwise).
    pub velocities: VelocitySource,
    /// The actuator's velocity `ϑ̇`, when it comes from elsewhere than the link's: a motor
    /// encoder is often finer than the link's, or the rig measures one rate and not the other.
    /// `None`: as [`Self::velocities`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub actuator_velocities: Option<VelocitySource>,
    /// Force raw or filtered.
    pub force: ForceSource,
    /// The bias tare's window at start (s), in free space ([`BiasTare`]); `None`: no tare.
    #[cfg_attr(feature = "serde", serde(default))]
    pub tare_window: Option<f64>,
    /// Contact detection on the tared force ([`ContactDetector`]); `None`: none.
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact: Option<ContactConfig>,
    /// With a contact detector: hand the laws a zero force (and rate) while it reports free
    /// space, so that the sensor's noise does not drive them there ([`docs/math.md`](crate::math)
    /// §6.5); `false` by default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub gate_force: bool,
}

impl EstimationConfig {
    /// The stage that changes nothing: measured velocities, the raw force, its rate from
    /// [`ForceRate`] with `τ_c`, no tare and no contact detection. With it the laws behave
    /// bit for bit as without the stage.
    pub fn pass_through(rate_time_constant: f64) -> Self {
        Self {
            velocities: VelocitySource::Measured,
            actuator_velocities: None,
            force: ForceSource::Raw { rate_time_constant },
            tare_window: None,
            contact: None,
            gate_force: false,
        }
    }
}

/// The actuator part of a raw sample: `ϑ`, if measured `ϑ̇`, and for SEAs on the joints the
/// joint angles and Jacobian as read ([`Transmission`], passed to the law as given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawActuator<const N: usize> {
    /// Actuator position `ϑ` as read (quantised).
    pub position: SVector<f64, N>,
    /// Measured `ϑ̇`, when the rig measures it.
    pub velocity: Option<SVector<f64, N>>,
    /// Where the SEAs act on the joints: the measured joint angles and `J` at them; `None`
    /// for the task-level SEA.
    pub transmission: Option<Transmission<N>>,
}

/// One raw sample: what the rig reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawSample<const N: usize> {
    /// Link position `x` as read (e.g. the forward kinematics of quantised joint angles).
    pub position: SVector<f64, N>,
    /// Measured `ẋ`, when the rig measures it.
    pub velocity: Option<SVector<f64, N>>,
    /// The SEA's actuator, `None` for a rigid robot.
    pub actuator: Option<RawActuator<N>>,
    /// The force sensor's reading.
    pub force: SVector<f64, N>,
}

impl<const N: usize> RawSample<N> {
    /// The sample of a measurement: its positions, force and actuator, with its velocities
    /// when `with_velocities` (a rig that measures them), else none (positions only).
    pub fn of(m: &Measurement<N>, with_velocities: bool) -> Self {
        Self {
            position: m.x,
            velocity: with_velocities.then_some(m.x_dot),
            actuator: m.actuator.map(|a| RawActuator {
                position: a.theta,
                velocity: with_velocities.then_some(a.theta_dot),
                transmission: a.transmission,
            }),
            force: m.force,
        }
    }
}

/// The estimated actuator state `ϑ`, `ϑ̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorEstimate<const N: usize> {
    /// `ϑ`.
    pub position: SVector<f64, N>,
    /// `ϑ̇`.
    pub velocity: SVector<f64, N>,
}

/// What the stage gives the laws at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate<const N: usize> {
    /// `x`.
    pub position: SVector<f64, N>,
    /// `ẋ`.
    pub velocity: SVector<f64, N>,
    /// `ϑ`, `ϑ̇` (when the sample has an actuator).
    pub actuator: Option<ActuatorEstimate<N>>,
    /// `τ_f` (tared, filtered as configured).
    pub force: SVector<f64, N>,
    /// `τ̇_f`.
    pub force_rate: SVector<f64, N>,
    /// The time in contact ([`ContactDetector`]): `None` out of contact or without a
    /// detector, `0` at onset. The contact-onset schedule takes it as its clock.
    pub contact: Option<f64>,
}

impl<const N: usize> Estimate<N> {
    /// The measurement the laws take: the estimated positions, rates and force, with the
    /// transmission of the sample it was estimated from.
    pub fn measurement(&self, sample: &RawSample<N>) -> Measurement<N> {
        Measurement {
            x: self.position,
            x_dot: self.velocity,
            actuator: self.actuator.map(|a| ActuatorState {
                theta: a.position,
                theta_dot: a.velocity,
                transmission: sample.actuator.and_then(|r| r.transmission),
            }),
            force: self.force,
        }
    }
}

/// How one position channel (link or actuator) is estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PositionChannel<const N: usize> {
    Measured,
    /// The previous position (`None` before the first sample).
    Differenced(Option<SVector<f64, N>>),
    Observed(AlphaBetaGamma<N>),
    Modelled(ModelObserver<N>),
}

impl<const N: usize> PositionChannel<N> {
    /// The channel for `source`; a bad bandwidth is reported on `field`.
    fn new(source: VelocitySource, field: &'static str) -> Result<Self, EstimationError> {
        let bad_bandwidth = |_| EstimationError::Config {
            field,
            rule: "must be finite and > 0",
        };
        Ok(match source {
            VelocitySource::Measured => Self::Measured,
            VelocitySource::BackwardDifference => Self::Differenced(None),
            VelocitySource::Observed { bandwidth } => {
                Self::Observed(AlphaBetaGamma::new(bandwidth).map_err(bad_bandwidth)?)
            }
            VelocitySource::Model { bandwidth } => {
                Self::Modelled(ModelObserver::new(bandwidth).map_err(bad_bandwidth)?)
            }
        })
    }

    /// `(position, velocity)` at the sample, the channel advanced to it in place (on error
    /// unchanged); the model observer also takes the link's `drive` and the contact force
    /// `contact_force`.
    fn update(
        &mut self,
        position: &SVector<f64, N>,
        velocity: Option<&SVector<f64, N>>,
        field: &'static str,
        dt: f64,
        drive: Option<&LinkDrive<'_, N>>,
        contact_force: &SVector<f64, N>,
    ) -> Result<ValueAndRate<N>, EstimationError> {
        match self {
            Self::Measured => {
                let v = velocity.ok_or(EstimationError::MissingVelocity { field })?;
                Ok((*position, *v))
            }
            Self::Differenced(last) => {
                let rate = last.map_or_else(SVector::zeros, |l| (position - l) / dt);
                *last = Some(*position);
                Ok((*position, rate))
            }
            Self::Observed(o) => {
                let (x, next) = o.update(position, dt)?;
                *o = next;
                Ok((x[0], x[1]))
            }
            Self::Modelled(o) => {
                let drive = drive.ok_or(unavailable(
                    "this step was given no link model (`EstimationStage::step_with_model`)",
                ))?;
                let ((_, v), next) = o.update(
                    drive.model,
                    position,
                    &(drive.actuation - contact_force),
                    dt,
                )?;
                *o = next;
                Ok((*position, v))
            }
        }
    }
}

/// How the force channel is estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ForceChannel<const N: usize> {
    Raw(ForceRate<N>),
    Observed(AlphaBeta<N>),
    Filtered(CommandFilter<N>, ForceRate<N>),
}

impl<const N: usize> ForceChannel<N> {
    fn new(source: ForceSource) -> Result<Self, EstimationError> {
        let rate = |tau_c: f64| {
            positive(
                tau_c,
                "force.rate_time_constant",
                "must be finite and > 0 s",
            )
            .map(ForceRate::new)
        };
        Ok(match source {
            ForceSource::Raw { rate_time_constant } => Self::Raw(rate(rate_time_constant)?),
            ForceSource::Observed { bandwidth } => Self::Observed(
                AlphaBeta::new(bandwidth).map_err(|_| EstimationError::Config {
                    field: "force.bandwidth",
                    rule: "must be finite and > 0",
                })?,
            ),
            ForceSource::Filtered {
                bandwidth,
                damping,
                rate_time_constant,
            } => Self::Filtered(
                CommandFilter::new(
                    positive(bandwidth, "force.bandwidth", "must be finite and > 0")?,
                    positive(damping, "force.damping", "must be finite and > 0")?,
                ),
                rate(rate_time_constant)?,
            ),
        })
    }

    /// `(τ_f, τ̇_f)` at the sample, the channel advanced to it in place (on error unchanged).
    fn update(&mut self, f: &SVector<f64, N>, dt: f64) -> Result<ValueAndRate<N>, EstimationError> {
        match self {
            Self::Raw(rate) => {
                let (r, next) = rate.estimate(f, dt);
                *rate = next;
                Ok((*f, r))
            }
            Self::Observed(o) => {
                let (x, next) = o.update(f, dt)?;
                *o = next;
                Ok((x[0], x[1]))
            }
            Self::Filtered(filter, rate) => {
                // The filter's state after the sample, `p_{k+1} = Φ p_k + Γ f_k`: the
                // low-pass of the force up to and including this sample.
                filter.step(f, dt);
                let filtered = filter.current().map_or(*f, |(p, _)| p);
                let (r, next) = rate.estimate(&filtered, dt);
                *rate = next;
                Ok((filtered, r))
            }
        }
    }
}

/// The estimation stage: bias tare, force filter, position observers and contact detector,
/// advanced together by [`EstimationStage::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationStage<const N: usize> {
    config: EstimationConfig,
    link: PositionChannel<N>,
    actuator: PositionChannel<N>,
    force: ForceChannel<N>,
    tare: Option<BiasTare<N>>,
    contact: Option<ContactDetector<N>>,
}

impl<const N: usize> EstimationStage<N> {
    /// The stage for `config`, not yet started; every value is checked.
    pub fn new(config: EstimationConfig) -> Result<Self, EstimationError> {
        let actuator = config.actuator_velocities.unwrap_or(config.velocities);
        if matches!(actuator, VelocitySource::Model { .. }) {
            return Err(EstimationError::Config {
                field: "actuator_velocities",
                rule: "the model observer is the link's: give the actuator a source of its own",
            });
        }
        Ok(Self {
            config,
            link: PositionChannel::new(config.velocities, "velocities.bandwidth")?,
            actuator: PositionChannel::new(actuator, "actuator_velocities.bandwidth")?,
            force: ForceChannel::new(config.force)?,
            tare: config.tare_window.map(BiasTare::new).transpose()?,
            contact: config.contact.map(ContactDetector::new).transpose()?,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &EstimationConfig {
        &self.config
    }

    /// Whether the stage estimates the link's velocity from its model, and so takes the model
    /// with each sample ([`Self::step_with_model`]).
    pub fn needs_link_model(&self) -> bool {
        matches!(self.link, PositionChannel::Modelled(_))
    }

    /// Whether the stage detects contact ([`Estimate::contact`] then comes from its
    /// [`ContactDetector`]).
    pub fn detects_contact(&self) -> bool {
        self.contact.is_some()
    }

    /// The force sensor's bias estimate so far (`None` without a tare or before the first
    /// sample).
    pub fn bias(&self) -> Option<SVector<f64, N>> {
        self.tare.as_ref().and_then(BiasTare::bias)
    }

    /// Takes in the sample `s`, `dt` after the previous one, and returns the estimates. On
    /// error (a non-finite input or `dt ≤ 0`, a velocity to pass through that the sample
    /// lacks, an estimate that would not be finite) the stage is left untouched.
    /// A stage whose link velocity comes from the model ([`VelocitySource::Model`]) needs
    /// [`Self::step_with_model`] instead.
    pub fn step(&mut self, s: &RawSample<N>, dt: f64) -> Result<Estimate<N>, EstimationError> {
        Self::check_sample(s, dt)?;
        self.on_copy(|stage| stage.advance(s, dt, None))
    }

    /// [`Self::step`] with the link's model and its actuators' force at this sample, for the
    /// model observer ([`VelocitySource::Model`]; another stage ignores them).
    pub fn step_with_model(
        &mut self,
        s: &RawSample<N>,
        dt: f64,
        drive: &LinkDrive<'_, N>,
    ) -> Result<Estimate<N>, EstimationError> {
        Self::check_sample(s, dt)?;
        finite(&drive.actuation, "link drive")?;
        self.on_copy(|stage| stage.advance(s, dt, Some(drive)))
    }

    /// `advance` run on a copy of the stage, which replaces it only on success.
    fn on_copy(
        &mut self,
        advance: impl FnOnce(&mut Self) -> Result<Estimate<N>, EstimationError>,
    ) -> Result<Estimate<N>, EstimationError> {
        let mut next = *self;
        let estimate = advance(&mut next)?;
        *self = next;
        Ok(estimate)
    }

    /// The input checks of [`Self::step`]: `dt` finite and positive, every value of `s`
    /// finite.
    pub(crate) fn check_sample(s: &RawSample<N>, dt: f64) -> Result<(), EstimationError> {
        period(dt)?;
        finite(&s.position, "position")?;
        if let Some(v) = &s.velocity {
            finite(v, "velocity")?;
        }
        if let Some(a) = &s.actuator {
            finite(&a.position, "actuator.position")?;
            if let Some(v) = &a.velocity {
                finite(v, "actuator.velocity")?;
            }
        }
        finite(&s.force, "force")
    }

    /// [`Self::step`] on a sample that has passed [`Self::check_sample`] (or the controller's
    /// equivalent checks of a measurement), in place: the outputs are still checked, but on
    /// error the stage may be partly advanced (the public steps run it on a copy; the
    /// controller, on the step's copy of its state).
    pub(crate) fn advance(
        &mut self,
        s: &RawSample<N>,
        dt: f64,
        drive: Option<&LinkDrive<'_, N>>,
    ) -> Result<Estimate<N>, EstimationError> {
        let force = match &mut self.tare {
            Some(t) => {
                let (f, next) = t.update(&s.force, dt)?;
                *t = next;
                f
            }
            None => s.force,
        };
        let contact = match &mut self.contact {
            Some(d) => {
                let (clock, next) = d.update(&force, dt)?;
                *d = next;
                clock
            }
            None => None,
        };
        // The tared force, ungated: the model observer's contact force.
        let tared = force;
        let gated = self.config.gate_force && self.contact.is_some() && contact.is_none();
        let force = if gated { SVector::zeros() } else { force };
        let (force, force_rate) = self.force.update(&force, dt)?;
        let (position, velocity) = self.link.update(
            &s.position,
            s.velocity.as_ref(),
            "velocity",
            dt,
            drive,
            &tared,
        )?;
        let actuator = match &s.actuator {
            Some(a) => {
                let (position, velocity) = self.actuator.update(
                    &a.position,
                    a.velocity.as_ref(),
                    "actuator.velocity",
                    dt,
                    None,
                    &tared,
                )?;
                Some(ActuatorEstimate { position, velocity })
            }
            None => None,
        };
        let estimate = Estimate {
            position,
            velocity,
            actuator,
            force,
            force_rate,
            contact,
        };
        let outputs = [
            (&estimate.position, "position"),
            (&estimate.velocity, "velocity"),
            (&estimate.force, "force"),
            (&estimate.force_rate, "force_rate"),
        ];
        for (v, field) in outputs {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(EstimationError::NonFiniteOutput { field });
            }
        }
        if let Some(a) = &estimate.actuator
            && !(a.position.iter().chain(a.velocity.iter())).all(|x| x.is_finite())
        {
            return Err(EstimationError::NonFiniteOutput { field: "actuator" });
        }
        Ok(estimate)
    }
}
