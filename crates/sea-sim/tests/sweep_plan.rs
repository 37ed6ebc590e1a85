//! A sweep as a library: rows computed one index at a time, in any order, on a plan rebuilt
//! from the spec's TOML, make the file of the whole sweep; bad specs are refused with errors
//! that name what is wrong.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use sea_sim::sweep::{GridAxis, ScenarioSource, SweepError, SweepPlan, SweepSpec};

/// `k1` × 2 Monte-Carlo draws × 2 variants, 0.3 s each: 8 runs.
fn spec() -> SweepSpec {
    let mut spec = SweepSpec::new(ScenarioSource::Embedded("paper".to_owned()));
    spec.grid.push(GridAxis {
        name: "k1".to_owned(),
        values: vec![20.0, 30.0],
    });
    spec.monte_carlo = 2;
    spec.seed = 3;
    spec.variants = vec![
        "model-consistent-rigid".to_owned(),
        "nn-consistent-sea".to_owned(),
    ];
    spec.duration = Some(0.3);
    spec
}

/// The CSV of `rows` (put in index order) under `plan`'s header.
fn csv_of(plan: &SweepPlan, mut rows: Vec<sea_sim::sweep::SweepRow>) -> Vec<u8> {
    rows.sort_by_key(|r| r.index);
    let mut bytes = Vec::new();
    plan.write_csv(&mut bytes, &rows).unwrap();
    bytes
}

/// The whole sweep run locally, and the same sweep run one index at a time, in a shuffled
/// order, by plans rebuilt from the spec's TOML (as workers on other machines would).
fn local_and_piecewise(spec: &SweepSpec) -> (Vec<u8>, Vec<u8>) {
    let plan = spec.plan().unwrap();
    let local = csv_of(&plan, plan.run_range(0..plan.len(), &|_| {}).unwrap());
    let text = spec.to_toml().unwrap();
    let mut order: Vec<usize> = (0..plan.len()).collect();
    order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(11));
    let rows = order
        .chunks(3)
        .flat_map(|chunk| {
            let worker = SweepSpec::from_toml(&text, "worker")
                .unwrap()
                .plan()
                .unwrap();
            chunk
                .iter()
                .map(|&i| worker.run(i).unwrap())
                .collect::<Vec<_>>()
        })
        .collect();
    (local, csv_of(&plan, rows))
}

#[test]
fn rows_run_one_at_a_time_in_any_order_make_the_local_file() {
    let spec = spec();
    let (local, piecewise) = local_and_piecewise(&spec);
    let text = String::from_utf8(local.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 8, "{text}");
    assert!(text.starts_with("k1,draw,mismatch_m1,"), "{text}");
    assert!(!text.contains("wall_time_s"), "{text}");
    assert_eq!(local, piecewise);
}

#[test]
fn rows_on_a_family_are_independent_of_each_other() {
    let mut spec = spec();
    spec.grid.clear();
    spec.monte_carlo = 0;
    spec.variants.truncate(1);
    spec.duration = Some(0.2);
    spec.family = Some(sea_sim::scenario::FamilyKind::Tuning);
    let (local, piecewise) = local_and_piecewise(&spec);
    let text = String::from_utf8(local.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 24);
    assert!(text.starts_with("family_index,"), "{text}");
    assert_eq!(local, piecewise);
}

#[test]
fn rows_are_in_the_order_grid_point_member_draw_variant() {
    let plan = spec().plan().unwrap();
    assert_eq!(plan.len(), 8);
    let header = plan.header();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (k1, draw, name) = (col("k1"), col("draw"), col("name"));
    let rows: Vec<_> = [0, 1, 2, 7]
        .map(|i| plan.run(i).unwrap().record)
        .into_iter()
        .collect();
    let cells = |r: &Vec<String>| (r[k1].clone(), r[draw].clone(), r[name].clone());
    assert_eq!(
        cells(&rows[0]),
        ("20.0".into(), "0".into(), "model-consistent-rigid".into())
    );
    assert_eq!(
        cells(&rows[1]),
        ("20.0".into(), "0".into(), "nn-consistent-sea".into())
    );
    assert_eq!(
        cells(&rows[2]),
        ("20.0".into(), "1".into(), "model-consistent-rigid".into())
    );
    assert_eq!(
        cells(&rows[3]),
        ("30.0".into(), "1".into(), "nn-consistent-sea".into())
    );
    let hash = &rows[0][col("spec_hash")];
    assert_eq!(hash, plan.spec_hash());
    assert_eq!(hash.len(), 16);
}

#[test]
fn the_spec_round_trips_and_its_hash_ignores_the_run_limit() {
    let spec = spec();
    let text = spec.to_toml().unwrap();
    assert_eq!(SweepSpec::from_toml(&text, "t").unwrap(), spec);
    let mut raised = spec.clone();
    raised.max_runs = Some(1_000_000);
    assert_eq!(raised.hash().unwrap(), spec.hash().unwrap());
    let mut other = spec.clone();
    other.seed = 4;
    assert_ne!(other.hash().unwrap(), spec.hash().unwrap());
    let inline = SweepSpec::new(ScenarioSource::Toml(
        sea_sim::scenario::PAPER_TOML.to_owned(),
    ));
    let text = inline.to_toml().unwrap();
    assert_eq!(SweepSpec::from_toml(&text, "t").unwrap(), inline);
}

/// The error of planning the spec `text`, as a message, after checking its kind.
fn refused(text: &str, kind: fn(&SweepError) -> bool) -> String {
    let e = SweepSpec::from_toml(text, "bad.toml")
        .and_then(|s| s.plan())
        .expect_err(text);
    assert!(kind(&e), "{e:?}");
    e.to_string()
}

#[test]
fn bad_specs_are_refused_with_what_is_wrong() {
    let paper = "[scenario]\nembedded = \"paper\"\n";
    let e = refused(&format!("colour = 1\n{paper}"), |e| {
        matches!(e, SweepError::Parse { .. })
    });
    assert!(e.contains("bad.toml") && e.contains("colour"), "{e}");
    let e = refused(&format!("variants = [\"model-sea\"]\n{paper}"), |e| {
        matches!(e, SweepError::Scenario(_))
    });
    assert!(
        e.contains("`model-sea`") && e.contains("nn-consistent-sea"),
        "{e}"
    );
    let e = refused(
        &format!("{paper}[[grid]]\nname = \"kk\"\nvalues = [1.0]\n"),
        |e| matches!(e, SweepError::Scenario(_)),
    );
    assert!(e.contains("`kk`") && e.contains("width"), "{e}");
    let e = refused(
        &format!("{paper}[[grid]]\nname = \"k1\"\nvalues = []\n"),
        |e| matches!(e, SweepError::NoValues { .. }),
    );
    assert!(e.contains("`k1`"), "{e}");
    let e = refused(
        &format!(
            "{paper}[[grid]]\nname = \"k1\"\nvalues = [1.0]\n[[grid]]\nname = \"k1\"\nvalues = [2.0]\n"
        ),
        |e| matches!(e, SweepError::DuplicateParameter { .. }),
    );
    assert!(e.contains("`k1`"), "{e}");
    let e = refused(&format!("monte_carlo = 3\nmax_runs = 20\n{paper}"), |e| {
        matches!(e, SweepError::Limit(_))
    });
    assert!(
        e.contains("1 grid point × 3 draws × 10 variants")
            && e.contains("is 30")
            && e.contains("limit of 20")
            && e.contains("max_runs"),
        "{e}"
    );
    let e = refused("[scenario]\nembedded = \"moon\"\n", |e| {
        matches!(e, SweepError::UnknownScenario { .. })
    });
    assert!(e.contains("`moon`") && e.contains("paper"), "{e}");
    let e = refused("[scenario]\ntoml = \"name = 1\"\n", |e| {
        matches!(e, SweepError::Scenario(_))
    });
    assert!(e.contains("<sweep spec>"), "{e}");
    let e = refused(&format!("duration = -1.0\n{paper}"), |e| {
        matches!(e, SweepError::Scenario(_))
    });
    assert!(e.contains("duration"), "{e}");
}

#[test]
fn indices_beyond_the_sweep_are_refused() {
    let mut spec = spec();
    spec.duration = Some(0.05);
    let plan = spec.plan().unwrap();
    let e = plan.run(8).unwrap_err();
    assert!(
        matches!(e, SweepError::OutOfRange { index: 8, len: 8 }),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("run 8") && e.to_string().contains("8 runs"),
        "{e}"
    );
    let e = plan.run_range(6..9, &|_| {}).unwrap_err();
    assert!(
        matches!(
            e,
            SweepError::BadRange {
                start: 6,
                end: 9,
                len: 8
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("6..9"), "{e}");
    assert!(plan.run_range(8..8, &|_| {}).unwrap().is_empty());
}
