//! The basis of a batch of points, vectorised across points: for one node, `LANES`
//! consecutive points are one vector, so each node's values over a tile of points are
//! contiguous stores into its column of the (column-major) basis matrix. No transposition,
//! no scratch matrix.
//!
//! Every lane runs the operations of the single-point path for its point (lanes are
//! independent IEEE operations), so the direct batch equals [`super::ops::basis`] bit for
//! bit on the same kernel, and the grid batch is within the separable path's bound.

use faer::reborrow::ReborrowMut;
use faer::{ContiguousFwd, MatMut};

use super::Simd;
use super::grid::GridPlan;
use super::ops::{MAX_LANES, store_padded};
use crate::exp::exp_v;

/// Points per tile: 8 widest vectors, so a node's stores to its column are 512 contiguous
/// bytes (whole cache lines when the column is aligned).
pub(crate) const TILE: usize = 8 * MAX_LANES;

/// Up to [`TILE`] points as a structure of arrays: axis `a` of point `i` at `axes[a][i]`,
/// zero past `len`.
pub(crate) struct Tile<const D: usize> {
    pub(crate) axes: [[f64; TILE]; D],
    pub(crate) len: usize,
}

impl<const D: usize> Tile<D> {
    /// `len ≤ TILE` points, `point(i, a)` the coordinate `a` of point `i`.
    pub(crate) fn new(len: usize, point: impl Fn(usize, usize) -> f64) -> Self {
        let mut axes = [[0.0; TILE]; D];
        for (a, axis) in axes.iter_mut().enumerate() {
            for (i, x) in axis.iter_mut().take(len).enumerate() {
                *x = point(i, a);
            }
        }
        Self { axes, len }
    }
}

/// Φ's columns for one tile: `nrows = tile.len`, one column per node, each contiguous.
pub(crate) type Columns<'a> = MatMut<'a, f64, usize, usize, ContiguousFwd>;

/// `out[(i, k)] = exp(−‖p_i − c_k‖²·q_k)` for every point `i` of the tile and node `k`
/// (`out.ncols()` nodes), with the operations and order of [`super::ops::basis`]:
/// `d = c_a − p_a` summed as `d² + acc` over the even and the odd axes, the sums added,
/// times `−q_k`, then exp.
#[inline(always)]
pub(crate) fn direct<S: Simd, const D: usize>(
    s: S,
    coords: &[f64],
    stride: usize,
    neg_q: &[f64],
    tile: &Tile<D>,
    mut out: Columns<'_>,
) {
    // `neg_q` and every axis of `coords` (`stride` values each) have a value per node.
    for (k, &q) in neg_q.iter().enumerate().take(out.ncols()) {
        // Indexed, not zipped with the axes' chunks: a loop of `D` known trips, which
        // unrolls and keeps the splats in registers.
        let c: [S::V; D] =
            core::array::from_fn(|a| s.splat(coords.get(a * stride + k).copied().unwrap_or(0.0)));
        let q = s.splat(q);
        let col = out.rb_mut().col_mut(k).as_slice_mut();
        // Whole vectors as plain stores (at most `TILE / LANES` of them: a tile's points),
        // then the partial last one, if any, through a padded copy: outside the loop, so
        // that its copy does not make the loop keep its registers on the stack.
        let len = col.len().min(TILE);
        let whole = len / S::LANES;
        for (v, dst) in col.chunks_exact_mut(S::LANES).take(whole).enumerate() {
            s.store(dst, values(s, tile, &c, q, v * S::LANES));
        }
        let done = whole * S::LANES;
        if done < len {
            store_padded(s, col, done, values(s, tile, &c, q, done));
        }
    }
}

/// The basis values of one node (centre `c` splat per axis, `q = −1/b²` splat) at the
/// `LANES` points of the tile from `i` on.
#[inline(always)]
fn values<S: Simd, const D: usize>(s: S, tile: &Tile<D>, c: &[S::V; D], q: S::V, i: usize) -> S::V {
    let mut acc = [s.splat(0.0); 2];
    for (a, (axis, &c)) in tile.axes.iter().zip(c).enumerate() {
        let d = s.sub(c, s.load(axis.get(i..).unwrap_or_default()));
        #[expect(clippy::indexing_slicing, reason = "`a % 2 < 2`")]
        let acc = &mut acc[a % 2];
        *acc = s.mul_add(d, d, *acc);
    }
    exp_v(s, s.mul(s.add(acc[0], acc[1]), q))
}

/// The separable basis of a uniform-width grid over one tile: the factors
/// `e_{a,j}(p_i) = exp((p_{i,a} − level_{a,j})²·(−1/b²))` of every level of every axis
/// (`Σ_a m_a` exps per point, with the operations of the single-point grid path), then node
/// `k = j_0 + m_0·(j_1 + …)` as `Π_a e_{a, j_a}` in axis order (D − 1 products: the bound
/// of the single-point grid path). `e` is scratch for the factors, one row per level.
#[inline(always)]
pub(crate) fn grid<S: Simd, const D: usize>(
    s: S,
    plan: &GridPlan<D>,
    tile: &Tile<D>,
    e: &mut [[f64; TILE]],
    mut out: Columns<'_>,
) {
    let n = tile.len;
    let (level, axes) = (plan.level_values(), plan.axes());
    let neg_q = s.splat(plan.neg_q());
    // Axis `a`'s levels are `at..at + m` of `level`, and `e` has a row per level; the
    // vectors of the `n ≤ TILE` points are the first `⌈n / LANES⌉` of each row.
    let vectors = n.div_ceil(S::LANES);
    for (&(at, m), points) in axes.iter().zip(&tile.axes) {
        let rows = e.get_mut(at..at + m).unwrap_or_default();
        let levels = level.get(at..at + m).unwrap_or_default();
        for (e, &l) in rows.iter_mut().zip(levels) {
            let l = s.splat(l);
            let pairs = e
                .chunks_exact_mut(S::LANES)
                .zip(points.chunks_exact(S::LANES));
            for (e, points) in pairs.take(vectors) {
                let d = s.sub(s.load(points), l);
                s.store(e, exp_v(s, s.mul(s.mul(d, d), neg_q)));
            }
        }
    }
    // The level of each axis for node k, first axis fastest.
    let mut j = [0usize; D];
    for k in 0..out.ncols() {
        let col = out.rb_mut().col_mut(k).as_slice_mut();
        #[expect(
            clippy::indexing_slicing,
            reason = "`D ≥ 1` (`Centres` has no grid of 0 axes); `j[a] < m_a`, so `at + j[a]` is \
                      a row of `e` (one per level); `i < n ≤ TILE`, and each row holds `TILE` \
                      values"
        )]
        for i in (0..n).step_by(S::LANES) {
            let mut p = s.load(&e[axes[0].0 + j[0]][i..]);
            for (&(at, _), &j) in axes.iter().zip(&j).skip(1) {
                p = s.mul(p, s.load(&e[at + j][i..]));
            }
            store_padded(s, col, i, p);
        }
        for (j, &(_, m)) in j.iter_mut().zip(axes) {
            *j += 1;
            if *j < m {
                break;
            }
            *j = 0;
        }
    }
}
