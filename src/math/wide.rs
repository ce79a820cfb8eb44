//! Exact sums of 32 × 32-bit products, wider than `i64`.
//!
//! A product of two `i32` reaches 2⁶², so three of them, or four, can leave `i64`: a matrix
//! row times a vector overflows for entries and coordinates near the ends of their range. The
//! accumulator keeps such a sum exactly as `hi·2^S + lo` with `lo ≥ 0`, and hands it back
//! shifted right by 16, which always fits `i64` again.
//!
//! No 64-bit multiply is added, and no 128-bit arithmetic: where 64-bit products are library
//! calls (ARMv6-M) each product is split into four 16 × 16-bit ones, as [`super::mul_wide`]
//! does, and `S = 16` (the parts land in `hi` and `lo` without carries between them); elsewhere
//! the product is one instruction and `S = 32` (its two halves are the two registers it comes
//! in). Either way a product costs a few 32-bit additions more than a plain `i64` sum.

use super::{mul_wide, SLOW_MUL64, V3};

/// The weight of `hi` on this target, as a shift: 16 where products are split, else 32.
const S: u32 = if SLOW_MUL64 { 16 } else { 32 };

/// The accumulator of this target.
pub(crate) type Wide = WideSum<S>;

/// An exact sum `hi·2^S + lo` of up to eight products of `i32`s plus an `i64` constant; `S`
/// is 16 (products split into 16-bit halves) or 32 (full 64-bit products).
///
/// Bounds: each product adds less than 2⁴⁷ to `hi` (S = 16) or at most 2³⁰ (S = 32), and
/// less than 2³² to `lo`: with at most eight terms neither can overflow, and the value, below
/// 2⁶⁶ in magnitude, shifted right by 16 is below 2⁵⁰.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WideSum<const S: u32> {
    hi: i64,
    lo: u64,
}

impl<const S: u32> WideSum<S> {
    /// The constant `c`.
    #[inline(always)]
    pub(crate) const fn new(c: i64) -> Self {
        WideSum {
            hi: c >> S,
            lo: (c as u64) & ((1 << S) - 1),
        }
    }

    /// The sum plus `a · b`.
    #[inline(always)]
    pub(crate) fn mac(self, a: i32, b: i32) -> Self {
        if S == 16 {
            // a·b = ah·bh·2^32 + (ah·bl + al·bh)·2^16 + al·bl with al, bl in [0, 2^16): the
            // middle products fit i32 (|ah| ≤ 2^15), al·bl fits u32.
            let (ah, al) = (a >> 16, a & 0xFFFF);
            let (bh, bl) = (b >> 16, b & 0xFFFF);
            let mid = i64::from(ah * bl) + i64::from(al * bh);
            WideSum {
                hi: self.hi + (i64::from(ah * bh) << 16) + mid,
                lo: self.lo + u64::from(al as u32 * bl as u32),
            }
        } else {
            let p = i64::from(a) * i64::from(b);
            WideSum {
                hi: self.hi + (p >> 32),
                lo: self.lo + u64::from(p as u32),
            }
        }
    }

    /// `floor(value / 2^16)`, exact.
    #[inline(always)]
    pub(crate) fn shr16(self) -> i64 {
        // lo ≥ 0 and 2^S is a multiple of 2^16: the floor distributes over the two parts.
        (self.hi << (S - 16)) + (self.lo >> 16) as i64
    }

    /// `floor(value / 2^16)` saturated to `i32`.
    #[inline(always)]
    pub(crate) fn shr16_sat(self) -> i32 {
        self.shr16().clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }
}

/// `floor((Σ a_k·b_k + c) / 2^16)`, exact for every input.
#[inline(always)]
pub(crate) fn dot_shr16<const N: usize>(a: [i32; N], b: [i32; N], c: i64) -> i64 {
    let mut w = Wide::new(c);
    for k in 0..N {
        w = w.mac(a[k], b[k]);
    }
    w.shr16()
}

/// Whether every component lies in [−2³⁰, 2³⁰): then a matrix row times `v` (three products
/// of at most 2³¹·2³⁰) plus any 16.16 translation and rounding stays below
/// 3·2⁶¹ + 2⁴⁷ + 2¹⁵ < 2⁶³, and plain `i64` sums are exact. Bit 31 of each offset value is
/// clear exactly when it is in range, so one sign test of their union decides all three.
#[inline(always)]
pub(crate) fn narrow(v: V3) -> bool {
    let o = |c: i32| c.wrapping_add(1 << 30);
    (o(v.x) | o(v.y) | o(v.z)) >= 0
}

/// `a₀·v.x + a₁·v.y + a₂·v.z`, for sums that fit `i64` (every `a` below 2³⁰ in magnitude,
/// or every component of `v`). Out of line on ARMv6-M (its nine 16-bit products are about
/// 100 bytes there), shared by [`row_point`] and the general normal matrix.
#[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
#[cfg_attr(
    not(all(target_arch = "arm", not(target_has_atomic = "32"))),
    inline(always)
)]
pub(crate) fn dot3(a: [i32; 3], v: V3) -> i64 {
    mul_wide(a[0], v.x) + mul_wide(a[1], v.y) + mul_wide(a[2], v.z)
}

/// `floor((r₀·v.x + r₁·v.y + r₂·v.z + r₃·2¹⁶ + 2¹⁵) / 2¹⁶)`: one row of a 16.16 matrix times
/// `(v, 1)`, rounded to nearest 16.16, exact for every input (below 2⁴⁸ in magnitude).
///
/// Points within ±16384 (every mesh vertex, and every eye position of a sane scene) take
/// the plain 64-bit sum; beyond, the [`Wide`] one. The test costs six to eight instructions.
///
/// Out of line on ARMv6-M, where its split products take 400 bytes: the model-view rows
/// (`Mat4::eye_point`) and the projection's (`clip_of`) share one copy, for a call per row on
/// the paths that a translated mesh under a perspective projection (S1) does not take.
#[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
#[cfg_attr(
    not(all(target_arch = "arm", not(target_has_atomic = "32"))),
    inline(always)
)]
pub(crate) fn row_point(r: &[i32; 4], v: V3) -> i64 {
    let c = (i64::from(r[3]) << 16) + (1 << 15);
    if narrow(v) {
        (dot3([r[0], r[1], r[2]], v) + c) >> 16
    } else {
        dot_shr16([r[0], r[1], r[2]], [v.x, v.y, v.z], c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::test_rng::next;

    /// `floor((Σ a_k·b_k + c) / 2^16)` through accumulator `WideSum<S>`, and saturated.
    fn through<const S: u32>(a: &[i32], b: &[i32], c: i64) -> (i64, i32) {
        let mut w = WideSum::<S>::new(c);
        for (&a, &b) in a.iter().zip(b) {
            w = w.mac(a, b);
        }
        (w.shr16(), w.shr16_sat())
    }

    fn exact(a: &[i32], b: &[i32], c: i64) -> i128 {
        a.iter()
            .zip(b)
            .map(|(&a, &b)| i128::from(a) * i128::from(b))
            .sum::<i128>()
            + i128::from(c)
    }

    /// A value over the whole range, biased to the extremes where sums overflow `i64`.
    fn any(st: &mut u64) -> i32 {
        match next(st) % 8 {
            0 => [
                i32::MIN,
                i32::MAX,
                i32::MIN + 1,
                0,
                1,
                -1,
                1 << 16,
                -(1 << 16),
            ][(next(st) % 8) as usize],
            1 => (next(st) as i32) >> (next(st) % 32),
            _ => next(st) as i32,
        }
    }

    /// Both representations (this host runs only one of them in the library) against i128.
    #[test]
    fn sums_are_exact_over_the_whole_range() {
        let check = |a: &[i32], b: &[i32], c: i64| {
            let want = exact(a, b, c) >> 16;
            let sat = want.clamp(i32::MIN.into(), i32::MAX.into()) as i32;
            let want = (want as i64, sat);
            assert_eq!(through::<16>(a, b, c), want, "{a:?} {b:?} {c}");
            assert_eq!(through::<32>(a, b, c), want, "{a:?} {b:?} {c}");
        };
        let mut st = 17u64;
        for i in 0..300_000 {
            let a = [any(&mut st), any(&mut st), any(&mut st), any(&mut st)];
            let b = [any(&mut st), any(&mut st), any(&mut st), any(&mut st)];
            let c = match i % 3 {
                0 => 0,
                1 => (i64::from(any(&mut st)) << 16) + (1 << 15),
                _ => next(&mut st) as i64,
            };
            check(&a, &b, c);
            check(&a[..3], &b[..3], c);
            let want = exact(&a[..3], &b[..3], c) >> 16;
            let got = dot_shr16([a[0], a[1], a[2]], [b[0], b[1], b[2]], c);
            assert_eq!(i128::from(got), want);
        }
        // A matrix row times a point, either side of the narrow test's edges.
        let edge = [
            1 << 30,
            (1 << 30) - 1,
            -(1 << 30),
            -(1 << 30) - 1,
            i32::MIN,
            i32::MAX,
        ];
        for i in 0..300_000u32 {
            let r = [any(&mut st), any(&mut st), any(&mut st), any(&mut st)];
            let mut c = || match next(&mut st) % 4 {
                0 => edge[(next(&mut st) % 6) as usize],
                1 => any(&mut st) >> 2,
                _ => any(&mut st),
            };
            let v = V3::new(c(), c(), c());
            let (a, b) = (&r[..3], &[v.x, v.y, v.z][..]);
            let want = exact(a, b, (i64::from(r[3]) << 16) + (1 << 15)) >> 16;
            assert_eq!(i128::from(row_point(&r, v)), want, "{r:?} {v:?} {i}");
            let small = [v.x, v.y, v.z]
                .iter()
                .all(|c| (-(1 << 30)..1 << 30).contains(c));
            assert_eq!(narrow(v), small, "{v:?}");
        }
        // The extremes themselves, eight terms: every product 2^62, and every product
        // −2^62 + 2^31, with the constant at either end.
        let (m, x) = ([i32::MIN; 8], [i32::MAX; 8]);
        for c in [i64::MAX, i64::MIN, 0] {
            check(&m, &m, c);
            check(&m, &x, c);
            check(&x, &x, c);
        }
    }
}
