//! Helpers shared by the integration tests: random arms and states, and an independent
//! description of the two-link arm's geometry (link centres of mass written from the
//! parameters, not read back from the crate).

#![allow(dead_code)] // each test file uses a different subset

use std::f64::consts::PI;

use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{MassDistribution, PlanarTwoLink, TwoLinkParams};

/// The paper's arm with the given mass distribution.
pub fn paper_arm(dist: MassDistribution) -> PlanarTwoLink {
    PlanarTwoLink::new(TwoLinkParams {
        mass_distribution: dist,
        ..TwoLinkParams::PAPER
    })
    .unwrap()
}

/// The arms the URDF and MJCF export tests read back: the paper's and an unlike one, each with
/// both mass distributions.
pub fn export_arms() -> Vec<PlanarTwoLink> {
    let mut out = Vec::new();
    for dist in [
        MassDistribution::UniformRods,
        MassDistribution::DistalPointMasses,
    ] {
        out.push(paper_arm(dist));
        out.push(
            PlanarTwoLink::new(TwoLinkParams {
                m1: 3.7,
                m2: 0.123,
                l1: 0.45,
                l2: 1.9,
                gravity: 1.62,
                mass_distribution: dist,
            })
            .unwrap(),
        );
    }
    out
}

/// Random, physically sensible arm parameters, both mass distributions.
pub fn arb_params() -> impl Strategy<Value = TwoLinkParams> {
    (
        0.1f64..5.0,
        0.1f64..5.0,
        0.2f64..2.0,
        0.2f64..2.0,
        0.0f64..20.0,
        any::<bool>(),
    )
        .prop_map(|(m1, m2, l1, l2, gravity, point)| TwoLinkParams {
            m1,
            m2,
            l1,
            l2,
            gravity,
            mass_distribution: if point {
                MassDistribution::DistalPointMasses
            } else {
                MassDistribution::UniformRods
            },
        })
}

/// Any configuration, angles over two turns (the models must be 2π-periodic).
pub fn arb_q() -> impl Strategy<Value = Vector2<f64>> {
    (-2.0 * PI..2.0 * PI, -2.0 * PI..2.0 * PI).prop_map(|(a, b)| Vector2::new(a, b))
}

/// A configuration with `|sin q2| > 0.1`, away from both singular postures.
pub fn arb_q_regular() -> impl Strategy<Value = Vector2<f64>> {
    // asin(0.1) = 0.10017; keep a little margin.
    (-PI..PI, 0.101f64..(PI - 0.101), any::<bool>())
        .prop_map(|(q1, m, neg)| Vector2::new(q1, if neg { -m } else { m }))
}

/// Joint rates (or accelerations) of a few rad/s.
pub fn arb_rate() -> impl Strategy<Value = Vector2<f64>> {
    (-3.0f64..3.0, -3.0f64..3.0).prop_map(|(a, b)| Vector2::new(a, b))
}

/// The geometry of the arm as this test suite derives it from the parameters alone:
/// centre-of-mass distances and own inertias per the documented mass distribution.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    pub m: [f64; 2],
    pub l: [f64; 2],
    /// Distance of each link's centre of mass from its proximal joint.
    pub lc: [f64; 2],
    /// Each link's inertia about its centre of mass (about z).
    pub inertia: [f64; 2],
    pub g: f64,
}

impl Reference {
    pub fn new(p: &TwoLinkParams) -> Self {
        let (lc, inertia) = match p.mass_distribution {
            // Slender rod: centre at mid-length, m l² / 12 about it.
            MassDistribution::UniformRods => (
                [p.l1 / 2.0, p.l2 / 2.0],
                [p.m1 * p.l1 * p.l1 / 12.0, p.m2 * p.l2 * p.l2 / 12.0],
            ),
            MassDistribution::DistalPointMasses => ([p.l1, p.l2], [0.0, 0.0]),
        };
        Self {
            m: [p.m1, p.m2],
            l: [p.l1, p.l2],
            lc,
            inertia,
            g: p.gravity,
        }
    }

    /// Centres of mass of both links in the base frame.
    pub fn com_positions(&self, q: &Vector2<f64>) -> [Vector2<f64>; 2] {
        let u1 = Vector2::new(q[0].cos(), q[0].sin());
        let u12 = Vector2::new((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        [self.lc[0] * u1, self.l[0] * u1 + self.lc[1] * u12]
    }

    /// Velocities of both centres of mass: `ω × r` link by link (planar, ω about z).
    pub fn com_velocities(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> [Vector2<f64>; 2] {
        // d/dt of (cos θ, sin θ) is θ̇ (−sin θ, cos θ).
        let n1 = Vector2::new(-q[0].sin(), q[0].cos());
        let n12 = Vector2::new(-(q[0] + q[1]).sin(), (q[0] + q[1]).cos());
        let w1 = qd[0];
        let w2 = qd[0] + qd[1];
        [
            self.lc[0] * w1 * n1,
            self.l[0] * w1 * n1 + self.lc[1] * w2 * n12,
        ]
    }

    /// `T = ½ Σ (m_i |v_ci|² + I_i ω_i²)`, with absolute link rates `ω1 = q̇1`, `ω2 = q̇1 + q̇2`.
    pub fn kinetic_energy(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> f64 {
        let v = self.com_velocities(q, qd);
        let w = [qd[0], qd[0] + qd[1]];
        (0..2)
            .map(|i| 0.5 * (self.m[i] * v[i].norm_squared() + self.inertia[i] * w[i] * w[i]))
            .sum()
    }

    /// `U = g Σ m_i y_ci` (zero at the height of the base).
    pub fn potential_energy(&self, q: &Vector2<f64>) -> f64 {
        let c = self.com_positions(q);
        self.g * (self.m[0] * c[0].y + self.m[1] * c[1].y)
    }

    /// The inertia matrix recovered from `T(q, ·)` by polarisation of the quadratic form:
    /// `M_ii = 2 T(e_i)`, `M_ij = T(e_i + e_j) − T(e_i) − T(e_j)`. Exact, no differencing.
    pub fn inertia(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let t = |v: Vector2<f64>| self.kinetic_energy(q, &v);
        let (e1, e2) = (Vector2::x(), Vector2::y());
        let off = t(e1 + e2) - t(e1) - t(e2);
        Matrix2::new(2.0 * t(e1), off, off, 2.0 * t(e2))
    }
}

/// `|a − b|_max ≤ tol · (1 + max(|a|_max, |b|_max))`: a mixed absolute/relative test.
pub fn close<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
    tol: f64,
) -> bool {
    (a - b).amax() <= tol * (1.0 + a.amax().max(b.amax()))
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}
