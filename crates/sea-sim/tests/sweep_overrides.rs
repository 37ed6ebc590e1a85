//! A sweep changes what it says: an explicit parameter beats a variant's override. The paper
//! scenario pins `nn-consistent-sea`'s width at 2.4 in `[overrides.nn-consistent-sea.nn]`; a
//! width sweep on that variant must run the widths it names.

use sea_sim::scenario::{PlantMismatch, Scenario, Variant, set_parameter};

fn free_rms_at_width(width: Option<f64>) -> (f64, f64) {
    let mut cfg = Scenario::paper().config;
    cfg.simulation.duration = 3.0;
    if let Some(b) = width {
        set_parameter(&mut cfg, "width", b).unwrap();
    }
    let s = Scenario::new(cfg, "test").unwrap();
    let v = Variant::from_name("nn-consistent-sea").unwrap();
    let (_, nn) = s.variant_configs(v).unwrap();
    let m = s
        .run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
        .unwrap()
        .summary
        .metrics;
    (nn.width, m.tracking_rms_contact_m.unwrap())
}

#[test]
fn a_width_sweep_on_nn_consistent_sea_changes_the_run() {
    let (pinned, at_pinned) = free_rms_at_width(None);
    assert_eq!(pinned, 2.4, "the scenario's override");
    let (narrow, at_narrow) = free_rms_at_width(Some(2.1));
    let (wide, at_wide) = free_rms_at_width(Some(2.75));
    assert_eq!(
        (narrow, wide),
        (2.1, 2.75),
        "the swept values reach the variant"
    );
    assert_ne!(at_narrow, at_pinned);
    assert_ne!(at_wide, at_pinned);
    assert_ne!(at_narrow, at_wide);
}

#[test]
fn a_swept_parameter_leaves_other_variants_overrides_alone() {
    let mut cfg = Scenario::paper().config;
    set_parameter(&mut cfg, "width", 2.0).unwrap();
    let s = Scenario::new(cfg, "test").unwrap();
    // The joint-SEA variants keep their own P override: only the swept key is dropped.
    let v = Variant::from_name("model-consistent-joint-sea").unwrap();
    let (ctrl, _) = s.variant_configs(v).unwrap();
    assert_eq!(ctrl.gains.p, impedance_ctrl::MatrixSpec::Scalar(40.0));
}
