//! `stable` means what it says: the NN law on the SEA plant with 0.05 N of force noise (the
//! scenario file's noise example, force only) and the command filter at 500 rad/s (the
//! scenario's filter before it took the tuning family's 1500 rad/s) tracks 278 mm off its path
//! and chatters on the wall; it must come out unstable, while the same run without noise is
//! stable.

use sea_sim::closed_loop::NoiseConfig;
use sea_sim::scenario::{PlantMismatch, Scenario, Variant, set_parameter};

fn nn_sea(noise: Option<NoiseConfig>) -> sea_sim::scenario::VariantSummary {
    let mut s = Scenario::paper();
    s.config.simulation.noise = noise;
    set_parameter(&mut s.config, "omega", 500.0).unwrap();
    let v = Variant::from_name("nn-consistent-sea").unwrap();
    s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
        .unwrap()
        .summary
}

#[test]
fn force_noise_on_the_nn_sea_run_is_unstable() {
    let noisy = nn_sea(Some(NoiseConfig {
        seed: 1,
        position: 0.0,
        velocity: 0.0,
        force: 0.05,
    }));
    assert!(!noisy.stable, "{noisy:?}");
    let why = noisy.instability.as_deref().unwrap_or_default();
    assert!(
        why.contains("free-space") || why.contains("onsets"),
        "{why}"
    );
    // The run the issue measured: far off its path, many contact onsets.
    let free = noisy.metrics.tracking_rms_free_m.unwrap();
    assert!(free > 0.1, "free-space RMS {free} m");
    assert!(
        noisy.metrics.contact_onsets > 4,
        "{}",
        noisy.metrics.contact_onsets
    );

    let clean = nn_sea(None);
    assert!(clean.stable, "{:?}", clean.instability);
    assert_eq!(clean.metrics.reference_contact_onsets, Some(2));
}
