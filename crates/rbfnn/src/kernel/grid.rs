//! The separable basis of a uniform-width tensor grid:
//! `φ_k(Z) = Π_a exp(−(Z_a − level_a[j_a(k)])²/b²)` (the Gaussian of `‖Z − c_k‖²` factorises
//! over the axes), so `Σ_a m_a` exps and about 2L products replace L exps and L·D flops.

use arrayvec::ArrayVec;

use super::Simd;
use super::ops::MAX_LANES;
use crate::exp::exp_v;
use crate::net::MAX_GRID_LEVELS;
use crate::{Centres, Storage};

/// Runs spreading `z` over the levels: one per axis and widest vector its levels touch, each
/// holding at least one level, so at most one per level.
type SpreadRuns = ArrayVec<Masked, MAX_GRID_LEVELS>;

/// Runs selecting the factors of a table of at most `MAX_LANES` nodes: one per level of its
/// axes (each of two or more levels, so at most 6 of them for 8 nodes).
type SelectRuns = ArrayVec<Masked, MAX_LANES>;

/// Largest outer table `U` (nodes): the one stage that multiplies `T` by `U` replaces
/// several doubling stages, each of which waits for the stores of the one before.
const MAX_OUTER: usize = 8 * MAX_LANES;

/// What [`grid_basis`] needs, laid out once when the network is built. It depends on the
/// grid only, not on the instruction set, so that every kernel computes the same products.
#[derive(Debug, Clone)]
pub(crate) struct GridPlan<const D: usize> {
    /// The levels of all axes, concatenated in axis order; zero past `levels`.
    level: [f64; MAX_GRID_LEVELS],
    /// `Σ_a m_a`.
    levels: usize,
    /// `(offset in level, m_a)` of every axis, in axis order.
    axis: [(usize, usize); D],
    /// `−1/b²`.
    neg_q: f64,
    /// `z_a` spread over the levels of axis `a`, one widest vector of levels at a time:
    /// `src` is the axis, a run per vector.
    spread: SpreadRuns,
    /// Where the factors of the single-level axes are (they multiply every node); the first
    /// `constants` entries are used.
    constant: [usize; D],
    constants: usize,
    /// The first axes of two or more levels with at most `MAX_LANES` nodes together (the
    /// vector `T`), one run per axis selecting its factor per lane: `src` is the index of
    /// the factor.
    select: SelectRuns,
    /// Nodes of `T`.
    table: usize,
    /// If `T` fills a widest vector, the next axes of two or more levels with at most
    /// [`MAX_OUTER`] nodes together make the outer table `U`: its first axes (at most
    /// `MAX_LANES` nodes, the vector `A`) selected per lane like `T`, ...
    outer: SelectRuns,
    /// ... (nodes of `A`) ...
    outer_table: usize,
    /// ... and `(offset, m_a)` of the other axes of `U`, as stages on `A`; the first
    /// `outer_stages` entries are used.
    outer_stage: [(usize, usize); D],
    outer_stages: usize,
    /// Nodes of `U` (1 if there are no such axes).
    outer_len: usize,
    /// `(offset, m_a)` of the other axes of two or more levels, in axis order; the first
    /// `stages` entries are used.
    stage: [(usize, usize); D],
    stages: usize,
}

/// One term of a run of masked broadcasts, `v[src]·mask`, added to an accumulator of one
/// widest vector (`at` says which: its first lane); `last` ends the run. A run's masks are
/// 1 in disjoint lanes and 0 elsewhere, so its sum selects one term per lane, exactly.
#[derive(Debug, Clone)]
struct Masked {
    src: usize,
    at: usize,
    mask: [f64; MAX_LANES],
    last: bool,
}

/// Appends a 1 at lane `lane < MAX_LANES` of vector `at` of run `(src, at)`: to the last term if it is
/// that run's, else as a new term (ending the previous run if it was another vector's or
/// `new_run`).
fn mark<const N: usize>(
    terms: &mut ArrayVec<Masked, N>,
    src: usize,
    at: usize,
    lane: usize,
    new_run: bool,
) {
    match terms.last_mut() {
        Some(t) if (t.src, t.at) == (src, at) => {
            if let Some(m) = t.mask.get_mut(lane) {
                *m = 1.0;
            }
        }
        last => {
            if let Some(t) = last {
                t.last = new_run || t.at != at;
            }
            let mut mask = [0.0; MAX_LANES];
            if let Some(m) = mask.get_mut(lane) {
                *m = 1.0;
            }
            terms.push(Masked {
                src,
                at,
                mask,
                last: false,
            });
        }
    }
}

impl<const D: usize> GridPlan<D> {
    /// The plan for `centres` with width `b`, if they are a grid whose levels fit the
    /// separable path (`Σ_a m_a ≤ MAX_GRID_LEVELS`).
    pub(crate) fn new<S: Storage>(centres: &Centres<D, S>, b: f64) -> Option<Self> {
        let shape = centres.grid_shape()?;
        if shape.iter().sum::<usize>() > MAX_GRID_LEVELS {
            return None;
        }
        let mut plan = Self {
            level: [0.0; MAX_GRID_LEVELS],
            levels: 0,
            axis: [(0, 0); D],
            neg_q: -1.0 / (b * b),
            spread: ArrayVec::new(),
            constant: [0; D],
            constants: 0,
            select: ArrayVec::new(),
            table: 1,
            outer: ArrayVec::new(),
            outer_table: 1,
            outer_stage: [(0, 0); D],
            outer_stages: 0,
            outer_len: 1,
            stage: [(0, 0); D],
            stages: 0,
        };
        let (mut select, mut selected) = ([(0, 0); D], 0);
        let (mut outer, mut outers) = ([(0, 0); D], 0);
        // Each list gets at most one entry per axis, so none overflows its `D` entries; the
        // levels fit `level` (their sum was checked above).
        let put = |list: &mut [(usize, usize); D], count: &mut usize, entry| {
            if let Some(e) = list.get_mut(*count) {
                *e = entry;
            }
            *count += 1;
        };
        for ((a, &m), axis) in shape.iter().enumerate().zip(&mut plan.axis) {
            let at = plan.levels;
            for (j, level) in plan.level.iter_mut().skip(at).take(m).enumerate() {
                *level = centres.grid_level(a, j).unwrap_or(f64::NAN);
            }
            *axis = (at, m);
            for j in at..at + m {
                mark(&mut plan.spread, a, j - j % MAX_LANES, j % MAX_LANES, false);
            }
            if m == 1 {
                if let Some(c) = plan.constant.get_mut(plan.constants) {
                    *c = at;
                }
                plan.constants += 1;
            } else if plan.outer_len == 1 && plan.stages == 0 && plan.table * m <= MAX_LANES {
                put(&mut select, &mut selected, (at, m));
                plan.table *= m;
            } else if plan.stages == 0 && plan.table == MAX_LANES && plan.outer_len * m <= MAX_OUTER
            {
                if plan.outer_stages == 0 && plan.outer_table * m <= MAX_LANES {
                    put(&mut outer, &mut outers, (at, m));
                    plan.outer_table *= m;
                } else {
                    put(&mut plan.outer_stage, &mut plan.outer_stages, (at, m));
                }
                plan.outer_len *= m;
            } else {
                put(&mut plan.stage, &mut plan.stages, (at, m));
            }
            plan.levels += m;
        }
        plan.select = select_runs(select.get(..selected).unwrap_or_default(), plan.table);
        plan.outer = select_runs(outer.get(..outers).unwrap_or_default(), plan.outer_table);
        if let Some(t) = plan.spread.last_mut() {
            t.last = true;
        }
        Some(plan)
    }
}

/// What the batch basis reads of the plan.
#[cfg(feature = "batch")]
impl<const D: usize> GridPlan<D> {
    /// The levels of all axes, concatenated (see [`GridPlan::axes`]).
    pub(crate) fn level_values(&self) -> &[f64] {
        // `levels ≤ MAX_GRID_LEVELS` (checked by `GridPlan::new`).
        self.level.get(..self.levels).unwrap_or(&self.level)
    }

    /// `(offset, m_a)` of each axis's levels in [`GridPlan::level_values`].
    pub(crate) fn axes(&self) -> &[(usize, usize); D] {
        &self.axis
    }

    /// `−1/b²`.
    pub(crate) fn neg_q(&self) -> f64 {
        self.neg_q
    }
}

/// The runs that select, in lane `i < nodes ≤ MAX_LANES`, the factor of node `i` of the
/// table of `axes` (`(offset, m)` each, first axis fastest): its level on the k-th axis is
/// `(i / stride) mod m`, `stride` = Π of the levels of the axes before. One run per axis.
fn select_runs(axes: &[(usize, usize)], nodes: usize) -> SelectRuns {
    let mut terms = ArrayVec::new();
    let mut stride = 1;
    for &(at, m) in axes {
        for j in 0..m {
            for lane in (0..nodes).filter(|lane| (lane / stride) % m == j) {
                mark(&mut terms, at + j, 0, lane, j == 0);
            }
        }
        stride *= m;
    }
    if let Some(t) = terms.last_mut() {
        t.last = true;
    }
    terms
}

/// The separable grid basis into `out` (`out.len() = L`): node
/// `k = j_0 + m_0·(j_1 + m_1·(…))` (first axis fastest) gets `Π_a e_{a, j_a}` with
/// `e_{a,j} = exp(−(z_a − level_a[j])²/b²)`.
///
/// 1. `z_a` spread over the levels of axis `a` in registers ([`runs`]), the arguments
///    `(z_a − level)²·(−1/b²)` (two roundings, the same on every kernel) and their exps,
///    a whole vector at a time (padding lanes are exp(0), unused).
/// 2. The product of the single-level axes' factors (e.g. a bias input), times the
///    factors of the first axes selected per lane ([`runs`]): the vector `T` of the first
///    `P ≤ MAX_LANES` nodes, stored once (a vector load of values stored one by one would
///    wait for the stores to reach the cache: no store forwarding).
/// 3. If `T` fills a widest vector, the outer table `U` of the next axes (at most
///    [`MAX_OUTER`] nodes; [`outer_table`], independent of `T`), and block `j` of the
///    output is `T·U[j]` from the registers: one pass instead of a [`stage`] per axis over
///    the whole output (each stage waits for the stores of the one before: that chain was
///    the critical path of the basis).
/// 4. One [`stage`] per other axis: `len` products become `m·len`.
///
/// Every node is the product of its D factors with at most D − 1 roundings (factors of 1
/// are exact): `T`'s in axis order, times `U`'s in axis order, then the other axes'. For
/// the paper's grid (8 axes of 2 levels, a bias axis) on AVX-512: 17 exps (3 vectors of
/// 8), `T` of 8 nodes (axes 0–2), `U` of 32 (`A` of axes 3–5, stages of axes 6 and 7:
/// 6 vector products), then 32 vector products.
#[inline(always)]
pub(crate) fn grid_basis<S: Simd, const D: usize>(
    s: S,
    g: &GridPlan<D>,
    z: &[f64; D],
    out: &mut [f64],
) {
    let neg_q = s.splat(g.neg_q);
    let mut e = [0.0; MAX_GRID_LEVELS];
    runs(
        s,
        &g.spread,
        z,
        #[inline(always)]
        |at, zs| {
            // `at` is a multiple of `MAX_LANES` below the levels' count, which is at most
            // `MAX_GRID_LEVELS` (a multiple of `MAX_LANES`): the vector is within both.
            let span = at..at + MAX_LANES;
            let (Some(level), Some(e)) = (g.level.get(span.clone()), e.get_mut(span)) else {
                return;
            };
            for ((&z, level), e) in zs
                .iter()
                .zip(level.chunks_exact(S::LANES))
                .zip(e.chunks_exact_mut(S::LANES))
            {
                let d = s.sub(z, s.load(level));
                s.store(e, exp_v(s, s.mul(s.mul(d, d), neg_q)));
            }
        },
    );
    let seed = g
        .constant
        .iter()
        .take(g.constants)
        .filter_map(|&at| e.get(at))
        .fold(1.0, |p, &f| p * f);
    let t = select_product(s, &g.select, &e, seed);
    let mut len = g.table;
    if g.outer_len > 1 {
        // `T` fills a widest vector (see `GridPlan::outer`): block `j` is `T·U[j]`,
        // straight from the registers.
        len *= g.outer_len;
        let u = outer_table(s, g, &e);
        let blocks = out.chunks_exact_mut(MAX_LANES).take(len / MAX_LANES);
        for (block, &u) in blocks.zip(&u) {
            let u = s.splat(u);
            for (&t, block) in t.iter().zip(block.chunks_exact_mut(S::LANES)) {
                s.store(block, s.mul(t, u));
            }
        }
    } else if let Some(head) = out.get_mut(..MAX_LANES) {
        for (&t, head) in t.iter().zip(head.chunks_exact_mut(S::LANES)) {
            s.store(head, t);
        }
    } else {
        let mut tmp = [0.0; MAX_LANES];
        for (&t, tmp) in t.iter().zip(tmp.chunks_exact_mut(S::LANES)) {
            s.store(tmp, t);
        }
        for (out, &t) in out.iter_mut().take(len).zip(&tmp) {
            *out = t;
        }
    }
    for &(at, m) in g.stage.iter().take(g.stages) {
        stage(s, out, len, e.get(at..at + m).unwrap_or_default());
        len *= m;
    }
}

/// `seed` times the factors the runs `terms` select per lane, in their order (lanes past
/// the table's nodes are unused): `T`, or `A` with seed 1 (exact).
#[inline(always)]
fn select_product<S: Simd>(
    s: S,
    terms: &[Masked],
    e: &[f64; MAX_GRID_LEVELS],
    seed: f64,
) -> [S::V; MAX_LANES] {
    let mut t = [s.splat(seed); MAX_LANES];
    runs(
        s,
        terms,
        e,
        #[inline(always)]
        |_, factors| {
            for ((t, &f), _) in t
                .iter_mut()
                .zip(factors)
                .zip((0..MAX_LANES).step_by(S::LANES))
            {
                *t = s.mul(*t, f);
            }
        },
    );
    t
}

/// The outer table `U` of [`GridPlan::outer`]: the vector `A` of its first axes, then one
/// [`stage`] per other axis of `U` (short: `U` has at most [`MAX_OUTER`] nodes, and they
/// overlap with `T`). Node `u` is the product of its factors in axis order, the first by
/// 1 (exact); entries past `outer_len` are unused.
#[inline(always)]
fn outer_table<S: Simd, const D: usize>(
    s: S,
    g: &GridPlan<D>,
    e: &[f64; MAX_GRID_LEVELS],
) -> [f64; MAX_OUTER] {
    let mut u = [0.0; MAX_OUTER];
    let a = select_product(s, &g.outer, e, 1.0);
    let head = u.chunks_exact_mut(S::LANES).take(MAX_LANES / S::LANES);
    for (&a, u) in a.iter().zip(head) {
        s.store(u, a);
    }
    let mut len = g.outer_table;
    for &(at, m) in g.outer_stage.iter().take(g.outer_stages) {
        stage(s, &mut u, len, e.get(at..at + m).unwrap_or_default());
        len *= m;
    }
    u
}

/// Evaluates runs of masked broadcasts: for each run, the sum `Σ v[src]·mask` over its
/// terms, as the `MAX_LANES / LANES` vectors of one widest vector, goes to
/// `done(at, sums)` (the sums sit in the first `MAX_LANES / LANES` entries).
#[inline(always)]
fn runs<S: Simd>(
    s: S,
    terms: &[Masked],
    v: &[f64],
    mut done: impl FnMut(usize, &[S::V; MAX_LANES]),
) {
    let zero = s.splat(0.0);
    let mut acc = [zero; MAX_LANES];
    for t in terms {
        // `src` is an axis of `z` or a level of `e` (see `Masked`).
        let x = s.splat(v.get(t.src).copied().unwrap_or(0.0));
        for (acc, mask) in acc.iter_mut().zip(t.mask.chunks_exact(S::LANES)) {
            *acc = s.mul_add(x, s.load(mask), *acc);
        }
        if t.last {
            done(t.at, &acc);
            acc = [zero; MAX_LANES];
        }
    }
}

/// One tensor-product stage: on entry `buf[..len]` holds the products so far; on exit
/// block `j < f.len()`, `buf[j·len..][..len]`, holds them times `f[j]` (the new factor
/// varies slowest): blocks `j ≥ 1` from block 0, then block 0 in place.
#[inline(always)]
fn stage<S: Simd>(s: S, buf: &mut [f64], len: usize, f: &[f64]) {
    let Some((&f0, rest)) = f.split_first() else {
        return;
    };
    // `buf` holds the `f.len()` blocks (the plan's node count).
    let Some((head, mut tail)) = buf.split_at_mut_checked(len) else {
        return;
    };
    for &fj in rest {
        let Some((block, after)) = tail.split_at_mut_checked(len) else {
            break;
        };
        scale(s, block, head, fj);
        tail = after;
    }
    scale_in_place(s, head, f0);
}

/// `dst[i] = src[i]·f` (equal lengths): whole vectors, then scalar products for a partial
/// rest (the same IEEE products).
#[inline(always)]
fn scale<S: Simd>(s: S, dst: &mut [f64], src: &[f64], f: f64) {
    let fv = s.splat(f);
    let mut d = dst.chunks_exact_mut(S::LANES);
    let mut x = src.chunks_exact(S::LANES);
    for (d, x) in (&mut d).zip(&mut x) {
        s.store(d, s.mul(s.load(x), fv));
    }
    for (d, &x) in d.into_remainder().iter_mut().zip(x.remainder()) {
        *d = x * f;
    }
}

/// `x[i] *= f`, as [`scale`] computes it.
#[inline(always)]
fn scale_in_place<S: Simd>(s: S, x: &mut [f64], f: f64) {
    let fv = s.splat(f);
    let mut v = x.chunks_exact_mut(S::LANES);
    for x in &mut v {
        let p = s.mul(s.load(x), fv);
        s.store(x, p);
    }
    for x in v.into_remainder() {
        *x *= f;
    }
}
