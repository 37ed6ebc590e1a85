//! The robot the examples control: a simulated plant standing in for the real one (which
//! would supply `state` to the callback itself), and the paper's desired trajectory.

use impedance_ctrl::Reference;
use nalgebra::Vector2;
use sea_dynamics::{OdeState, Plant};

/// The paper's desired trajectory (Appendix C): `x_d = [0.1 sin t + cos t; sin 0.2t]` m.
pub fn desired(t: f64) -> Reference<2> {
    Reference {
        x: Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin()),
        x_dot: Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
        x_ddot: Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin()),
    }
}

/// The plant driven by `u` held over `dt`: RK4 in 10 substeps.
pub fn hold<P: Plant<2>>(plant: &P, mut y: P::State, u: &Vector2<f64>, dt: f64) -> P::State {
    let h = dt / 10.0;
    for _ in 0..10 {
        let k1 = plant.derivative(&y, u).expect("the plant is defined here");
        let k2 = plant
            .derivative(&y.add_scaled(h / 2.0, &k1), u)
            .expect("defined");
        let k3 = plant
            .derivative(&y.add_scaled(h / 2.0, &k2), u)
            .expect("defined");
        let k4 = plant.derivative(&y.add_scaled(h, &k3), u).expect("defined");
        y = y
            .add_scaled(h / 6.0, &k1)
            .add_scaled(h / 3.0, &k2)
            .add_scaled(h / 3.0, &k3)
            .add_scaled(h / 6.0, &k4);
    }
    y
}

/// Tracking statistics of a run: RMS and peak `|x − x_d|` after the 2 s start-up, and the
/// peak contact force.
#[derive(Default)]
pub struct Stats {
    sq: f64,
    n: usize,
    pub peak_error: f64,
    pub peak_force: f64,
}

impl Stats {
    pub fn add(&mut self, t: f64, x: &Vector2<f64>, force: &Vector2<f64>) {
        if t >= 2.0 {
            let e = (x - desired(t).x).norm();
            self.sq += e * e;
            self.n += 1;
            self.peak_error = self.peak_error.max(e);
        }
        self.peak_force = self.peak_force.max(force.norm());
    }

    pub fn report(&self, name: &str) {
        let rms = (self.sq / self.n.max(1) as f64).sqrt();
        println!(
            "{name}: RMS |x - x_d| after 2 s {:.1} mm, peak {:.1} mm, peak force {:.2} N",
            rms * 1e3,
            self.peak_error * 1e3,
            self.peak_force
        );
    }
}
