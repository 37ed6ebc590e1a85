//! The estimation stage's step allocates nothing, with every part on: the binary's counting
//! global allocator (`allocation-counter`'s, which counts the calling thread's allocations)
//! watches it (as `allocation.rs` does for the controller's step).

use crate::common::allocations_during;
use impedance_ctrl::estimation::{
    ContactConfig, EstimationConfig, EstimationStage, ForceSource, RawActuator, RawSample,
    VelocitySource,
};
use nalgebra::Vector2;

/// Three blocks of 100 steps through a contact (tare, observers, detector all on; the force
/// observed, then filtered): the
/// fewest allocations a block made is zero (the best of three tolerates a rare one-off
/// allocation outside the stage, as in `allocation.rs`).
#[test]
fn stage_step_allocates_nothing() {
    for force in [
        ForceSource::Observed { bandwidth: 25.0 },
        ForceSource::Filtered {
            bandwidth: 150.0,
            damping: 1.0,
            rate_time_constant: 0.2,
        },
    ] {
        stage_with_force_allocates_nothing(force);
    }
}

fn stage_with_force_allocates_nothing(force: ForceSource) {
    let mut stage = EstimationStage::new(EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth: 100.0 },
        actuator_velocities: None,
        force,
        tare_window: Some(0.01),
        contact: Some(ContactConfig {
            on: 0.5,
            off: 0.2,
            dwell: 0.002,
            time_constant: 0.005,
        }),
        gate_force: false,
    })
    .unwrap();
    let sample = |k: usize| {
        let t = k as f64 * 1e-3;
        RawSample {
            position: Vector2::new(t.cos(), t.sin()),
            velocity: None,
            actuator: Some(RawActuator {
                position: Vector2::new(t, 0.0),
                velocity: None,
                transmission: None,
            }),
            force: Vector2::new(0.0, if (k / 30) % 2 == 1 { 2.0 } else { 0.0 }),
        }
    };
    stage.step(&sample(0), 1e-3).unwrap();
    let mut contacts = 0;
    let fewest = (0..3)
        .map(|b| {
            allocations_during(|| {
                for k in 1..=100 {
                    let e = std::hint::black_box(stage.step(&sample(b * 100 + k), 1e-3).unwrap());
                    contacts += usize::from(e.contact == Some(0.0));
                }
            })
        })
        .min()
        .unwrap();
    assert!(contacts > 0, "the run passes through contact onsets");
    assert_eq!(fewest, 0);
}
