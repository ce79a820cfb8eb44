//! Integer vectors and their normalization without division or 64-bit products.
//!
//! A vector of any magnitude is first brought, by a power-of-two shift, to a largest component
//! in [2¹⁴, 2¹⁵]: its squared length then fits 32 bits. The inverse square root of that comes
//! from a 193-entry table (built at compile time) with linear interpolation, relative error
//! below 4·10⁻⁵ (table and rounding); the unit vector comes out in Q15.

use super::fx::{bit_length, Fx};

/// Three `i32` components: Q15 for unit vectors, 16.16 for positions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct V3 {
    pub x: i32,
    pub y: i32,
    pub z: i32,
}

impl V3 {
    pub const ZERO: V3 = V3::new(0, 0, 0);

    pub const fn new(x: i32, y: i32, z: i32) -> Self {
        V3 { x, y, z }
    }

    pub const fn neg(self) -> V3 {
        V3::new(-self.x, -self.y, -self.z)
    }

    /// Componentwise difference. The callers' ranges keep it within `i32`.
    pub const fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }

    pub const fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }

    /// Dot product of two vectors of length ≤ 1 in Q15, in Q30.
    ///
    /// Each product is at most 2³⁰ and, by Cauchy–Schwarz, so is every partial sum.
    #[inline(always)]
    pub fn dot_q30(self, o: V3) -> i32 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Dot product of two unit vectors in Q15, rounded.
    #[inline(always)]
    pub fn dot(self, o: V3) -> i32 {
        (self.dot_q30(o) + (1 << 14)) >> 15
    }

    /// Squared sine of the angle between two unit vectors, `|a × b|²`, in Q30.
    ///
    /// Near parallel vectors this is far more precise than `1 − (a·b)²`: the cross product is
    /// exact in Q30 and small, so the Q15 rounding of the inputs enters only at second order.
    /// Each cross component is bounded by `|a||b| ≤ 2³⁰`.
    #[inline(always)]
    pub fn cross_sq(self, o: V3) -> u32 {
        let cx = (self.y * o.z - self.z * o.y + (1 << 14)) >> 15;
        let cy = (self.z * o.x - self.x * o.z + (1 << 14)) >> 15;
        let cz = (self.x * o.y - self.y * o.x + (1 << 14)) >> 15;
        (cx * cx) as u32 + (cy * cy) as u32 + (cz * cz) as u32
    }
}

/// Intervals of the inverse square root table over μ in [1, 4], and 16 beyond, to 4.25,
/// for [`inv_len_near_unit`].
const ISQRT_STEPS: usize = 192 + 16;

/// `1/√μ` in Q24 at μ = 1 + i/64.
static ISQRT: [u32; ISQRT_STEPS + 1] = isqrt_table();

const fn isqrt_table() -> [u32; ISQRT_STEPS + 1] {
    let mut t = [0u32; ISQRT_STEPS + 1];
    let mut i = 0;
    while i <= ISQRT_STEPS {
        // 1/√(1 + i/64) = 8/√(64 + i); in Q24 that is √(2^54 / (64 + i)).
        // Computed at twice the precision, then rounded.
        let x = (1u64 << 56) / (64 + i as u64);
        t[i] = x.isqrt().div_ceil(2) as u32;
        i += 1;
    }
    t
}

/// Rounding arithmetic right shift by `s` in 1..=31, without overflow.
#[inline(always)]
const fn shr_round(x: i32, s: u32) -> i32 {
    (x >> s) + ((x >> (s - 1)) & 1)
}

/// A vector scaled by `2^-s` so that its largest component lies in [2¹⁴, 2¹⁵].
struct Scaled {
    v: V3,
    /// The applied right shift (negative: left shift).
    s: i32,
    /// `|v|²`, in [2²⁸, 3·2³⁰].
    sq: u32,
}

#[inline(always)]
fn scaled(v: V3) -> Option<Scaled> {
    let m =
        v.x.unsigned_abs()
            .max(v.y.unsigned_abs())
            .max(v.z.unsigned_abs());
    if m == 0 {
        return None;
    }
    let s = bit_length(m) as i32 - 15;
    let v = if s > 0 {
        let s = s as u32;
        V3::new(shr_round(v.x, s), shr_round(v.y, s), shr_round(v.z, s))
    } else {
        let s = (-s) as u32;
        V3::new(v.x << s, v.y << s, v.z << s)
    };
    let sq = (v.x * v.x) as u32 + (v.y * v.y) as u32 + (v.z * v.z) as u32;
    Some(Scaled { v, s, sq })
}

/// `2³⁰/√sq` for `sq` in [2²⁸, 3·2³⁰], in (2¹⁴·1.15, 2¹⁶].
#[inline(always)]
fn inv_len(sq: u32) -> u32 {
    // sq = μ · 2^28 · 4^j with μ in [1, 4).
    let j = (sq >> 30 != 0) as u32;
    let mm = sq >> (2 * j);
    let idx = ((mm >> 22) - 64) as usize;
    let frac = (mm >> 8) & 0x3FFF;
    let (a, b) = match (ISQRT.get(idx), ISQRT.get(idx + 1)) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return 0,
    };
    // a − b < 2^17 and frac < 2^14: the product fits in u32.
    let g = a - (((a - b) * frac + (1 << 13)) >> 14);
    // 2^30/√sq = 2^(16−j)/√μ = g · 2^(16−j−24).
    (g + (1 << (7 + j))) >> (8 + j)
}

/// Squared lengths (Q30) up to which [`inv_len_near_unit`] applies: 2³⁰ + 2²⁶ (`|v|` just
/// above 1.03).
pub(crate) const NEAR_UNIT_MAX: u32 = (1 << 30) + (1 << 26);

/// `2³⁰/√sq` for the squared lengths of interpolated unit normals, `sq` in
/// [2²⁸, [`NEAR_UNIT_MAX`]) (the caller checks; 0 outside): [`inv_len`]'s value below 2³⁰,
/// and above it the same interpolation carried on over the table's last entries rather than
/// the coarser scaled branch. One path without selects: interpolated unit normals are never
/// longer than 1 but by rounding, and those at a triangle's corners often are, just.
#[inline(always)]
pub(crate) fn inv_len_near_unit(sq: u32) -> u32 {
    let idx = ((sq >> 22) as usize).wrapping_sub(64);
    let frac = (sq >> 8) & 0x3FFF;
    let (a, b) = match ISQRT.get(idx..idx.wrapping_add(2)) {
        Some(&[a, b]) => (a, b),
        _ => return 0,
    };
    let g = a - (((a - b) * frac + (1 << 13)) >> 14);
    (g + (1 << 7)) >> 8
}

#[inline(always)]
fn unit(sc: &Scaled, r: u32) -> V3 {
    // |v_i| ≤ |v| and r ≈ 2^30/|v|: every product is at most 2^30.
    let r = r as i32;
    V3::new(
        (sc.v.x * r + (1 << 14)) >> 15,
        (sc.v.y * r + (1 << 14)) >> 15,
        (sc.v.z * r + (1 << 14)) >> 15,
    )
}

/// The unit vector along `v` in Q15 (any input scale); the zero vector stays zero.
#[inline]
pub(crate) fn normalize(v: V3) -> V3 {
    match scaled(v) {
        None => V3::ZERO,
        Some(sc) => unit(&sc, inv_len(sc.sq)),
    }
}

/// The unit vector along `v`, which has `frac` fractional bits beyond Q15 and a length near 1
/// (an interpolated normal: components within ±1, length at least 1/2). Skips the general
/// range reduction; anything else takes the general path.
#[inline(always)]
pub(crate) fn normalize_near_unit(v: V3, frac: u32) -> V3 {
    let s = V3::new(v.x >> frac, v.y >> frac, v.z >> frac);
    // `|c| > 2¹⁵` as one unsigned compare of `c + 2¹⁵` (below -2¹⁵ it wraps above 2¹⁶).
    let big = |c: i32| c.wrapping_add(1 << 15) as u32 > 1 << 16;
    if big(s.x) || big(s.y) || big(s.z) {
        return normalize(v);
    }
    // Each square is at most 2^30: the sum fits u32 and lies in inv_len's domain if ≥ 2^28.
    let sq = (s.x * s.x) as u32 + (s.y * s.y) as u32 + (s.z * s.z) as u32;
    if !((1 << 28)..=(3 << 30)).contains(&sq) {
        return normalize(v);
    }
    let sc = Scaled { v: s, s: 0, sq };
    unit(&sc, inv_len(sq))
}

/// The unit vector along `v`, its length and its squared length, in the units of `v`.
#[inline]
pub(crate) fn normalize_with_length(v: V3) -> (V3, Fx, Fx) {
    match scaled(v) {
        None => (V3::ZERO, Fx::ZERO, Fx::ZERO),
        Some(sc) => {
            let r = inv_len(sc.sq);
            // |v| = sq · r · 2^(s − 30), |v|² = sq · 4^s.
            let len = Fx::new(sc.sq, 0).mul(Fx::new(r, sc.s - 30));
            (unit(&sc, r), len, Fx::new(sc.sq, 2 * sc.s))
        }
    }
}

/// [`normalize`] as a `const fn`, for preparation in `const` context (the lighting of a scene
/// fixed at build time): the same steps with `const` operations, kept apart so that the
/// per-point code is not touched (`normalize_const_equals_normalize` compares the two).
pub(crate) const fn normalize_const(v: V3) -> V3 {
    let (ax, ay, az) = (v.x.unsigned_abs(), v.y.unsigned_abs(), v.z.unsigned_abs());
    let m = if ax > ay { ax } else { ay };
    let m = if m > az { m } else { az };
    if m == 0 {
        return V3::ZERO;
    }
    let s = bit_length(m) as i32 - 15;
    let v = if s > 0 {
        let s = s as u32;
        V3::new(shr_round(v.x, s), shr_round(v.y, s), shr_round(v.z, s))
    } else {
        let s = (-s) as u32;
        V3::new(v.x << s, v.y << s, v.z << s)
    };
    let sq = (v.x * v.x) as u32 + (v.y * v.y) as u32 + (v.z * v.z) as u32;
    // inv_len
    let j = (sq >> 30 != 0) as u32;
    let mm = sq >> (2 * j);
    let idx = ((mm >> 22) - 64) as usize;
    let frac = (mm >> 8) & 0x3FFF;
    let r = if idx >= ISQRT_STEPS {
        0
    } else {
        let (a, b) = (ISQRT[idx], ISQRT[idx + 1]);
        let g = a - (((a - b) * frac + (1 << 13)) >> 14);
        (g + (1 << (7 + j))) >> (8 + j)
    } as i32;
    V3::new(
        (v.x * r + (1 << 14)) >> 15,
        (v.y * r + (1 << 14)) >> 15,
        (v.z * r + (1 << 14)) >> 15,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::ONE;

    fn len_f64(v: V3) -> f64 {
        ((v.x as f64).powi(2) + (v.y as f64).powi(2) + (v.z as f64).powi(2)).sqrt()
    }

    use crate::math::test_rng::next;

    #[test]
    fn inverse_square_root_table_error() {
        let mut worst = 0f64;
        for sq in ((1u32 << 28)..=(3u32 << 30)).step_by(4099) {
            let r = inv_len(sq) as f64;
            let exact = 2f64.powi(30) / (sq as f64).sqrt();
            worst = worst.max((r / exact - 1.0).abs());
        }
        assert!(worst < 4e-5, "worst relative error {worst}");
    }

    #[test]
    fn near_unit_inverse_length_is_inv_len_below_one() {
        let mut worst = 0f64;
        for sq in ((1u32 << 28)..NEAR_UNIT_MAX)
            .step_by(997)
            .chain([(1 << 30) - 1])
        {
            let r = inv_len_near_unit(sq);
            if sq < 1 << 30 {
                assert_eq!(r, inv_len(sq), "{sq}");
            }
            let exact = 2f64.powi(30) / (sq as f64).sqrt();
            worst = worst.max((r as f64 / exact - 1.0).abs());
        }
        assert!(worst < 4e-5, "worst relative error {worst}");
        assert_eq!(inv_len_near_unit((1 << 28) - 1), 0);
        assert_eq!(inv_len_near_unit(NEAR_UNIT_MAX), 0);
    }

    #[test]
    fn normalizes_every_scale_and_direction() {
        let mut st = 7u64;
        let mut worst_len = 0f64;
        let mut worst_dir = 0f64;
        for i in 0..200_000 {
            let sh = (i % 31) as u32;
            let c = |st: &mut u64| (next(st) as i64 as i32) >> sh;
            let v = V3::new(c(&mut st), c(&mut st), c(&mut st));
            if v == V3::ZERO {
                continue;
            }
            let u = normalize(v);
            let l = len_f64(u) / ONE as f64;
            worst_len = worst_len.max((l - 1.0).abs());
            // Direction: angle error via |u × v̂|.
            let lv = len_f64(v);
            let (vx, vy, vz) = (v.x as f64 / lv, v.y as f64 / lv, v.z as f64 / lv);
            let (ux, uy, uz) = (
                u.x as f64 / ONE as f64,
                u.y as f64 / ONE as f64,
                u.z as f64 / ONE as f64,
            );
            let cx = uy * vz - uz * vy;
            let cy = uz * vx - ux * vz;
            let cz = ux * vy - uy * vx;
            worst_dir = worst_dir.max((cx * cx + cy * cy + cz * cz).sqrt());
        }
        assert!(worst_len < 8e-5, "length error {worst_len}");
        assert!(worst_dir < 8e-5, "direction error {worst_dir}");
    }

    #[test]
    fn normalize_const_equals_normalize() {
        let mut st = 0x5eed_u64;
        let check = |v: V3| assert_eq!(normalize_const(v), normalize(v), "{v:?}");
        for e in [
            i32::MIN,
            i32::MAX,
            0,
            1,
            -1,
            1 << 15,
            -(1 << 15),
            3,
            46341,
            -46341,
        ] {
            check(V3::new(e, 0, 0));
            check(V3::new(e, e, e));
            check(V3::new(1, e, e.wrapping_neg()));
        }
        for _ in 0..200_000 {
            let r = next(&mut st);
            // Every scale: components cut to a random bit length.
            let b = (r % 32) as u32;
            let mut c = |k: u32| ((next(&mut st) as i32) >> (31 - b)) ^ (k as i32 & 1);
            check(V3::new(c(1), c(2), c(3)));
        }
    }

    #[test]
    fn extremes_do_not_overflow() {
        for v in [
            V3::new(i32::MIN, i32::MIN, i32::MIN),
            V3::new(i32::MAX, i32::MIN, 0),
            V3::new(1, 0, 0),
            V3::new(0, -1, 0),
            V3::new(1, 1, 1),
            V3::new(i32::MAX, 1, -1),
        ] {
            let u = normalize(v);
            let l = len_f64(u) / ONE as f64;
            assert!((l - 1.0).abs() < 1e-4, "{v:?} -> {u:?}");
        }
        assert_eq!(normalize(V3::ZERO), V3::ZERO);
    }

    #[test]
    fn length_and_square() {
        let (u, l, l2) = normalize_with_length(V3::new(3 << 16, 4 << 16, 0));
        // 0.6 and 0.8 in Q15 are 19660.8 and 26214.4.
        assert!(
            (u.x - 19661).abs() <= 1 && (u.y - 26214).abs() <= 1 && u.z == 0,
            "{u:?}"
        );
        assert!((l.to_f64() / 65536.0 - 5.0).abs() < 5.0 * 4e-5);
        assert!((l2.to_f64() / 65536f64.powi(2) - 25.0).abs() < 25.0 * 4e-5);
        let (_, l, _) = normalize_with_length(V3::ZERO);
        assert!(l.is_zero());
    }

    #[test]
    fn cross_square_is_sine_squared() {
        let a = normalize(V3::new(1000, 0, 0));
        let b = normalize(V3::new(1000, 1, 0));
        // sin² = 1e-6 (1074 in Q30): the dot product rounds to exactly 1 in Q15, the cross
        // product still resolves the angle.
        assert_eq!(a.dot(b), ONE);
        let t = a.cross_sq(b) as f64;
        assert!((t - 1073.7).abs() < 1073.7 * 0.1, "{t}");
        let c = normalize(V3::new(866, 500, 0)); // 30°
        let t = a.cross_sq(c) as f64 / 2f64.powi(30);
        assert!((t - 0.25).abs() < 1e-4, "{t}");
    }

    #[test]
    fn componentwise_operations_by_hand() {
        let (a, b) = (V3::new(10, 20, -30), V3::new(3, -4, 5));
        assert_eq!(a.neg(), V3::new(-10, -20, 30));
        assert_eq!(a.sub(b), V3::new(7, 24, -35));
        assert_eq!(a.add(b), V3::new(13, 16, -25));
        // 10·3 − 20·4 − 30·5.
        assert_eq!(a.dot_q30(b), -200);
    }

    /// `normalize_near_unit` against f64's direction, for its own inputs (lengths 1/2 to just
    /// above 1, `frac` 0 to 8, components of every size down to 0) and for those it must hand
    /// on (a component of ±1.5 or ±1.9 in each position, the others of either sign, lengths
    /// 0.1 to 0.5, zero). Limit 3 Q15 steps a component (measured between 2.6 and 3).
    #[test]
    fn near_unit_normalization_follows_f64() {
        let mut st = 0x0e4_u64;
        let check = |v: V3, frac: u32| {
            let u = normalize_near_unit(v, frac);
            let l = len_f64(v);
            for (got, c) in [(u.x, v.x), (u.y, v.y), (u.z, v.z)] {
                let err = (f64::from(got) - f64::from(c) / l * f64::from(ONE)).abs();
                assert!(err <= 3.0, "{v:?} >> {frac}: {u:?} {err}");
            }
        };
        for i in 0..100_000u32 {
            let frac = i % 9;
            let one = f64::from(ONE << frac);
            // A direction with components of every size: each cut by a random shift.
            let mut c = || ((next(&mut st) as i32) >> 16) >> (next(&mut st) % 18);
            let d = [c(), c(), c()];
            let ld = len_f64(V3::new(d[0], d[1], d[2]));
            if ld == 0.0 {
                continue;
            }
            let len = match i % 4 {
                0 => 0.1 + 0.4 * f64::from(i % 97) / 97.0,
                1 => 1.0 + 0.03 * f64::from(i % 89) / 89.0,
                _ => 0.5 + 0.5 * f64::from(i % 83) / 83.0,
            };
            let k = len * one / ld;
            let v = d.map(|x| (f64::from(x) * k) as i32);
            check(V3::new(v[0], v[1], v[2]), frac);
            // One component above 1 (1.5 or 1.9), in each position.
            let big = if i % 2 == 0 { 1.5 } else { 1.9 };
            let (b, s) = ((big * one) as i32, (0.3 * one) as i32);
            check(V3::new(b, s, -s), frac);
            check(V3::new(s, -b, s), frac);
            check(V3::new(-s, s, b), frac);
            check(V3::new(b, s, s), frac);
            check(V3::new(s, b, s), frac);
            check(V3::new(s, s, b), frac);
        }
        assert_eq!(normalize_near_unit(V3::ZERO, 4), V3::ZERO);
    }

    /// A vector of length at most 1 in Q15, in every direction and at every length.
    fn within_unit(st: &mut u64) -> V3 {
        loop {
            let mut c = || (next(st) as i32) >> 16;
            let v = V3::new(c(), c(), c());
            if len_f64(v) <= ONE as f64 {
                return v;
            }
        }
    }

    /// `dot_q30`, `dot` and `cross_sq` against f64 (exact at these sizes): the Q30 dot product,
    /// it rounded to Q15 (ties up), and the cross product's components each rounded to Q15
    /// (ties up) and squared.
    #[test]
    fn products_follow_f64() {
        let mut st = 0xd07_u64;
        let round = |x: f64| (x / 2f64.powi(15) + 0.5).floor();
        for _ in 0..100_000 {
            let (a, b) = (within_unit(&mut st), within_unit(&mut st));
            let (ax, ay, az) = (f64::from(a.x), f64::from(a.y), f64::from(a.z));
            let (bx, by, bz) = (f64::from(b.x), f64::from(b.y), f64::from(b.z));
            let d = ax * bx + ay * by + az * bz;
            assert_eq!(f64::from(a.dot_q30(b)), d, "{a:?} {b:?}");
            assert_eq!(f64::from(a.dot(b)), round(d), "{a:?} {b:?}");
            let c = [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx].map(round);
            let want = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            assert_eq!(f64::from(a.cross_sq(b)), want, "{a:?} {b:?}");
        }
    }
}
