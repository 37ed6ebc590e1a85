//! The scenario family: robots, paths and walls drawn around a base scenario (the paper's),
//! on which the laws are judged ([`GATED_SEED`]) or tuned ([`TUNING_SEED`]).
//!
//! Draw `i` of a family with seed `s` comes from the ChaCha8 stream `i` of seed `s`, so it
//! does not depend on how many are drawn. Each draw, uniformly:
//!
//! - both link masses `m1, m2` × [0.8, 1.2] (plant and model alike: the scenario's `[arm]`);
//! - the path's cos amplitude × [0.85, 1.1];
//! - each coordinate's angular frequency × [0.85, 1.2] (one factor per coordinate, for all its
//!   terms, so that `x_d` keeps its shape);
//! - the wall's offset 0.4 ± 0.05 m and its stiffness 250–1000 N/m.
//!
//! A draw whose desired position comes closer than [`MIN_RADIUS`] to the shoulder within the
//! run (checked every 1 ms) is rejected and drawn again from the same stream: the arm cannot
//! reach the inner disc of radius `|l1 − l2|` = 0.16 m, and the model degenerates near it.

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sea_dynamics::Wall;
use serde::{Deserialize, Serialize};

use super::{Scenario, ScenarioConfig, ScenarioError};
use crate::reference::{Trajectory, Wave};

/// The seed of the family the laws are judged on (the paper's year).
pub const GATED_SEED: u64 = 2020;
/// The seed of the family the laws may be tuned on, disjoint from the gated one.
pub const TUNING_SEED: u64 = 7;
/// Draws in each family.
pub const SIZE: usize = 24;
/// The desired position stays at least this far from the shoulder (m).
pub const MIN_RADIUS: f64 = 0.3;
/// Attempts per draw before giving up.
const ATTEMPTS: usize = 1000;

/// Which family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FamilyKind {
    /// The family the laws are judged on ([`GATED_SEED`]).
    Gated,
    /// The family to tune on ([`TUNING_SEED`]).
    Tuning,
}

impl FamilyKind {
    /// Its seed.
    pub fn seed(self) -> u64 {
        match self {
            FamilyKind::Gated => GATED_SEED,
            FamilyKind::Tuning => TUNING_SEED,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            FamilyKind::Gated => "gated",
            FamilyKind::Tuning => "tuning",
        }
    }

    /// The family named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        [FamilyKind::Gated, FamilyKind::Tuning]
            .into_iter()
            .find(|k| k.name() == name)
    }
}

/// What one draw changed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FamilyDraw {
    /// Draw index.
    pub index: u64,
    /// Factor on `m1`.
    pub m1: f64,
    /// Factor on `m2`.
    pub m2: f64,
    /// Factor on the cos amplitude.
    pub cos_amplitude: f64,
    /// Factor on each coordinate's angular frequency.
    pub frequency: [f64; 2],
    /// Wall offset (m).
    pub wall_offset: f64,
    /// Wall stiffness (N/m).
    pub wall_stiffness: f64,
}

/// One member: its draw and the scenario it makes.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyMember {
    /// The draw.
    pub draw: FamilyDraw,
    /// The scenario.
    pub scenario: Scenario,
}

impl Scenario {
    /// The family `kind` of [`SIZE`] members around this scenario.
    pub fn family(&self, kind: FamilyKind) -> Result<Vec<FamilyMember>, ScenarioError> {
        self.draws(kind.seed(), SIZE)
    }

    /// The first `count` members drawn with `seed`.
    pub fn draws(&self, seed: u64, count: usize) -> Result<Vec<FamilyMember>, ScenarioError> {
        (0..count as u64).map(|i| self.draw(seed, i)).collect()
    }

    /// Member `index` of the family of `seed`.
    pub fn draw(&self, seed: u64, index: u64) -> Result<FamilyMember, ScenarioError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        for _ in 0..ATTEMPTS {
            let draw = FamilyDraw {
                index,
                m1: rng.random_range(0.8..=1.2),
                m2: rng.random_range(0.8..=1.2),
                cos_amplitude: rng.random_range(0.85..=1.1),
                frequency: [rng.random_range(0.85..=1.2), rng.random_range(0.85..=1.2)],
                wall_offset: rng.random_range(0.35..=0.45),
                wall_stiffness: rng.random_range(250.0..=1000.0),
            };
            let config = self.apply(&draw)?;
            if min_path_radius(&config) >= MIN_RADIUS {
                return Ok(FamilyMember {
                    draw,
                    scenario: Scenario::new(config, &self.origin)?,
                });
            }
        }
        Err(self.invalid(
            "trajectory",
            format!("no draw of {ATTEMPTS} keeps the path {MIN_RADIUS} m from the shoulder"),
        ))
    }

    /// This scenario's settings changed by `draw`.
    fn apply(&self, draw: &FamilyDraw) -> Result<ScenarioConfig, ScenarioError> {
        let mut c = self.config.clone();
        c.name = format!("{}-family-{}", c.name, draw.index);
        c.arm.m1 *= draw.m1;
        c.arm.m2 *= draw.m2;
        for (coordinate, factor) in c.trajectory.coordinates.iter_mut().zip(draw.frequency) {
            for term in &mut coordinate.terms {
                term.frequency *= factor;
                if term.wave == Wave::Cos {
                    term.amplitude *= draw.cos_amplitude;
                }
            }
        }
        let p = *c.wall.params();
        c.wall = Wall::new(p.normal, draw.wall_offset, draw.wall_stiffness, p.damping)
            .map_err(|e| self.invalid("wall", e))?;
        Ok(c)
    }
}

/// The smallest distance of the desired position from the shoulder over the run of `c`,
/// sampled every 1 ms.
fn min_path_radius(c: &ScenarioConfig) -> f64 {
    let samples = (c.simulation.duration / 1e-3).ceil() as usize;
    (0..=samples)
        .map(|k| {
            let x: Vector2<f64> = c.trajectory.at(k as f64 * 1e-3).x;
            x.norm()
        })
        .fold(f64::INFINITY, f64::min)
}
