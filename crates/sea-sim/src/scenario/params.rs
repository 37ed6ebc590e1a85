//! The scenario settings a sweep can vary, by name.

use impedance_ctrl::MatrixSpec;

use super::{ScenarioConfig, ScenarioError};

/// The sweepable parameters: name and the setting it sets (gains as `s · I`).
pub const PARAMETERS: &[(&str, &str)] = &[
    ("k1", "controller.gains.k1"),
    ("k2", "controller.gains.k2"),
    ("beta", "controller.gains.beta"),
    ("p", "controller.gains.p"),
    ("damping", "controller.impedance.damping (D_d)"),
    ("stiffness", "controller.impedance.stiffness (K_d)"),
    ("omega", "controller.command_filter.omega"),
    ("zeta", "controller.command_filter.zeta"),
    ("acc_limit", "controller.command_filter.acceleration_limit"),
    (
        "acc_ff",
        "controller.command_filter.acceleration_feedforward",
    ),
    (
        "k1_onset",
        "controller.contact_onset.k1 (needs [controller.contact_onset])",
    ),
    (
        "onset_recovery",
        "controller.contact_onset.recovery (needs [controller.contact_onset])",
    ),
    ("force_tau", "controller.force_rate_time_constant"),
    ("width", "nn.width"),
    ("gamma", "nn.gamma"),
    ("sigma", "nn.sigma"),
    ("scale_acc", "nn.scale.reference_acceleration"),
    ("wall_stiffness", "wall.stiffness"),
    ("control_rate", "simulation.control_rate"),
];

/// The valid names, comma-separated.
pub(crate) fn names() -> String {
    PARAMETERS
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Where parameter `name` sits in a variant's `[overrides.<variant>]` tables: the table
/// (`controller` or `nn`) and the key path inside it; `None` for settings no override holds.
fn override_key(name: &str) -> Option<(&'static str, &'static [&'static str])> {
    Some(match name {
        "k1" => ("controller", &["gains", "k1"]),
        "k2" => ("controller", &["gains", "k2"]),
        "beta" => ("controller", &["gains", "beta"]),
        "p" => ("controller", &["gains", "p"]),
        "damping" => ("controller", &["impedance", "damping"]),
        "stiffness" => ("controller", &["impedance", "stiffness"]),
        "omega" => ("controller", &["command_filter", "omega"]),
        "zeta" => ("controller", &["command_filter", "zeta"]),
        "acc_limit" => ("controller", &["command_filter", "acceleration_limit"]),
        "acc_ff" => (
            "controller",
            &["command_filter", "acceleration_feedforward"],
        ),
        "k1_onset" => ("controller", &["contact_onset", "k1"]),
        "onset_recovery" => ("controller", &["contact_onset", "recovery"]),
        "force_tau" => ("controller", &["force_rate_time_constant"]),
        "width" => ("nn", &["width"]),
        "gamma" => ("nn", &["gamma"]),
        "sigma" => ("nn", &["sigma"]),
        "scale_acc" => ("nn", &["scale", "reference_acceleration"]),
        _ => return None,
    })
}

/// Removes parameter `name` from every variant override of `cfg`, so that the value a sweep
/// sets is the value every variant runs with.
fn drop_from_overrides(cfg: &mut ScenarioConfig, name: &str) {
    let Some((table, path)) = override_key(name) else {
        return;
    };
    let (last, parents) = path.split_last().expect("a non-empty key path");
    for o in cfg.overrides.values_mut() {
        let mut t = match table {
            "controller" => o.controller.as_mut(),
            _ => o.nn.as_mut(),
        };
        for key in parents {
            t = t
                .and_then(|t| t.get_mut(*key))
                .and_then(|v| v.as_table_mut());
        }
        if let Some(t) = t {
            t.remove(*last);
        }
    }
}

/// Sets parameter `name` of `cfg` to `value` for every variant: an explicit sweep value beats
/// a variant's `[overrides.<variant>]` entry for the same setting, which is removed. Values
/// are checked when the scenario is rebuilt ([`super::Scenario::new`]).
pub fn set_parameter(
    cfg: &mut ScenarioConfig,
    name: &str,
    value: f64,
) -> Result<(), ScenarioError> {
    let c = &mut cfg.controller;
    let gain = MatrixSpec::Scalar(value);
    let missing_onset = || ScenarioError::Invalid {
        origin: "--param".to_owned(),
        key: name.to_owned(),
        problem: "the scenario has no [controller.contact_onset] table".to_owned(),
    };
    match name {
        "k1" => c.gains.k1 = gain,
        "k2" => c.gains.k2 = gain,
        "beta" => c.gains.beta = value,
        "p" => c.gains.p = gain,
        "damping" => c.impedance.damping = gain,
        "stiffness" => c.impedance.stiffness = gain,
        "omega" => c.command_filter.omega = value,
        "zeta" => c.command_filter.zeta = value,
        "acc_limit" => c.command_filter.acceleration_limit = Some(value),
        "acc_ff" => c.command_filter.acceleration_feedforward = value,
        "k1_onset" => c.contact_onset.as_mut().ok_or_else(missing_onset)?.k1 = gain,
        "onset_recovery" => c.contact_onset.as_mut().ok_or_else(missing_onset)?.recovery = value,
        "force_tau" => c.force_rate_time_constant = value,
        "width" => cfg.nn.width = value,
        "gamma" => cfg.nn.gamma = value,
        "sigma" => cfg.nn.sigma = value,
        "scale_acc" => cfg.nn.scale.reference_acceleration = value,
        "wall_stiffness" => {
            cfg.wall = cfg
                .wall
                .with_stiffness(value)
                .map_err(|e| ScenarioError::Invalid {
                    origin: "--param".to_owned(),
                    key: name.to_owned(),
                    problem: e.to_string(),
                })?;
        }
        "control_rate" => cfg.simulation.control_rate = value,
        _ => {
            return Err(ScenarioError::UnknownParameter {
                name: name.to_owned(),
            });
        }
    }
    drop_from_overrides(cfg, name);
    Ok(())
}
