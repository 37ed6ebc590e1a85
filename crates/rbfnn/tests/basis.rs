//! Basis values on every instruction set against the textbook formula.

use crate::common::{Rng, gaussian, paper_grid, within_bound};
use proptest::prelude::*;
use rbfnn::{Centres, Isa, Kernel, RbfNet, Widths};

/// Nets with node counts around every vector width, per-node and uniform widths.
fn nets(rng: &mut Rng) -> Vec<RbfNet<9>> {
    let mut nets = Vec::new();
    for (i, &l) in [1usize, 2, 7, 8, 9, 13, 64, 255, 256, 300]
        .iter()
        .enumerate()
    {
        let centres = Centres::latin_hypercube(l, [(-1.0, 1.0); 9], i as u64).unwrap();
        let widths = if i % 2 == 0 {
            Widths::Uniform(rng.uniform(0.3, 3.0))
        } else {
            Widths::PerNode(rng.values(l, 0.05, 3.0))
        };
        nets.push(RbfNet::new(centres, widths).unwrap());
    }
    nets
}

fn check_against_formula(net: &RbfNet<9>, z: &[f64; 9], phi: &[f64], extra_ulps: f64) {
    for (k, &got) in phi.iter().enumerate() {
        let c = net.centres().point(k).unwrap();
        let b = net.widths().get(k).unwrap();
        let (want, x) = gaussian(z, &c, b);
        assert!(
            within_bound(got, want, x, 9, extra_ulps),
            "{:?} node {k}: {got:e} vs {want:e} (x = {x})",
            net.kernel().isa()
        );
    }
}

#[test]
fn every_kernel_matches_the_formula_on_random_points_and_centres() {
    let mut rng = Rng(1);
    for kernel in Kernel::available() {
        for net in nets(&mut rng) {
            let net = net.with_kernel(kernel);
            let mut phi = vec![f64::NAN; net.nodes()];
            // Points near the centres and far outside the box (deep underflow included).
            for scale in [0.5, 2.0, 20.0, 1e3] {
                let z: [f64; 9] = rng.point(-scale, scale);
                net.basis_into(&z, &mut phi).unwrap();
                check_against_formula(&net, &z, &phi, 0.0);
            }
        }
    }
}

#[test]
fn every_kernel_agrees_with_the_scalar_kernel() {
    let mut rng = Rng(2);
    let scalar = Kernel::new(Isa::Scalar).unwrap();
    for net in nets(&mut rng) {
        let z: [f64; 9] = rng.point(-1.5, 1.5);
        let mut reference = vec![0.0; net.nodes()];
        net.clone()
            .with_kernel(scalar)
            .basis_into(&z, &mut reference)
            .unwrap();
        for kernel in Kernel::available() {
            let mut phi = vec![0.0; net.nodes()];
            net.clone()
                .with_kernel(kernel)
                .basis_into(&z, &mut phi)
                .unwrap();
            for (k, (&a, &b)) in phi.iter().zip(&reference).enumerate() {
                let c = net.centres().point(k).unwrap();
                let (_, x) = gaussian(&z, &c, net.widths().get(k).unwrap());
                assert!(within_bound(a, b, x, 9, 0.0), "{:?} node {k}", kernel.isa());
            }
        }
    }
}

#[test]
fn grid_path_matches_direct_path_and_formula_on_every_kernel() {
    let mut rng = Rng(3);
    for kernel in Kernel::available() {
        let net = RbfNet::new(paper_grid(), Widths::Uniform(1.7))
            .unwrap()
            .with_kernel(kernel);
        assert!(net.uses_grid_path());
        let (mut fast, mut direct) = (vec![0.0; 256], vec![0.0; 256]);
        for scale in [0.3, 1.0, 3.0, 30.0] {
            let z: [f64; 9] = rng.point(-scale, scale);
            net.basis_into(&z, &mut fast).unwrap();
            net.basis_direct_into(&z, &mut direct).unwrap();
            // D factors and D − 1 products: 2D − 1 ulp on top of the direct bound.
            check_against_formula(&net, &z, &fast, 2.0 * 9.0 - 1.0);
            check_against_formula(&net, &z, &direct, 0.0);
        }
    }
}

/// The separable path splits the grid into an inner table (the first axes, at least 8 nodes
/// when the grid has them), an outer table (the next axes, up to 64 nodes, when the inner
/// one fills a vector) and row factors: uneven levels, single-level axes, tables that are
/// not a whole number of vectors, outer vectors that do not start at level 0, grids smaller
/// than a vector.
#[test]
fn grid_path_matches_the_formula_on_uneven_grids_on_every_kernel() {
    let mut rng = Rng(8);
    let shapes: [[usize; 4]; 12] = [
        [8, 3, 3, 1],
        [2, 4, 9, 2],
        [8, 9, 8, 1],
        [3, 3, 3, 1],
        [2, 5, 1, 3],
        [1, 1, 1, 1],
        [7, 1, 1, 1],
        [3, 3, 2, 2],
        [1, 9, 2, 1],
        [8, 4, 1, 2],
        [2, 2, 2, 2],
        [16, 1, 3, 1],
    ];
    for shape in shapes {
        let axes = core::array::from_fn(|a| rbfnn::GridAxis::new(-1.0, 1.0, shape[a]));
        let centres = Centres::<4>::grid(axes).unwrap();
        for kernel in Kernel::available() {
            let net = RbfNet::new(centres.clone(), Widths::Uniform(0.9))
                .unwrap()
                .with_kernel(kernel);
            assert!(net.uses_grid_path());
            let mut phi = vec![f64::NAN; net.nodes()];
            for scale in [0.5, 2.0, 40.0] {
                let z: [f64; 4] = rng.point(-scale, scale);
                net.basis_into(&z, &mut phi).unwrap();
                for (k, &got) in phi.iter().enumerate() {
                    let (want, x) = gaussian(&z, &centres.point(k).unwrap(), 0.9);
                    assert!(
                        within_bound(got, want, x, 4, 2.0 * 4.0 - 1.0),
                        "{:?} {shape:?} node {k}: {got:e} vs {want:e}",
                        kernel.isa()
                    );
                }
            }
        }
    }
}

#[test]
fn per_node_widths_or_large_grids_take_the_direct_path() {
    let per_node = RbfNet::new(paper_grid(), Widths::PerNode(vec![1.0; 256])).unwrap();
    assert!(!per_node.uses_grid_path());
    let scattered = Centres::from_points(&[[0.0; 9], [1.0; 9]]).unwrap();
    assert!(
        !RbfNet::new(scattered, Widths::Uniform(1.0))
            .unwrap()
            .uses_grid_path()
    );
    let big = Centres::<1>::grid([rbfnn::GridAxis::new(0.0, 1.0, 65)]).unwrap();
    assert!(
        !RbfNet::new(big, Widths::Uniform(1.0))
            .unwrap()
            .uses_grid_path()
    );
}

#[test]
fn value_at_a_centre_is_one_and_far_away_is_zero() {
    for kernel in Kernel::available() {
        let net = RbfNet::new(paper_grid(), Widths::Uniform(1.0))
            .unwrap()
            .with_kernel(kernel);
        let mut phi = vec![0.0; 256];
        let c = net.centres().point(77).unwrap();
        net.basis_into(&c, &mut phi).unwrap();
        assert_eq!(phi[77], 1.0);
        net.basis_into(&[1e200; 9], &mut phi).unwrap();
        assert!(phi.iter().all(|&p| p == 0.0));
    }
}

/// The batch path on every kernel: direct entries are the bits of the single-point direct
/// path, grid entries within the grid path's bound of the formula; point counts around the
/// vector widths and the tile of 64 points; contiguous and transposed outputs.
#[test]
fn batch_entries_equal_single_point_evaluations_on_every_kernel() {
    let mut rng = Rng(4);
    let nets = [
        RbfNet::new(paper_grid(), Widths::Uniform(2.0)).unwrap(),
        RbfNet::new(
            Centres::latin_hypercube(37, [(-1.0, 1.0); 9], 9).unwrap(),
            Widths::PerNode(rng.values(37, 0.3, 2.0)),
        )
        .unwrap(),
    ];
    for kernel in Kernel::available() {
        for net in &nets {
            let net = net.clone().with_kernel(kernel);
            for rows in [0, 1, 3, 8, 63, 64, 65, 150] {
                let points: Vec<[f64; 9]> = (0..rows).map(|_| rng.point(-1.2, 1.2)).collect();
                let mat = faer::Mat::from_fn(rows, 9, |i, a| points[i][a]);
                let phi = net.basis_batch(mat.as_ref()).unwrap();
                assert_eq!((phi.nrows(), phi.ncols()), (rows, net.nodes()));
                // The same into a transposed (row-major) view.
                let mut t = faer::Mat::<f64>::zeros(net.nodes(), rows);
                net.basis_batch_into(mat.as_ref(), t.as_mut().transpose_mut())
                    .unwrap();
                let mut row = vec![0.0; net.nodes()];
                for (i, z) in points.iter().enumerate() {
                    if net.uses_grid_path() {
                        net.basis_into(z, &mut row).unwrap();
                        check_against_formula(
                            &net,
                            z,
                            &phi.row(i).iter().copied().collect::<Vec<_>>(),
                            2.0 * 9.0 - 1.0,
                        );
                    } else {
                        net.basis_direct_into(z, &mut row).unwrap();
                        for (k, &v) in row.iter().enumerate() {
                            assert_eq!(
                                phi[(i, k)].to_bits(),
                                v.to_bits(),
                                "{:?} row {i} node {k}",
                                kernel.isa()
                            );
                        }
                    }
                    for k in 0..net.nodes() {
                        assert_eq!(phi[(i, k)].to_bits(), t[(k, i)].to_bits());
                    }
                }
            }
        }
    }
}

/// Shapes are checked before anything is written.
#[test]
fn batch_into_checks_the_output_shape() {
    let net = RbfNet::new(paper_grid(), Widths::Uniform(2.0)).unwrap();
    let points = faer::Mat::from_fn(5, 9, |i, a| (i + a) as f64 * 0.1);
    let mut out = faer::Mat::from_fn(5, 255, |_, _| 7.0);
    assert_eq!(
        net.basis_batch_into(points.as_ref(), out.as_mut())
            .unwrap_err(),
        rbfnn::RbfError::LengthMismatch {
            what: "out columns",
            expected: 256,
            got: 255
        }
    );
    let mut out = faer::Mat::from_fn(4, 256, |_, _| 7.0);
    assert!(net.basis_batch_into(points.as_ref(), out.as_mut()).is_err());
    assert!(out.col_iter().all(|c| c.iter().all(|&v| v == 7.0)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn detected_kernel_matches_formula(
        z in prop::array::uniform3(-5.0f64..5.0),
        c in prop::collection::vec(prop::array::uniform3(-5.0f64..5.0), 1..40),
        b in 0.05f64..10.0,
    ) {
        let net = RbfNet::new(Centres::from_points(&c).unwrap(), Widths::Uniform(b)).unwrap();
        let mut phi = vec![0.0; c.len()];
        net.basis_into(&z, &mut phi).unwrap();
        for (k, ck) in c.iter().enumerate() {
            let (want, x) = gaussian(&z, ck, b);
            prop_assert!(within_bound(phi[k], want, x, 3, 0.0), "node {}: {} vs {}", k, phi[k], want);
        }
    }
}
