/* The floor the rbfnn kernels are measured against: the same algorithms in plain C
 * intrinsics (gcc -O3), one function per instruction set, each compiled for its own target
 * by a target attribute, so one object serves every x86-64 host and the Rust side calls
 * only what the CPU has (detected at run time).
 *
 *  - floor_step_*: the NN step of `RbfNet::predict_adapt` on the direct path with one
 *    scalar-gain block: the basis phi_k = exp(-|z - c_k|^2 q_k) (arguments, then exps in
 *    place), then one pass over the weights predicting y_i = scale * w_i . phi and updating
 *    w = scale * v (rows in groups of 5 on AVX-512, 4 on AVX2, sharing each load of phi).
 *  - floor_batch_*: the basis matrix of a batch (column-major, points x nodes), across
 *    points: for each node, consecutive points are one vector, one contiguous store.
 *
 * The exp is rbfnn's (src/exp.rs): Cody-Waite reduction, the degree-11 polynomial with
 * the same coefficients and evaluation order, one correctly rounded scaling. Built with
 * -ffp-contract=off, so every product and sum is the one written: the results are those
 * of rbfnn on the same instruction set, which the tests check bit for bit.
 *
 * Layout (rbfnn's): centres as D = 9 arrays of `stride` values (axis a of node k at
 * coords[a * stride + k]), neg_q[k] = -1/b_k^2; nodes a multiple of 8; weights row-major
 * (row i at v[i * nodes]).
 */
#include <immintrin.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define D 9
#define TILE 64

static inline double bits(uint64_t u) {
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

#define ROUND_SHIFTER 6755399441055744.0
#define POW2_SHIFTER (ROUND_SHIFTER + 1023.0)
#define LOG2E bits(0x3ff71547652b82feull)
#define LN2_HI bits(0x3fe62e42fee00000ull)
#define LN2_LO bits(0x3dea39ef35793c76ull)
#define C2 bits(0x3fe0000000000001ull)
#define C3 bits(0x3fc5555555555556ull)
#define C4 bits(0x3fa5555555553d68ull)
#define C5 bits(0x3f811111111109b5ull)
#define C6 bits(0x3f56c16c17889ef1ull)
#define C7 bits(0x3f2a01a01a7c2efeull)
#define C8 bits(0x3efa019b9149a41cull)
#define C9 bits(0x3ec71de0db2f6b19ull)
#define C10 bits(0x3e928917c89a43e5ull)
#define C11 bits(0x3e5af389ecfc4be9ull)

/* The scale range of a weight block (rbfnn's SCALE_RANGE). */
static int scale_in_range(double a) {
    a = a < 0 ? -a : a;
    return a >= 1.0 / 65536.0 && a <= 65536.0;
}

/* One instruction set's kernels, written once over its vector type V and operations. */
#define KERNELS(ISA, TARGET, V, LANES, R, set1, load, store, add, sub, mul, fma, min, max,   \
                LDEXP, REDUCE)                                                                \
    __attribute__((target(TARGET))) static inline V exp_##ISA(V x) {                          \
        x = min(set1(710.0), max(set1(-746.0), x));                                           \
        V sh = set1(ROUND_SHIFTER);                                                           \
        V k = sub(fma(x, set1(LOG2E), sh), sh);                                               \
        V r = fma(k, set1(-LN2_HI), x);                                                       \
        r = fma(k, set1(-LN2_LO), r);                                                         \
        V r2 = mul(r, r), r4 = mul(r2, r2);                                                   \
        V p3 = fma(set1(C4), r, set1(C3)), p5 = fma(set1(C6), r, set1(C5));                   \
        V p7 = fma(set1(C8), r, set1(C7)), p9 = fma(set1(C10), r, set1(C9));                  \
        V s0 = fma(p5, r2, p3), s1 = fma(p9, r2, p7);                                         \
        V u = fma(fma(set1(C11), r4, s1), r4, s0);                                            \
        u = fma(u, r, set1(C2));                                                              \
        u = fma(u, r, set1(1.0));                                                             \
        u = fma(u, r, set1(1.0));                                                             \
        return LDEXP(u, k);                                                                   \
    }                                                                                         \
                                                                                              \
    /* The arguments of nodes k..k+LANES at the point whose coordinates are splat in zs. */   \
    __attribute__((target(TARGET))) static inline V arg_##ISA(                                \
        const double *coords, size_t stride, const double *neg_q, size_t k, const V *zs) {    \
        V acc0 = set1(0.0), acc1 = set1(0.0);                                                 \
        for (int a = 0; a < D; a++) {                                                         \
            V d = sub(load(coords + a * stride + k), zs[a]);                                  \
            if (a % 2 == 0)                                                                   \
                acc0 = fma(d, d, acc0);                                                       \
            else                                                                              \
                acc1 = fma(d, d, acc1);                                                       \
        }                                                                                     \
        return mul(add(acc0, acc1), load(neg_q + k));                                         \
    }                                                                                         \
                                                                                              \
    /* `n` rows (n <= R) from `v`: predictions (weights on entry) into y, then the update     \
     * v = p * coef + v * decay (no decay product when decay_on is 0). Inlined where n and   \
     * decay_on are constants (see group_*), so the row loops unroll into registers. */      \
    __attribute__((target(TARGET), always_inline)) static inline void rows_##ISA(             \
        double *v, size_t nodes, const double *phi, int n, const double *coef, int decay_on,  \
        double decay, double *y) {                                                            \
        V acc[R][2], c[R], dv = set1(decay);                                                  \
        for (int j = 0; j < R; j++) {                                                         \
            acc[j][0] = acc[j][1] = set1(0.0);                                                \
            c[j] = set1(j < n ? coef[j] : 0.0);                                               \
        }                                                                                     \
        for (size_t k = 0, u = 0; k < nodes; k += LANES, u ^= 1) {                            \
            V p = load(phi + k), old[R];                                                      \
            for (int j = 0; j < R; j++)                                                       \
                old[j] = j < n ? load(v + j * nodes + k) : p;                                 \
            for (int j = 0; j < R; j++) {                                                     \
                if (j >= n)                                                                   \
                    continue;                                                                 \
                acc[j][u] = fma(old[j], p, acc[j][u]);                                        \
                V w = decay_on ? mul(old[j], dv) : old[j];                                    \
                store(v + j * nodes + k, fma(p, c[j], w));                                    \
            }                                                                                 \
        }                                                                                     \
        for (int j = 0; j < n && j < R; j++)                                                  \
            y[j] = REDUCE(add(acc[j][0], acc[j][1]));                                         \
    }                                                                                         \
                                                                                              \
    /* rows_ with constant n and decay_on. */                                                 \
    __attribute__((target(TARGET))) static void group_##ISA(                                  \
        double *v, size_t nodes, const double *phi, int n, const double *coef, int decay_on,  \
        double decay, double *y) {                                                            \
        switch (n * 2 + decay_on) {                                                           \
        case 2: rows_##ISA(v, nodes, phi, 1, coef, 0, decay, y); break;                       \
        case 3: rows_##ISA(v, nodes, phi, 1, coef, 1, decay, y); break;                       \
        case 4: rows_##ISA(v, nodes, phi, 2, coef, 0, decay, y); break;                       \
        case 5: rows_##ISA(v, nodes, phi, 2, coef, 1, decay, y); break;                       \
        case 6: rows_##ISA(v, nodes, phi, 3, coef, 0, decay, y); break;                       \
        case 7: rows_##ISA(v, nodes, phi, 3, coef, 1, decay, y); break;                       \
        case 8: rows_##ISA(v, nodes, phi, 4, coef, 0, decay, y); break;                       \
        case 9: rows_##ISA(v, nodes, phi, 4, coef, 1, decay, y); break;                       \
        case 10: rows_##ISA(v, nodes, phi, 5, coef, 0, decay, y); break;                      \
        default: rows_##ISA(v, nodes, phi, 5, coef, 1, decay, y); break;                      \
        }                                                                                     \
    }                                                                                         \
                                                                                              \
    __attribute__((target(TARGET))) void floor_step_##ISA(                                    \
        const double *coords, size_t stride, const double *neg_q, size_t nodes,               \
        const double *z, double *phi, double *v, size_t rows, double *scale,                  \
        const double *signals, double decay_coef, double step, double *y) {                   \
        V zs[D];                                                                              \
        for (int a = 0; a < D; a++)                                                           \
            zs[a] = set1(z[a]);                                                               \
        for (size_t k = 0; k < nodes; k += LANES)                                             \
            store(phi + k, arg_##ISA(coords, stride, neg_q, k, zs));                          \
        for (size_t k = 0; k < nodes; k += LANES)                                             \
            store(phi + k, exp_##ISA(load(phi + k)));                                         \
        double before = *scale, after = decay_coef * before, coef[R];                         \
        int fold = !scale_in_range(after);                                                    \
        double h = fold ? step : step / after;                                                \
        *scale = fold ? 1.0 : after;                                                          \
        for (size_t i = 0; i < rows; i += R) {                                                \
            int n = rows - i < R ? (int)(rows - i) : R;                                       \
            for (int j = 0; j < n; j++)                                                       \
                coef[j] = -h * signals[i + j];                                                \
            group_##ISA(v + i * nodes, nodes, phi, n, coef, fold, after, y + i);              \
            for (int j = 0; j < n; j++)                                                       \
                y[i + j] *= before;                                                           \
        }                                                                                     \
    }                                                                                         \
                                                                                              \
    __attribute__((target(TARGET))) void floor_batch_##ISA(                                   \
        const double *coords, size_t stride, const double *neg_q, size_t nodes,               \
        const double *points, size_t count, double *out) {                                    \
        double tile[D][TILE] __attribute__((aligned(64)));                                    \
        for (size_t t = 0; t < count; t += TILE) {                                            \
            size_t n = count - t < TILE ? count - t : TILE;                                   \
            for (int a = 0; a < D; a++)                                                       \
                for (size_t i = 0; i < TILE; i++)                                             \
                    tile[a][i] = i < n ? points[a * count + t + i] : 0.0;                     \
            for (size_t k = 0; k < nodes; k++) {                                              \
                V c[D], q = set1(neg_q[k]);                                                   \
                for (int a = 0; a < D; a++)                                                   \
                    c[a] = set1(coords[a * stride + k]);                                      \
                double *col = out + k * count + t;                                            \
                for (size_t i = 0; i < n; i += LANES) {                                       \
                    V acc0 = set1(0.0), acc1 = set1(0.0);                                     \
                    for (int a = 0; a < D; a++) {                                             \
                        V d = sub(c[a], load(tile[a] + i));                                   \
                        if (a % 2 == 0)                                                       \
                            acc0 = fma(d, d, acc0);                                           \
                        else                                                                  \
                            acc1 = fma(d, d, acc1);                                           \
                    }                                                                         \
                    V e = exp_##ISA(mul(add(acc0, acc1), q));                                 \
                    if (i + LANES <= n) {                                                     \
                        store(col + i, e);                                                    \
                    } else {                                                                  \
                        double tmp[LANES];                                                    \
                        store(tmp, e);                                                        \
                        memcpy(col + i, tmp, (n - i) * sizeof(double));                       \
                    }                                                                         \
                }                                                                             \
            }                                                                                 \
        }                                                                                     \
    }

/* AVX2 + FMA: 4 lanes, rows in groups of 4, 2^k as two exponent-field products. */
__attribute__((target("avx2,fma"))) static inline __m256d pow2_avx2(__m256d k) {
    __m256i b = _mm256_castpd_si256(_mm256_add_pd(k, _mm256_set1_pd(POW2_SHIFTER)));
    return _mm256_castsi256_pd(_mm256_slli_epi64(b, 52));
}
__attribute__((target("avx2,fma"))) static inline __m256d ldexp_avx2(__m256d p, __m256d k) {
    __m256d sh = _mm256_set1_pd(ROUND_SHIFTER);
    __m256d half = _mm256_mul_pd(k, _mm256_set1_pd(0.5));
    __m256d k1 = _mm256_sub_pd(_mm256_add_pd(half, sh), sh);
    __m256d k2 = _mm256_sub_pd(k, k1);
    return _mm256_mul_pd(_mm256_mul_pd(p, pow2_avx2(k1)), pow2_avx2(k2));
}
__attribute__((target("avx2,fma"))) static inline double reduce_avx2(__m256d v) {
    __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}
KERNELS(avx2, "avx2,fma", __m256d, 4, 4, _mm256_set1_pd, _mm256_loadu_pd, _mm256_storeu_pd,
        _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_fmadd_pd, _mm256_min_pd,
        _mm256_max_pd, ldexp_avx2, reduce_avx2)

/* AVX-512F: 8 lanes, rows in groups of 5, 2^k by vscalefpd. */
__attribute__((target("avx512f"))) static inline double reduce_avx512(__m512d v) {
    __m256d h = _mm256_add_pd(_mm512_castpd512_pd256(v), _mm512_extractf64x4_pd(v, 1));
    __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(h), _mm256_extractf128_pd(h, 1));
    return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}
KERNELS(avx512, "avx512f", __m512d, 8, 5, _mm512_set1_pd, _mm512_loadu_pd, _mm512_storeu_pd,
        _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd, _mm512_fmadd_pd, _mm512_min_pd,
        _mm512_max_pd, _mm512_scalef_pd, reduce_avx512)
