//! How far apart perspective correction's exact points may lie: the longest power-of-two
//! interval over which linear interpolation stays within each attribute's tolerance,
//! chosen per segment from per-triangle constants, with no division per segment.
//!
//! # The bound
//!
//! Along a row the planes `P_i(x) = λ_i·q_i` (`q_i ∝ 1/w_i`) are linear in `x`, and so is their
//! sum `S = Σ P_i ∝ 1/w`. A perspective-correct attribute is `a = Σ P_i·a_i / S`. Then
//! - `a' = Σ P_i'·(a_i − a) / S`, and `a` lies within the corner values (a convex
//!   combination), so `|a'| ≤ R·G / S` with `R` the corners' range of the attribute and
//!   `G = Σ |P_i'|`;
//! - `S·a = Σ P_i·a_i` is linear, so `S·a'' + 2·S'·a' = 0`: `|a''| = 2·|S'|·|a'| / S ≤
//!   2·R·G·|S'| / S²`.
//!
//! Linear interpolation between the exact values at the ends of an interval of `n` pixels is
//! off by at most `n²/8 · max|a''|`, so by at most
//!
//! `E(n) = R·G·|S'|·n² / (4·S_min²)`,
//!
//! `S_min` the smaller of `S` at the interval's ends (`S` is linear). In terms of the `w` ratio
//! `r = S_max/S_min ≥ 1` across the interval (`|S'|·n = (r − 1)·S_min`) and the attribute's
//! change `Δa` across it (`|Δa| ≤ n·R·G/S_min`): the exact largest error of the chord is
//! `|Δa|·(√r − 1)/(√r + 1) ≤ |Δa|·(r − 1)/4`, the same bound. It vanishes where `w` is
//! constant along the row (`S' = 0`) and grows with the square of the interval, the attribute's
//! screen gradient and the relative change of `1/w` per pixel: long intervals are safe where
//! the surface faces the viewer and near the eye (large `S`), short ones are needed where it
//! grazes and far away.
//!
//! # The choice
//!
//! For tolerances `t_k` (per attribute, in the stepped units), `E(n) ≤ t_k/2` for every `k` if
//! `n·√(ρ·G·|S'|)/2 ≤ S_min` with `ρ = max_k 2·R_k/t_k`. Let `T₀ = ⌈√(ρ·G·|S'|)/2⌉` (taken
//! upwards, in integers, once per triangle). Where `S' ≥ 0`, `S_min` is `S(x)` at the
//! segment's start; where `S' < 0`, `S_min = S(x) − |S'|·n`, and the condition becomes
//! `n·(T₀ + |S'|) ≤ S(x)`. So with `T = T₀ + max(0, −S')` the segment may take `2^k` pixels
//! for the largest `k` with `T·2^k ≤ S(x)`: a leading-zero count and a comparison.
//!
//! The other half of each tolerance covers the stepping: the per-pixel increment is the
//! segment's difference divided by its length, rounded down, which leaves the stepped value
//! less than one unit per pixel from the chord, so `2^k ≤ t_k/2` as well.
//!
//! Both halves bound the difference from exact-every-pixel, whose own rounding (of the
//! weights at the exact points) carries over unchanged: the chord between two values each
//! within `ε` of the exact ones stays within `ε` of the exact chord.

/// The per-triangle constants of the interval choice.
#[derive(Clone, Copy, Debug)]
pub(super) struct Interval {
    /// `T` above; `u32::MAX` (with `kmax` 0) where no interval longer than a pixel is safe.
    t: u32,
    /// The largest `k` allowed: the caller's and the stepping's limit.
    kmax: u32,
}

impl Interval {
    /// For `x` gradients `gx` of the planes `λ_i·q_i`, the corners' range `range` of each
    /// attribute and its tolerance `tol` (both in the stepped units), intervals of at most
    /// `2^log2` pixels.
    pub(super) fn new<const N: usize>(
        gx: [i64; 3],
        range: [u64; N],
        tol: [u64; N],
        log2: u32,
    ) -> Interval {
        if log2 == 0 {
            return Interval { t: 0, kmax: 0 };
        }
        let ds = gx[0] + gx[1] + gx[2];
        let g: u64 = gx.iter().map(|v| v.unsigned_abs()).sum();
        // ρ = max 2·R/t, and the stepping's limit from the smallest tolerance of an attribute
        // that varies (a constant one steps by exact zeros).
        let mut rho = 0u64;
        let mut tmin = u64::MAX;
        for k in 0..N {
            if range[k] == 0 {
                continue;
            }
            tmin = tmin.min(tol[k]);
            rho = match tol[k] {
                0 => u64::MAX,
                t => rho.max((range[k].saturating_mul(2)).div_ceil(t)),
            };
        }
        if rho == 0 {
            // Nothing varies: every value is exact at every pixel.
            return Interval { t: 0, kmax: log2 };
        }
        let kmax = log2.min(floor_log2(tmin / 2));
        if ds == 0 {
            // `w` constant along rows: the attributes are linear along them.
            return Interval { t: 0, kmax };
        }
        let d = Up::of(rho).mul(Up::of(g)).mul(Up::of(ds.unsigned_abs()));
        let t0 = d.sqrt_half();
        let t = t0.saturating_add(if ds < 0 { ds.unsigned_abs() } else { 0 });
        match u32::try_from(t) {
            Ok(t) => Interval { t, kmax },
            Err(_) => Interval {
                t: u32::MAX,
                kmax: 0,
            },
        }
    }

    /// The log2 of the longest interval from a pixel where `S` (the sum of the planes
    /// `λ_i·q_i`) is `s`.
    #[inline(always)]
    pub(super) fn log2_at(&self, s: i64) -> u32 {
        if self.kmax == 0 {
            return 0;
        }
        if self.t == 0 {
            return self.kmax;
        }
        let s = s.clamp(0, i64::from(u32::MAX)) as u32;
        if s < self.t {
            return 0;
        }
        // `t·2^k` has the top bit of `s` at this `k`, so it cannot overflow.
        let mut k = self.t.leading_zeros() - s.leading_zeros();
        if self.t << k > s {
            k -= 1;
        }
        k.min(self.kmax)
    }
}

/// `⌊log2 v⌋`, 0 for 0.
fn floor_log2(v: u64) -> u32 {
    63u32.saturating_sub(v.leading_zeros())
}

/// An upper bound `m·2^e` of a non-negative value, `m ≤ 2^31`: products of a few 64-bit
/// factors without 128-bit arithmetic.
#[derive(Clone, Copy, Debug)]
struct Up {
    m: u64,
    e: u32,
}

impl Up {
    fn of(v: u64) -> Up {
        if v <= 1 << 31 {
            return Up { m: v, e: 0 };
        }
        // Shifted so that the kept part is below 2^31, plus one for what was dropped.
        let s = 33 - v.leading_zeros();
        Up {
            m: (v >> s) + 1,
            e: s,
        }
    }

    fn mul(self, o: Up) -> Up {
        let p = Up::of(self.m * o.m);
        Up {
            m: p.m,
            e: p.e + self.e + o.e,
        }
    }

    /// `⌈√(m·2^e) / 2⌉` or more, saturating.
    fn sqrt_half(self) -> u64 {
        let (m, e) = if self.e % 2 == 1 {
            (self.m << 1, self.e - 1)
        } else {
            (self.m, self.e)
        };
        let r = isqrt_up(m);
        let h = e / 2;
        if h >= 32 {
            return u64::MAX;
        }
        (r << h).div_ceil(2)
    }
}

/// `⌈√v⌉` for `v ≤ 2^32`, digit by digit.
fn isqrt_up(v: u64) -> u64 {
    let (mut x, mut r) = (v, 0u64);
    let mut bit = 1u64 << 32;
    while bit > x {
        bit >>= 2;
    }
    while bit != 0 {
        if x >= r + bit {
            x -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    if r * r < v {
        r + 1
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::math::test_rng::Rng;

    #[test]
    fn isqrt_up_is_the_ceiling() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for i in 0..20_000u64 {
            let v = if i < 2000 {
                i
            } else {
                rng.range(0, (1i64 << 32) + 1) as u64
            };
            let r = isqrt_up(v);
            assert!(r * r >= v && (r == 0 || (r - 1) * (r - 1) < v), "{v} {r}");
        }
    }

    #[test]
    fn up_bounds_the_product_from_above_within_a_little() {
        let mut rng = Rng(0x0fed_cba9_8765_4321);
        for _ in 0..20_000 {
            let mut f = || rng.range(0, 1 << 40) as u64;
            let (a, b, c) = (f(), f() >> 10, f() >> 20);
            let exact = u128::from(a) * u128::from(b) * u128::from(c);
            let u = Up::of(a).mul(Up::of(b)).mul(Up::of(c));
            let got = u128::from(u.m) << u.e;
            assert!(got >= exact, "{a} {b} {c}");
            // Each rounding adds at most one unit in 2^30 of the kept part.
            assert!(got as f64 <= exact as f64 * (1.0 + 1e-8) + 4.0 * (1u128 << u.e) as f64);
            let h = u.sqrt_half();
            assert!((h as f64) * 2.0 >= (got as f64).sqrt() * (1.0 - 1e-12));
        }
    }

    /// The choice meets its condition: `T·2^k ≤ S` at the chosen `k`, and the next `k` fails it
    /// (or is beyond the limit).
    #[test]
    fn log2_at_is_the_largest_allowed() {
        let mut rng = Rng(0x5555_aaaa_3333_cccc);
        for _ in 0..50_000 {
            let t = rng.range(1, 1 << 31) as u32 >> rng.range(0, 31);
            let iv = Interval {
                t: t.max(1),
                kmax: rng.range(1, 9) as u32,
            };
            let s = rng.range(0, 1 << 32);
            let k = iv.log2_at(s);
            let ok = |k: u32| (u64::from(iv.t) << k) <= s as u64;
            assert!(k == 0 || ok(k), "{iv:?} {s} {k}");
            assert!(k == iv.kmax || !ok(k + 1), "{iv:?} {s} {k}");
        }
    }
    /// `Up` of two operands above 2³¹ (both shifted) and its half square root, against
    /// `u128` and f64: above the exact values, and by the roundings only (a unit in 2³⁰ a
    /// factor; the root's ceiling on a mantissa of at least 2¹⁵).
    #[test]
    fn up_of_two_large_factors_and_its_root() {
        let mut rng = Rng(0x2468_ace0_1357_9bdf);
        for i in 0..20_000 {
            let (a, b) = (
                rng.range(0, 1 << 50) as u64,
                rng.range(0, 1 << 45) as u64 >> (i % 40),
            );
            let exact = u128::from(a) * u128::from(b);
            let u = Up::of(a).mul(Up::of(b));
            let got = u128::from(u.m) << u.e;
            assert!(got >= exact, "{a} {b}");
            assert!(got as f64 <= exact as f64 * (1.0 + 1e-8) + 4.0 * (1u128 << u.e) as f64);
            let h = u.sqrt_half() as f64;
            let w = (got as f64).sqrt() / 2.0;
            // Saturated only where the root is far beyond what an interval's `T` (32 bits) uses.
            let sat = h == u64::MAX as f64;
            assert!(
                h >= w * (1.0 - 1e-12) && (sat || h <= w * (1.0 + 1e-4) + 1.0),
                "{a} {b}: {h} {w}"
            );
            assert!(!sat || w > 2f64.powi(40), "{a} {b}: {w}");
        }
        // From `e = 64` the root saturates (it is then at least 2⁴⁶).
        assert_eq!(Up { m: 1 << 30, e: 64 }.sqrt_half(), u64::MAX);
        assert_eq!(Up { m: 1 << 30, e: 62 }.sqrt_half(), 1 << 45);
        assert_eq!(Up { m: 1 << 30, e: 30 }.sqrt_half(), 1 << 29);
        // The largest argument the root takes (`m = 2³¹` doubled for an odd `e`).
        assert_eq!(isqrt_up(1 << 32), 1 << 16);
    }

    /// At `s = T·2^k` exactly the interval is `2^k` (the condition is `T·2^k ≤ S`), at `s = T`
    /// it is 1, below `T` 1 as well.
    #[test]
    fn log2_at_its_bounds() {
        for t in [1u32, 3, 1000, 65_535, 1 << 20] {
            let iv = Interval { t, kmax: 8 };
            for k in 0..=8u32 {
                let s = i64::from(t) << k;
                assert_eq!(iv.log2_at(s), k, "{t} {k}");
                assert_eq!(iv.log2_at(s - 1), k.saturating_sub(1), "{t} {k}");
            }
            assert_eq!(iv.log2_at(i64::from(t) - 1), 0);
            assert_eq!(iv.log2_at(-5), 0);
        }
        assert_eq!(Interval { t: 0, kmax: 5 }.log2_at(0), 5);
        assert_eq!(Interval { t: 7, kmax: 0 }.log2_at(1 << 30), 0);
        assert_eq!(Interval { t: 1, kmax: 31 }.log2_at(i64::MAX), 31);
    }

    /// `⌊log2 v⌋` by hand.
    #[test]
    fn floor_log2_by_hand() {
        for (v, w) in [
            (0u64, 0u32),
            (1, 0),
            (2, 1),
            (3, 1),
            (4, 2),
            (1023, 9),
            (1024, 10),
            (u64::MAX, 63),
        ] {
            assert_eq!(floor_log2(v), w, "{v}");
        }
    }

    /// `Interval::new` against the module's choice in f64: `T = ⌈√(ρ·G·|S'|)/2⌉ + max(0, −S')`
    /// with `ρ = max 2·R_k/t_k` (rounded up) over the attributes that vary, `kmax` the caller's
    /// limit and `⌊log2(t_min/2)⌋`; the special cases (no interval asked for, nothing varying,
    /// `w` constant along rows, a zero tolerance, `T` beyond 32 bits). `T` may only be above the
    /// exact value, by the roundings of its upward products and of the root's ceiling on a
    /// mantissa of at least 2³⁰ (a step of a root of at least 2¹⁵: 2·2⁻¹⁵ with the products)
    /// and a unit.
    #[test]
    fn new_follows_the_choice() {
        let mut rng = Rng(0x1111_2222_3333_4444);
        let mut seen = [0u32; 4];
        for i in 0..40_000 {
            let big = [1i64 << 12, 1 << 24, 1 << 36][i % 3];
            let gx = [0; 3].map(|_| rng.range(-big, big));
            let gx = if i % 17 == 0 { [gx[0], -gx[0], 0] } else { gx };
            let mut range = [0u64; 3];
            let mut tol = [0u64; 3];
            for k in 0..3 {
                range[k] = if rng.range(0, 5) == 0 {
                    0
                } else {
                    rng.range(0, 1 << 32) as u64
                };
                tol[k] = if rng.range(0, 50) == 0 {
                    0
                } else {
                    rng.range(1, 1 << 20) as u64
                };
            }
            let log2 = rng.range(0, 9) as u32;
            let iv = Interval::new(gx, range, tol, log2);
            let varying: std::vec::Vec<usize> = (0..3).filter(|&k| range[k] > 0).collect();
            if log2 == 0 {
                assert_eq!((iv.t, iv.kmax), (0, 0));
                continue;
            }
            if varying.is_empty() {
                assert_eq!((iv.t, iv.kmax), (0, log2));
                continue;
            }
            let tmin = varying.iter().map(|&k| tol[k]).min().unwrap();
            let kmax = log2.min((tmin / 2).max(1).ilog2());
            let ds: i64 = gx.iter().sum();
            if ds == 0 {
                assert_eq!((iv.t, iv.kmax), (0, kmax), "{gx:?}");
                seen[0] += 1;
                continue;
            }
            let rho = if varying.iter().any(|&k| tol[k] == 0) {
                f64::INFINITY
            } else {
                varying
                    .iter()
                    .map(|&k| (2 * range[k]).div_ceil(tol[k]) as f64)
                    .fold(0.0, f64::max)
            };
            let g: f64 = gx.iter().map(|v| v.unsigned_abs() as f64).sum();
            let t = ((rho * g * ds.unsigned_abs() as f64).sqrt() / 2.0).ceil()
                + if ds < 0 {
                    ds.unsigned_abs() as f64
                } else {
                    0.0
                };
            if t > f64::from(u32::MAX) * 1.000_01 {
                assert_eq!((iv.t, iv.kmax), (u32::MAX, 0), "{gx:?} {range:?} {tol:?}");
                seen[1] += 1;
            } else if t < f64::from(u32::MAX) * 0.999_99 {
                let got = f64::from(iv.t);
                assert!(
                    got >= t && got <= t * (1.0 + 6.2e-5) + 1.0,
                    "{gx:?} {range:?} {tol:?}: {got} {t}"
                );
                assert_eq!(iv.kmax, kmax);
                seen[2 + usize::from(ds < 0)] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n > 500), "{seen:?}");
    }
}
