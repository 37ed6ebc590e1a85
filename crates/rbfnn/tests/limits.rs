//! Sizes computed from small inputs (a grid's levels, a node count) are checked against
//! their documented limit before anything is allocated (the allocation counter of
//! `tests/alloc.rs` shows that nothing is), and reported with the value and the limit.

use rbfnn::{Centres, GridAxis, MAX_NODES, RbfError, RbfNet, Widths};

/// The NN law's grid (`impedance_ctrl::NnCompensation::new`): `levels` on 8 signal axes
/// over `[−bound, bound]`, then a one-level bias axis, and the network on it.
fn nn_law_net(levels: usize) -> Result<RbfNet<9>, RbfError> {
    let signal = GridAxis::new(-1.0, 1.0, levels);
    let bias = GridAxis::new(-1.0, 1.0, 1);
    let axes = core::array::from_fn(|a| if a == 8 { bias } else { signal });
    RbfNet::new(Centres::grid(axes)?, Widths::Uniform(2.4))
}

fn too_large(value: u128) -> RbfError {
    RbfError::TooLarge {
        what: "grid nodes (product of the axes' levels)",
        value,
        limit: 1 << 20,
    }
}

#[test]
fn the_nn_laws_grid_with_8_or_100_levels_is_refused_with_its_node_count() {
    assert_eq!(MAX_NODES, 1 << 20);
    // 8⁸ = 16.8 M nodes and 100⁸ = 10¹⁶ (the latter once aborted on a 720 PB allocation).
    assert_eq!(nn_law_net(8).unwrap_err(), too_large(8u128.pow(8)));
    assert_eq!(nn_law_net(100).unwrap_err(), too_large(10u128.pow(16)));
    let message = nn_law_net(100).unwrap_err().to_string();
    assert_eq!(
        message,
        "grid nodes (product of the axes' levels) = 10000000000000000 exceeds the limit of 1048576"
    );
    // 5⁸ = 390,625 nodes is within the limit (not built here: 28 MB of centres).
    assert_eq!(nn_law_net(2).unwrap().nodes(), 256);
}

#[test]
fn every_grid_builder_checks_the_product_and_reports_it_exactly_or_saturated() {
    let level = |m| GridAxis::new(0.0, 1.0, m);
    // Exactly the limit passes (one axis: 8 MB of centres); one node more does not.
    assert_eq!(
        Centres::<1>::grid([level(MAX_NODES)]).unwrap().len(),
        MAX_NODES
    );
    assert_eq!(
        Centres::<2>::grid([level(MAX_NODES + 1), level(1)]).unwrap_err(),
        too_large(MAX_NODES as u128 + 1)
    );
    // A product beyond u128 saturates.
    assert_eq!(
        Centres::<9>::grid([level(usize::MAX); 9]).unwrap_err(),
        too_large(u128::MAX)
    );
    // An empty axis is reported as such even after a huge one (which is not allocated).
    assert!(matches!(
        Centres::<2>::grid([level(usize::MAX), level(0)]).unwrap_err(),
        RbfError::InvalidGridAxis { axis: 1, .. }
    ));
    // Explicit levels: the same count, before the levels are validated.
    let axis: Vec<f64> = (0..1025).map(f64::from).collect();
    assert_eq!(
        Centres::<2>::grid_from_levels([axis.clone(), axis]).unwrap_err(),
        too_large(1025 * 1025)
    );
}

#[test]
fn latin_hypercube_and_point_lists_are_limited_too() {
    assert_eq!(
        Centres::<3>::latin_hypercube(usize::MAX, [(0.0, 1.0); 3], 1).unwrap_err(),
        RbfError::TooLarge {
            what: "latin hypercube nodes",
            value: usize::MAX as u128,
            limit: MAX_NODES as u128,
        }
    );
    let points = vec![[0.0]; MAX_NODES + 1];
    assert_eq!(
        Centres::<1>::from_points(&points).unwrap_err(),
        RbfError::TooLarge {
            what: "centres",
            value: MAX_NODES as u128 + 1,
            limit: MAX_NODES as u128,
        }
    );
}
