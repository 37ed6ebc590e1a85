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
    if i + S::LANES <= src.len() {
        s.load(&src[i..])
    } else {
        let mut tmp = [0.0; MAX_LANES];
        tmp[..src.len() - i].copy_from_slice(&src[i..]);
        s.load(&tmp)
    }
}

/// Stores the lanes of `v` to `dst` from `i`, dropping those past its end.
#[inline(always)]
fn store_padded<S: Simd>(s: S, dst: &mut [f64], i: usize, v: S::V) {
    if i + S::LANES <= dst.len() {
        s.store(&mut dst[i..], v);
    } else {
        let mut tmp = [0.0; MAX_LANES];
        s.store(&mut tmp, v);
        let n = dst.len() - i;
        dst[i..].copy_from_slice(&tmp[..n]);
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

/// The fold behind the weight passes: `Σ` of the lanes of `acc ← f(acc, io_i, ins_i)`
/// over the vectors `io_i = io[i..i+LANES]` (updated in place by `f`) and the matching
/// vectors of every input (each at least `io.len()` long). Four interleaved accumulators hide
/// the `mul_add` latency; the partial last vector goes through zero-padded copies.
#[inline(always)]
fn fold_vectors<S: Simd, const N: usize>(
    s: S,
    io: &mut [f64],
    ins: [&[f64]; N],
    mut f: impl FnMut(S::V, &mut [f64], [&[f64]; N]) -> S::V,
) -> f64 {
    let step = S::LANES;
    let n = io.len();
    let full = n - n % step;
    let mut acc = [s.splat(0.0); 4];
    let mut i = 0;
    while i + 4 * step <= full {
        for (j, acc) in acc.iter_mut().enumerate() {
            let k = i + j * step;
            *acc = f(*acc, &mut io[k..k + step], ins.map(|x| &x[k..k + step]));
        }
        i += 4 * step;
    }
    while i < full {
        acc[0] = f(acc[0], &mut io[i..i + step], ins.map(|x| &x[i..i + step]));
        i += step;
    }
    if full < n {
        let mut io_tmp = [0.0; MAX_LANES];
        let mut in_tmp = [[0.0; MAX_LANES]; N];
        io_tmp[..n - full].copy_from_slice(&io[full..]);
        for (tmp, x) in in_tmp.iter_mut().zip(ins) {
            tmp[..n - full].copy_from_slice(&x[full..n]);
        }
        acc[0] = f(
            acc[0],
            &mut io_tmp,
            core::array::from_fn(|j| &in_tmp[j][..]),
        );
        io[full..].copy_from_slice(&io_tmp[..n - full]);
    }
    s.reduce_sum(s.add(s.add(acc[0], acc[1]), s.add(acc[2], acc[3])))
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
    for (a, (za, axis)) in zs.iter_mut().zip(&mut axes).enumerate() {
        *za = s.splat(z[a]);
        *axis = &coords[a * stride..(a + 1) * stride];
    }
    for_each_vector(
        s,
        out,
        #[inline(always)]
        |k| {
            // Two partial sums (even and odd axes) halve the dependency chain.
            let mut acc = [s.splat(0.0); 2];
            for (a, (axis, &za)) in axes.iter().zip(&zs).enumerate() {
                let d = s.sub(s.load(&axis[k..]), za);
                acc[a % 2] = s.mul_add(d, d, acc[a % 2]);
            }
            exp_v(s, s.mul(s.add(acc[0], acc[1]), s.load(&neg_q[k..])))
        },
    );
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

/// `Σ_k w_k φ_k` over `w.len()` terms (`phi.len() ≥ w.len()`), with four accumulators.
#[inline(always)]
pub(crate) fn dot<S: Simd>(s: S, w: &[f64], phi: &[f64]) -> f64 {
    let step = S::LANES;
    let mut acc = [s.splat(0.0); 4];
    let mut i = 0;
    while i + 4 * step <= w.len() {
        for (j, acc) in acc.iter_mut().enumerate() {
            let k = i + j * step;
            *acc = s.mul_add(s.load(&w[k..k + step]), s.load(&phi[k..k + step]), *acc);
        }
        i += 4 * step;
    }
    while i < w.len() {
        acc[0] = s.mul_add(load_padded(s, w, i), load_padded(s, phi, i), acc[0]);
        i += step;
    }
    s.reduce_sum(s.add(s.add(acc[0], acc[1]), s.add(acc[2], acc[3])))
}

/// Fused predict + adapt of one weight vector with node-independent coefficients:
/// returns `Σ_k w_k φ_k` with the weights on entry, and sets `w_k ← decay·w_k + drive·φ_k`.
/// One pass over `w`; `phi.len() ≥ w.len()`.
#[inline(always)]
pub(crate) fn dot_update<S: Simd>(s: S, w: &mut [f64], phi: &[f64], decay: f64, drive: f64) -> f64 {
    let (decay, drive) = (s.splat(decay), s.splat(drive));
    fold_vectors(
        s,
        w,
        [phi],
        #[inline(always)]
        |acc, w, [p]| {
            let (wv, p) = (s.load(w), s.load(p));
            s.store(w, s.mul_add(p, drive, s.mul(wv, decay)));
            s.mul_add(wv, p, acc)
        },
    )
}

/// Fused predict + adapt with per-node coefficients: returns `Σ_k w_k φ_k` (weights on
/// entry) and sets `w_k ← decay_k·w_k + signal·g_k`, where the caller passes
/// `g_k = −h_k φ_k`. `phi`, `decay`, `g` have at least `w.len()` entries.
#[inline(always)]
pub(crate) fn dot_update_per_node<S: Simd>(
    s: S,
    w: &mut [f64],
    phi: &[f64],
    decay: &[f64],
    g: &[f64],
    signal: f64,
) -> f64 {
    let signal = s.splat(signal);
    fold_vectors(
        s,
        w,
        [phi, decay, g],
        #[inline(always)]
        |acc, w, [p, d, g]| {
            let wv = s.load(w);
            s.store(w, s.mul_add(s.load(g), signal, s.mul(wv, s.load(d))));
            s.mul_add(wv, s.load(p), acc)
        },
    )
}

/// Tensor-product expansion for the separable grid path. On entry `out[..len]` holds the
/// products over the axes so far; on exit `out[j·len + i] = out_in[i]·f[j]` for
/// `j < f.len()`, `i < len` (the new axis varies slowest). `out.len() ≥ len·f.len()`.
///
/// Stages shorter than a vector run as scalar loops (same IEEE products, no padding).
#[inline(always)]
pub(crate) fn expand<S: Simd>(s: S, out: &mut [f64], len: usize, f: &[f64]) {
    let Some((&f0, rest)) = f.split_first() else {
        return;
    };
    let (head, tail) = out.split_at_mut(len);
    for (&fj, block) in rest.iter().zip(tail.chunks_exact_mut(len)) {
        if len < S::LANES {
            for (b, &h) in block.iter_mut().zip(head.iter()) {
                *b = h * fj;
            }
        } else {
            let fj = s.splat(fj);
            for_each_vector(
                s,
                block,
                #[inline(always)]
                |i| s.mul(load_padded(s, head, i), fj),
            );
        }
    }
    if len < S::LANES {
        head.iter_mut().for_each(|h| *h *= f0);
    } else {
        let f0 = s.splat(f0);
        for i in (0..len).step_by(S::LANES) {
            let v = s.mul(load_padded(s, head, i), f0);
            store_padded(s, head, i, v);
        }
    }
}
