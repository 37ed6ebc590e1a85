//! Centre builders: counts, coordinates, ordering, validation.

use crate::common;

use rbfnn::{Centres, GridAxis, RbfError};

#[test]
fn paper_grid_has_256_nodes_first_axis_fastest() {
    let c = common::paper_grid();
    assert_eq!(c.len(), 256);
    for k in 0..256 {
        let p = c.point(k).unwrap();
        for (a, &v) in p.iter().take(8).enumerate() {
            let bit = (k >> a) & 1;
            assert_eq!(v, if bit == 1 { 1.0 } else { -1.0 }, "node {k} axis {a}");
        }
        assert_eq!(p[8], 0.0, "bias axis: the midpoint");
    }
    assert_eq!(c.point(1).unwrap()[..2], [1.0, -1.0]);
    assert_eq!(c.point(2).unwrap()[..2], [-1.0, 1.0]);
    assert!(c.point(256).is_none());
}

#[test]
fn uneven_levels_and_midpoint() {
    let c = Centres::grid([
        GridAxis::new(0.0, 1.0, 3),
        GridAxis::new(-2.0, 2.0, 1),
        GridAxis::new(10.0, 11.0, 2),
    ])
    .unwrap();
    assert_eq!(c.len(), 6);
    assert_eq!(c.axis(0).unwrap(), &[0.0, 0.5, 1.0, 0.0, 0.5, 1.0]);
    assert_eq!(c.axis(1).unwrap(), &[0.0; 6]);
    assert_eq!(c.axis(2).unwrap(), &[10.0, 10.0, 10.0, 11.0, 11.0, 11.0]);
    assert_eq!(c.grid_shape(), Some([3, 1, 2]));
    let levels = |a, m| {
        (0..m)
            .map(|j| c.grid_level(a, j).unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(levels(0, 3), vec![0.0, 0.5, 1.0]);
    assert_eq!(levels(1, 1), vec![0.0]);
    assert_eq!(levels(2, 2), vec![10.0, 11.0]);
    assert_eq!((c.grid_level(0, 3), c.grid_level(3, 0)), (None, None));
    assert!(c.axis(3).is_none());
}

#[test]
fn end_levels_are_exactly_the_bounds() {
    let c = Centres::<1>::grid([GridAxis::new(-0.3, 0.7, 7)]).unwrap();
    let axis = c.axis(0).unwrap();
    assert_eq!((axis[0], axis[6]), (-0.3, 0.7));
    assert!(
        axis.windows(2)
            .all(|w| (w[1] - w[0] - 1.0 / 6.0).abs() < 1e-15)
    );
}

#[test]
fn malformed_axes_are_rejected_with_their_index() {
    let bad = [
        GridAxis::new(0.0, 1.0, 0),
        GridAxis::new(1.0, 0.0, 2),
        GridAxis::new(0.0, 0.0, 2),
        GridAxis::new(f64::NAN, 1.0, 1),
    ];
    for axis in bad {
        let err = Centres::<2>::grid([GridAxis::new(0.0, 1.0, 2), axis]).unwrap_err();
        assert!(
            matches!(err, RbfError::InvalidGridAxis { axis: 1, .. }),
            "{err}"
        );
    }
    let err = Centres::<1>::grid_from_levels([vec![0.0, 0.0]]).unwrap_err();
    assert!(matches!(err, RbfError::InvalidGridAxis { axis: 0, .. }));
    let err = Centres::<2>::grid([
        GridAxis::new(0.0, 1.0, usize::MAX),
        GridAxis::new(0.0, 1.0, 2),
    ])
    .unwrap_err();
    assert_eq!(
        err,
        RbfError::TooLarge {
            what: "grid nodes (product of the axes' levels)",
            value: 2 * usize::MAX as u128,
            limit: rbfnn::MAX_NODES as u128,
        }
    );
}

#[test]
fn from_points_keeps_order_and_rejects_bad_input() {
    let pts = [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]];
    let c = Centres::from_points(&pts).unwrap();
    assert_eq!(c.len(), 3);
    assert_eq!(c.point(2), Some([5.0, 6.0]));
    assert_eq!(c.axis(1).unwrap(), &[2.0, 4.0, 6.0]);
    assert!(c.grid_shape().is_none());
    assert!(c.grid_level(0, 0).is_none());
    assert_eq!(
        Centres::<2>::from_points(&[]).unwrap_err(),
        RbfError::NodeCount { what: "is zero" }
    );
    assert_eq!(
        Centres::from_points(&[[0.0, 0.0], [1.0, f64::INFINITY]]).unwrap_err(),
        RbfError::NonFinite {
            what: "centre coordinate",
            index: 3
        }
    );
}

#[test]
fn latin_hypercube_has_one_centre_per_stratum_and_is_reproducible() {
    let n = 50;
    let bounds = [(-1.0, 1.0), (0.0, 10.0), (5.0, 5.5)];
    let c = Centres::latin_hypercube(n, bounds, 42).unwrap();
    assert_eq!(c.len(), n);
    for (a, &(lo, hi)) in bounds.iter().enumerate() {
        let mut strata: Vec<usize> = c
            .axis(a)
            .unwrap()
            .iter()
            .map(|&v| {
                assert!((lo..=hi).contains(&v));
                (((v - lo) / (hi - lo)) * n as f64)
                    .floor()
                    .min(n as f64 - 1.0) as usize
            })
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>(), "axis {a}");
    }
    assert_eq!(c, Centres::latin_hypercube(n, bounds, 42).unwrap());
    assert_ne!(c, Centres::latin_hypercube(n, bounds, 43).unwrap());
    assert!(Centres::latin_hypercube(0, bounds, 1).is_err());
    assert!(Centres::latin_hypercube(3, [(1.0, 0.0)], 1).is_err());
}
