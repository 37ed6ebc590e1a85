//! Save and load: networks and weight blocks round-trip; invalid files are rejected.

use crate::common;

use rbfnn::{Centres, RbfNet, WeightBlock, Widths};

#[test]
fn networks_round_trip_and_keep_the_grid_path() {
    let grid = RbfNet::new(common::paper_grid(), Widths::Uniform(2.0)).unwrap();
    let points = RbfNet::new(
        Centres::latin_hypercube(10, [(-1.0, 1.0); 9], 1).unwrap(),
        Widths::PerNode((1..=10).map(f64::from).collect()),
    )
    .unwrap();
    for net in [grid, points] {
        let json = serde_json::to_string(&net).unwrap();
        let back: RbfNet<9> = serde_json::from_str(&json).unwrap();
        assert_eq!(back.centres(), net.centres());
        assert_eq!(back.widths(), net.widths());
        assert_eq!(back.uses_grid_path(), net.uses_grid_path());
        let z = [0.3; 9];
        let (mut a, mut b) = (vec![0.0; net.nodes()], vec![0.0; net.nodes()]);
        net.basis_into(&z, &mut a).unwrap();
        back.basis_into(&z, &mut b).unwrap();
        assert_eq!(a, b);
    }
}

#[test]
fn weight_blocks_round_trip() {
    let block = WeightBlock::from_weights(2, 3, vec![1.0, -2.0, 3.5, 0.0, 1e-300, -7.0]).unwrap();
    let back: WeightBlock = serde_json::from_str(&serde_json::to_string(&block).unwrap()).unwrap();
    assert_eq!(back, block);
}

#[test]
fn invalid_files_are_rejected() {
    let bad_width =
        r#"{"centres":{"kind":"Points","axes":[[0.0],[1.0]]},"widths":{"Uniform":-1.0}}"#;
    assert!(
        serde_json::from_str::<RbfNet<2>>(bad_width)
            .unwrap_err()
            .to_string()
            .contains("width of node 0")
    );
    let ragged =
        r#"{"centres":{"kind":"Points","axes":[[0.0, 1.0],[1.0]]},"widths":{"Uniform":1.0}}"#;
    assert!(serde_json::from_str::<RbfNet<2>>(ragged).is_err());
    let wrong_dim = r#"{"centres":{"kind":"Grid","levels":[[0.0, 1.0]]},"widths":{"Uniform":1.0}}"#;
    assert!(serde_json::from_str::<RbfNet<2>>(wrong_dim).is_err());
    let short = r#"{"outputs":2,"nodes":2,"weights":[1.0,2.0,3.0]}"#;
    assert!(serde_json::from_str::<WeightBlock>(short).is_err());
}
