//! The routines, written once over [`Simd`] and instantiated for every instruction set.
//!
//! Every routine processes whole vectors; a partial last vector goes through a zero-padded
//! stack copy, so the tail gets exactly the same operations as the body.

use super::Simd;
use crate::exp::exp_v;

/// Widest vector of any implementation, in lanes (AVX-512: 8). Centre arrays are padded to a
/// multiple of it.
pub(crate) const MAX_LANES: usize = 8;

/// Loads `LANES` values of `src` from `i`, zero-padding past its end.
#[inline(always)]
fn load_padded<S: Simd>(s: S, src: &[f64], i: usize) -> S::V {
    let src = src.get(i..).unwrap_or_default();
    if S::LANES <= src.len() {
        s.load(src)
    } else {
        s.load(&pad(src))
    }
}

/// Stores the lanes of `v` to `dst` from `i`, dropping those past its end.
#[inline(always)]
pub(crate) fn store_padded<S: Simd>(s: S, dst: &mut [f64], i: usize, v: S::V) {
    let dst = dst.get_mut(i..).unwrap_or_default();
    if S::LANES <= dst.len() {
        s.store(dst, v);
    } else {
        let mut tmp = [0.0; MAX_LANES];
        s.store(&mut tmp, v);
        copy_prefix(dst, &tmp);
    }
}

/// `dst[i] = src[i]` for `i < dst.len()` (`src` at least as long): the partial last vector
/// back from its zero-padded copy.
#[inline(always)]
fn copy_prefix(dst: &mut [f64], src: &[f64]) {
    for (d, &x) in dst.iter_mut().zip(src) {
        *d = x;
    }
}

/// `out[i..i+LANES] = f(i)` for every vector start `i` of `out`.
#[inline(always)]
fn for_each_vector<S: Simd>(s: S, out: &mut [f64], mut f: impl FnMut(usize) -> S::V) {
    for i in (0..out.len()).step_by(S::LANES) {
        let v = f(i);
        store_padded(s, out, i, v);
    }
}

/// Gaussian basis, direct: `out[k] = exp(−‖z − c_k‖² · q_k)` with `q_k = 1/b_k²`, passed
/// negated as `neg_q[k]`.
///
/// `coords` holds axis `a` of node `k` at `a·stride + k` (structure of arrays); `stride` and
/// `neg_q.len()` are ≥ `out.len()` rounded up to [`MAX_LANES`]. The squared distance is
/// accumulated over the even and the odd axes separately, `acc ← (z_a − c_a)² + acc` (fused
/// where there is FMA), then added.
#[inline(always)]
pub(crate) fn basis<S: Simd, const D: usize>(
    s: S,
    coords: &[f64],
    stride: usize,
    neg_q: &[f64],
    z: &[f64; D],
    out: &mut [f64],
) {
    let mut zs = [s.splat(0.0); D];
    let mut axes: [&[f64]; D] = [&[]; D];
    #[expect(
        clippy::indexing_slicing,
        reason = "`a < D` and `coords` has `D·stride` values (the padded layout of `Centres`); \
                  the same axes by `chunks_exact(stride)` made the direct NN step ~11 % slower \
                  on AVX2"
    )]
    for (a, (za, axis)) in zs.iter_mut().zip(&mut axes).enumerate() {
        *za = s.splat(z[a]);
        *axis = &coords[a * stride..(a + 1) * stride];
    }
    // Phase 1: the arguments (short dependency chains), phase 2: their exps in place, so
    // that the out-of-order window holds more independent exps (measured faster than one
    // pass, and than staging the arguments in an aligned stack chunk).
    for_each_vector(
        s,
        out,
        #[inline(always)]
        #[expect(
            clippy::indexing_slicing,
            reason = "`k` is a vector start of `out`, and each axis and `neg_q` hold `out.len()` \
                      rounded up to `MAX_LANES` values (the padded layout, checked when the \
                      network is built); `a % 2 < 2`"
        )]
        |k| {
            // Two partial sums (even and odd axes) halve the dependency chain.
            let mut acc = [s.splat(0.0); 2];
            for (a, (axis, &za)) in axes.iter().zip(&zs).enumerate() {
                let d = s.sub(s.load(&axis[k..]), za);
                acc[a % 2] = s.mul_add(d, d, acc[a % 2]);
            }
            s.mul(s.add(acc[0], acc[1]), s.load(&neg_q[k..]))
        },
    );
    exp_in_place(s, out);
}

/// `x[i] = exp(x[i])`.
#[inline(always)]
fn exp_in_place<S: Simd>(s: S, x: &mut [f64]) {
    let mut whole = x.chunks_exact_mut(S::LANES);
    for x in &mut whole {
        let v = exp_v(s, s.load(x));
        s.store(x, v);
    }
    let x = whole.into_remainder();
    if !x.is_empty() {
        let v = exp_v(s, s.load(&pad(x)));
        let mut tmp = [0.0; MAX_LANES];
        s.store(&mut tmp, v);
        copy_prefix(x, &tmp);
    }
}

/// Whether every `x[i]` is finite: `x·0` is `0` for finite `x` and NaN for ±∞ or NaN, so the
/// sum of these products is `0` exactly when all are finite (one `mul_add` per vector; the
/// padded tail adds zeros).
#[inline(always)]
pub(crate) fn all_finite<S: Simd>(s: S, x: &[f64]) -> bool {
    let zero = s.splat(0.0);
    let mut acc = [zero; 2];
    let (blocks, rest) = x.as_chunks::<BLOCK>();
    let tail = walk_vectors::<S>(
        x.len(),
        #[inline(always)]
        #[expect(
            clippy::indexing_slicing,
            reason = "`walk_vectors` gives the whole vectors of `x.len()` values: whole blocks \
                      of `blocks`, offsets of `rest`; `u < 2`"
        )]
        |at, u| {
            let v = s.load(match at {
                At::Block(b, o) => &blocks[b][o..],
                At::Rest(i) => &rest[i..],
            });
            acc[u] = s.mul_add(v, zero, acc[u]);
        },
    );
    let [mut acc0, acc1] = acc;
    if let Some(rest) = rest.get(tail..).filter(|rest| !rest.is_empty()) {
        acc0 = s.mul_add(s.load(&pad(rest)), zero, acc0);
    }
    s.reduce_sum(s.add(acc0, acc1)) == 0.0
}

/// `out[i] = exp(x[i])`; `x.len() == out.len()` (checked by the caller).
#[inline(always)]
pub(crate) fn exp_slice<S: Simd>(s: S, x: &[f64], out: &mut [f64]) {
    for_each_vector(
        s,
        out,
        #[inline(always)]
        |i| exp_v(s, load_padded(s, x, i)),
    );
}

/// Values per block of [`walk_vectors`]: two vectors of the widest implementation.
const BLOCK: usize = 2 * MAX_LANES;

/// Where a vector of [`walk_vectors`] starts.
#[derive(Clone, Copy)]
pub(crate) enum At {
    /// Offset `.1` in block `.0` of [`BLOCK`] values: callers index `as_chunks` arrays,
    /// whose lengths the compiler knows, so the main loop carries no bounds checks.
    Block(usize, usize),
    /// Offset in the values past the whole blocks (the `as_chunks` remainder).
    Rest(usize),
}

/// Calls `f(at, u)` for every whole vector of `n` values in order, with `u` the accumulator
/// it feeds: vector `v` goes to accumulator `v mod 2` (two independent `mul_add` chains
/// hide its latency). Returns the offset of the partial last vector in the remainder past
/// the blocks (its length if there is no partial vector); callers feed it to accumulator 0.
///
/// This walk fixes the summation order of every dot product of the crate (see [`dot`]), so
/// the fused and the separate predictions agree bit for bit.
#[inline(always)]
fn walk_vectors<S: Simd>(n: usize, mut f: impl FnMut(At, usize)) -> usize {
    let step = S::LANES;
    for b in 0..n / BLOCK {
        for v in 0..BLOCK / step {
            f(At::Block(b, v * step), v % 2);
        }
    }
    let rest = n % BLOCK;
    let full = rest - rest % step;
    let mut i = 0;
    while i + 2 * step <= full {
        f(At::Rest(i), 0);
        f(At::Rest(i + step), 1);
        i += 2 * step;
    }
    if i < full {
        f(At::Rest(i), 0);
    }
    full
}

/// `Σ_k w_k φ_k` over `w.len()` terms (`phi.len() ≥ w.len()`), summed in the order of
/// [`walk_vectors`], the zero-padded partial last vector into the first accumulator, then
/// the lanes of the two accumulators' sum.
#[inline(always)]
pub(crate) fn dot<S: Simd>(s: S, w: &[f64], phi: &[f64]) -> f64 {
    // Both `n` long (the callers pass `phi.len() ≥ w.len()`: the block's nodes, checked).
    let n = w.len().min(phi.len());
    let (w, phi) = (
        w.get(..n).unwrap_or_default(),
        phi.get(..n).unwrap_or_default(),
    );
    let ((w_blocks, w_rest), (p_blocks, p_rest)) =
        (w.as_chunks::<BLOCK>(), phi.as_chunks::<BLOCK>());
    let mut acc = [s.splat(0.0); 2];
    let tail = walk_vectors::<S>(
        w.len(),
        #[inline(always)]
        #[expect(
            clippy::indexing_slicing,
            reason = "`walk_vectors` gives the whole vectors of `w.len()` values, which `w` and \
                      `phi` both hold (cut to it above): whole blocks, offsets of the rests; \
                      `u < 2`"
        )]
        |at, u| {
            let (w, p) = match at {
                At::Block(b, o) => (&w_blocks[b][o..], &p_blocks[b][o..]),
                At::Rest(i) => (&w_rest[i..], &p_rest[i..]),
            };
            acc[u] = s.mul_add(s.load(w), s.load(p), acc[u]);
        },
    );
    let [mut acc0, acc1] = acc;
    if let (Some(w), Some(p)) = (w_rest.get(tail..), p_rest.get(tail..))
        && !w.is_empty()
    {
        acc0 = s.mul_add(s.load(&pad(w)), s.load(&pad(p)), acc0);
    }
    s.reduce_sum(s.add(acc0, acc1))
}

/// `x` (at most [`MAX_LANES`] values) zero-padded to a whole vector.
#[inline(always)]
fn pad(x: &[f64]) -> [f64; MAX_LANES] {
    let mut tmp = [0.0; MAX_LANES];
    copy_prefix(&mut tmp, x);
    tmp
}

/// Rows per pass of [`weight_pass`]: each vector of `φ` (and of the per-node inputs) is
/// loaded once for this many weight rows. Five where there are 32 vector registers (AVX-512:
/// 10 accumulators, 5 coefficients, 5 rows and `φ`), four elsewhere (AVX2 has 16).
const fn rows_per_pass<S: Simd>() -> usize {
    if S::LANES >= 8 { 5 } else { 4 }
}

/// A weight row as [`weight_pass`] takes it: one slice updated in place (`&mut [f64]`), or a
/// source row that is only read and a destination row that receives the update
/// (`(&[f64], &mut [f64])`, a staged step: the source keeps its weights). Both go through
/// the same pass, so the two give the same bits.
pub(crate) trait WeightRow<'w>: Default {
    /// The row cut to the pass's length, as [`Group::run`] walks it.
    type Cut: CutRow;

    /// Values `range` of the row (empty if it is not within the row).
    fn sub(self, range: core::ops::Range<usize>) -> Self;

    /// The first `n` values, in whole blocks of [`BLOCK`] and the rest; the row holds at least
    /// `n` values (the callers' rows have the block's node count, checked).
    fn cut(self, n: usize) -> Self::Cut;
}

/// A row of a [`weight_pass`] cut to its length ([`WeightRow::cut`]): where the weights on
/// entry are read and the updated ones written, vector by vector.
pub(crate) trait CutRow: Default {
    /// The vector at `at` of the weights on entry.
    fn load<S: Simd>(&self, s: S, at: At) -> S::V;
    /// Writes the updated vector at `at`.
    fn store<S: Simd>(&mut self, s: S, at: At, v: S::V);
    /// The partial last vector, from `tail` in the rest: the weights on entry zero-padded.
    fn load_tail<S: Simd>(&self, s: S, tail: usize) -> S::V;
    /// Writes the lanes of the updated partial last vector that are in the row.
    fn store_tail<S: Simd>(&mut self, s: S, tail: usize, v: S::V);
}

/// One row read and written in place: its whole blocks and the rest.
#[derive(Default)]
pub(crate) struct InPlace<'w>(&'w mut [[f64; BLOCK]], &'w mut [f64]);

/// A source row read and a destination row of the same length written: blocks and rest of
/// each.
#[derive(Default)]
pub(crate) struct Staged<'w> {
    from: (&'w [[f64; BLOCK]], &'w [f64]),
    to: InPlace<'w>,
}

impl<'w> WeightRow<'w> for &'w mut [f64] {
    type Cut = InPlace<'w>;

    #[inline(always)]
    fn sub(self, range: core::ops::Range<usize>) -> Self {
        self.get_mut(range).unwrap_or_default()
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "the row holds at least `n` values (the callers' rows have the block's \
                  nodes, checked); slicing to `n` lets the compiler drop the bounds checks of \
                  the loop"
    )]
    fn cut(self, n: usize) -> InPlace<'w> {
        let (blocks, rest) = self[..n].as_chunks_mut::<BLOCK>();
        InPlace(blocks, rest)
    }
}

impl<'w> WeightRow<'w> for (&'w [f64], &'w mut [f64]) {
    type Cut = Staged<'w>;

    #[inline(always)]
    fn sub(self, range: core::ops::Range<usize>) -> Self {
        (
            self.0.get(range.clone()).unwrap_or_default(),
            self.1.sub(range),
        )
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "both rows hold at least `n` values (the callers' rows have the blocks' \
                  nodes, checked equal); slicing to `n` lets the compiler drop the bounds \
                  checks of the loop"
    )]
    fn cut(self, n: usize) -> Staged<'w> {
        Staged {
            from: self.0[..n].as_chunks::<BLOCK>(),
            to: self.1.cut(n),
        }
    }
}

impl CutRow for InPlace<'_> {
    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`at` is a whole vector of the row's length (`walk_vectors`): a whole block, \
                  or an offset of the rest"
    )]
    fn load<S: Simd>(&self, s: S, at: At) -> S::V {
        s.load(match at {
            At::Block(b, o) => &self.0[b][o..],
            At::Rest(i) => &self.1[i..],
        })
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`at` is a whole vector of the row's length, as in `load`"
    )]
    fn store<S: Simd>(&mut self, s: S, at: At, v: S::V) {
        s.store(
            match at {
                At::Block(b, o) => &mut self.0[b][o..],
                At::Rest(i) => &mut self.1[i..],
            },
            v,
        );
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`tail ≤` the rest's length (`walk_vectors`)"
    )]
    fn load_tail<S: Simd>(&self, s: S, tail: usize) -> S::V {
        s.load(&pad(&self.1[tail..]))
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`tail ≤` the rest's length, which is under `MAX_LANES` from `tail` on"
    )]
    fn store_tail<S: Simd>(&mut self, s: S, tail: usize, v: S::V) {
        let w = &mut self.1[tail..];
        let mut tmp = [0.0; MAX_LANES];
        s.store(&mut tmp, v);
        let m = w.len();
        w.copy_from_slice(&tmp[..m]);
    }
}

impl CutRow for Staged<'_> {
    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`at` is a whole vector of the row's length (`walk_vectors`), which the \
                  source has as the destination does"
    )]
    fn load<S: Simd>(&self, s: S, at: At) -> S::V {
        s.load(match at {
            At::Block(b, o) => &self.from.0[b][o..],
            At::Rest(i) => &self.from.1[i..],
        })
    }

    #[inline(always)]
    fn store<S: Simd>(&mut self, s: S, at: At, v: S::V) {
        self.to.store(s, at, v);
    }

    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`tail ≤` the rest's length (`walk_vectors`)"
    )]
    fn load_tail<S: Simd>(&self, s: S, tail: usize) -> S::V {
        s.load(&pad(&self.from.1[tail..]))
    }

    #[inline(always)]
    fn store_tail<S: Simd>(&mut self, s: S, tail: usize, v: S::V) {
        self.to.store_tail(s, tail, v);
    }
}

/// The fused predict + adapt of a weight block: for every row `w_r` (each of `phi.len()`
/// values), `emit(r, Σ_k w_rk φ_k)` with the weights on entry (summed as [`dot`] sums), and,
/// vector by vector, `w_r ← update(w_r, φ, ins, c_r)` with `c_r = splat(row_coef(r))` and
/// `ins` the matching vectors of the per-node inputs (each at least `phi.len()` long).
///
/// One pass over the weights, reading each `w` vector once; rows go in groups of
/// [`rows_per_pass`] that share every load of `φ` and `ins`. The rows ([`WeightRow`]) are
/// updated in place or written to a destination (the source then unchanged): the same
/// operations in the same order either way.
#[inline(always)]
pub(crate) fn weight_pass<'w, S: Simd, W: WeightRow<'w>, const N: usize>(
    s: S,
    rows: impl ExactSizeIterator<Item = W>,
    phi: &[f64],
    ins: [&[f64]; N],
    row_coef: impl Fn(usize) -> f64,
    update: impl Fn(S::V, S::V, [S::V; N], S::V) -> S::V,
    mut emit: impl FnMut(usize, f64),
) {
    let n = phi.len();
    let mut cut = ins;
    for x in &mut cut {
        #[expect(
            clippy::indexing_slicing,
            reason = "the callers pass inputs of at least `phi.len()` values (per-node \
                      coefficients of `phi`'s chunk)"
        )]
        let short = &x[..n];
        *x = short;
    }
    let group = Group {
        s,
        phi,
        ins: cut,
        update: &update,
    };
    let mut rows = rows;
    let mut first = 0;
    while rows.len() > 0 {
        let coef = |j| row_coef(first + j);
        let y: &[f64] = match rows.len().min(rows_per_pass::<S>()) {
            1 => &group.run::<W, 1>(&mut rows, coef),
            2 => &group.run::<W, 2>(&mut rows, coef),
            3 => &group.run::<W, 3>(&mut rows, coef),
            4 => &group.run::<W, 4>(&mut rows, coef),
            _ => &group.run::<W, 5>(&mut rows, coef),
        };
        for (j, &y) in y.iter().enumerate() {
            emit(first + j, y);
        }
        first += y.len();
    }
}

/// What the row groups of one [`weight_pass`] share.
struct Group<'a, S: Simd, const N: usize, U> {
    s: S,
    phi: &'a [f64],
    /// The per-node inputs, cut to `phi.len()`.
    ins: [&'a [f64]; N],
    update: &'a U,
}

impl<S: Simd, const N: usize, U> Group<'_, S, N, U>
where
    U: Fn(S::V, S::V, [S::V; N], S::V) -> S::V,
{
    /// [`weight_pass`] for the next `R` rows of `rows` (which has at least `R` left), with
    /// row coefficients `coef(j)`, `j < R`; returns their predictions.
    ///
    /// Written with plain loops: `array::map` and `array::from_fn` are not always inlined,
    /// and a vector operation in a closure they call would leave the `#[target_feature]`
    /// function.
    #[inline(always)]
    #[expect(
        clippy::indexing_slicing,
        reason = "`walk_vectors` gives the whole vectors of `phi.len()` values, to which the \
                  inputs are cut by `weight_pass` and the rows by `WeightRow::cut`: whole \
                  blocks, offsets of the rests, the partial vector at `tail ≤` their length; \
                  `u < 2`"
    )]
    fn run<'w, W: WeightRow<'w>, const R: usize>(
        &self,
        rows: &mut impl Iterator<Item = W>,
        coef: impl Fn(usize) -> f64,
    ) -> [f64; R] {
        let (s, n) = (self.s, self.phi.len());
        let mut w: [W::Cut; R] = core::array::from_fn(|_| W::Cut::default());
        // Every row cut to `n` (the caller passes at least `R` rows; a missing one would
        // panic in the cut), so the compiler knows all have `phi`'s blocks: no bounds checks
        // in the loop.
        for w in &mut w {
            *w = rows.next().unwrap_or_default().cut(n);
        }
        let mut c = [s.splat(0.0); R];
        for (j, c) in c.iter_mut().enumerate() {
            *c = s.splat(coef(j));
        }
        let mut acc = [[s.splat(0.0); 2]; R];
        let (p_blocks, p_rest) = self.phi.as_chunks::<BLOCK>();
        let tail = walk_vectors::<S>(
            n,
            #[inline(always)]
            |at, u| {
                let mut x = [s.splat(0.0); N];
                for (x, input) in x.iter_mut().zip(self.ins) {
                    *x = s.load(match at {
                        At::Block(b, o) => &input.as_chunks::<BLOCK>().0[b][o..],
                        At::Rest(i) => &input.as_chunks::<BLOCK>().1[i..],
                    });
                }
                let p = s.load(match at {
                    At::Block(b, o) => &p_blocks[b][o..],
                    At::Rest(i) => &p_rest[i..],
                });
                // All rows' loads before any store: rows of 256 weights are 4 KiB apart in
                // pairs, and a load that follows a store to the same address modulo 4 KiB
                // waits for it (4K aliasing).
                let mut old = [s.splat(0.0); R];
                for (old, w) in old.iter_mut().zip(w.iter()) {
                    *old = w.load(s, at);
                }
                for (((w, acc), &c), &old) in w.iter_mut().zip(&mut acc).zip(&c).zip(&old) {
                    w.store(s, at, self.vector(old, p, x, c, &mut acc[u]));
                }
            },
        );
        if tail < p_rest.len() {
            // The partial last vector through zero-padded copies: the same operations.
            let mut x = [s.splat(0.0); N];
            for (x, input) in x.iter_mut().zip(self.ins) {
                *x = s.load(&pad(&input.as_chunks::<BLOCK>().1[tail..]));
            }
            let p = s.load(&pad(&p_rest[tail..]));
            for ((w, acc), &c) in w.iter_mut().zip(&mut acc).zip(&c) {
                let new = self.vector(w.load_tail(s, tail), p, x, c, &mut acc[0]);
                w.store_tail(s, tail, new);
            }
        }
        let mut y = [0.0; R];
        for (y, [a, b]) in y.iter_mut().zip(acc) {
            *y = s.reduce_sum(s.add(a, b));
        }
        y
    }

    /// One vector of one row (`w`: its weights on entry; `p`, `x`: the matching vectors
    /// of `φ` and the inputs): `acc += w·φ`, and the updated weights.
    #[inline(always)]
    fn vector(&self, w: S::V, p: S::V, x: [S::V; N], c: S::V, acc: &mut S::V) -> S::V {
        *acc = self.s.mul_add(w, p, *acc);
        (self.update)(w, p, x, c)
    }
}
