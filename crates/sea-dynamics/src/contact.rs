//! The contact environment: what the robot touches, and the force `τ_f` it exerts on it.
//!
//! Sign convention (the paper's (1)): `τ_f` is the force the robot exerts *on* the environment;
//! the environment pushes back on the robot with `−τ_f`.

use nalgebra::SVector;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

use crate::ModelError;
use crate::error::{finite, non_negative, positive};

/// The interaction at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact<const N: usize> {
    /// Force the robot exerts on the environment, `τ_f` (N).
    pub force: SVector<f64, N>,
    /// Whether the robot touches the environment.
    pub in_contact: bool,
}

impl<const N: usize> Contact<N> {
    /// No contact, no force.
    pub fn none() -> Self {
        Self {
            force: SVector::zeros(),
            in_contact: false,
        }
    }
}

/// Anything the end effector can touch.
pub trait Environment<const N: usize> {
    /// The interaction with the end effector at position `x` moving at `ẋ`.
    fn contact(&self, x: &SVector<f64, N>, x_dot: &SVector<f64, N>) -> Contact<N>;

    /// Potential energy stored in the environment at `x` (0 for a dissipative-only model).
    fn energy(&self, x: &SVector<f64, N>) -> f64;
}

/// Free space: never any contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
pub struct FreeSpace;

impl<const N: usize> Environment<N> for FreeSpace {
    fn contact(&self, _x: &SVector<f64, N>, _xd: &SVector<f64, N>) -> Contact<N> {
        Contact::none()
    }
    fn energy(&self, _x: &SVector<f64, N>) -> f64 {
        0.0
    }
}

/// A flat wall: the half-space `n·x > d` is solid, with a spring (and optional damper) normal
/// to its surface.
///
/// With penetration `δ = n·x − d`, the force is `τ_f = n · max(0, k δ + c δ̇)` while `δ > 0`,
/// else 0. The `max` keeps the damper from ever pulling the robot into the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "WallParams<N>", into = "WallParams<N>")
)]
pub struct Wall<const N: usize> {
    params: WallParams<N>,
}

/// Parameters of a [`Wall`], as written in a config file.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WallParams<const N: usize> {
    /// Outward normal of the solid side (normalised at construction).
    pub normal: SVector<f64, N>,
    /// Offset `d` of the surface along the normal (m).
    pub offset: f64,
    /// Stiffness `k` (N/m), > 0.
    pub stiffness: f64,
    /// Damping `c` (N s/m), ≥ 0.
    #[cfg_attr(feature = "serde", serde(default))]
    pub damping: f64,
}

impl<const N: usize> TryFrom<WallParams<N>> for Wall<N> {
    type Error = ModelError;
    fn try_from(p: WallParams<N>) -> Result<Self, ModelError> {
        Wall::new(p.normal, p.offset, p.stiffness, p.damping)
    }
}

impl<const N: usize> From<Wall<N>> for WallParams<N> {
    fn from(w: Wall<N>) -> Self {
        w.params
    }
}

impl<const N: usize> Wall<N> {
    /// A wall with the given normal (any non-zero length), offset, stiffness and damping.
    pub fn new(
        normal: SVector<f64, N>,
        offset: f64,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self, ModelError> {
        crate::linalg::check_finite_param("wall.normal", &normal)?;
        // Scale by the largest entry first: `norm()` of (1e200, 0) overflows to ∞ and of
        // (1e-200, 0) underflows to 0, though both are good directions.
        let largest = normal.amax();
        if largest == 0.0 {
            return Err(ModelError::ZeroVector {
                field: "wall.normal",
            });
        }
        let scaled = normal / largest;
        Ok(Self {
            params: WallParams {
                normal: scaled / scaled.norm(),
                offset: finite("wall.offset", offset)?,
                stiffness: positive("wall.stiffness", stiffness)?,
                damping: non_negative("wall.damping", damping)?,
            },
        })
    }

    /// The validated parameters (unit normal).
    pub fn params(&self) -> &WallParams<N> {
        &self.params
    }

    /// The same wall with another stiffness.
    pub fn with_stiffness(self, stiffness: f64) -> Result<Self, ModelError> {
        let p = self.params;
        Self::new(p.normal, p.offset, stiffness, p.damping)
    }

    /// Penetration depth `δ = n·x − d` (negative outside the wall).
    pub fn penetration(&self, x: &SVector<f64, N>) -> f64 {
        self.params.normal.dot(x) - self.params.offset
    }
}

impl Wall<2> {
    /// The paper's wall (Appendix C): the plane `y = 0.4 m`, solid above, 500 N/m, no damping.
    #[allow(
        clippy::expect_used,
        reason = "constants that pass the validation: every test that builds it checks so"
    )]
    pub fn paper() -> Self {
        Self::new(SVector::<f64, 2>::new(0.0, 1.0), 0.4, 500.0, 0.0)
            .expect("the paper's wall is valid")
    }
}

impl<const N: usize> Environment<N> for Wall<N> {
    fn contact(&self, x: &SVector<f64, N>, x_dot: &SVector<f64, N>) -> Contact<N> {
        let depth = self.penetration(x);
        if depth > 0.0 {
            let p = &self.params;
            let push = (p.stiffness * depth + p.damping * p.normal.dot(x_dot)).max(0.0);
            Contact {
                force: p.normal * push,
                in_contact: true,
            }
        } else {
            Contact::none()
        }
    }

    /// `½ k δ²` while `δ > 0`.
    fn energy(&self, x: &SVector<f64, N>) -> f64 {
        let depth = self.penetration(x).max(0.0);
        0.5 * self.params.stiffness * depth * depth
    }
}
