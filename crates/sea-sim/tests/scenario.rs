//! The paper scenario: short runs of every variant, well-formed outputs, determinism, errors.

use sea_sim::scenario::{PlantMismatch, Scenario, ScenarioError, Variant, set_parameter};
use sea_sim::trace::Trace;

fn short(seconds: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.set_duration(seconds).unwrap();
    s
}

#[test]
fn every_variant_runs_and_reports() {
    let s = short(3.0);
    for v in Variant::all() {
        let r = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
        let m = &r.summary.metrics;
        assert_eq!(r.summary.name, v.to_string());
        assert_eq!(r.summary.sea, v.sea());
        assert_eq!(r.summary.sea, !v.to_string().ends_with("-rigid"));
        assert_eq!(m.samples, 3000, "{v}: {:?}", r.summary.error);
        // The first contact (≈ 2.06 s on the desired path; earlier for a lagging law, and for
        // a literal SEA law, which the scenario runs to show how it fails, at any time) is
        // inside 3 s.
        let t_c = m.first_contact_s.expect("contact within 3 s");
        let earliest = if r.summary.expected_failure { 0.0 } else { 0.5 };
        assert!(
            (earliest..3.0).contains(&t_c),
            "{v}: first contact at {t_c}"
        );
        assert!(m.contact_onsets >= 1, "{v}: a first contact is an onset");
        assert_eq!(m.final_weight_norm.is_some(), v.law_name() == "nn");
        assert_eq!(r.trace.rows().len(), 300);
        let json = serde_json::to_value(&r.summary).unwrap();
        for key in [
            "name",
            "law",
            "form",
            "sea",
            "stable",
            "instability",
            "error",
            "tracking_rms_free_m",
            "tracking_max_free_m",
            "tracking_rms_contact_m",
            "impedance_residual_rel",
            "first_impact",
            "impact",
            "command_rms",
            "saturation_fraction",
            "spring_deflection_range",
            "reference_contact_onsets",
            "max_command",
            "final_weight_norm",
            "wall_time_s",
            "command_p99",
            "contact_fraction",
            "contact_onsets",
        ] {
            assert!(json.get(key).is_some(), "{v}: missing {key}");
        }
        if v.to_string().starts_with("model-consistent") {
            assert!(r.summary.stable, "{v}: {:?}", r.summary.error);
            // It reaches the wall once in 3 s and stays on it.
            assert_eq!(m.contact_onsets, 1, "{v}");
        }
    }
}

#[test]
fn runs_are_deterministic() {
    let s = short(0.5);
    let v = Variant::from_name("nn-consistent-sea").unwrap();
    let csv = |r: &sea_sim::scenario::VariantRun| {
        let mut buf = Vec::new();
        r.trace.write_csv(&mut buf).unwrap();
        buf
    };
    let a = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
    let b = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
    assert_eq!(csv(&a), csv(&b));
    let (mut sa, mut sb) = (a.summary, b.summary);
    (sa.wall_time_s, sb.wall_time_s) = (0.0, 0.0);
    assert_eq!(
        serde_json::to_string(&sa).unwrap(),
        serde_json::to_string(&sb).unwrap()
    );
}

#[test]
fn trace_header_is_documented() {
    assert_eq!(
        Trace::<2>::header().join(","),
        "t,x,y,x_d,y_d,e_x,e_y,f_x,f_y,tau_x,tau_y,z_x,z_y,eta_x,eta_y,V,w_M,w_C,w_G"
    );
}

#[test]
fn the_embedded_text_round_trips() {
    let s = Scenario::paper();
    assert_eq!(s.config.name, "paper");
    assert_eq!(s.loop_config().steps, 40_000);
    let text = toml::to_string(&s.config).unwrap();
    assert_eq!(Scenario::from_toml(&text, "x").unwrap().config, s.config);
}

fn error(text: &str) -> String {
    Scenario::from_toml(text, "my.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn config_errors_name_file_and_key() {
    let paper = sea_sim::scenario::PAPER_TOML;
    let e = error(&paper.replace("duration = 40.0", "duration = 40.0\nbogus = 1"));
    assert!(e.contains("my.toml") && e.contains("bogus"), "{e}");
    let e = error(&paper.replace("k1 = 30.0", "k1 = -30.0"));
    assert!(
        e.contains("my.toml") && e.contains("controller.gains.k1"),
        "{e}"
    );
    let e = error(&paper.replace("width = 3.0", "width = 0.0"));
    assert!(e.contains("nn.width"), "{e}");
    let e = error(&paper.replace("m1 = 2.0\n", ""));
    assert!(e.contains("m1"), "{e}");
    let e = error(&format!(
        "{paper}\n[overrides.nope.controller]\nform = \"literal\"\n"
    ));
    assert!(
        e.contains("overrides.nope") && e.contains("model-consistent-sea"),
        "{e}"
    );
}

#[test]
fn overrides_apply_to_one_variant() {
    let text = format!(
        "{}\n[overrides.nn-literal-sea.nn]\nwidth = 1.5\n",
        sea_sim::scenario::PAPER_TOML
    );
    let s = Scenario::from_toml(&text, "x").unwrap();
    let (_, nn) = s
        .variant_configs(Variant::from_name("nn-literal-sea").unwrap())
        .unwrap();
    assert_eq!(nn.width, 1.5);
    let (_, nn) = s
        .variant_configs(Variant::from_name("nn-literal-rigid").unwrap())
        .unwrap();
    assert_eq!(nn.width, 3.0);
    // The shipped scenario's own override of the NN width on the SEA plant.
    let (_, nn) = s
        .variant_configs(Variant::from_name("nn-consistent-sea").unwrap())
        .unwrap();
    assert_eq!(nn.width, 2.4);
}

#[test]
fn unknown_names_list_the_valid_ones() {
    let e = set_parameter(&mut Scenario::paper().config, "kx", 1.0).unwrap_err();
    assert!(matches!(e, ScenarioError::UnknownParameter { .. }));
    assert!(e.to_string().contains("k1") && e.to_string().contains("width"));
    assert!(Variant::from_name("model-x").is_none());
    // The paper's eight keep their names and places; the joint-SEA variants come after.
    let names: Vec<String> = Variant::all().iter().map(ToString::to_string).collect();
    assert_eq!(
        names,
        [
            "model-consistent-sea",
            "model-consistent-rigid",
            "model-literal-sea",
            "model-literal-rigid",
            "nn-consistent-sea",
            "nn-consistent-rigid",
            "nn-literal-sea",
            "nn-literal-rigid",
            "model-consistent-joint-sea",
            "nn-consistent-joint-sea",
        ]
    );
    assert!(
        Variant::all()
            .iter()
            .all(|v| Variant::from_name(&v.to_string()) == Some(*v))
    );
}

#[test]
fn mismatch_draws_are_seeded_and_in_range() {
    let a = PlantMismatch::sample(7, 3);
    assert_eq!(a, PlantMismatch::sample(7, 3));
    assert_ne!(a, PlantMismatch::sample(7, 4));
    assert!((0.8..=1.2).contains(&a.m1) && (0.5..=1.5).contains(&a.wall_stiffness));
}

/// `[model] terms = "gravity"` reaches the model-based variants (not the NN ones): the law
/// given the gravity alone tracks worse than given every term, and the effective scenario
/// (its hash) says so; the default table is not written out.
#[test]
fn the_model_table_chooses_the_terms() {
    let full = short(3.0);
    let mut gravity = full.clone();
    gravity.config.model.terms = impedance_ctrl::ModelTerms::Gravity;
    let free = |s: &Scenario, name: &str| {
        let v = Variant::from_name(name).unwrap();
        let r = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
        r.summary.metrics.tracking_rms_free_m.unwrap()
    };
    let (a, b) = (
        free(&full, "model-consistent-rigid"),
        free(&gravity, "model-consistent-rigid"),
    );
    assert!(b > 2.0 * a, "full {a} m, gravity alone {b} m");
    assert_eq!(
        free(&full, "nn-consistent-rigid"),
        free(&gravity, "nn-consistent-rigid")
    );
    let text = |s: &Scenario| toml::to_string(&s.config).unwrap();
    assert!(!text(&full).contains("[model]"));
    assert!(text(&gravity).contains("terms = \"gravity\""));
}
