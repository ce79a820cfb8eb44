//! A tiny unsigned float with a 16-bit mantissa, for quantities whose range is too wide for
//! one fixed-point format: distances, squared distances and attenuation factors.
//!
//! Every operation is a handful of 32-bit integer instructions; the reciprocal uses a table
//! (built at compile time) with linear interpolation, relative error below 7·10⁻⁵.

/// `m · 2^e` with `m` in [2¹⁵, 2¹⁶), or zero (`m = 0`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Fx {
    m: u32,
    e: i32,
}

/// Bits of the mantissa.
const MB: u32 = 16;

/// Intervals of the reciprocal table over [1, 2].
const RECIP_STEPS: usize = 64;

/// `1/μ` in Q24 at μ = 1 + i/64, rounded to nearest.
static RECIP: [u32; RECIP_STEPS + 1] = recip_table();

const fn recip_table() -> [u32; RECIP_STEPS + 1] {
    let mut t = [0u32; RECIP_STEPS + 1];
    let mut i = 0;
    while i <= RECIP_STEPS {
        // 1/(1 + i/64) = 64/(64 + i); in Q24, rounded.
        let den = (RECIP_STEPS + i) as u64;
        t[i] = (((RECIP_STEPS as u64) << 25) / den).div_ceil(2) as u32;
        i += 1;
    }
    t
}

/// `1/μ` in Q24 (relative error below 7·10⁻⁵) for `μ = m / 2^15` with `m` in [2¹⁵, 2¹⁶);
/// 0 outside.
#[inline(always)]
pub(crate) const fn recip_q24(m: u32) -> u32 {
    // Index by the 6 bits below the leading one.
    let idx = (m >> 9).wrapping_sub(64) as usize;
    let frac = m & 0x1FF;
    if idx >= RECIP_STEPS {
        return 0;
    }
    let (a, b) = (RECIP[idx], RECIP[idx + 1]);
    // a - b < 2^18, frac < 2^9: the product fits.
    a - (((a - b) * frac + 256) >> 9)
}

/// The number of significant bits of `x` (0 for 0).
#[inline(always)]
pub(crate) const fn bit_length(x: u32) -> u32 {
    if super::ARMV6M {
        bit_length_soft(x)
    } else {
        32 - x.leading_zeros()
    }
}

/// [`bit_length`] of `x < 2^16` (the divisors of the edge set-up): on ARMv6-M, the halving
/// steps less the first.
#[inline(always)]
pub(crate) const fn bit_length16(x: u32) -> u32 {
    if super::ARMV6M {
        bit_length_soft8(x & 0xFFFF, 0)
    } else {
        32 - x.leading_zeros()
    }
}

/// [`bit_length_soft`]'s last steps: `b` plus the bits of `x < 2^16`.
#[inline(always)]
const fn bit_length_soft8(x: u32, b: u32) -> u32 {
    const NIBBLE: [u8; 16] = [0, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4];
    let (mut x, mut b) = (x, b);
    if x >> 8 != 0 {
        x >>= 8;
        b += 8;
    }
    if x >> 4 != 0 {
        x >>= 4;
        b += 4;
    }
    b + NIBBLE[x as usize] as u32
}

/// [`bit_length`] where there is no `CLZ` (ARMv6-M, on which `leading_zeros` is a call of
/// about 45 instructions): three halving steps and a table of the last four bits, about 15
/// instructions inline.
#[inline(always)]
const fn bit_length_soft(x: u32) -> u32 {
    // One copy of the last steps (with one per branch, every inlined copy grew).
    let (x, b) = if x >> 16 != 0 { (x >> 16, 16) } else { (x, 0) };
    bit_length_soft8(x, b)
}

impl Fx {
    pub(crate) const ZERO: Fx = Fx { m: 0, e: 0 };

    /// `v · 2^e`, normalized (rounding to nearest when bits are dropped).
    pub(crate) const fn new(v: u32, e: i32) -> Fx {
        if v == 0 {
            return Fx::ZERO;
        }
        let b = bit_length(v);
        if b > MB {
            let s = b - MB;
            let mut m = (v >> s) + ((v >> (s - 1)) & 1);
            let mut e = e + s as i32;
            if m >> MB != 0 {
                m >>= 1;
                e += 1;
            }
            Fx { m, e }
        } else {
            let s = MB - b;
            Fx {
                m: v << s,
                e: e - s as i32,
            }
        }
    }

    /// `x · 2^k`.
    pub(crate) const fn shl(self, k: i32) -> Fx {
        if self.m == 0 {
            return self;
        }
        Fx {
            m: self.m,
            e: self.e + k,
        }
    }

    pub(crate) const fn is_zero(self) -> bool {
        self.m == 0
    }

    pub(crate) const fn mul(self, o: Fx) -> Fx {
        if self.m == 0 || o.m == 0 {
            return Fx::ZERO;
        }
        // [2^30, 2^32): fits u32.
        Fx::new(self.m * o.m, self.e + o.e)
    }

    pub(crate) const fn add(self, o: Fx) -> Fx {
        let (big, small) = if self.m == 0 {
            return o;
        } else if o.m == 0 {
            return self;
        } else if self.e >= o.e {
            (self, o)
        } else {
            (o, self)
        };
        let d = (big.e - small.e) as u32;
        if d > MB + 1 {
            return big;
        }
        // Two guard bits keep the rounding of the smaller addend.
        let s = (big.m << 2) + ((small.m << 2) >> d);
        Fx::new(s, big.e - 2)
    }

    /// `1/x`; zero maps to the largest value (callers floor the argument first).
    pub(crate) const fn recip(self) -> Fx {
        if self.m == 0 {
            return Fx {
                m: (1 << MB) - 1,
                e: 64,
            };
        }
        let g = recip_q24(self.m);
        if g == 0 {
            return Fx::ZERO;
        }
        // x = μ · 2^(15+e), 1/x = (g / 2^24) · 2^(-15-e).
        Fx::new(g, -24 - 15 - self.e)
    }

    /// Compares with `v · 2^e` for a normalized constant.
    pub(crate) const fn ge(self, o: Fx) -> bool {
        if o.m == 0 {
            return true;
        }
        if self.m == 0 {
            return false;
        }
        self.e > o.e || (self.e == o.e && self.m >= o.m)
    }

    /// The value in fixed point with `frac` fractional bits, saturating at `u32::MAX`.
    pub(crate) const fn to_fixed(self, frac: i32) -> u32 {
        if self.m == 0 {
            return 0;
        }
        let sh = self.e + frac;
        if sh >= 0 {
            if sh >= 16 {
                u32::MAX
            } else {
                self.m << sh
            }
        } else if sh <= -32 {
            0
        } else {
            let s = (-sh) as u32;
            (self.m >> s) + ((self.m >> (s - 1)) & 1)
        }
    }

    /// As `(w, s)` with value · 2¹⁵ = w · 2^s and w ≤ 2¹⁵: a Q15 factor and a left shift, so
    /// that factors above 1 can scale a Q15 term without overflowing.
    pub(crate) const fn to_scaled_q15(self) -> (u32, u32) {
        // value · 2^15 = m · 2^(e+15) = (m/2) · 2^(e+16), and m/2 < 2^15.
        let sh = self.e + 16;
        if sh > 0 {
            ((self.m + 1) >> 1, sh as u32)
        } else {
            (self.to_fixed(15), 0)
        }
    }

    #[cfg(test)]
    pub(crate) fn to_f64(self) -> f64 {
        self.m as f64 * 2f64.powi(self.e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn soft_bit_length_is_the_hardware_one() {
        let mut x = 1u64;
        for _ in 0..2_000_000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = (x >> 32) as u32 >> (x % 33).min(31);
            assert_eq!(bit_length_soft(v), 32 - v.leading_zeros(), "{v}");
        }
        for k in 0..32 {
            for v in [1u32 << k, (1 << k) - 1, (1 << k) + 1, u32::MAX >> k] {
                assert_eq!(bit_length_soft(v), 32 - v.leading_zeros(), "{v}");
            }
        }
        assert_eq!(bit_length_soft(0), 0);
        for v in 0..1 << 16 {
            assert_eq!(bit_length_soft8(v, 0), 32 - v.leading_zeros(), "{v}");
            assert_eq!(bit_length16(v), 32 - v.leading_zeros(), "{v}");
        }
    }

    #[test]
    fn new_normalizes_and_rounds() {
        assert_eq!(Fx::new(1, 0).to_f64(), 1.0);
        assert_eq!(Fx::new(3, -1).to_f64(), 1.5);
        // 0x1_FFFF_FFFF does not fit: 2^32 - 1 rounds up to 2^32.
        assert_eq!(Fx::new(u32::MAX, 0).to_f64(), 4294967296.0);
        assert!(Fx::new(0, 5).is_zero());
    }

    #[test]
    fn arithmetic_matches_f64() {
        let vals = [1u32, 7, 255, 1000, 65535, 65536, 123_456_789, u32::MAX];
        for &a in &vals {
            for &b in &vals {
                for ea in [-20, 0, 9] {
                    let x = Fx::new(a, ea);
                    let y = Fx::new(b, -3);
                    assert!(close(x.mul(y).to_f64(), x.to_f64() * y.to_f64(), 4e-5));
                    assert!(close(x.add(y).to_f64(), x.to_f64() + y.to_f64(), 4e-5));
                    assert!(close(x.recip().to_f64(), 1.0 / x.to_f64(), 8e-5));
                }
            }
        }
    }

    #[test]
    fn recip_error_bound_over_all_mantissas() {
        let mut worst = 0f64;
        for m in (1u32 << 15)..(1u32 << 16) {
            let x = Fx::new(m, -15);
            let r = x.recip().to_f64() * x.to_f64();
            worst = worst.max((r - 1.0).abs());
        }
        assert!(worst < 7e-5, "worst relative error {worst}");
    }

    #[test]
    fn fixed_conversions() {
        assert_eq!(Fx::new(3, 0).to_fixed(15), 3 << 15);
        assert_eq!(Fx::new(1, -20).to_fixed(15), 0);
        assert_eq!(Fx::new(1, 40).to_fixed(15), u32::MAX);
        let (m, s) = Fx::new(5, 0).to_scaled_q15();
        assert_eq!(m << s, 5 << 15);
        let (m, s) = Fx::new(1, -2).to_scaled_q15();
        assert_eq!((m, s), (1 << 13, 0));
    }

    /// Every value of the module is zero (`m = 0, e = 0`) or has `m` in [2¹⁵, 2¹⁶).
    fn normalized(x: Fx) -> bool {
        (x.m == 0 && x.e == 0) || (1 << 15..1 << 16).contains(&x.m)
    }

    /// Mantissas at the ends of the range and between, odd and even, at several exponents.
    fn samples() -> impl Iterator<Item = Fx> {
        let ms = [
            1u32 << 15,
            (1 << 15) + 1,
            40_000,
            49_151,
            49_152,
            65_534,
            65_535,
        ];
        ms.into_iter()
            .flat_map(|m| (-40..=20).map(move |e| Fx::new(m, e)))
            .chain([Fx::ZERO])
    }

    #[test]
    fn shl_scales_by_a_power_of_two_and_keeps_zero() {
        assert_eq!(Fx::new(3, 0).shl(5).to_f64(), 96.0);
        assert_eq!(Fx::new(3, 0).shl(-2).to_f64(), 0.75);
        assert_eq!(Fx::new(3, 0).shl(0).to_f64(), 3.0);
        // Zero stays the one zero, whatever the shift.
        assert_eq!(Fx::ZERO.shl(7), Fx::ZERO);
        assert_eq!(Fx::new(0, 3).shl(-9), Fx::ZERO);
        assert!(!Fx::new(1, 0).is_zero() && !Fx::new(1, -60).is_zero());
    }

    /// `ge` against f64's `>=`, for every pair of samples (equal values, the same exponent with
    /// mantissas either way, exponents either way with mantissas either way, zero on either side).
    #[test]
    fn ge_is_the_f64_comparison() {
        for x in samples() {
            for y in samples() {
                assert_eq!(x.ge(y), x.to_f64() >= y.to_f64(), "{x:?} >= {y:?}");
            }
        }
    }

    /// The sum rounded to nearest where the smaller addend is 16 or 17 binades below: 32 768 +
    /// 0.75 and 32 768 + 65 535/65 536 round up to 32 769, 32 768 + 0.375 (17 below) rounds down.
    #[test]
    fn add_rounds_a_far_smaller_addend() {
        let big = Fx::new(1 << 15, 0);
        assert_eq!(big.add(Fx::new(3 << 14, -16)).to_f64(), 32_769.0);
        assert_eq!(Fx::new(65_535, -16).add(big).to_f64(), 32_769.0);
        assert_eq!(big.add(Fx::new(3 << 14, -17)).to_f64(), 32_768.0);
        assert_eq!(big.add(Fx::new(65_535, -40)), big);
    }

    /// The reciprocal of zero is a normalized value above every reciprocal of a sample.
    #[test]
    fn recip_of_zero_is_normalized_and_huge() {
        let z = Fx::ZERO.recip();
        assert!(normalized(z), "{z:?}");
        assert!(z.to_f64() >= 2f64.powi(79));
        for x in samples() {
            assert!(normalized(x.recip()) && normalized(x.mul(x)) && normalized(x.add(x)));
        }
    }

    /// `to_fixed` as f64's round to nearest (ties up, as every rounding here) of `x · 2^frac`,
    /// for every scale below the saturation at 2³¹, and saturated above 2³².
    #[test]
    fn to_fixed_rounds_to_nearest() {
        for x in samples() {
            for frac in [0, 8, 15, 16, 24, 30] {
                let v = x.to_f64() * 2f64.powi(frac);
                if v < 2f64.powi(31) {
                    assert_eq!(
                        f64::from(x.to_fixed(frac)),
                        (v + 0.5).floor(),
                        "{x:?} {frac}"
                    );
                } else if v >= 2f64.powi(32) {
                    assert_eq!(x.to_fixed(frac), u32::MAX, "{x:?} {frac}");
                }
            }
        }
    }

    /// `(w, s)` with `w ≤ 2¹⁵` and `w` the nearest integer (ties up) to `x · 2¹⁵ / 2^s`, with
    /// `s = 0` when a non-zero `x` is below 1 (then `w` is `x` in Q15, rounded).
    #[test]
    fn scaled_q15_is_a_rounded_factor_and_a_shift() {
        for x in samples() {
            let (w, s) = x.to_scaled_q15();
            let v = x.to_f64() * 2f64.powi(15);
            assert!(w <= 1 << 15, "{x:?}: {w}");
            assert_eq!(
                f64::from(w),
                (v / 2f64.powi(s as i32) + 0.5).floor(),
                "{x:?}: {w} {s}"
            );
            if !x.is_zero() && x.to_f64() < 1.0 {
                assert_eq!(s, 0, "{x:?}");
            }
        }
    }
}
