//! Sign conventions of τ_f, e and the impedance target on a static contact whose equilibrium
//! is known in closed form.
//!
//! A desired point `x_d` inside the wall `y = 0.4` (stiffness k_w): at rest, the target
//! `K_d e = −τ_f` with `τ_f = k_w (y − 0.4) n` gives
//! `y* = (K_d y_d + k_w 0.4) / (K_d + k_w)`, `x* = x_d`, force `k_w (y* − 0.4)` along +y.

use crate::common;

use impedance_ctrl::{Form, ImpedanceController, ModelCompensation};
use nalgebra::Vector2;
use sea_dynamics::Wall;

fn settle(form: Form, sea: bool) -> common::Run {
    let params = common::config(form, sea).validate::<2>().unwrap();
    let mut c = ImpedanceController::new(params, ModelCompensation::new(common::task()));
    common::run(
        &mut c,
        Wall::paper(),
        Vector2::new(0.8, 0.3),
        common::fixed(Vector2::new(0.8, 0.5)),
        6.0,
    )
}

#[test]
fn static_contact_settles_on_the_closed_form_equilibrium() {
    let (kd, kw, yd) = (20.0, 500.0, 0.5);
    let y_star = (kd * yd + kw * 0.4) / (kd + kw);
    for sea in [false, true] {
        let run = settle(Form::Consistent, sea);
        assert!(
            (run.final_x[0] - 0.8).abs() < 1e-4,
            "sea={sea}: x = {}",
            run.final_x
        );
        assert!(
            (run.final_x[1] - y_star).abs() < 1e-4,
            "sea={sea}: y = {}, y* = {y_star}",
            run.final_x[1]
        );
        // The robot pushes the wall along +y: τ_f is the force *on* the environment.
        let f = kw * (y_star - 0.4);
        assert!(run.final_force[0].abs() < 1e-9);
        assert!(
            (run.final_force[1] - f).abs() < 0.05,
            "sea={sea}: force {} vs {f}",
            run.final_force[1]
        );
    }
}

/// The literal A9 integral stiffens the contact (`docs/math.md` §3.3): at a static contact it
/// forces `e = ϑ̃`, and A15 (with `−K_1 z`) then balances at
/// `τ_f = −(K_d + D_d β K_2 / K_1) e`, an effective stiffness of 20 + 4·10·40/30 = 73.3 N/m
/// instead of K_d = 20 N/m.
#[test]
fn literal_law_settles_on_its_stiffened_equilibrium() {
    let (kd, kw, yd) = (20.0, 500.0, 0.5);
    let k_eff = kd + 4.0 * 10.0 * 40.0 / 30.0;
    let y_eff = (k_eff * yd + kw * 0.4) / (k_eff + kw);
    let run = settle(Form::Literal, true);
    assert!(
        (run.final_x[1] - y_eff).abs() < 2e-4,
        "y = {}, y_eff = {y_eff}",
        run.final_x[1]
    );
    let y_target = (kd * yd + kw * 0.4) / (kd + kw);
    assert!((run.final_x[1] - y_target).abs() > 5e-3);
}
