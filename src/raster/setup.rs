//! Triangle set-up: the exact edge walkers of the top-left rule, the one reciprocal of the
//! area, and the coverage set-up that splits a triangle at its middle vertex.

use super::plane::{Plane, Wrap};
use super::{RasterCfg, F};
use crate::clip::ScreenVertex;
use crate::math::{bit_length, bit_length16, mul_wide, recip_q24, to_i32, ARMV6M, SLOW_MUL64};
use crate::target::{DepthBuffer, Target};

/// One edge walked scanline by scanline: `q` is the first pixel at or right of the edge
/// (left edges: first covered; right edges: first uncovered).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Edge {
    pub(super) q: i32,
    r: i32,
    den: i32,
    step_q: i32,
    step_r: i32,
}

/// `a · b` (within i64). Where 64-bit products are library calls (about 40 instructions each,
/// some fifty per triangle), factors that fit 32 bits, as set-up's nearly always do, take the
/// inline product of halves instead.
#[inline(always)]
pub(super) fn mul64(a: i64, b: i64) -> i64 {
    if SLOW_MUL64 {
        if let (Some(x), Some(y)) = (to_i32(a), to_i32(b)) {
            return mul_wide(x, y);
        }
    }
    a * b
}

/// `v >> s` (arithmetic) for `s` in `0..64`. ARMv6-M has no 64-bit shifts: a variable one is
/// a library call there, and set-up makes a dozen per triangle; from the halves, it is a few
/// 32-bit shifts inline.
#[inline(always)]
pub(super) fn sar64(v: i64, s: u32) -> i64 {
    if ARMV6M {
        sar64_split(v, s)
    } else {
        v >> s
    }
}

/// [`sar64`] in 32-bit shifts.
#[inline(always)]
fn sar64_split(v: i64, s: u32) -> i64 {
    let (lo, hi) = (v as u32, (v >> 32) as i32);
    if s == 0 {
        v
    } else if s < 32 {
        let lo = (lo >> s) | ((hi as u32) << (32 - s));
        (i64::from(hi >> s) << 32) | i64::from(lo)
    } else {
        i64::from(hi >> (s - 32))
    }
}

/// `a · b`, exact, for unsigned factors: [`mul_wide`]'s halves where 64-bit products are calls.
#[inline(always)]
fn mul_u32(a: u32, b: u32) -> u64 {
    if SLOW_MUL64 {
        mul_u32_split(a, b)
    } else {
        u64::from(a) * u64::from(b)
    }
}

/// [`mul_u32`] from 16-bit halves.
#[inline(always)]
fn mul_u32_split(a: u32, b: u32) -> u64 {
    let (ah, al, bh, bl) = (a >> 16, a & 0xFFFF, b >> 16, b & 0xFFFF);
    let mid = u64::from(ah * bl) + u64::from(al * bh);
    (u64::from(ah * bh) << 32) + (mid << 16) + u64::from(al * bl)
}

/// The high word of `a · b` for `a, b < 2^31`, from 16-bit halves: with `ah, bh < 2^15`,
/// `ah·bl + al·bh ≤ 2^32 − 3·2^16 + 2`, so that adding `(al·bl) >> 16` (below 2^16) cannot
/// carry out of 32 bits, and the low half of `al·bl` cannot reach the high word.
#[inline(always)]
fn mul_hi_split(a: u32, b: u32) -> u32 {
    let (ah, al, bh, bl) = (a >> 16, a & 0xFFFF, b >> 16, b & 0xFFFF);
    ah * bh + ((ah * bl + al * bh + ((al * bl) >> 16)) >> 16)
}

/// `floor((a · b / 2^(sh − 1) + 1) / 2)`, `a · b / 2^sh` rounded half up, for `a, b < 2^31`
/// and `sh` in `1..64`: the product and shift of every gradient. A shift past the low word
/// needs only the high one; where 64-bit products and shifts are calls, the low word is one
/// 32-bit product more and the shift is done in halves.
#[inline(always)]
fn round_shr(a: u32, b: u32, sh: u32) -> u64 {
    round_shr_with::<SLOW_MUL64>(a, b, sh)
}

/// [`round_shr`] in 32-bit halves (`SPLIT`) or from the 64-bit product.
#[inline(always)]
fn round_shr_with<const SPLIT: bool>(a: u32, b: u32, sh: u32) -> u64 {
    let hi = if SPLIT {
        mul_hi_split(a, b)
    } else {
        ((u64::from(a) * u64::from(b)) >> 32) as u32
    };
    if sh > 32 {
        // floor(p / 2^(sh − 1)) = floor(hi / 2^(sh − 33)): below 2^30, no carry out.
        return u64::from(((hi >> (sh - 33)) + 1) >> 1);
    }
    if SPLIT {
        let (s, lo) = (sh - 1, a.wrapping_mul(b));
        let (h, l) = if s == 0 {
            (hi, lo)
        } else {
            (hi >> s, (lo >> s) | (hi << (32 - s)))
        };
        // h·2^32 + l < 2^62: the increment carries into h at most once.
        let (l, c) = l.overflowing_add(1);
        (u64::from(h + u32::from(c)) << 31) | u64::from(l >> 1)
    } else {
        (((u64::from(a) * u64::from(b)) >> (sh - 1)) + 1) >> 1
    }
}

/// `ceil(n / 2^k)`.
pub(super) fn ceil_shr(n: i64, k: u32) -> i64 {
    -((-n) >> k)
}

/// `ceil(n / d)` and the remainder `ceil·d − n` in `[0, d)`, for `d > 0`.
pub(super) fn ceil_div(n: i64, d: i64) -> (i64, i64) {
    // One division: the remainder from the quotient (with both, two library calls).
    let fl = n.div_euclid(d);
    let r = n - fl * d;
    if r == 0 {
        (fl, 0)
    } else {
        (fl + 1, d - r)
    }
}

impl Edge {
    /// The edge `a → b` (non-horizontal) at the scanline centre `yc`, for subpixels of
    /// `sub = 2^sub_bits`.
    pub(super) fn new(a: (i32, i32), b: (i32, i32), yc: i64, sub_bits: u32) -> Edge {
        let (dx, dy) = (
            i64::from(b.0) - i64::from(a.0),
            i64::from(b.1) - i64::from(a.1),
        );
        // Only for edges beyond the 32-bit set-up's bounds (`new_small` takes the others),
        // which are rare: no shortcut of `small`'s here, which took 300 bytes of flash.
        let t = yc - i64::from(a.1);
        let sub = 1i64 << sub_bits;
        // Translating by whole pixels leaves coverage unchanged: measure from the pixel corner
        // at or left of `a`, so that edges up to 1024 pixels long fit 32-bit arithmetic (one
        // hardware division on the M4, a short library call rather than a 64-bit one on the M0).
        // `sub` is a power of two: a mask floors to the pixel corner.
        let ox = i64::from(a.0) & !(sub - 1);
        let ax = i64::from(a.0) - ox;
        let (sdx, d) = if dy > 0 { (dx, dy) } else { (-dx, -dy) };
        let den = d << sub_bits;
        // num = σ·dx·(yc − ay) + D·(ax − S/2); bound = ceil(num / (S·D)).
        let num = mul64(sdx, t) + mul64(d, ax - sub / 2);
        // Per scanline num grows by σ·dx·S = a·den + b with b in [0, den).
        let inc = mul64(sdx, sub);
        let small = |v: i64| v.unsigned_abs() < 1 << 30;
        let (q, r, a, b) = if small(num) && small(den) && small(inc) {
            let (num, den, inc) = (num as i32, den as i32, inc as i32);
            let fl = num.div_euclid(den);
            let q = fl + i32::from(fl * den != num);
            let a = inc.div_euclid(den);
            (
                i64::from(q),
                i64::from(q * den - num),
                i64::from(a),
                i64::from(inc - a * den),
            )
        } else {
            let (q, r) = ceil_div(num, den);
            let a = inc.div_euclid(den);
            (q, r, a, inc - a * den)
        };
        Edge {
            q: (q + (ox >> sub_bits)).clamp(-(1 << 30), 1 << 30) as i32,
            r: r as i32,
            den: den as i32,
            step_q: a as i32,
            step_r: b as i32,
        }
    }

    /// [`Edge::new`] for corners in [−2^13, 2^13) subpixels (every coordinate), as nearly all
    /// triangles on a small display have: the same edge, from 32-bit arithmetic throughout
    /// (there `|dx|, d < 2^14`, so the only condition left for [`Edge::small`] is `t`'s).
    #[inline(always)]
    pub(super) fn new_small(a: (i32, i32), b: (i32, i32), yc: i32, sub_bits: u32) -> Edge {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (top, sdx, d) = if dy > 0 { (a, dx, dy) } else { (b, -dx, -dy) };
        let t = yc.wrapping_sub(top.1);
        if sub_bits <= 15 && (0..1 << 15).contains(&t) {
            return Edge::small::<true, ARMV6M>(top.0, sdx, d, t, sub_bits);
        }
        Edge::new(a, b, i64::from(yc), sub_bits)
    }

    /// [`Edge::new_small`] of an edge of a triangle that [`setup_near`] sets up, at the
    /// centre `yc` of a row it starts a half at: there `t` lies in `[0, 2^14)`, and no
    /// fallback to [`Edge::new`] is linked. The row's centre lies at or below the edge's
    /// upper end (`row(y)·S + S/2 ≥ y`, and the row is at or below `row` of the end) and
    /// above the triangle's lowest corner (the row is above `row` of it, whose centre lies
    /// less than `S` below it): `t` is below the triangle's height, under 2^14. The mask
    /// changes no such `t`; it keeps [`Edge::small`]'s domain by construction.
    #[inline(always)]
    fn new_near<const SHORTCUT: bool>(
        a: (i32, i32),
        b: (i32, i32),
        yc: i32,
        sub_bits: u32,
    ) -> Edge {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (top, sdx, d) = if dy > 0 { (a, dx, dy) } else { (b, -dx, -dy) };
        let t = yc.wrapping_sub(top.1) & ((1 << 15) - 1);
        Edge::small::<true, SHORTCUT>(top.0, sdx, d, t, sub_bits)
    }

    /// [`Edge::new_near`] into `e`: out of line (one copy for the set-up's calls), and
    /// written where the set-up keeps it (returned, it was copied there: some 12
    /// instructions an edge on the M0). `SHORTCUT`: [`div_steep`]'s.
    #[inline(never)]
    fn near_into<const SHORTCUT: bool>(
        e: &mut Option<Edge>,
        a: (i32, i32),
        b: (i32, i32),
        yc: i32,
        sub_bits: u32,
    ) {
        *e = Some(Edge::new_near::<SHORTCUT>(a, b, yc, sub_bits));
    }

    /// [`Edge::new`], through [`Edge::new_small`] where its bounds hold (as [`setup_in`]
    /// decides for a whole triangle): for an edge set up apart from its triangle.
    pub(super) fn new_any(a: (i32, i32), b: (i32, i32), yc: i64, sub_bits: u32) -> Edge {
        let near = |v: i32| v.unsigned_abs() < 1 << 13;
        match i32::try_from(yc) {
            Ok(y) if sub_bits <= 15 && near(a.0) && near(a.1) && near(b.0) && near(b.1) => {
                Edge::new_small(a, b, y, sub_bits)
            }
            _ => Edge::new(a, b, yc, sub_bits),
        }
    }

    /// [`Edge::new`] from the upper end `(x, y_top)` of an edge `dx` subpixels wide and `d`
    /// high, at `t = yc − y_top`, for `|dx|, d < 2^14`, `t` in `[0, 2^15)`, `sub_bits ≤ 15`, in
    /// 32 bits and one division. With `dx = a·D + b` (b in [0, D)) and `M = a·t + ax − S/2 =
    /// Mh·S + Ml` (Ml in [0, S)), the numerator of `new` is `num = dx·t + D·(ax − S/2) =
    /// den·Mh + R` with `R = D·Ml + b·t` in `[0, D·(S + t))`: for `t < S`, `R < 2·den` and
    /// `ceil(R / den)` is 0, 1 or 2. Every term stays below 2^30. `NEAR`: `|x| ≤ 2^13`, so
    /// that `|q| < 2^15` needs no clamp.
    #[inline(always)]
    fn small<const NEAR: bool, const SHORTCUT: bool>(
        x: i32,
        dx: i32,
        d: i32,
        t: i32,
        sub_bits: u32,
    ) -> Edge {
        let sub = 1i32 << sub_bits;
        let ox = x & !(sub - 1);
        let ax = x.wrapping_sub(ox);
        let den = d << sub_bits;
        let (a, b) = div_steep::<SHORTCUT>(dx, d);
        let m = a * t + ax - sub / 2;
        let rr = d * (m & (sub - 1)) + b * t;
        let (c, r) = if t < sub {
            if rr == 0 {
                (0, 0)
            } else if rr <= den {
                (1, den - rr)
            } else {
                (2, 2 * den - rr)
            }
        } else {
            let fl = rr / den;
            let c = fl + i32::from(fl * den != rr);
            (c, c * den - rr)
        };
        if NEAR {
            // |m| < 2^29 + 2^14 and |ox| < 2^13 + S: the sum is within the clamp's bounds.
            return Edge {
                q: (m >> sub_bits) + c + (ox >> sub_bits),
                r,
                den,
                step_q: a,
                step_r: b << sub_bits,
            };
        }
        // |q| < 2^30 / S and |ox / S| ≤ 2^31 / S: the sum fits i64 and is clamped as in `new`.
        let q = i64::from((m >> sub_bits) + c) + i64::from(ox >> sub_bits);
        Edge {
            q: q.clamp(-(1 << 30), 1 << 30) as i32,
            r,
            den,
            step_q: a,
            step_r: b << sub_bits,
        }
    }

    /// The carry on the branch that restores the remainder (`step_q + 1` added there,
    /// `step_q` on the other path), the paths kept apart by an empty asm statement (no
    /// instruction): without it LLVM merges them into `q + step_q + (r >> 31)`, about two
    /// instructions a step more on the M0, and unrolls the batch's row loops twice, where
    /// the asm statement keeps them rolled (measured, S1: M0 2 576 005 -> 2 566 403, M4F
    /// 1 665 240 -> 1 664 592, RV32 1 860 558 -> 1 829 232 instructions; without the asm
    /// statement, the same code as before).
    #[inline(always)]
    pub(super) fn step(&mut self) {
        self.r -= self.step_r;
        if self.r < 0 {
            self.r += self.den;
            self.q = self.q.wrapping_add(self.step_q.wrapping_add(1));
        } else {
            self.q = self.q.wrapping_add(self.step_q);
            core::hint::black_box(());
        }
    }

    /// [`Edge::step`] with the carry merged (`q + step_q + (r >> 31)`): for the band walker on
    /// RV32, whose loops took more instructions with the carry on the branch.
    #[inline(always)]
    pub(super) fn step_merged(&mut self) {
        self.q = self.q.wrapping_add(self.step_q);
        self.r -= self.step_r;
        if self.r < 0 {
            self.r += self.den;
            self.q = self.q.wrapping_add(1);
        }
    }
}

/// `dx = a·d + b` with `b` in `[0, d)`, for `d > 0` and `|dx|, d < 2^14`. `SHORTCUT`: where
/// a division is a library call (ARMv6-M), an edge steeper than 45° (`|dx| < d`) takes none,
/// and the others take [`div_table`]. (A shift and subtract per quotient bit saved only some
/// 20 instructions per triangle on S1, whose flatter edges have quotients of several bits.)
#[inline(always)]
fn div_steep<const SHORTCUT: bool>(dx: i32, d: i32) -> (i32, i32) {
    if SHORTCUT && (0..d).contains(&dx) {
        (0, dx)
    } else if SHORTCUT && (-d..0).contains(&dx) {
        (-1, dx + d)
    } else if SHORTCUT {
        div_table(dx, d)
    } else {
        let a = dx.div_euclid(d);
        (a, dx - a * d)
    }
}

/// [`div_steep`]'s division without one, for `|dx|, d < 2^14` (`d > 0`): the estimate from
/// the reciprocal table ([`recip_q24`], linked for the vertex stage), corrected by the
/// remainder. On the M0 some 40 instructions inline, where the library's division took about
/// 100 with its call (S1 makes some 370 of them a frame).
///
/// With `d·2^s = m` in `[2^15, 2^16)`, `recip_q24(m) >> 8` is `2^31/m` within a relative
/// `7·10⁻⁵ + 2^-15`, so `|dx|·(y >> 8) / 2^(31 − s)` is `|dx|/d` within a relative `1.1·10⁻⁴`:
/// below `2^14`, within 1.8 of it, and its floor within 2 of the quotient (the tests check
/// every `d`). The product is below `2^14 · (2^16 + 1)`.
#[inline(always)]
fn div_table(dx: i32, d: i32) -> (i32, i32) {
    let (n, du) = (dx.unsigned_abs(), d as u32);
    let s = 16 - bit_length16(du);
    let y = recip_q24(du << s) >> 8;
    let mut q = ((n * y) >> (31 - s)) as i32;
    let mut r = n as i32 - q * d;
    while r < 0 {
        q -= 1;
        r += d;
    }
    while r >= d {
        q += 1;
        r -= d;
    }
    if dx >= 0 {
        (q, r)
    } else if r == 0 {
        (-q, 0)
    } else {
        (-q - 1, d - r)
    }
}

/// `1/A` for a triangle's doubled area `A > 0` as `m · 2^-e` with `m` below 2³¹: the one
/// division of the triangle setup; every gradient is then a multiplication. For a triangle
/// that [`setup_in`] set up in 32 bits, also what every plane of it shares ([`Near`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Recip {
    m: u32,
    e: i32,
    pub(super) near: Option<Near>,
}

/// A triangle with every corner in [−2^13, 2^13) subpixels (and `sub_bits ≤ 15`), in the 32-bit
/// terms its planes are set up from ([`super::plane::Plane::new_wrap32`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Near {
    /// Corners 1 and 2 less corner 0 (coverage order), `dx1, dy1, dx2, dy2`: below 2^14 in
    /// magnitude.
    pub(super) d: [i32; 4],
    /// Their magnitudes ORed: at least each, below 2^14.
    pub(super) o: u32,
    /// The pixel holding corner 0, and its centre less corner 0 (each in `(−S/2, S/2]`).
    pub(super) px: i32,
    pub(super) py: i32,
    pub(super) ex: i32,
    pub(super) ey: i32,
    /// The gradients' shift `e − F − sub_bits`: with `A < 2^29`, `e` is at least 30 and at
    /// most 59, so it lies in `7..60` for `sub_bits ≤ 15`.
    sh: u8,
    /// [`Near::grad_hi`]'s shifts: a numerator is shifted left by `k = max(33 − sh, 0)` so
    /// that the rounding shift, `sh + k`, drops the product's low word; the high word right
    /// by `s = sh + k − 33` (one of the two is 0). Bytes: the terms are copied with the
    /// set-up, whose every word costs on the M0.
    k: u8,
    s: u8,
    /// `sub_bits`.
    pub(super) sb: u8,
}

impl Near {
    /// The terms of a triangle of corner differences `d` whose first corner lies in pixel
    /// `p`, `e` subpixels from its centre, with the reciprocal `recip` of its area (below
    /// 2^29), at `sb ≤ 15` subpixel bits.
    #[inline(always)]
    pub(super) fn new(d: [i32; 4], p: (i32, i32), e: (i32, i32), recip: &Recip, sb: u32) -> Near {
        // See `Near::sh`.
        let sh = (recip.e - (F + sb) as i32) as u32;
        let k = 33u32.saturating_sub(sh);
        Near {
            d,
            o: d.iter().fold(0, |o, v| o | v.unsigned_abs()),
            px: p.0,
            py: p.1,
            ex: e.0,
            ey: e.1,
            sh: sh as u8,
            k: k as u8,
            s: (sh + k - 33) as u8,
            sb: sb as u8,
        }
    }

    /// [`Recip::scaled`]`(n, F + sub_bits)` for this triangle, in 32 bits, if `|n| · 2^k <
    /// 2^31` (every numerator of a triangle of more than a few dozen pixels at 4 subpixel
    /// bits, where `k = 0`, and nearly all of the others'): `round(n·m / 2^sh)` is
    /// `round(n·2^k·m / 2^(sh + k))`, and with `sh + k > 32` the shift needs only the
    /// product's high word, below 2^30 (so is the value: no clamp). `None` for the others.
    #[inline(always)]
    pub(super) fn grad_hi(&self, n: i32, recip: &Recip) -> Option<i32> {
        let (an, k) = (n.unsigned_abs(), u32::from(self.k));
        if an >= 1 << (31 - k) {
            return None;
        }
        let (a, m) = (an << k, recip.m);
        let hi = if SLOW_MUL64 {
            mul_hi_split(a, m)
        } else {
            ((u64::from(a) * u64::from(m)) >> 32) as u32
        };
        // floor(p / 2^(sh + k − 1)) = floor(hi / 2^s), below 2^30: no carry out.
        let v = (((hi >> self.s) + 1) >> 1) as i32;
        Some(if n < 0 { -v } else { v })
    }

    /// A plane's gradient numerators `(da1·dy2 − da2·dy1, da2·dx1 − da1·dx2)` from its value
    /// differences, if both fit i32 (`None` otherwise): exact, in 32-bit products where
    /// 64-bit ones are calls.
    #[inline(always)]
    pub(super) fn numerators(&self, da1: i32, da2: i32) -> Option<(i32, i32)> {
        self.numerators_with::<SLOW_MUL64>(da1, da2)
    }

    /// [`Near::numerators`] in 32-bit products (`SPLIT`) or 64-bit ones.
    #[inline(always)]
    fn numerators_with<const SPLIT: bool>(&self, da1: i32, da2: i32) -> Option<(i32, i32)> {
        let [dx1, dy1, dx2, dy2] = self.d;
        if !SPLIT {
            // Each product below 2^45.
            let n = |a: i32, u: i32, b: i32, v: i32| to_i32(mul_wide(a, u) - mul_wide(b, v));
            return Some((n(da1, dy2, da2, dy1)?, n(da2, dx1, da1, dx2)?));
        }
        // |da| < 2^17 and every |d| ≤ o < 2^14: the magnitudes' OR times `o` is below 2^31
        // and at least each |da·d|; below 2^30, so is each product, and each numerator below
        // 2^31.
        let oa = da1.unsigned_abs() | da2.unsigned_abs();
        if oa < 1 << 17 && oa * self.o < 1 << 30 {
            return Some((da1 * dy2 - da2 * dy1, da2 * dx1 - da1 * dx2));
        }
        Some((
            cross_split(da1, dy2, da2, dy1)?,
            cross_split(da2, dx1, da1, dx2)?,
        ))
    }
}

/// `a·u − b·v` if it fits i32, for `|u|, |v| < 2^14`, in 32-bit products: with `a = ah·2^16 +
/// al` (`al` in `[0, 2^16)`, `|ah| ≤ 2^15`), `ah·u − bh·v` is below 2^30 in magnitude and
/// `al·u − bl·v` below 2^31.
#[inline(always)]
fn cross_split(a: i32, u: i32, b: i32, v: i32) -> Option<i32> {
    let hi = (a >> 16) * u - (b >> 16) * v;
    let lo = (a & 0xFFFF) * u - (b & 0xFFFF) * v;
    to_i32((i64::from(hi) << 16) + i64::from(lo))
}

/// Gradients are bounded: slivers of tiny area have huge ones, and bounded, every product
/// with a distance (below 2¹⁸ subpixels) stays within i64; a sliver covers a pixel or two.
pub(super) const G: i64 = 1 << 44;

/// `floor(2⁶² / a)` for `a` in `(2³¹, 2³²)`, without a 64-bit division (a library call of
/// some hundred instructions on the M0 and the M4 alike): where a 32-bit division is an
/// instruction, one for 16 bits, one Newton step and an exact correction by the remainder;
/// on ARMv6-M, no division at all ([`div_2_62_newton`]).
pub(super) fn div_2_62(a: u32) -> u32 {
    if ARMV6M {
        div_2_62_newton(a)
    } else {
        div_2_62_div(a)
    }
}

/// [`div_2_62`] for `a` in `(2^31, 2^32)` one quotient bit a step, in a few bytes: the
/// remainder of the dividend's top 32 bits is `2^31` (below `a`), and each of the other 31
/// bits, all zero, doubles it (past 32 bits only when it is at least `2^31`, and then
/// above `a`: the wrapping difference is the remainder).
#[inline(always)]
fn div_2_62_bits(a: u32) -> u32 {
    let (mut r, mut q) = (1u32 << 31, 0u32);
    for _ in 0..31 {
        let carry = r >> 31 != 0;
        r = r.wrapping_shl(1);
        q <<= 1;
        if carry || r >= a {
            r = r.wrapping_sub(a);
            q |= 1;
        }
    }
    q
}

/// [`div_2_62`] where a 32-bit division is one instruction.
#[inline(always)]
fn div_2_62_div(a: u32) -> u32 {
    // An under-estimate of 2⁴⁸/a from the top 16 bits rounded up.
    let t = u32::MAX / ((a >> 16) + 1);
    let a64 = u64::from(a);
    let q0 = u64::from(t) << 14;
    // 2⁶² − q0·a ≥ 0 and below 2⁴⁹; times 2⁴⁸/a over 2⁴⁸ is the missing part of q. t < 2¹⁷
    // and r >> 16 < 2³³: its top bit times t is added on its own.
    let r = (1u64 << 62) - (mul_u32(t, a) << 14);
    let r16 = r >> 16;
    let rt = mul_u32(r16 as u32, t)
        + if r16 >> 32 != 0 {
            u64::from(t) << 32
        } else {
            0
        };
    let mut q = q0 + (rt >> 32);
    // q·a < 2⁶³: the remainder fits i64 (q < 2³²).
    let mut rem = (1i64 << 62) - mul_u32(q as u32, a) as i64;
    while rem < 0 {
        q -= 1;
        rem += a64 as i64;
    }
    while rem >= a64 as i64 {
        q += 1;
        rem -= a64 as i64;
    }
    q as u32
}

/// [`div_2_62`] without any division, for ARMv6-M, whose 32-bit division is a library call
/// of some 160 instructions: the reciprocal table's estimate ([`recip_q24`], already linked
/// for the vertex stage), lowered to an under-estimate, then two Newton steps, each an
/// under-estimate again, and the exact correction by the remainder.
///
/// With `m = a >> 16`, `recip_q24(m)` is `2^39/m` within a relative 7·10⁻⁵, and `2^62/a` lies
/// in `(2^46/(m+1), 2^46/m]`: less a relative 2^-12, times 2^7, it is below `2^62/a` for every
/// `a` (the tests check every `m`), short by a relative 3.6·10⁻⁴ at most. A Newton step
/// `q + floor(r·q / 2^62)` with `r = 2^62 − q·a ≥ 0` stays at or below `2^62/a` (it adds
/// `r/a · (1 − r/2^62)`, less its truncations) and leaves it short by `q·ε²` plus those
/// truncations: some 300 after the first step (the product from the remainder's and the
/// estimate's top 16 bits), at most 2 after the second. The factors are clamped to 16 bits,
/// so that no bound is relied on for more than the number of corrections.
#[inline(always)]
fn div_2_62_newton(a: u32) -> u32 {
    let y = recip_q24(a >> 16);
    let q0 = (y - (y >> 12) - 1) << 7;
    // Below 2^62 · 3.6·10⁻⁴ < 2^51: the top 16 bits from bit 35.
    let r0 = (1u64 << 62) - mul_u32(q0, a);
    let h0 = ((r0 >> 35) as u32).min(0xFFFF);
    let q1 = q0 + ((h0 * (q0 >> 16)) >> 11);
    // Short by 2^11 at most: below 2^43, from bit 28.
    let r1 = (1u64 << 62) - mul_u32(q1, a);
    let h1 = ((r1 >> 28) as u32).min(0xFFFF);
    let mut q = q1 + ((h1 * (q1 >> 15)) >> 19);
    let mut rem = (1u64 << 62) - mul_u32(q, a);
    while rem >= u64::from(a) {
        q += 1;
        rem -= u64::from(a);
    }
    q
}

impl Recip {
    pub(super) fn new(area: i64) -> Recip {
        let a = area.unsigned_abs().max(1);
        if let Ok(a) = u32::try_from(a) {
            return Recip::new32(a);
        }
        let inv = (1u64 << 62) / a;
        let s = (64 - inv.leading_zeros()).saturating_sub(31);
        Recip {
            m: (inv >> s) as u32,
            e: 62 - s as i32,
            near: None,
        }
    }

    /// [`Recip::new`] of an area `a` in `1..2^32`.
    #[inline(always)]
    fn new32(a: u32) -> Recip {
        Recip::new32_by::<true>(a)
    }

    /// [`Recip::new32`]; `INLINE`: its division by [`div_2_62`], else on ARMv6-M one quotient
    /// bit a step ([`div_2_62_bits`]): for the compact walks, 256 bytes less on the M0 (the
    /// library's 64-bit division there, 8 bytes fewer, took 90 instructions a triangle more:
    /// a Fixed flat S3 frame 1.1 % slower).
    #[inline(always)]
    fn new32_by<const INLINE: bool>(a: u32) -> Recip {
        // floor(2⁶²/a) to 31 significant bits: with a normalized to [2³¹, 2³²) by z bits,
        // that is floor(2⁶²/(a·2^z)) and the exponent 62 − z; a power of two has one bit
        // more in its quotient, so one shift more.
        // `bit_length`: ARMv6-M has no count of leading zeros (a library call there).
        let z = 32 - bit_length(a);
        let an = a << z;
        let (m, e) = if an == 1 << 31 {
            (1 << 30, 61 - z as i32)
        } else {
            let m = if INLINE {
                div_2_62(an)
            } else {
                if ARMV6M {
                    div_2_62_bits(an)
                } else {
                    // Where a 32-bit division is an instruction, the library's 64-bit one
                    // is faster (a Fixed flat S3 frame 5 % on RV32).
                    ((1u64 << 62) / u64::from(an)) as u32
                }
            };
            (m, 62 - z as i32)
        };
        Recip { m, e, near: None }
    }

    /// `round(n · 2^k / A)`, clamped to ±`G`. Both factors are cut to 31 significant bits:
    /// a relative error below 2⁻²⁹.
    pub(super) fn scaled(&self, n: i64, k: u32) -> i64 {
        if n == 0 {
            return 0;
        }
        let an = n.unsigned_abs();
        // Most numerators have 31 bits or fewer: no count of leading zeros (a library call on
        // the M0) for them.
        let sn = if an < 1 << 31 {
            0
        } else {
            (64 - an.leading_zeros()) - 31
        };
        // Both factors are below 2^31; `e` is at most 62, so a positive shift is below 64.
        let a = sar64(an as i64, sn) as u32;
        let sh = self.e - sn as i32 - k as i32;
        let v = if sh > 0 {
            return round_signed(n < 0, a, self.m, sh as u32);
        } else {
            let prod = mul_u32(a, self.m);
            if sh > -18 && prod < (G >> -sh) as u64 {
                prod << -sh
            } else {
                G as u64
            }
        };
        signed(n < 0, v)
    }

    /// [`Recip::grad`] where the shift drops the product's low word (`sh > 32`, every
    /// triangle of more than a few dozen pixels at 4 subpixel bits), in 32 bits: the value is
    /// below 2^30 (no clamp); `None` for the other triangles (see [`Near::grad_hi`]).
    #[inline(always)]
    pub(super) fn grad32(&self, n: i32, near: &Near) -> Option<i32> {
        if near.sh <= 32 {
            return None;
        }
        let hi = if SLOW_MUL64 {
            mul_hi_split(n.unsigned_abs(), self.m)
        } else {
            ((u64::from(n.unsigned_abs()) * u64::from(self.m)) >> 32) as u32
        };
        let v = (((hi >> (near.sh - 33)) + 1) >> 1) as i32;
        Some(if n < 0 { -v } else { v })
    }

    /// [`Recip::scaled`]`(n, F + sub_bits)` for the triangle `near` of this reciprocal, and
    /// `|n| < 2^31`: no cut, and a shift within `1..64`.
    #[inline(always)]
    pub(super) fn grad(&self, n: i32, near: &Near) -> i64 {
        if n == 0 {
            return 0;
        }
        round_signed(n < 0, n.unsigned_abs(), self.m, u32::from(near.sh))
    }

    /// [`Recip::scaled`]`(n, F + sub_bits)` for the triangle `near` of this reciprocal, and
    /// any `n`, without `scaled` (so the pipelines without the wide set-up do not link it):
    /// `n` cut to 31 significant bits by `sn` as there, then rounded by `sh − sn` if positive
    /// (for `|n| < 2^31`, [`Recip::grad`]); else `scaled` shifts left a product of two
    /// factors of 31 bits (`m ≥ 2^30`), at least 2^60, past `G`: the clamp. Out of line: one
    /// copy for both gradients.
    /// `SHORT`: the rounding in [`round_signed`]'s 32-bit halves on the M0, else in plain
    /// 64-bit operations (for the compact walks' one plane: short calls).
    #[inline(never)]
    pub(super) fn grad_far<const SHORT: bool>(&self, n: i64, near: &Near) -> i64 {
        // One bit a step (16 at most for the numerators below 2^47): no count of leading
        // zeros and no variable 64-bit shift, each a call on the M0 (with [`bit_length`]
        // and the shift, 148 bytes there; 64-bit numerators are rare).
        let (mut a, mut sh) = (n.unsigned_abs(), i32::from(near.sh));
        while a >> 31 != 0 {
            a >>= 1;
            sh -= 1;
        }
        if sh <= 0 {
            signed(n < 0, G as u64)
        } else if SHORT {
            round_signed(n < 0, a as u32, self.m, sh as u32)
        } else {
            // `round_shr`'s definition: the product below 2^62, `sh` in 1..64.
            let p = u64::from(a as u32) * u64::from(self.m);
            signed(n < 0, ((p >> (sh - 1)) + 1) >> 1)
        }
    }
}

/// `±min(round_shr(a, b, sh), G)`: one copy for [`Recip::scaled`] and [`Recip::grad`], which
/// serve rare planes now (triangles past the 32-bit bounds, and numerators of small ones past
/// [`Near::grad_hi`]'s bound).
#[inline(never)]
fn round_signed(neg: bool, a: u32, b: u32, sh: u32) -> i64 {
    signed(neg, round_shr(a, b, sh))
}

/// `±min(v, G)`.
#[inline(always)]
fn signed(neg: bool, v: u64) -> i64 {
    let v = v.min(G as u64) as i64;
    if neg {
        -v
    } else {
        v
    }
}
/// A triangle after the coverage setup, in 32 bits (corners and rows fit: the rows lie
/// between the corners' and the window's): its rows and what plane set-up needs (the corners
/// in coverage order and the reciprocal of the area); its edges apart ([`Edges`]). On
/// ARMv6-M every 64-bit field was a register pair, moved and spilled as two (the i64 form,
/// [`Setup`], is built from it for the generic row loop). The planes, depth included, are the
/// caller's: a set-up returned with its planes was copied whole (some 100 instructions a
/// triangle on the M0), where the caller keeps this one in place, by reference.
pub(super) struct Tri {
    /// Subpixel corners, counter-clockwise on screen (y down).
    pub(super) p: [(i32, i32); 3],
    /// Corners 1 and 2 are the input's 2 and 1 (else the input's order).
    pub(super) swapped: bool,
    pub(super) recip: Recip,
    /// The first row, the first of the lower half (below the middle corner) and one past
    /// the last.
    pub(super) lo: i32,
    pub(super) mid: i32,
    pub(super) hi: i32,
    /// The lower half's new edge (see [`Edges`]) replaces the left edge (else the right).
    pub(super) lower_left: bool,
}

impl Tri {
    /// The input vertex of each corner.
    #[inline(always)]
    pub(super) fn order(&self) -> [usize; 3] {
        if self.swapped {
            [0, 2, 1]
        } else {
            [0, 1, 2]
        }
    }

    /// The input vertices `v` in coverage order.
    #[inline(always)]
    pub(super) fn corners<'v, const N: usize>(
        &self,
        v: [&'v ScreenVertex<N>; 3],
    ) -> [&'v ScreenVertex<N>; 3] {
        if self.swapped {
            [v[0], v[2], v[1]]
        } else {
            v
        }
    }

    /// The lower half's new edge of `edges` on the left and on the right.
    #[inline(always)]
    pub(super) fn lower(&self, edges: &Edges) -> [Option<Edge>; 2] {
        if self.lower_left {
            [edges[2], None]
        } else {
            [None, edges[2]]
        }
    }
}

/// A triangle's edges after its set-up ([`Tri`]): the upper half's left and right edges at its
/// first row, and the lower half's new edge at the first row below the middle corner (at
/// most the one from that corner down; see [`setup_wide`]). Apart from the rest of the
/// set-up, in the caller's place: set up in place there, not moved (by value, the set-up's
/// result was copied whole twice, some 80 instructions a triangle on the M0: the edges are
/// indexed at run time, so they stay in memory).
pub(super) type Edges = [Option<Edge>; 3];

/// A triangle after the coverage setup, for the generic row loop
/// ([`super::span::rows_loop`]): [`Tri`] widened.
pub(super) struct Setup {
    /// Subpixel corners, counter-clockwise on screen (y down).
    pub(super) p: [(i64, i64); 3],
    /// `order[k]`: which input vertex is corner `k`.
    pub(super) order: [usize; 3],
    pub(super) recip: Recip,
    pub(super) row_lo: i64,
    pub(super) width: i32,
    pub(super) halves: [(i64, i64, Option<Edge>, Option<Edge>); 2],
    /// The depth plane, exact modulo 2³² only (its low words, see [`Plane::new_wrap32`]).
    pub(super) zplane: Plane,
}

impl Setup {
    fn widen(t: Tri, edges: &Edges, z: Wrap, width: i32) -> Setup {
        let (lo, mid, hi) = (t.lo.into(), t.mid.into(), t.hi.into());
        let [ll, lr] = t.lower(edges);
        Setup {
            p: t.p.map(|(x, y)| (x.into(), y.into())),
            order: t.order(),
            recip: t.recip,
            row_lo: lo,
            width,
            halves: [(lo, mid, edges[0], edges[1]), (mid, hi, ll, lr)],
            zplane: Plane::from(z),
        }
    }
}

/// The coverage setup of a triangle (any winding), or `None` if it covers no row of the target.
#[inline(always)]
pub(super) fn setup<R: RasterCfg, const N: usize, T: Target>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    target: &T,
    depth: &DepthBuffer,
) -> Option<Setup> {
    let rows = target.rows();
    let band = depth.rows();
    let rows = (
        i64::from(rows.start.max(band.start)),
        i64::from(rows.end.min(band.end)),
    );
    let width = i32::from(target.width().min(depth.width()));
    setup_in(cfg, v, rows, width)
}

/// [`setup`] within the rows `rows.0..rows.1` of a target `width` pixels wide.
#[inline(always)]
pub(super) fn setup_in<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
) -> Option<Setup> {
    let mut edges = [None; 3];
    let t = setup_tri(cfg, v, rows, &mut edges)?;
    let z = Plane::new_wrap32(
        &t.p,
        t.corners(v).map(|v| v.z),
        &t.recip,
        cfg.sub_bits(),
        cfg.wide(),
    );
    Some(Setup::widen(t, &edges, z, width))
}

/// The coverage set-up of a triangle (any winding) within the rows `rows.0..rows.1`, its
/// edges into `edges` (every entry written), or `None` if it covers none of the rows
/// (`edges` is then unspecified): the coverage set-up of a triangle drawn in pieces
/// ([`super::resume`]) spans the whole image.
///
/// In 32-bit arithmetic where every corner lies in [−2^13, 2^13) subpixels (a display up to 512
/// pixels a side at 4 subpixel bits, and nearly every triangle of larger ones), else in 64.
#[inline(always)]
pub(super) fn setup_tri<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    edges: &mut Edges,
) -> Option<Tri> {
    let c = v.map(|v| (v.x, v.y));
    let sb = cfg.sub_bits();
    // Every coordinate in [−2^13, 2^13): offset by 2^13, each is below 2^14, and so is their
    // OR (one test rather than six, some 50 instructions fewer a triangle on the M0).
    let o = c.iter().fold(0, |o, &(x, y)| {
        o | x.wrapping_add(1 << 13) as u32 | y.wrapping_add(1 << 13) as u32
    });
    if sb <= 15 && o < 1 << 14 {
        // The form a const parameter: as an argument, the edges' closure, out of line, took
        // it at run time and linked both forms.
        if super::compact::<R, N>(cfg) {
            setup_near::<true>(c, rows, sb, edges)
        } else {
            setup_near::<false>(c, rows, sb, edges)
        }
    } else if !cfg.wide() {
        None
    } else {
        // Rebuilt field by field: passed on whole, the callee wrote it where the caller's
        // set-up lives, which the caller then copied as a whole (some 120 instructions per
        // triangle on the M0, whichever path had built it).
        let w = setup_wide(c, rows, sb, edges)?;
        Some(Tri {
            p: w.p,
            swapped: w.swapped,
            recip: w.recip,
            lo: w.lo,
            mid: w.mid,
            hi: w.hi,
            lower_left: w.lower_left,
        })
    }
}

/// [`setup_tri`] of the corners `c` (subpixels, in [−2^13, 2^13)), for `sub_bits ≤ 15`, in
/// 32-bit arithmetic: the same set-up as [`setup_wide`]'s. Inlined: out of line, the caller
/// copied the set-up it returned (some 120 instructions on the M0). `COMPACT`: for the
/// compact walks ([`super::compact`]), the edges in a loop and the divisions the library's.
#[inline(always)]
fn setup_near<const COMPACT: bool>(
    c: [(i32, i32); 3],
    rows: (i64, i64),
    sb: u32,
    edges: &mut Edges,
) -> Option<Tri> {
    let mut c = c;
    // |dx|, |dy| < 2^14: each product is below 2^28 and the doubled area below 2^29.
    let [dx1, dy1, dx2, dy2] = [
        c[1].0 - c[0].0,
        c[1].1 - c[0].1,
        c[2].0 - c[0].0,
        c[2].1 - c[0].1,
    ];
    let mut area = dx1 * dy2 - dx2 * dy1;
    let mut d = [dx1, dy1, dx2, dy2];
    if area == 0 {
        return None;
    }
    let swapped = area < 0;
    if swapped {
        c.swap(1, 2);
        area = -area;
        d = [dx2, dy2, dx1, dy1];
    }
    let half = (1i32 << sb) / 2;
    let y_top = c[0].1.min(c[1].1).min(c[2].1);
    let y_bot = c[0].1.max(c[1].1).max(c[2].1);
    let y_mid = c[0].1 + c[1].1 + c[2].1 - y_top - y_bot;
    // `ceil_shr(y − S/2)`: |y − S/2| < 2^13 + 2^14, so rows are within ±2^15 / S.
    let row = |y: i32| -((half - y) >> sb);
    // The window in 32 bits once (clamped: the corners' rows lie well within i32), so that
    // every comparison after is one (on the M0, 64-bit ones took a register pair each).
    let w = |r: i64| r.clamp(i32::MIN.into(), i32::MAX.into()) as i32;
    let (lo, hi) = (row(y_top).max(w(rows.0)), row(y_bot).min(w(rows.1)));
    if lo >= hi {
        return None;
    }
    // Both between the corners' rows: `yc = row·S + S/2` stays within ±(2^15 + 2^14).
    let mid = row(y_mid).clamp(lo, hi);
    // The compact walks' edges divide by the library's division ([`div_steep`] without its
    // shortcuts, 208 bytes less on the M0).
    let edge = |e: &mut Option<Edge>, a, b, row: i32| {
        if COMPACT {
            Edge::near_into::<false>(e, a, b, (row << sb) + half, sb)
        } else {
            Edge::near_into::<ARMV6M>(e, a, b, (row << sb) + half, sb)
        }
    };
    // As in `setup_wide`, edge by edge: in a loop, the corners were indexed at run time,
    // hence kept in memory (M0).
    let mut lower_left = false;
    *edges = [None; 3];
    let mut one = |a: (i32, i32), b: (i32, i32)| {
        if a.1 == b.1 {
            return;
        }
        let side = usize::from(b.1 >= a.1);
        if a.1.min(b.1) == y_top {
            if lo < mid || a.1.max(b.1) == y_bot {
                edge(&mut edges[side], a, b, lo);
            }
        } else if a.1.max(b.1) == y_bot && mid < hi {
            edge(&mut edges[2], a, b, mid);
            lower_left = side == 0;
        }
    };
    if COMPACT {
        // One copy of the edge's set-up (206 bytes on the M0).
        for (a, b) in [(c[0], c[1]), (c[1], c[2]), (c[2], c[0])] {
            one(a, b);
        }
    } else {
        one(c[0], c[1]);
        one(c[1], c[2]);
        one(c[2], c[0]);
    }
    let mut recip = if COMPACT {
        Recip::new32_by::<false>(area as u32)
    } else {
        Recip::new32(area as u32)
    };
    let (px, py) = (c[0].0 >> sb, c[0].1 >> sb);
    recip.near = Some(Near::new(
        d,
        (px, py),
        (half - (c[0].0 - (px << sb)), half - (c[0].1 - (py << sb))),
        &recip,
        sb,
    ));
    Some(Tri {
        p: c,
        swapped,
        recip,
        lo,
        mid,
        hi,
        lower_left,
    })
}

/// [`setup_tri`] of the corners `c` (subpixels), in 64-bit arithmetic: one copy for every
/// configuration and attribute count.
#[inline(never)]
fn setup_wide(c: [(i32, i32); 3], rows: (i64, i64), sb: u32, edges: &mut Edges) -> Option<Tri> {
    let mut p = c.map(|(x, y)| (i64::from(x), i64::from(y)));
    // Rare (guard-band triangles, or more than 15 subpixel bits): plain 64-bit operations,
    // short calls on the M0.
    let mut area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
    if area == 0 {
        return None;
    }
    let swapped = area < 0;
    if swapped {
        p.swap(1, 2);
        area = -area;
    }
    let sub = 1i64 << sb;
    let half = sub / 2;
    // Rows whose centre lies in [ymin, ymax), clipped to the target's band.
    let ymin = p.iter().map(|q| q.1).min().unwrap_or(0);
    let ymax = p.iter().map(|q| q.1).max().unwrap_or(0);
    let row_lo = ceil_shr(ymin - half, sb).max(rows.0);
    let row_hi = ceil_shr(ymax - half, sb).min(rows.1);
    if row_lo >= row_hi {
        return None;
    }

    // Split at the middle vertex: above it and below it each side is one edge, so a row
    // costs two edge steps. (For a convex triangle, the edge spanning a row is the one that
    // bounds it: the other edge of that side lies outside there.)
    let (y_top, y_bot) = (ymin, ymax);
    let y_mid = p[0].1 + p[1].1 + p[2].1 - y_top - y_bot;
    let row_mid = ceil_shr(y_mid - half, sb).clamp(row_lo, row_hi);
    // One pass over the edges: each non-horizontal one bounds the upper half (it starts at
    // the top) or the lower one, on the left (it runs upwards: the corners are clockwise on
    // screen) or the right. An edge spanning the whole height serves both halves: it is set
    // up once (below the middle vertex, `None` means "keep stepping the upper half's edge").
    // Edges of an empty half are not set up, except that one. (No edge but that from the
    // middle vertex down starts below the top: one lower edge at most.)
    let mut lower_left = false;
    *edges = [None; 3];
    let edge = |a: (i32, i32), b: (i32, i32), row: i64| Edge::new(a, b, row * sub + half, sb);
    for i in 0..3 {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        if a.1 == b.1 {
            continue;
        }
        let side = usize::from(b.1 >= a.1);
        let (lo, hi) = (a.1.min(b.1), a.1.max(b.1));
        let ends = ((a.0 as i32, a.1 as i32), (b.0 as i32, b.1 as i32));
        if lo == y_top {
            if row_lo < row_mid || hi == y_bot {
                edges[side] = Some(edge(ends.0, ends.1, row_lo));
            }
        } else if hi == y_bot && row_mid < row_hi {
            edges[2] = Some(edge(ends.0, ends.1, row_mid));
            lower_left = side == 0;
        }
    }
    // The corners as the set-up's input (32-bit values), the rows between theirs.
    Some(Tri {
        p: p.map(|(x, y)| (x as i32, y as i32)),
        swapped,
        recip: Recip::new(area),
        lo: row_lo as i32,
        mid: row_mid as i32,
        hi: row_hi as i32,
        lower_left,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::math::test_rng::Rng;

    /// The M0 forms of the shift and the product, which the host does not otherwise run.
    #[test]
    fn split_forms_are_exact() {
        let mut rng = Rng(0x51_7cc1_b727_220a);
        for i in 0..100_000u32 {
            let v = rng.range(i64::MIN / 2, i64::MAX / 2) >> (i % 63);
            let s = i % 64;
            assert_eq!(sar64_split(v, s), v >> s, "{v} >> {s}");
            let (a, b) = (
                rng.range(0, 1 << 32) as u32,
                rng.range(0, 1 << 32) as u32 >> (i % 32),
            );
            assert_eq!(mul_u32_split(a, b), u64::from(a) * u64::from(b), "{a} {b}");
        }
        assert_eq!(
            mul_u32_split(u32::MAX, u32::MAX),
            u64::from(u32::MAX).pow(2)
        );
        assert_eq!(sar64_split(i64::MIN, 63), -1);
    }

    /// `scaled` against its definition in 128 bits: both factors cut to 31 significant bits,
    /// the product rounded to nearest at 2^(e − k), clamped to ±G.
    #[test]
    fn scaled_equals_its_definition() {
        let mut rng = Rng(0x2f2d_1c0b_9a8e_7d6c);
        for i in 0..100_000u32 {
            let area = rng.range(1, 1i64 << (1 + i % 40));
            let n = rng.range(-(1i64 << 50), 1i64 << 50) >> (i % 50);
            let k = 8 + i % 10;
            let r = Recip::new(area);
            let an = i128::from(n.unsigned_abs());
            let bits = 128 - an.leading_zeros() as i32;
            let sn = (bits - 31).max(0);
            let prod = (an >> sn) * i128::from(r.m);
            let sh = r.e - sn - k as i32;
            let g = i128::from(G);
            let v = if n == 0 {
                0
            } else if sh > 0 {
                ((prod + (1 << (sh - 1))) >> sh).min(g)
            } else if sh > -18 && prod < g >> -sh {
                prod << -sh
            } else {
                g
            };
            let want = if n < 0 { -v } else { v };
            assert_eq!(i128::from(r.scaled(n, k)), want, "{n} {area} {k}");
        }
    }

    /// `grad_far` is `scaled` at `F + sub_bits` over the numerators of the 32-bit set-up's
    /// triangles (areas below 2^29, every subpixel precision): within i32, past it up to 2^47
    /// and beyond, both where it rounds and where `scaled` clamps its left shift.
    #[test]
    fn grad_far_is_scaled() {
        let mut rng = Rng(0x1f83_d9ab_fb41_bd6b);
        let (mut rounded, mut clamped) = (0u32, 0u32);
        for i in 0..200_000u32 {
            let area = (rng.range(1, 1 << 29) >> (i % 29)).max(1);
            let sb = [4, 1, 2, 3, 6, 8, 15][i as usize % 7];
            let r = Recip::new(area);
            if r.e < (F + sb) as i32 + 7 {
                continue;
            }
            let t = Near::new([1, 0, 0, 1], (0, 0), (0, 0), &r, sb);
            let mag = match i % 5 {
                0 => 1i64 << rng.range(31, 48),
                1 => (1 << 31) + rng.range(0, 1 << 20),
                // Within i32 (`grad`'s and `grad_hi`'s), and the extremes of i64.
                2 => rng.range(0, 1 << 31) >> (i % 31),
                3 if i % 7 == 0 => [i64::MAX, 1 << 62, 0][i as usize % 3],
                _ => (rng.range(1 << 31, 1 << 47) >> (i % 16)).max(1 << 31),
            };
            let n = if i & 1 == 0 { mag } else { -mag };
            let (got, want) = (r.grad_far::<true>(n, &t), r.scaled(n, F + sb));
            assert_eq!(r.grad_far::<false>(n, &t), got, "{n} area {area} sub {sb}");
            assert_eq!(got, want, "{n} {area} {sb}");
            if want.unsigned_abs() == G as u64 {
                clamped += 1;
            } else {
                rounded += 1;
            }
        }
        assert!(rounded > 50_000 && clamped > 1_000, "{rounded} {clamped}");
    }

    /// `scaled` where it shifts the product left (`e − sn − k ≤ 0`: small areas at the `k` of
    /// quadratic Phong's barycentrics, `LQ + sub_bits` up to 40, or numerators near i64's
    /// limits), which `scaled_equals_its_definition` does not reach: against the quotient
    /// `n · 2^k / A` in f64, within half a unit plus the two cuts' relative error (the
    /// numerator's to 31 significant bits, below 2⁻³⁰, and the reciprocal's floor, below
    /// `1/m`), or `G` where that reaches it, with the sign of `n`. (Past `A = 2^32` the
    /// reciprocal `floor(2^62/A)` has fewer than 31 bits: `Recip::scaled`'s "2⁻²⁹" holds
    /// below that.)
    #[test]
    fn scaled_is_the_quotient_where_it_shifts_left() {
        let mut rng = Rng(0x6c8e_9cf5_7043_2a1b);
        let (mut left, mut clamped) = (0u32, 0u32);
        for i in 0..100_000u32 {
            let area = match i % 3 {
                // Small areas (`e` from 30 to 42, at or below the larger `k`), any up to 2^62,
                // powers of two (whose reciprocal is exact).
                0 => rng.range(1, 1 << 12),
                1 => rng.range(1, 1 << 62) >> (i % 31),
                _ => 1i64 << rng.range(0, 40),
            }
            .max(1);
            let n = match i % 5 {
                0 => [1, -1, i64::MAX, -i64::MAX, 1 << 31, -(1 << 31)][rng.range(0, 6) as usize],
                // Coordinate differences: left-shifted but not clamped for the larger `k`.
                1 | 2 => rng.range(-(1 << 17), 1 << 17) >> (i % 17),
                _ => (2 * rng.range(-(1 << 61), 1 << 61) + 1) >> (i % 62),
            };
            let k = 24 + i % 17;
            let r = Recip::new(area);
            let an = n.unsigned_abs();
            let sn = (64 - an.leading_zeros()).saturating_sub(31) as i32;
            let shl = n != 0 && r.e - sn - k as i32 <= 0;
            let x = an as f64 * (1u64 << k) as f64 / area as f64;
            let tol = 0.5 + x * (1.0 / (1u64 << 30) as f64 + 1.0 / f64::from(r.m)) * 1.000_001;
            let got = r.scaled(n, k);
            // The sign of `n` (0 where the quotient rounds to it).
            assert!(
                got == 0 || got.signum() == n.signum(),
                "{n} {area} {k}: {got}"
            );
            let (v, g) = (got.unsigned_abs() as f64, G as f64);
            assert!(v <= g, "{n} {area} {k}: {v}");
            if v < g {
                let d = if v > x { v - x } else { x - v };
                assert!(d <= tol, "{n} {area} {k}: {v} for {x}");
                left += u32::from(shl && x > 1.0);
            } else {
                assert!(x >= g - tol, "{n} {area} {k}: G for {x}");
                clamped += u32::from(shl);
            }
        }
        // The left shift is taken, below the clamp and at it (measured: 3 018 and 14 145).
        assert!(left > 2_000 && clamped > 10_000, "{left} {clamped}");
    }

    /// Edges against the definition in 128-bit arithmetic, from either end, in and beyond the
    /// 32-bit path's bounds: `q` the first pixel whose centre is at or right of the edge, `r`
    /// its distance from it in units of `1/(S·D)`, and the same after each of a few rows.
    #[test]
    fn edges_equal_the_definition() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for i in 0..200_000u32 {
            let sub_bits = [4, 4, 1, 2, 6, 8, 15][i as usize % 7];
            let sub = 1i128 << sub_bits;
            let reach = [1i64 << 8, 1 << 13, 1 << 14, 1 << 15, 1 << 17][i as usize / 7 % 5];
            let c = |rng: &mut Rng| rng.range(-reach, reach + 1) as i32;
            let (a, b) = ((c(&mut rng), c(&mut rng)), (c(&mut rng), c(&mut rng)));
            if a.1 == b.1 {
                continue;
            }
            let (ylo, yhi) = (a.1.min(b.1) as i64, a.1.max(b.1) as i64);
            // Rows from the upper end on, mostly the first one, sometimes far below it.
            let first = ceil_shr(ylo - (1 << sub_bits) / 2, sub_bits);
            let last = ceil_shr(yhi - (1 << sub_bits) / 2, sub_bits);
            let row = if i % 4 == 0 && last > first {
                rng.range(first, last)
            } else {
                first
            };
            let yc = (row << sub_bits) + (1 << sub_bits) / 2;
            let mut e = Edge::new(a, b, yc, sub_bits);
            let (dx, dy) = (
                i128::from(b.0) - i128::from(a.0),
                i128::from(b.1) - i128::from(a.1),
            );
            let (sdx, d) = if dy > 0 { (dx, dy) } else { (-dx, -dy) };
            let den = sub * d;
            // The edge keeps `S·D` in 32 bits; the guard band keeps real ones far inside.
            if den >= 1 << 31 {
                continue;
            }
            for k in 0..3i128 {
                let y = i128::from(yc) + k * sub;
                let num = sdx * (y - i128::from(a.1)) + d * (i128::from(a.0) - sub / 2);
                let q = num.div_euclid(den) + i128::from(num.rem_euclid(den) != 0);
                let want = (q.clamp(-(1 << 30), 1 << 30) as i32, (q * den - num) as i32);
                assert_eq!(
                    (e.q, e.r),
                    want,
                    "{a:?} {b:?} yc {yc} sub {sub_bits} row +{k}"
                );
                e.step();
            }
        }
    }

    /// [`Edge::new_any`] is [`Edge::new`] for corners on both sides of its ±2^13 bound, at
    /// scanlines near the upper end and far below it, within and past 32 bits.
    #[test]
    fn any_edges_equal_edges() {
        let mut rng = Rng(0x6a09_e667_f3bc_c908);
        for i in 0..200_000u32 {
            let sub_bits = [4, 4, 1, 2, 6, 8, 15, 16][i as usize % 8];
            let reach = [1i64 << 13, (1 << 13) + 2, 1 << 15][i as usize / 8 % 3];
            let c = |rng: &mut Rng| rng.range(-reach + 1, reach) as i32;
            let (a, b) = ((c(&mut rng), c(&mut rng)), (c(&mut rng), c(&mut rng)));
            if a.1 == b.1 {
                continue;
            }
            let ylo = i64::from(a.1.min(b.1));
            let first = ceil_shr(ylo - (1 << sub_bits) / 2, sub_bits);
            let row = first + [0, 0, 1, rng.range(0, 3000), 1 << 20][i as usize / 24 % 5];
            let yc = (row << sub_bits) + (1 << sub_bits) / 2;
            let (e, f) = (
                Edge::new(a, b, yc, sub_bits),
                Edge::new_any(a, b, yc, sub_bits),
            );
            assert_eq!(
                (e.q, e.r, e.den, e.step_q, e.step_r),
                (f.q, f.r, f.den, f.step_q, f.step_r),
                "{a:?} {b:?} yc {yc} sub {sub_bits}"
            );
        }
    }

    /// [`Edge::new_small`] is [`Edge::new`] for corners within ±2^13, at scanlines from the
    /// upper end down, near it and far (where it falls back), for every subpixel precision.
    #[test]
    fn near_edges_equal_edges() {
        let mut rng = Rng(0x3c6e_f372_fe94_f82b);
        for i in 0..300_000u32 {
            let sub_bits = [4, 4, 1, 2, 6, 8, 15][i as usize % 7];
            let c = |rng: &mut Rng| rng.range(-(1 << 13) + 1, 1 << 13) as i32;
            let (a, b) = ((c(&mut rng), c(&mut rng)), (c(&mut rng), c(&mut rng)));
            if a.1 == b.1 {
                continue;
            }
            let ylo = i64::from(a.1.min(b.1));
            let first = ceil_shr(ylo - (1 << sub_bits) / 2, sub_bits).max(0);
            let row = first + if i % 4 == 0 { rng.range(0, 3000) } else { 0 };
            let yc = (row << sub_bits) + (1 << sub_bits) / 2;
            if yc >= 1 << 31 {
                continue;
            }
            let (mut e, mut f) = (
                Edge::new(a, b, yc, sub_bits),
                Edge::new_small(a, b, yc as i32, sub_bits),
            );
            for k in 0..3 {
                assert_eq!(
                    (e.q, e.r, e.den, e.step_q, e.step_r),
                    (f.q, f.r, f.den, f.step_q, f.step_r),
                    "{a:?} {b:?} yc {yc} sub {sub_bits} row +{k}"
                );
                e.step();
                f.step();
            }
        }
    }

    /// The ARMv6-M form of the edge's step split, which the host does not otherwise run.
    #[test]
    fn steep_split_is_the_division() {
        let mut rng = Rng(0x1f83_d9ab_fb41_bd6b);
        for i in 0..200_000u32 {
            let d = rng.range(1, 1 << (1 + i % 14)) as i32;
            let dx = rng.range(-(1 << 14) + 1, 1 << 14) as i32 >> (i % 12);
            assert_eq!(
                div_steep::<true>(dx, d),
                div_steep::<false>(dx, d),
                "{dx} / {d}"
            );
        }
        let m = (1 << 14) - 1;
        for (dx, d) in [
            (0, 1),
            (-1, 1),
            (5, 6),
            (-6, 6),
            (-7, 6),
            (6, 6),
            (m, 1),
            (-m, 1),
            (m, m),
            (-m, m),
            (m - 1, m),
            (m, 2),
            (-m, 2),
            (-m, 3),
            (1 << 13, 1),
            (-(1 << 13), 1 << 12),
        ] {
            assert_eq!(
                div_steep::<true>(dx, d),
                (dx.div_euclid(d), dx.rem_euclid(d))
            );
        }
    }

    /// The table's division is the division for every divisor, at the ends of the range of
    /// numerators, at and around the divisor's multiples, and at random.
    #[test]
    fn table_division_is_the_division() {
        let mut rng = Rng(0x5be0_cd19_137e_2179);
        let m = (1 << 14) - 1;
        for d in 1..1 << 14 {
            let check = |dx: i32| {
                // The estimate is within 2 of the quotient (the corrections' bound).
                let (n, s) = (dx.unsigned_abs(), 16 - bit_length(d as u32));
                let est = i64::from((n * (recip_q24((d as u32) << s) >> 8)) >> (31 - s));
                assert!((est - i64::from(n) / i64::from(d)).abs() <= 2, "{dx} / {d}");
                assert_eq!(
                    div_table(dx, d),
                    (dx.div_euclid(d), dx.rem_euclid(d)),
                    "{dx} / {d}"
                );
            };
            for dx in [0, 1, -1, m, -m, m - 1, -m + 1, d, -d] {
                check(dx);
            }
            for k in [1, 2, 3, m / d, m / d - 1] {
                for e in [-1, 0, 1] {
                    let dx = (k * d + e).clamp(-m, m);
                    check(dx);
                    check(-dx);
                }
            }
            for _ in 0..48 {
                check(rng.range(-i64::from(m), i64::from(m) + 1) as i32);
            }
        }
    }

    /// The forms of `floor(2^62 / a)` against the division, at both ends of every 16-bit
    /// prefix `m` of `a` (the table's estimate is lowest against the definition at the top
    /// end) and at random within each.
    #[test]
    fn quotient_forms_equal_the_division() {
        let mut rng = Rng(0x243f_6a88_85a3_08d3);
        for m in 1u32 << 15..1 << 16 {
            let lo = (m << 16).max((1 << 31) + 1);
            for a in [
                lo,
                lo + 1,
                m << 16 | 0xFFFF,
                m << 16 | 0xFFFE,
                m << 16 | 0x8000,
            ]
            .into_iter()
            .chain((0..4).map(|_| m << 16 | rng.range(0, 1 << 16) as u32))
            {
                let want = ((1u64 << 62) / u64::from(a)) as u32;
                assert_eq!(div_2_62_newton(a), want, "{a}");
                assert_eq!(div_2_62_div(a), want, "{a}");
                assert_eq!(div_2_62_bits(a), want, "{a}");
            }
            // The estimate is an under-estimate for every `a` with this prefix.
            let y = recip_q24(m);
            let q0 = u64::from((y - (y >> 12) - 1) << 7);
            assert!(q0 * (u64::from(m + 1) << 16) <= 1 << 62, "m {m}");
        }
    }

    /// The reciprocal without a 64-bit division is the one with it, bit for bit.
    #[test]
    fn reciprocal_equals_the_division() {
        let reference = |area: i64| {
            let inv = (1u64 << 62) / area.unsigned_abs().max(1);
            let s = (64 - inv.leading_zeros()).saturating_sub(31);
            ((inv >> s) as i64, 62 - s as i32)
        };
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut areas: [i64; 64] = core::array::from_fn(|i| 1i64 << (i % 40));
        areas[40..]
            .iter_mut()
            .enumerate()
            .for_each(|(i, a)| *a = (1i64 << (i + 8)) - 1);
        let randoms = (0..20000).map(|_| {
            let bits = rng.range(1, 33) as u32;
            rng.range(1, 1i64 << bits)
        });
        for a in areas
            .into_iter()
            .chain(randoms)
            .chain([0, 1, 2, 3, u32::MAX as i64, -7])
        {
            let r = Recip::new(a);
            assert_eq!((i64::from(r.m), r.e), reference(a), "area {a}");
        }
    }

    /// The products and shifts of the gradients in 32-bit halves (the M0's form) and from the
    /// 64-bit product, against the definition in 128 bits, over the whole domain: factors
    /// below 2^31 (random, at every bit length, and the extremes), every shift in `1..64`.
    #[test]
    fn rounded_shift_equals_its_definition() {
        let check = |a: u32, b: u32, sh: u32| {
            let want = ((u128::from(a) * u128::from(b) + (1 << (sh - 1))) >> sh) as u64;
            assert_eq!(round_shr_with::<true>(a, b, sh), want, "{a} {b} >> {sh}");
            assert_eq!(round_shr_with::<false>(a, b, sh), want, "{a} {b} >> {sh}");
            let hi = ((u64::from(a) * u64::from(b)) >> 32) as u32;
            assert_eq!(mul_hi_split(a, b), hi, "{a} {b}");
        };
        let edge = [
            0u32,
            1,
            2,
            0xFFFF,
            0x1_0000,
            0x1_0001,
            0x7FFF_0000,
            (1 << 30) - 1,
            1 << 30,
            i32::MAX as u32,
        ];
        for a in edge {
            for b in edge {
                for sh in 1..64 {
                    check(a, b, sh);
                }
            }
        }
        let mut rng = Rng(0x8c3a_51e2_07d9_b46f);
        for i in 0..300_000u32 {
            let a = rng.range(0, 1 << 31) as u32 >> (i % 31);
            let b = rng.range(0, 1 << 31) as u32 >> (i / 31 % 31);
            check(a, b, 1 + i % 63);
            check(a, b, [1, 2, 31, 32, 33, 34, 63][i as usize % 7]);
        }
    }

    /// Subpixel bits, and whether the wide set-up is there ([`RasterCfg::wide`]).
    #[derive(Clone, Copy)]
    struct Cfg(u32, bool);

    impl RasterCfg for Cfg {
        fn sub_bits(&self) -> u32 {
            self.0
        }
        fn depth_test(&self) -> bool {
            true
        }
        fn perspective(&self) -> Option<u32> {
            None
        }
        fn wide(&self) -> bool {
            self.1
        }
    }

    /// Without the wide set-up, every triangle set up is near (the one case that
    /// `Plane::new_wrap32` leaves out with `wide` false), corners beyond the 32-bit domain
    /// draw nothing, and the planes (depth's range and values past i32 apart among them)
    /// are the general plane's low words.
    #[test]
    fn narrow_setups_are_near() {
        let mut rng = Rng(0x3c6e_f372_fe94_f82b);
        let (mut near, mut refused) = (0u32, 0u32);
        for i in 0..100_000u32 {
            let sb = 1 + i % 15;
            let reach = [1i64 << 13, 1 << 14, 1 << 18][i as usize % 3];
            let c = [0; 3].map(|_| {
                (
                    rng.range(-reach, reach) as i32,
                    rng.range(-reach, reach) as i32,
                )
            });
            let sv = c.map(|(x, y)| ScreenVertex::<0> {
                x,
                y,
                ..Default::default()
            });
            let mut ed = [None; 3];
            let Some(t) = setup_tri(&Cfg(sb, false), [&sv[0], &sv[1], &sv[2]], (0, 240), &mut ed)
            else {
                let inside = c.iter().all(|&(x, y)| {
                    (-(1 << 13)..1 << 13).contains(&x) && (-(1 << 13)..1 << 13).contains(&y)
                });
                refused += u32::from(!inside);
                continue;
            };
            assert!(t.recip.near.is_some(), "{c:?} sub {sb}");
            near += 1;
            let arange = [1i64 << 22, 1 << 31][i as usize / 3 % 2];
            let v = [0; 3].map(|_| rng.range(-arange, arange) as i32);
            let p64 = t.p.map(|(x, y)| (i64::from(x), i64::from(y)));
            let full = Plane::new(p64, v.map(i64::from), &t.recip, sb).wrap();
            for w in [
                Plane::new_wrap32(&t.p, v, &t.recip, sb, false),
                Plane::new_wrap32_inline(&t.p, v, &t.recip, sb, false),
                Plane::new_wrap32_alone(&t.p, v, &t.recip, sb, false),
            ] {
                assert_eq!((w.c, w.gx, w.gy), (full.c, full.gx, full.gy), "{c:?} {v:?}");
            }
        }
        assert!(near > 20_000 && refused > 20_000, "{near} {refused}");
    }

    type EdgeKey = Option<(i32, i32, i32, i32, i32)>;

    fn key(e: &Option<Edge>) -> EdgeKey {
        e.map(|e| (e.q, e.r, e.den, e.step_q, e.step_r))
    }

    /// Everything of a set-up but its reciprocal's shared terms ([`Near`]).
    #[allow(clippy::type_complexity)]
    fn setup_key(
        (s, edges): (&Tri, &Edges),
    ) -> (
        [(i32, i32); 3],
        [usize; 3],
        (u32, i32),
        [i32; 3],
        [EdgeKey; 4],
    ) {
        let [ll, lr] = s.lower(edges);
        (
            s.p,
            s.order(),
            (s.recip.m, s.recip.e),
            [s.lo, s.mid, s.hi],
            [edges[0], edges[1], ll, lr].map(|e| key(&e)),
        )
    }

    /// Random triangles within ±2^13 (the 32-bit set-up's domain): spread over the whole
    /// domain or within a few pixels, corners at its limits, slivers, degenerate ones (no
    /// area), flat tops and bottoms.
    fn near_triangle(rng: &mut Rng, i: u32) -> [(i32, i32); 3] {
        const M: i64 = (1 << 13) - 1;
        let reach = [M, 64, 1 << 10, 8][i as usize % 4];
        let (cx, cy) = (rng.range(-M, M + 1), rng.range(-M, M + 1));
        let c = |rng: &mut Rng, o: i64| (o + rng.range(-reach, reach + 1)).clamp(-M, M) as i32;
        let mut t = [0; 3].map(|_| (c(rng, cx), c(rng, cy)));
        match i / 4 % 8 {
            // Corners at the limits.
            0 => {
                t[0] = (
                    [-M, M][rng.range(0, 2) as usize] as i32,
                    [-M, M][rng.range(0, 2) as usize] as i32,
                )
            }
            1 => {
                t = [0; 3].map(|_| {
                    // -2^13 too: the domain's lower end.
                    let v = [-M - 1, -M, M, 0, -M + 1];
                    (
                        v[rng.range(0, 5) as usize] as i32,
                        v[rng.range(0, 5) as usize] as i32,
                    )
                })
            }
            // A sliver: the third corner near the line through the first two.
            2 => {
                let k = rng.range(1, 5) as i32;
                t[2] = (
                    (t[0].0 + (t[1].0 - t[0].0) / k + rng.range(-1, 2) as i32)
                        .clamp(-M as i32, M as i32),
                    (t[0].1 + (t[1].1 - t[0].1) / k).clamp(-M as i32, M as i32),
                );
            }
            // Degenerate: on one line.
            3 => t[2] = t[0],
            4 => t[1].1 = t[0].1,
            5 => t[2].1 = t[1].1,
            _ => {}
        }
        t
    }

    /// The 32-bit set-up is the 64-bit one over its whole domain: the same corners, order,
    /// reciprocal, rows, edges and depth plane, for every subpixel precision and row window
    /// (whole image, band cuts, windows the triangle misses), and the same attribute planes
    /// from its shared terms as from the general ones (values of every range: the 32-bit
    /// gradients where their bound holds, the general path beyond).
    #[test]
    fn near_setup_equals_wide() {
        let mut rng = Rng(0x7b3f_0e19_c4a2_5d86);
        let (mut near_planes, mut checked) = (0, 0);
        for i in 0..300_000u32 {
            let sb = 1 + i % 15;
            let c = near_triangle(&mut rng, i);
            let z = [0; 3].map(|_| rng.range(0, 1 << 22) as i32);
            let rows = match i % 5 {
                0 => (0, 240),
                1 => (-(1 << 20), 1 << 20),
                2 => {
                    let r = rng.range(-600, 600);
                    (r, r + rng.range(1, 9))
                }
                3 => (i64::MIN / 2, i64::MAX / 2),
                _ => (0, 1 << 13),
            };
            // Every entry is written: stale ones before.
            let stale = Some(Edge {
                q: 7,
                ..Default::default()
            });
            let (mut ea, mut eb, mut er) = ([stale; 3], [stale; 3], [stale; 3]);
            let (a, b) = (
                setup_near::<false>(c, rows, sb, &mut ea),
                setup_wide(c, rows, sb, &mut eb),
            );
            // The rolled form (compact walks): the same set-up.
            let r = setup_near::<true>(c, rows, sb, &mut er);
            assert_eq!(
                r.as_ref().map(|r| setup_key((r, &er))),
                a.as_ref().map(|a| setup_key((a, &ea)))
            );
            let (a, b) = match (a, b) {
                (Some(a), Some(b)) => ((a, &ea), (b, &eb)),
                (None, None) => continue,
                _ => panic!("{c:?} sub {sb} rows {rows:?}: one set-up draws, the other not"),
            };
            assert_eq!(
                setup_key((&a.0, a.1)),
                setup_key((&b.0, b.1)),
                "{c:?} {z:?} sub {sb} rows {rows:?}"
            );
            let ((a, ea), (b, _)) = (a, b);
            // The dispatch takes the 32-bit set-up here.
            let sv = [0, 1, 2].map(|k| ScreenVertex::<0> {
                x: c[k].0,
                y: c[k].1,
                z: z[k],
                ..Default::default()
            });
            let sv = [&sv[0], &sv[1], &sv[2]];
            let mut ed = [stale; 3];
            let d = setup_tri(&Cfg(sb, true), sv, rows, &mut ed).unwrap();
            assert_eq!(setup_key((&d, &ed)), setup_key((&a, ea)));
            assert_eq!(d.recip.near, a.recip.near);
            // The generic row loop's form: the same, widened.
            let g = setup_in(&Cfg(sb, true), sv, rows, 240).unwrap();
            let wide = |v: i32| i64::from(v);
            assert_eq!(g.p, a.p.map(|(x, y)| (wide(x), wide(y))));
            assert_eq!((g.order, g.row_lo, g.width), (a.order(), wide(a.lo), 240));
            let [ll, lr] = a.lower(ea);
            assert_eq!(
                g.halves.map(|(f, t, l, r)| (f, t, key(&l), key(&r))),
                [
                    (wide(a.lo), wide(a.mid), key(&ea[0]), key(&ea[1])),
                    (wide(a.mid), wide(a.hi), key(&ll), key(&lr)),
                ]
            );
            // Its depth plane: the general plane's low words, in coverage order.
            let zs = a.order().map(|k| i64::from(z[k]));
            let p64 = a.p.map(|(x, y)| (i64::from(x), i64::from(y)));
            let (gz, want) = (g.zplane.wrap(), Plane::new(p64, zs, &b.recip, sb).wrap());
            assert_eq!((gz.c, gz.gx, gz.gy), (want.c, want.gx, want.gy));
            let t = a.recip.near.expect("a near set-up keeps its terms");
            let arange = [1i64 << 8, 1 << 16, 1 << 17, 1 << 22, 1 << 31][i as usize / 3 % 5];
            for j in 0..4 {
                let v = if j < 3 {
                    [0; 3].map(|_| rng.range(-arange, arange))
                } else {
                    // The extremes of i32.
                    let e = [i32::MIN, i32::MAX, 0, -1, 1 << 30];
                    [0; 3].map(|_| i64::from(e[rng.range(0, 5) as usize]))
                };
                let (pa, pb) = (
                    Plane::new_wrap32(&a.p, v.map(|v| v as i32), &a.recip, sb, false),
                    Plane::new_wrap32(&b.p, v.map(|v| v as i32), &b.recip, sb, true),
                );
                let p64 = a.p.map(|(x, y)| (i64::from(x), i64::from(y)));
                let full = Plane::new(p64, v, &b.recip, sb).wrap();
                assert_eq!(
                    (pa.c, pa.gx, pa.gy),
                    (pb.c, pb.gx, pb.gy),
                    "{c:?} {v:?} sub {sb}"
                );
                assert_eq!((pa.c, pa.gx, pa.gy), (full.c, full.gx, full.gy));
                // The forms of 32-bit values, with differences past i32 among them.
                let v32 = v.map(|v| v as i32);
                let full = Plane::new(p64, v32.map(i64::from), &b.recip, sb).wrap();
                for w in [
                    Plane::new_wrap32(&a.p, v32, &a.recip, sb, false),
                    Plane::new_wrap32_inline(&a.p, v32, &a.recip, sb, false),
                    Plane::new_wrap32_alone(&a.p, v32, &a.recip, sb, false),
                ] {
                    assert_eq!((w.c, w.gx, w.gy), (full.c, full.gx, full.gy), "{v32:?}");
                }
                let da = [v[1] - v[0], v[2] - v[0]].map(|d| i32::try_from(d).ok());
                let n = da[0].zip(da[1]).and_then(|(a, b)| t.numerators(a, b));
                near_planes += usize::from(n.is_some());
            }
            checked += 1;
        }
        // Both paths of the planes, and most set-ups, are exercised.
        assert!(checked > 80_000, "{checked}");
        assert!(
            near_planes > 120_000 && near_planes < 4 * checked - 50_000,
            "{near_planes}"
        );
    }

    /// The set-up's coverage, walked as the generic row loop walks it
    /// ([`super::span::rows_loop`]: a half's `None` edge keeps the edge before it, spans
    /// clipped to `[0, width)`), is the top-left rule of `docs/raster-model.md` evaluated at
    /// every pixel centre of the window in i128, independently of every edge walker: for
    /// triangles within the 32-bit domain and past it (corners up to 2^17 subpixels, the
    /// 64-bit set-up), both windings, slivers and degenerate ones, whole windows and bands
    /// of a few rows, at 1 to 16 subpixel bits.
    #[test]
    fn setup_covers_what_the_top_left_rule_covers() {
        const W: i32 = 24;
        const H: i32 = 20;
        let mut rng = Rng(0x94d0_49bb_1331_11eb);
        let (mut covered, mut drawn, mut near, mut lower) = (0u32, 0u32, 0u32, 0u32);
        for i in 0..10_000u32 {
            let sb = [4, 4, 1, 2, 6, 8, 15, 16][i as usize % 8];
            let s = 1i64 << sb;
            // Corners around the window: within a pixel or two of it, across it, or far out
            // (past ±2^13 subpixels: the 64-bit set-up at every precision).
            let reach = [s, 4 * s, 16 * s, 1 << 13, 1 << 17][i as usize / 8 % 5];
            let (cx, cy) = (rng.range(-s, 24 * s), rng.range(-s, 20 * s));
            let mut c = [0; 3].map(|_| {
                (
                    (cx + rng.range(-reach, reach + 1)) as i32,
                    (cy + rng.range(-reach, reach + 1)) as i32,
                )
            });
            match i / 40 % 6 {
                // A corner on a pixel centre, an edge through others.
                0 => c[0] = (c[0].0 | (s as i32 / 2), c[0].1 | (s as i32 / 2)),
                1 => c[2].1 = c[1].1,
                2 => c[2] = ((c[0].0 + c[1].0) / 2, (c[0].1 + c[1].1) / 2 + 1),
                3 => c[2] = c[0],
                _ => {}
            }
            // Every edge's `S·D` within the edge's 32 bits, as the guard band keeps it (at 15
            // and 16 subpixel bits, edges under two pixels and half a pixel high).
            let high = |k: usize| i64::from(c[k].1.abs_diff(c[(k + 1) % 3].1)) << sb;
            if (0..3).any(|k| high(k) >= 1 << 31) {
                continue;
            }
            let rows = if i % 3 == 0 {
                let r = rng.range(0, i64::from(H));
                (r, (r + rng.range(1, 6)).min(i64::from(H)))
            } else {
                (0, i64::from(H))
            };
            // The reference: twice the area, the corners swapped to make it positive, and
            // the edge functions at each pixel centre.
            let p = c.map(|(x, y)| (i128::from(x), i128::from(y)));
            let area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
            let q = if area < 0 { [p[0], p[2], p[1]] } else { p };
            let inside = |x: i32, y: i32| {
                let (px, py) = (
                    i128::from(x) * i128::from(s) + i128::from(s / 2),
                    i128::from(y) * i128::from(s) + i128::from(s / 2),
                );
                area != 0
                    && (0..3).all(|k| {
                        let (a, b) = (q[k], q[(k + 1) % 3]);
                        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                        let e = dx * (py - a.1) - dy * (px - a.0);
                        e > 0 || (e == 0 && (dy < 0 || (dy == 0 && dx > 0)))
                    })
            };
            let mut want = [[false; W as usize]; H as usize];
            for y in rows.0..rows.1 {
                for x in 0..W {
                    want[y as usize][x as usize] = inside(x, y as i32);
                }
            }
            let sv = c.map(|(x, y)| ScreenVertex::<0> {
                x,
                y,
                ..Default::default()
            });
            let mut got = [[false; W as usize]; H as usize];
            if let Some(t) = setup_in(&Cfg(sb, true), [&sv[0], &sv[1], &sv[2]], rows, W) {
                drawn += 1;
                near += u32::from(t.recip.near.is_some());
                lower += u32::from(t.halves[1].2.is_some() || t.halves[1].3.is_some());
                let (mut cur_l, mut cur_r) = (None, None);
                for (from, to, left, right) in t.halves {
                    cur_l = left.or(cur_l);
                    cur_r = right.or(cur_r);
                    let (Some(l), Some(r)) = (cur_l.as_mut(), cur_r.as_mut()) else {
                        continue;
                    };
                    for y in from..to {
                        assert!(
                            (rows.0..rows.1).contains(&y),
                            "{c:?} sub {sb} rows {rows:?}: row {y} drawn"
                        );
                        for x in l.q.max(0)..r.q.min(W) {
                            got[y as usize][x as usize] = true;
                        }
                        l.step();
                        r.step();
                    }
                }
            }
            assert_eq!(got, want, "{c:?} sub {sb} rows {rows:?}");
            covered += want.iter().flatten().map(|&v| u32::from(v)).sum::<u32>();
        }
        // Both set-ups, lower halves with their own edge, and a fair share of pixels (measured:
        // 4 324 drawn, 3 086 of them in 32 bits, 2 295 with a lower edge, 176 270 pixels).
        assert!(
            drawn > 3_500 && near > 2_500 && drawn - near > 1_000 && lower > 1_800,
            "{drawn} {near} {lower}"
        );
        assert!(covered > 150_000, "{covered}");
    }

    /// [`Recip::grad`] is [`Recip::scaled`] for every numerator a near triangle's planes
    /// give it (below 2^31), over areas of the whole domain and every subpixel precision.
    #[test]
    fn near_gradients_equal_scaled() {
        let mut rng = Rng(0x1d8e_4c6b_a357_9f02);
        let (mut hi, mut small) = (0, 0);
        for i in 0..300_000u32 {
            let sb = 1 + i % 15;
            let area = match i % 4 {
                0 => 1i64 << rng.range(0, 29),
                1 => rng.range(1, 1 << 29),
                _ => {
                    let bits = rng.range(1, 30);
                    rng.range(1, 1 << bits)
                }
            };
            let mut r = Recip::new32(area as u32);
            let sh = (r.e - (F + sb) as i32) as u32;
            assert!((7..60).contains(&sh), "area {area} sub {sb}: {sh}");
            r.near = Some(Near::new([0; 4], (0, 0), (0, 0), &r, sb));
            let n = match i % 3 {
                0 => [i32::MAX, -i32::MAX, i32::MIN, 0, 1, -1][rng.range(0, 6) as usize],
                _ => rng.range(-(1i64 << 31), 1 << 31) as i32 >> (i % 31),
            };
            let t = r.near.unwrap();
            let want = r.scaled(i64::from(n), F + sb);
            if n != i32::MIN {
                assert_eq!(r.grad(n, &t), want, "{n} area {area} sub {sb}");
            }
            // The 32-bit form wherever |n| · 2^k fits 31 bits, and only there.
            let fits = u64::from(n.unsigned_abs()) << t.k < 1 << 31;
            match t.grad_hi(n, &r) {
                Some(g) => assert_eq!(i64::from(g), want, "{n} area {area} sub {sb}"),
                None => assert!(!fits, "{n} area {area} sub {sb}"),
            }
            hi += usize::from(fits);
            small += usize::from(fits && sh <= 32);
        }
        assert!(hi > 200_000 && small > 50_000, "{hi} {small}");
    }

    /// The numerators of a near triangle's planes, in 32-bit products (the M0's form: the
    /// bounded products, the split ones beyond) and from 64-bit ones, against the i64
    /// definition over the whole domain: coordinate differences below 2^14, value differences
    /// of every size up to the limits of i32.
    #[test]
    fn numerators_equal_their_definition() {
        let mut rng = Rng(0x4f1b_6a2d_93c8_e705);
        let dl = (1i64 << 14) - 1;
        let (mut fits, mut split) = (0, 0);
        for i in 0..400_000u32 {
            let d = [0; 4].map(|_| match i % 5 {
                0 => [dl, -dl, 0, 1, -1][rng.range(0, 5) as usize],
                _ => rng.range(-dl, dl + 1) >> (i % 14),
            } as i32);
            let da = [0; 2].map(|_| match i % 7 {
                0 => {
                    [i32::MAX, i32::MIN, 0, 1 << 16, -(1 << 17), 1 << 17][rng.range(0, 6) as usize]
                }
                _ => rng.range(i32::MIN.into(), i64::from(i32::MAX) + 1) as i32 >> (i % 31),
            });
            let t = Near::new(d, (0, 0), (0, 0), &Recip::new32(1 << 20), 4);
            let [dx1, dy1, dx2, dy2] = d.map(i64::from);
            let (a1, a2) = (i64::from(da[0]), i64::from(da[1]));
            let want = |n: i64| i32::try_from(n).ok();
            let (nx, ny) = (want(a1 * dy2 - a2 * dy1), want(a2 * dx1 - a1 * dx2));
            let want = nx.zip(ny);
            assert_eq!(
                t.numerators_with::<true>(da[0], da[1]),
                want,
                "{d:?} {da:?}"
            );
            assert_eq!(
                t.numerators_with::<false>(da[0], da[1]),
                want,
                "{d:?} {da:?}"
            );
            for (a, u, b, v) in [(da[0], d[3], da[1], d[1]), (da[1], d[0], da[0], d[2])] {
                let n = i64::from(a) * i64::from(u) - i64::from(b) * i64::from(v);
                assert_eq!(
                    cross_split(a, u, b, v),
                    i32::try_from(n).ok(),
                    "{a} {u} {b} {v}"
                );
            }
            let oa = u64::from(da[0].unsigned_abs() | da[1].unsigned_abs());
            fits += usize::from(want.is_some());
            split +=
                usize::from(want.is_some() && (oa >= 1 << 17 || oa * u64::from(t.o) >= 1 << 30));
        }
        assert!(fits > 100_000 && split > 20_000, "{fits} {split}");
    }
}
