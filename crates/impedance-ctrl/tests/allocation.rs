//! The control step allocates nothing: the binary's counting global allocator
//! (`allocation-counter`'s, which counts the calling thread's allocations) watches `step`.

use crate::common;
use crate::common::allocations_during;

use impedance_ctrl::estimation::{EstimationConfig, VelocitySource};
use impedance_ctrl::{
    ActuatorState, Form, ImpedanceController, JointSpace, Measurement, ModelCompensation,
    NnCompensation, Reference, Transmission,
};
use nalgebra::{Matrix2, Vector2};

/// Runs three blocks of 100 steps after a warm-up step and returns the fewest allocations a
/// block made. An allocation in `step` shows in every block (at least 100 each); the best of
/// three only tolerates a rare one-off 16-byte allocation outside the controller, seen on this
/// thread now and then on the first run of a freshly built binary and not reproducible.
fn allocations_of_steps<L: impedance_ctrl::LinkCompensation<2>>(
    c: &mut ImpedanceController<L, 2>,
    transmission: Option<Transmission<2>>,
) -> usize {
    let sea = c.law().sea().is_some();
    let mut m = Measurement {
        x: Vector2::new(0.85, 0.1),
        x_dot: Vector2::new(0.01, -0.02),
        actuator: sea.then_some(ActuatorState {
            theta: Vector2::new(0.9, 0.2),
            theta_dot: Vector2::zeros(),
            transmission,
        }),
        force: Vector2::new(0.0, 1.5),
    };
    let r = Reference {
        x: Vector2::new(1.0, 0.0),
        x_dot: Vector2::new(0.1, 0.2),
        x_ddot: Vector2::zeros(),
    };
    c.step(&m, &r, 1e-3).unwrap();
    (0..3)
        .map(|_| {
            allocations_during(|| {
                for k in 0..100 {
                    m.x[0] += 1e-5 * k as f64;
                    std::hint::black_box(c.step(&m, &r, 1e-3).unwrap());
                }
            })
        })
        .min()
        .expect("three blocks")
}

#[test]
fn every_law_steps_without_allocating() {
    // The joint-SEA path: the paper arm's joint angles near the start and its Jacobian there.
    let joint = Transmission {
        link_position: Vector2::new(-0.95, 2.49),
        jacobian: Matrix2::new(0.17, 0.73, 0.74, 0.99),
    };
    for form in [Form::Consistent, Form::Literal] {
        for sea in [true, false] {
            // The literal SEA law refuses a joint transmission (tests/joint_sea.rs).
            let transmissions: &[Option<Transmission<2>>] = if sea && form == Form::Consistent {
                &[None, Some(joint)]
            } else {
                &[None]
            };
            for &t in transmissions {
                let params = common::config(form, sea).validate::<2>().unwrap();
                let mut model =
                    ImpedanceController::new(params, ModelCompensation::new(common::task()));
                let joint = t.is_some();
                assert_eq!(
                    allocations_of_steps(&mut model, t),
                    0,
                    "model {form:?} sea={sea} joint={joint}"
                );
                if sea && form == Form::Consistent {
                    // The link's velocity from the model observer (the drive built each step).
                    let mut observed =
                        ImpedanceController::new(params, ModelCompensation::new(common::task()))
                            .with_estimation(EstimationConfig {
                                velocities: VelocitySource::Model { bandwidth: 100.0 },
                                actuator_velocities: Some(VelocitySource::Observed {
                                    bandwidth: 3000.0,
                                }),
                                ..EstimationConfig::pass_through(0.2)
                            })
                            .unwrap();
                    assert_eq!(
                        allocations_of_steps(&mut observed, t),
                        0,
                        "model observer joint={joint}"
                    );
                }
                let nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
                let mut plain = ImpedanceController::new(params, nn.clone());
                assert_eq!(
                    allocations_of_steps(&mut plain, t),
                    0,
                    "nn {form:?} sea={sea} joint={joint}"
                );
                // The weight norms, recorded on request, allocate nothing either.
                let mut nn = ImpedanceController::new(params, nn).record_weight_norms(true);
                assert_eq!(
                    allocations_of_steps(&mut nn, t),
                    0,
                    "nn {form:?} sea={sea} joint={joint}"
                );
                let on_joints = JointSpace::new(
                    common::task(),
                    NnCompensation::<2, 9>::new(&common::nn_config()).unwrap(),
                );
                let mut on_joints = ImpedanceController::new(params, on_joints);
                assert_eq!(
                    allocations_of_steps(&mut on_joints, t),
                    0,
                    "nn on the joints {form:?} sea={sea} joint={joint}"
                );
            }
        }
    }
}

/// The counter works: a `Vec` allocation is seen (else the test above could not fail).
#[test]
fn the_counter_sees_an_allocation() {
    assert!(
        allocations_during(|| {
            std::hint::black_box(vec![1u8; 16]);
        }) > 0
    );
}

/// The bounded-effort settings allocate nothing either: the acceleration-limited
/// (time-optimal) command filter with acceleration feedforward and the contact-onset schedule
/// (the measurement above is in contact).
#[test]
fn the_time_optimal_filter_steps_without_allocating() {
    let mut cfg = common::config(Form::Consistent, true);
    cfg.command_filter = impedance_ctrl::FilterConfig::time_optimal(50.0, 320.0, 0.6);
    cfg.contact_onset = Some(impedance_ctrl::ContactOnsetConfig::new(20.0, 0.03));
    let params = cfg.validate::<2>().unwrap();
    let mut model = ImpedanceController::new(params, ModelCompensation::new(common::task()));
    assert_eq!(allocations_of_steps(&mut model, None), 0);
}
