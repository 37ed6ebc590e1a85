//! The planar two-link rotary arm of the paper (Appendix C), in a vertical plane.
//!
//! Conventions: the arm moves in the x–y plane of the base frame, both joints rotate about +z,
//! `q1` is the angle of link 1 from the +x axis, `q2` the angle of link 2 relative to link 1,
//! and gravity acts along −y. The end effector is the distal tip of link 2.

use nalgebra::{Matrix2, Vector2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive};
use crate::math;
use crate::{DynamicsTerms, InverseKinematics, Kinematics, LinkDynamics, ModelError};

/// How the mass of each link is distributed along it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum MassDistribution {
    /// Uniform slender rods: centre of mass at `l/2`, inertia `m l² / 12` about it.
    #[default]
    UniformRods,
    /// Point masses at the distal end of each link: centre of mass at `l`, no own inertia.
    DistalPointMasses,
}

/// Physical parameters of [`PlanarTwoLink`], in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TwoLinkParams {
    /// Mass of link 1 `m1` (kg).
    pub m1: f64,
    /// Mass of link 2 `m2` (kg).
    pub m2: f64,
    /// Length of link 1 `l1` (m).
    pub l1: f64,
    /// Length of link 2 `l2` (m).
    pub l2: f64,
    /// Gravitational acceleration (m/s², along −y); 0 for a horizontal arm.
    pub gravity: f64,
    /// How the masses are distributed along the links.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mass_distribution: MassDistribution,
}

impl TwoLinkParams {
    /// The paper's arm (Appendix C): m1 = 2.0 kg, m2 = 0.85 kg, l1 = 1.40 m, l2 = 1.24 m,
    /// g = 9.81 m/s², uniform rods (the supplement does not say; see [`docs/math.md` §1][math]).
    ///
    /// [math]: https://docs.rs/impedance-ctrl/latest/impedance_ctrl/math/index.html#1-the-plant
    pub const PAPER: Self = Self {
        m1: 2.0,
        m2: 0.85,
        l1: 1.40,
        l2: 1.24,
        gravity: 9.81,
        mass_distribution: MassDistribution::UniformRods,
    };
}

/// Targets within this many ulps (of `l1 + l2`) outside the reachable annulus are taken as on
/// its boundary by the inverse kinematics.
const REACH_SLACK_ULPS: f64 = 8.0;

/// Elbow branch of the two-link inverse kinematics, named by the sign of `q2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Elbow {
    /// `q2 ∈ [0, π]`: link 2 turns counter-clockwise from link 1.
    Positive,
    /// `q2 ∈ (−π, 0)`: link 2 turns clockwise from link 1.
    Negative,
}

/// Inertial data of one link: mass, distance of its centre of mass from its proximal joint,
/// and its inertia about the centre of mass (about z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertial {
    /// Mass (kg).
    pub mass: f64,
    /// Distance of the centre of mass from the link's joint, along the link (m).
    pub com: f64,
    /// Rotational inertia about the centre of mass, about z (kg m²).
    pub inertia: f64,
}

/// A validated planar two-link rotary arm in a vertical plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarTwoLink {
    params: TwoLinkParams,
    links: [LinkInertial; 2],
}

impl PlanarTwoLink {
    /// Builds the arm, checking that masses and lengths are finite and positive and gravity
    /// finite and non-negative.
    pub fn new(params: TwoLinkParams) -> Result<Self, ModelError> {
        positive("m1", params.m1)?;
        positive("m2", params.m2)?;
        positive("l1", params.l1)?;
        positive("l2", params.l2)?;
        non_negative("gravity", params.gravity)?;
        let link = |mass: f64, length: f64| match params.mass_distribution {
            MassDistribution::UniformRods => LinkInertial {
                mass,
                com: 0.5 * length,
                inertia: mass * length * length / 12.0,
            },
            MassDistribution::DistalPointMasses => LinkInertial {
                mass,
                com: length,
                inertia: 0.0,
            },
        };
        Ok(Self {
            params,
            links: [link(params.m1, params.l1), link(params.m2, params.l2)],
        })
    }

    /// The paper's arm, [`TwoLinkParams::PAPER`].
    #[allow(
        clippy::expect_used,
        reason = "constants that pass the validation: every test that builds it checks so"
    )]
    pub fn paper() -> Self {
        Self::new(TwoLinkParams::PAPER).expect("the paper's parameters are valid")
    }

    /// The parameters the arm was built from.
    pub fn params(&self) -> &TwoLinkParams {
        &self.params
    }

    /// Inertial data of link `i` (0 or 1) as the dynamics use them; `None` for other indices.
    pub fn link(&self, i: usize) -> Option<&LinkInertial> {
        self.links.get(i)
    }

    /// Both links' inertial data, shoulder side first.
    pub fn links(&self) -> &[LinkInertial; 2] {
        &self.links
    }

    /// Reach of the arm: the annulus `[|l1 − l2|, l1 + l2]` (m).
    pub fn reach(&self) -> (f64, f64) {
        let (l1, l2) = (self.params.l1, self.params.l2);
        ((l1 - l2).abs(), l1 + l2)
    }

    /// The constant inertia coefficients `(a, b, d)` with
    /// `M = [[a + 2b cos q2, d + b cos q2], [d + b cos q2, d]]`.
    fn inertia_coefficients(&self) -> (f64, f64, f64) {
        let [p, s] = self.links;
        let l1 = self.params.l1;
        let d = s.mass * s.com * s.com + s.inertia;
        let a = p.mass * p.com * p.com + p.inertia + s.mass * l1 * l1 + d;
        let b = s.mass * l1 * s.com;
        (a, b, d)
    }
}

impl LinkDynamics<2> for PlanarTwoLink {
    /// Joint-space terms of the arm (angles `q = [q1, q2]`):
    ///
    /// `M = [[a + 2b c2, d + b c2], [d + b c2, d]]`, with `h = b s2`,
    /// `C = [[−h q̇2, −h (q̇1 + q̇2)], [h q̇1, 0]]` (Christoffel form),
    /// `G = [(m1 lc1 + m2 l1) g c1 + m2 lc2 g c12, m2 lc2 g c12]`.
    fn dynamics(
        &self,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
    ) -> Result<DynamicsTerms<2>, ModelError> {
        crate::linalg::check_finite_vec("q", q)?;
        crate::linalg::check_finite_vec("q_dot", q_dot)?;
        let (a, b, d) = self.inertia_coefficients();
        let (s2, c2) = math::sin_cos(q[1]);
        let c1 = math::cos(q[0]);
        let c12 = math::cos(q[0] + q[1]);
        let h = b * s2;
        let [p, s] = self.links;
        let g = self.params.gravity;
        let off = d + b * c2;
        Ok(DynamicsTerms {
            inertia: Matrix2::new(a + 2.0 * b * c2, off, off, d),
            coriolis: Matrix2::new(-h * q_dot[1], -h * (q_dot[0] + q_dot[1]), h * q_dot[0], 0.0),
            gravity: Vector2::new(
                (p.mass * p.com + s.mass * self.params.l1) * g * c1 + s.mass * s.com * g * c12,
                s.mass * s.com * g * c12,
            ),
        })
    }

    /// `U = m1 g lc1 sin q1 + m2 g (l1 sin q1 + lc2 sin(q1 + q2))`.
    fn potential_energy(&self, q: &Vector2<f64>) -> Result<f64, ModelError> {
        crate::linalg::check_finite_vec("q", q)?;
        let [p, s] = self.links;
        let (s1, s12) = (math::sin(q[0]), math::sin(q[0] + q[1]));
        Ok(self.params.gravity
            * (p.mass * p.com * s1 + s.mass * (self.params.l1 * s1 + s.com * s12)))
    }
}

impl Kinematics<2> for PlanarTwoLink {
    /// `x = [l1 c1 + l2 c12, l1 s1 + l2 s12]`.
    fn forward(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let (l1, l2) = (self.params.l1, self.params.l2);
        let (s1, c1) = math::sin_cos(q[0]);
        let (s12, c12) = math::sin_cos(q[0] + q[1]);
        Vector2::new(l1 * c1 + l2 * c12, l1 * s1 + l2 * s12)
    }

    /// `J = [[−l1 s1 − l2 s12, −l2 s12], [l1 c1 + l2 c12, l2 c12]]`, `det J = l1 l2 sin q2`.
    fn jacobian(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let (l1, l2) = (self.params.l1, self.params.l2);
        let (s1, c1) = math::sin_cos(q[0]);
        let (s12, c12) = math::sin_cos(q[0] + q[1]);
        Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)
    }

    /// `J̇ = [[−l1 c1 q̇1 − l2 c12 ω, −l2 c12 ω], [−l1 s1 q̇1 − l2 s12 ω, −l2 s12 ω]]`,
    /// `ω = q̇1 + q̇2`.
    fn jacobian_dot(&self, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> Matrix2<f64> {
        let (l1, l2) = (self.params.l1, self.params.l2);
        let (s1, c1) = math::sin_cos(q[0]);
        let (s12, c12) = math::sin_cos(q[0] + q[1]);
        let w = q_dot[0] + q_dot[1];
        Matrix2::new(
            -l1 * c1 * q_dot[0] - l2 * c12 * w,
            -l2 * c12 * w,
            -l1 * s1 * q_dot[0] - l2 * s12 * w,
            -l2 * s12 * w,
        )
    }
}

impl InverseKinematics<2> for PlanarTwoLink {
    type Branch = Elbow;

    /// Law of cosines: `cos q2 = (r² − l1² − l2²) / (2 l1 l2)`, `q2 = ±acos(·)` by `branch`,
    /// `q1 = atan2(y, x) − atan2(l2 sin q2, l1 + l2 cos q2)`.
    fn inverse(&self, x: &Vector2<f64>, branch: Elbow) -> Result<Vector2<f64>, ModelError> {
        crate::linalg::check_finite_vec("x", x)?;
        let (l1, l2) = (self.params.l1, self.params.l2);
        let (min_reach, max_reach) = self.reach();
        let r = x.norm();
        // Accept targets within a few ulps of the boundary: `l1 + l2` and `|l1 − l2|` are
        // themselves rounded (1.40 + 1.24 < 2.64 in binary), so a target written as exactly
        // stretched or folded must not be refused; the clamp below absorbs the excess.
        let slack = REACH_SLACK_ULPS * f64::EPSILON * max_reach;
        if r < min_reach - slack || r > max_reach + slack {
            return Err(ModelError::Unreachable {
                distance: r,
                min_reach,
                max_reach,
            });
        }
        let c2 = ((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let q2 = match branch {
            Elbow::Positive => math::acos(c2),
            Elbow::Negative => -math::acos(c2),
        };
        let q1 = math::atan2(x[1], x[0]) - math::atan2(l2 * math::sin(q2), l1 + l2 * math::cos(q2));
        Ok(Vector2::new(q1, q2))
    }

    fn branch_of(&self, q: &Vector2<f64>) -> Elbow {
        if math::sin(q[1]) >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        }
    }
}
