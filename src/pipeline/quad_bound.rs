//! Quadratic Phong's per-triangle error bound: whether the fitted terms stay within the
//! tolerance at every pixel, not only at a few check points.
//!
//! Per light, the colour error at a pixel is `dif·|ΔN·L| + spe·|T(fit) − T(exact)|`, `T` the
//! power table read at the specular argument. Two quantities bound it:
//! - the fit's remainder `r` per term, estimated as twice its largest value over the ten
//!   points of the quartic lattice that are not interpolation nodes (the quadratic's error is
//!   a cubic vanishing on the nodes; those points sample it between every pair of nodes);
//! - the smallest argument `lo` either the fit or the exact term takes on the triangle: for
//!   the exact term from the largest specular cosine over the spherical triangle of the corner
//!   normals (exact in integers), for the fit from its Bernstein coefficients (a quadratic lies
//!   within their range over the triangle).
//!
//! `T` falls and is convex in the argument, so over arguments at least `lo` and at most `r`
//! apart the power differs by at most `T(lo) − T(lo + r)`: the highlight's slope at the
//! triangle's peak amplifies the remainder. Where an exact argument reached the table's clamp
//! the fit is of a kinked function and the remainder means nothing: the bound is then the
//! whole peak `T(lo)`. Only `r` is estimated; the rest holds by construction.

use crate::light::Lighting;
use crate::math::{ONE, V3};

/// Check points: the quartic lattice's points that are not nodes of the quadratic (weights
/// in quarters), and the centroid (in thirds).
const CHECKS: [[i64; 3]; 10] = [
    [2, 1, 1],
    [1, 2, 1],
    [1, 1, 2],
    [3, 1, 0],
    [1, 3, 0],
    [0, 3, 1],
    [0, 1, 3],
    [3, 0, 1],
    [1, 0, 3],
    [1, 1, 1],
];

/// The quadratic through `q` (corners 0, 1, 2, midpoints 01, 12, 20) at barycentric weights
/// `c / Σc`, from its Lagrange form: `Σ c_i(2c_i − S)·v_i + 4·Σ c_i c_j·m_ij`, over `S²`.
fn fit_at(q: &[i32; 6], c: [i64; 3]) -> i64 {
    let s = c[0] + c[1] + c[2];
    let v = |i: usize| i64::from(q[i]);
    let corners: i64 = (0..3).map(|i| c[i] * (2 * c[i] - s) * v(i)).sum();
    let mids = c[0] * c[1] * v(3) + c[1] * c[2] * v(4) + c[0] * c[2] * v(5);
    (corners + 4 * mids) / (s * s)
}

/// The smallest Bernstein coefficient of the quadratic through `q`: a lower bound of its
/// values over the triangle (corner coefficients are the corner values, an edge's is
/// `2·m − (v_i + v_j)/2`).
fn fit_min(q: &[i32; 6]) -> i64 {
    let v = |i: usize| i64::from(q[i]);
    let edge = |i: usize, j: usize, m: usize| 2 * v(m) - (v(i) + v(j)) / 2 - 1;
    [
        v(0),
        v(1),
        v(2),
        edge(0, 1, 3),
        edge(1, 2, 4),
        edge(0, 2, 5),
    ]
    .into_iter()
    .min()
    .unwrap_or(0)
}

fn dot(a: V3, b: V3) -> i64 {
    i64::from(a.x) * i64::from(b.x)
        + i64::from(a.y) * i64::from(b.y)
        + i64::from(a.z) * i64::from(b.z)
}

fn det3(a: V3, b: V3, c: V3) -> i64 {
    let (a, b, c) = (
        [a.x, a.y, a.z].map(i64::from),
        [b.x, b.y, b.z].map(i64::from),
        [c.x, c.y, c.z].map(i64::from),
    );
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// `a · b`: out of line on ARMv6-M, where each inlined 128-bit product is about 100 bytes
/// (`max_cosine` has eleven, per triangle and light).
#[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
fn mul(a: i128, b: i128) -> i128 {
    a * b
}

fn isqrt(v: u128) -> u64 {
    // Bit by bit: at most 64 steps, per triangle and light.
    let (mut rem, mut root) = (v, 0u128);
    let mut bit = 1u128 << 126;
    while bit > rem {
        bit >>= 2;
    }
    while bit != 0 {
        if rem >= root + bit {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    root as u64
}

/// The largest `N·A` (Q15) over the unit normals spanned by the corner normals `n` (their
/// positive combinations, normalized): 1 where `A` lies in their cone, else the largest over
/// the three great-circle arcs between the corners.
pub(super) fn max_cosine(n: &[V3; 3], a: V3) -> i32 {
    let d = det3(n[0], n[1], n[2]);
    if d != 0 {
        let s = d.signum();
        let inside = [
            det3(a, n[1], n[2]),
            det3(n[0], a, n[2]),
            det3(n[0], n[1], a),
        ]
        .iter()
        .all(|m| m.signum() * s >= 0);
        if inside {
            return ONE;
        }
    }
    let mut best = n.iter().map(|v| dot(*v, a)).max().unwrap_or(0);
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        let (p, q) = (n[i], n[j]);
        let (cp, cq, g) = (
            i128::from(dot(p, a)),
            i128::from(dot(q, a)),
            i128::from(dot(p, q)),
        );
        let (pp, qq) = (i128::from(dot(p, p)), i128::from(dot(q, q)));
        // The foot of A in the arc's plane lies between p and q: (p×A)·(p×q) ≥ 0 and
        // (A×q)·(p×q) ≥ 0 (Binet–Cauchy).
        if mul(pp, cq) - mul(g, cp) < 0 || mul(cp, qq) - mul(cq, g) < 0 {
            continue;
        }
        let den = mul(pp, qq) - mul(g, g);
        if den <= 0 {
            continue;
        }
        // |projection of A on span(p, q)|² = [cp cq] G⁻¹ [cp cq]ᵀ, in Q30 (Q60 / Q30).
        let num = mul(mul(cp, cp), qq) - 2 * mul(mul(g, cp), cq) + mul(mul(cq, cq), pp);
        let sq = (num / den).clamp(0, 4 << 30);
        best = best.max(isqrt(sq as u128 * (1 << 30)) as i64);
    }
    // Q30 → Q15, rounded up, with two steps for the corners' own rounding.
    (((best + (1 << 15) - 1) >> 15) as i32 + 2).min(ONE)
}

/// Whether quadratic Phong's fit `samples` (two terms per light: `N·L`, specular argument) is
/// within `tol` (Q15 colour, summed over the lights) at every pixel of the triangle with unit
/// corner normals `n`; `exact(c)` is the normal at barycentric weights `∝ c`.
pub(super) fn within<const L: usize, const K: usize, const N: usize>(
    lighting: &Lighting<L, K>,
    n: &[V3; 3],
    samples: &[[i32; 6]; N],
    exact: impl Fn([i64; 3]) -> V3,
    tol: u32,
) -> bool {
    let mut normals = [V3::ZERO; CHECKS.len()];
    for (m, c) in normals.iter_mut().zip(CHECKS) {
        *m = exact(c);
    }
    let mut total = 0u32;
    let (_, table) = lighting.quadratic_arg(0);
    let (cap, _) = lighting.quadratic_arg(-ONE);
    for j in 0..N / 2 {
        // Padding beyond the lighting's own lights: zero terms, no colour.
        let Some((axis, lv)) = lighting.quadratic_axis(j) else {
            continue;
        };
        let (qd, qs) = (&samples[2 * j], &samples[2 * j + 1]);
        let mut clamped = table && qs.iter().any(|&v| v >= cap);
        let (mut rd, mut rs) = (0i64, 0i64);
        for (m, c) in normals.iter().zip(CHECKS) {
            let t = lighting.quadratic_terms(j, *m);
            clamped |= table && t[1] >= cap;
            rd = rd.max((fit_at(qd, c) - i64::from(t[0])).abs());
            rs = rs.max((fit_at(qs, c) - i64::from(t[1])).abs());
        }
        // Twice the sampled remainder, and a floor for the fit's own rounding.
        let rd = (2 * rd + 64).min(1 << 29) as i32;
        let rs = (2 * rs + 64).min(1 << 29) as i32;
        let c = max_cosine(n, axis);
        let c = match lv {
            None => c,
            Some(lv) => {
                let c2 = (i64::from(c.max(0)).pow(2)) >> 15;
                (((c2 * i64::from(ONE + lv)) >> 15) as i32 - lv + 1).min(ONE)
            }
        };
        // Diffuse at half its range (below its clamp, above the gate), specular from `lo`.
        let half = 1 << 28;
        let gap = if !table {
            lighting.quadratic_gap(j, [half, 0], [half + rd, rs])
        } else {
            let lo_exact = i64::from(lighting.quadratic_arg(c).0);
            let lo_fit = fit_min(qs);
            let lo = lo_exact.min(lo_fit.max(lo_exact - i64::from(rs))).max(0) as i32;
            let hi = if clamped { cap } else { lo.saturating_add(rs) };
            lighting.quadratic_gap(j, [half, lo], [half + rd, hi])
        };
        total = total.saturating_add(gap);
        if total > tol {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::normalize;
    use crate::math::test_rng::Rng;

    fn unit(rng: &mut Rng) -> V3 {
        let mut c = || rng.range(-(1 << 15), 1 << 15) as i32;
        normalize(V3::new(c(), c(), c()))
    }

    /// Against a dense barycentric grid in f64: never below the true maximum (a bound) and
    /// within a few steps of it (not a vacuous one).
    #[test]
    fn max_cosine_bounds_the_spherical_triangle() {
        let mut rng = Rng(0x00c0_ffee);
        let mut loose = 0;
        for k in 0..3000 {
            let base = unit(&mut rng);
            // Corner normals from nearly equal to 90° apart.
            let spread = [500, 4000, 12000, 30000][k % 4];
            let mut near = || {
                let mut c = || rng.range(-spread, spread) as i32;
                normalize(V3::new(base.x + c(), base.y + c(), base.z + c()))
            };
            let n = [near(), near(), near()];
            let a = if k % 3 == 0 { near() } else { unit(&mut rng) };
            let f = |v: V3| [v.x, v.y, v.z].map(|c| f64::from(c) / 32768.0);
            let (nf, af) = (n.map(f), f(a));
            let mut best = -1f64;
            let steps = 60;
            for i in 0..=steps {
                for j in 0..=steps - i {
                    let w = [i, j, steps - i - j].map(|v| v as f64);
                    let m: [f64; 3] =
                        core::array::from_fn(|c| (0..3).map(|v| w[v] * nf[v][c]).sum());
                    let len = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
                    if len > 0.0 {
                        best = best.max((m[0] * af[0] + m[1] * af[1] + m[2] * af[2]) / len);
                    }
                }
            }
            let got = f64::from(max_cosine(&n, a)) / 32768.0;
            assert!(got >= best - 1e-4, "{n:?} {a:?}: bound {got} below {best}");
            if got > best + 2e-3 {
                loose += 1;
            }
        }
        // The grid misses the exact maximum by up to its spacing; few cases beyond that.
        assert!(loose < 150, "{loose} loose bounds");
    }

    /// The smallest Bernstein coefficient lies below every value of the quadratic.
    #[test]
    fn fit_min_is_below_the_quadratic() {
        let mut rng = Rng(0xbe57);
        for _ in 0..2000 {
            let q: [i32; 6] = core::array::from_fn(|_| rng.range(-(1 << 26), 1 << 26) as i32);
            let lo = fit_min(&q);
            for i in 0..=12i64 {
                for j in 0..=12 - i {
                    assert!(fit_at(&q, [i, j, 12 - i - j]) >= lo, "{q:?}");
                }
            }
            // At the nodes the Lagrange form gives the samples.
            assert_eq!(fit_at(&q, [1, 0, 0]), i64::from(q[0]));
            assert_eq!(fit_at(&q, [1, 1, 0]), i64::from(q[3]));
            assert_eq!(fit_at(&q, [0, 1, 1]), i64::from(q[4]));
            assert_eq!(fit_at(&q, [1, 0, 1]), i64::from(q[5]));
        }
    }
}
