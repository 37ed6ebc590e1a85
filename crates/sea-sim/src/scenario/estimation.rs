//! The controller's estimation stage for a scenario: matched to the rig's sensors unless the
//! scenario's `[estimation]` table (or a variant's `[overrides.<variant>.estimation]`) says
//! otherwise, key by key.
//!
//! The matched stage is what a lab would configure from its sensors' data sheets (never from
//! the plant's true signals): measured velocities pass through; a positions-only rig gets the
//! backward difference of the link position and the α-β-γ observer of the actuator's; a noisy
//! or quantised force sensor gets a contact detector whose thresholds sit above its noise
//! floor, and the force is gated to zero while it reports free space; a biased one gets a tare
//! over the first [`TARE_WINDOW`] s, which ends before the first contact of every scenario of
//! the family. On exact sensors it is the pass-through stage, and the laws run as without it.
//! The choices were made on the paper run on the `lab` rig (five noise seeds) and on the
//! tuning family, never on the gated one (`docs/math.md` §6.5, `docs/validation.md`).

use impedance_ctrl::estimation::{ContactConfig, EstimationConfig, ForceSource, VelocitySource};

use crate::rig::{SensorValues, VelocitySource as RigVelocities};

/// `ω` of the actuator position's α-β-γ observer (rad/s): the motor-side encoders are finer,
/// and the SEA laws' actuator loop (`K_2/M_p`, 40–240 rad/s) needs a rate with little lag.
pub const ACTUATOR_BANDWIDTH: f64 = 3000.0;
/// `τ_d` of the contact detector's low-pass (s).
pub const CONTACT_TIME_CONSTANT: f64 = 0.005;
/// The tare window at start, in free space (s).
pub const TARE_WINDOW: f64 = 0.5;

/// The stage matched to `sensors` for a law with force-rate time constant `tau_c` sampled
/// every `period` (s).
pub fn matched(sensors: &SensorValues, tau_c: f64, period: f64) -> EstimationConfig {
    // The link: the backward difference. The α-β-γ observer, the better estimator open loop
    // (docs/math.md §6.1), makes the NN law on the rigid robot diverge in the loop at every
    // bandwidth tried (300–2000 rad/s) where the difference holds it (§6.5).
    let (velocities, actuator_velocities) = match sensors.velocities {
        RigVelocities::Measured => (VelocitySource::Measured, None),
        RigVelocities::Estimated => (
            VelocitySource::BackwardDifference,
            Some(VelocitySource::Observed {
                bandwidth: ACTUATOR_BANDWIDTH,
            }),
        ),
    };
    let noisy = sensors.force_noise > 0.0 || sensors.force_resolution > 0.0;
    let force = ForceSource::Raw {
        rate_time_constant: tau_c,
    };
    // The resolution's rounding error is uniform: RMS q/√12 on top of the white noise.
    let floor = (sensors.force_noise.powi(2) + sensors.force_resolution.powi(2) / 12.0).sqrt();
    EstimationConfig {
        velocities,
        actuator_velocities,
        force,
        tare_window: (sensors.force_bias != 0.0).then_some(TARE_WINDOW),
        contact: noisy.then(|| ContactConfig::above_noise(floor, CONTACT_TIME_CONSTANT, period)),
        gate_force: noisy,
    }
}
