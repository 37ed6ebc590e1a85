//! One description of a whole controller: its law, where its compensation comes from, and
//! the network, loadable from the `[controller]` and `[nn]` tables of a TOML file.

use crate::ControlError;
use crate::compensation::{NnCompensation, NnConfig};
use crate::config::ControllerConfig;
use crate::law::{
    ConsistentRigidConfig, ConsistentSeaConfig, Law, LawConfig, LiteralRigidConfig,
    LiteralSeaConfig, SeaConfig,
};

/// Where the link compensation `h = M Ȧ + C A + G` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum Compensation {
    /// A known model ([`crate::ModelCompensation`]; the paper's (14)).
    Model,
    /// The adaptive RBF network of `[nn]` ([`NnCompensation`]; the paper's (16)–(18)).
    #[default]
    Network,
}

/// A whole controller's settings.
///
/// As TOML (a table left out takes [`ControllerSpec::default`]'s, the NN law's validated
/// settings, whatever the compensation: a model-law spec states its own `[controller]`, the
/// model law's validated filter being [`ControllerConfig::default`]'s 1020 rad/s; inside a
/// table, unknown keys are errors):
///
/// ```toml
/// compensation = "network"
///
/// [controller]
/// law = "consistent-sea"
/// force_rate_time_constant = 0.2
/// start_blend = 1.5
/// expected_wall_stiffness = 1000.0
/// impedance = { stiffness = 20.0, damping = 4.0 }
/// gains = { k1 = 30.0, k2 = 40.0, beta = 10.0, p = 10.0 }
/// actuator = { inertia = 1.0, stiffness = 60.0 }
/// command_filter = { omega = 1500.0, zeta = 1.0 }
///
/// [nn]
/// levels = 2
/// bound = 1.0
/// width = 2.4
/// gamma = 100.0
/// sigma = 0.02
/// scale = { position_offset = [0.0, 0.0], position = 1.0, velocity = 1.0, reference_velocity = 1.0, reference_acceleration = 5.0 }
/// ```
///
/// The tables are a scenario's (`crates/sea-sim/scenarios/paper.toml`), with the law named
/// by `law` where a scenario's shared table has `form` and `actuator.kind`
/// ([`ControllerSpec::from_scenario_tables`] reads that form).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
#[non_exhaustive]
pub struct ControllerSpec {
    /// The compensation.
    pub compensation: Compensation,
    /// The law.
    pub controller: LawConfig,
    /// The network (read when `compensation` is the network).
    pub nn: NnConfig,
}

/// The NN laws' command filter bandwidth on the SEA plants (rad/s): faster than the model
/// laws' 1020 rad/s, which loses the stiffest walls of the tuning family with the network
/// (22 of 24 draws hold; 1500 rad/s holds all 24: [`docs/math.md`](crate::math) §6.5).
pub const NN_SEA_FILTER_OMEGA: f64 = 1500.0;

impl Default for ControllerSpec {
    /// The NN law in its consistent form on the paper's plant, with the settings validated
    /// there (`docs/validation.md`, the paper scenario's `nn-consistent-sea` variant):
    /// [`ControllerConfig::default`]'s law with the command filter at
    /// [`NN_SEA_FILTER_OMEGA`], and [`NnConfig::default`]'s network.
    fn default() -> Self {
        let mut law = ControllerConfig::default();
        law.command_filter.omega = NN_SEA_FILTER_OMEGA;
        Self::from_scenario_tables(&law, NnConfig::default())
    }
}

impl Default for LawConfig {
    /// The consistent SEA law with the paper scenario's settings ([`ControllerConfig::default`]).
    fn default() -> Self {
        ControllerConfig::default().law()
    }
}

impl Default for ConsistentSeaConfig {
    /// The paper scenario's settings on the paper's SEA ([`ControllerConfig::default`]).
    fn default() -> Self {
        ControllerConfig::default().consistent_sea(SeaConfig::default())
    }
}

impl Default for LiteralSeaConfig {
    /// The paper scenario's settings on the paper's SEA, A15 as printed.
    fn default() -> Self {
        ControllerConfig::default().literal_sea(SeaConfig::default())
    }
}

impl Default for ConsistentRigidConfig {
    /// The paper scenario's link settings.
    fn default() -> Self {
        ControllerConfig::default().consistent_rigid()
    }
}

impl Default for LiteralRigidConfig {
    /// The paper scenario's link settings, A15 as printed.
    fn default() -> Self {
        ControllerConfig::default().literal_rigid()
    }
}

impl ControllerSpec {
    /// A spec from a scenario's shared controller table (its `form` and `actuator` choose the
    /// law, [`ControllerConfig::law`]) and its network table.
    pub fn from_scenario_tables(controller: &ControllerConfig, nn: NnConfig) -> Self {
        Self {
            compensation: Compensation::Network,
            controller: controller.law(),
            nn,
        }
    }

    /// The same with the law `law`.
    pub fn with_law(mut self, law: LawConfig) -> Self {
        self.controller = law;
        self
    }

    /// The same with the compensation `compensation`.
    pub fn with_compensation(mut self, compensation: Compensation) -> Self {
        self.compensation = compensation;
        self
    }

    /// The same with the network `nn`.
    pub fn with_network(mut self, nn: NnConfig) -> Self {
        self.nn = nn;
        self
    }

    /// The validated law for `N` coordinates.
    pub fn law<const N: usize>(&self) -> Result<Law<N>, ControlError> {
        self.controller.validate()
    }

    /// The network for `N` link coordinates (input dimension `D = 4N + 1`), weights zero.
    pub fn network<const N: usize, const D: usize>(
        &self,
    ) -> Result<NnCompensation<N, D>, ControlError> {
        NnCompensation::new(&self.nn)
    }
}
