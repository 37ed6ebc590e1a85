//! `ControllerSpec` and the law configs: the defaults are the paper scenario's validated
//! values, TOML loads them, and a setting that does not apply to a law is an error.

use impedance_ctrl::law::{ConsistentSeaConfig, LiteralSeaConfig};
use impedance_ctrl::{
    ActuatorConfig, Compensation, ControllerConfig, ControllerSpec, Form, Law, LawConfig, NnConfig,
};

/// The scenario file, read as text (not through the crate's defaults).
const PAPER_TOML: &str = include_str!("../../sea-sim/scenarios/paper.toml");

/// The defaults are the paper scenario's `nn-consistent-sea` variant: its `[controller]` table
/// with the consistent form on the SEA, and its `[nn]` table with the variant's width.
#[test]
fn the_default_spec_is_the_paper_scenarios_nn_variant() {
    let file: toml::Table = toml::from_str(PAPER_TOML).unwrap();
    let controller: ControllerConfig = file["controller"].clone().try_into().unwrap();
    let mut nn: NnConfig = file["nn"].clone().try_into().unwrap();
    nn.width = file["overrides"]["nn-consistent-sea"]["nn"]["width"]
        .as_float()
        .unwrap();
    assert_eq!(nn.width, 2.4);
    assert_eq!(controller.form, Form::Consistent);
    assert!(matches!(controller.actuator, ActuatorConfig::Sea { .. }));
    // The base table is the model laws' (and ControllerConfig's default); the NN variant
    // overrides the filter's bandwidth.
    assert_eq!(controller, ControllerConfig::default());
    let mut nn_law = controller.clone();
    nn_law.command_filter.omega =
        file["overrides"]["nn-consistent-sea"]["controller"]["command_filter"]["omega"]
            .as_float()
            .unwrap();
    assert_eq!(nn_law.command_filter.omega, 1500.0);
    let spec = ControllerSpec::from_scenario_tables(&nn_law, nn);
    assert_eq!(spec, ControllerSpec::default());
}

/// The spec's documented TOML is the default spec; a round trip keeps it.
#[test]
fn the_documented_toml_loads_the_defaults() {
    let text = r#"
compensation = "network"

[controller]
law = "consistent-sea"
force_rate_time_constant = 0.2
start_blend = 1.5
expected_wall_stiffness = 1000.0
impedance = { stiffness = 20.0, damping = 4.0 }
gains = { k1 = 30.0, k2 = 40.0, beta = 10.0, p = 10.0 }
actuator = { inertia = 1.0, stiffness = 60.0 }
command_filter = { omega = 1500.0, zeta = 1.0 }

[nn]
levels = 2
bound = 1.0
width = 2.4
gamma = 100.0
sigma = 0.02
scale = { position_offset = [0.0, 0.0], position = 1.0, velocity = 1.0, reference_velocity = 1.0, reference_acceleration = 5.0 }
"#;
    let spec: ControllerSpec = toml::from_str(text).unwrap();
    assert_eq!(spec, ControllerSpec::default());
    let back: ControllerSpec = toml::from_str(&toml::to_string(&spec).unwrap()).unwrap();
    assert_eq!(back, spec);
    // Every table may be left out.
    assert_eq!(
        toml::from_str::<ControllerSpec>("").unwrap(),
        ControllerSpec::default()
    );
    let model: ControllerSpec = toml::from_str("compensation = \"model\"").unwrap();
    assert_eq!(model.compensation, Compensation::Model);
}

/// A key of another law is unknown to this one: the literal SEA law has no contact-onset
/// schedule and no `p`, a rigid law no filter, actuator or `k2`.
#[test]
fn a_setting_of_another_law_is_an_unknown_key() {
    let base = |law: &str, extra: &str| {
        format!(
            "law = \"{law}\"\nforce_rate_time_constant = 0.2\nimpedance = {{ stiffness = 20.0, damping = 4.0 }}\n{extra}"
        )
    };
    let sea = "actuator = { inertia = 1.0, stiffness = 60.0 }\ncommand_filter = { omega = 500.0, zeta = 1.0 }\n";
    let cases = [
        (
            base(
                "literal-sea",
                &format!(
                    "{sea}gains = {{ k1 = 30.0, k2 = 40.0, beta = 10.0 }}\ncontact_onset = {{ k1 = 10.0, recovery = 0.03 }}"
                ),
            ),
            "contact_onset",
        ),
        (
            base(
                "literal-sea",
                &format!("{sea}gains = {{ k1 = 30.0, k2 = 40.0, beta = 10.0, p = 10.0 }}"),
            ),
            "p",
        ),
        (
            base("consistent-rigid", &format!("{sea}gains = {{ k1 = 30.0 }}")),
            "actuator",
        ),
        (
            base("literal-rigid", "gains = { k1 = 30.0, k2 = 40.0 }"),
            "k2",
        ),
        (
            base(
                "consistent-rigid",
                "gains = { k1 = 30.0 }\nliteral_z_term = \"derived\"",
            ),
            "literal_z_term",
        ),
    ];
    for (text, key) in cases {
        let err = toml::from_str::<LawConfig>(&text).unwrap_err().to_string();
        assert!(err.contains(key), "{key}: {err}");
    }
    // The same tables without the stray key load.
    let ok = base(
        "literal-sea",
        &format!("{sea}gains = {{ k1 = 30.0, k2 = 40.0, beta = 10.0 }}"),
    );
    assert!(matches!(
        toml::from_str::<LawConfig>(&ok).unwrap(),
        LawConfig::LiteralSea(_)
    ));
}

/// A scenario's shared table gives the law of its form and actuator.
#[test]
fn a_shared_table_gives_the_law_of_its_form_and_actuator() {
    for (form, sea) in [
        (Form::Consistent, true),
        (Form::Literal, true),
        (Form::Consistent, false),
        (Form::Literal, false),
    ] {
        let mut c = ControllerConfig::default();
        c.form = form;
        if !sea {
            c.actuator = ActuatorConfig::Rigid;
        }
        let law = c.validate::<2>().unwrap();
        let kind = match law {
            Law::ConsistentSea(_) => (Form::Consistent, true),
            Law::LiteralSea(_) => (Form::Literal, true),
            Law::ConsistentRigid(_) => (Form::Consistent, false),
            Law::LiteralRigid(_) => (Form::Literal, false),
            _ => unreachable!("four laws"),
        };
        assert_eq!(kind, (form, sea));
        assert_eq!((law.form(), law.sea().is_some()), (form, sea));
    }
    // The defaults of the law configs are the shared table's.
    assert_eq!(
        LawConfig::ConsistentSea(ConsistentSeaConfig::default()),
        ControllerConfig::default().law()
    );
    let mut literal = ControllerConfig::default();
    literal.form = Form::Literal;
    assert_eq!(
        LawConfig::LiteralSea(LiteralSeaConfig::default()),
        literal.law()
    );
}
