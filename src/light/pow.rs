//! `x^n` for the specular and spot exponents, by table.
//!
//! A power is only worth a table over the part of its domain where it is not negligible: the
//! table for exponent `n` spans the arguments where the result is at least 2⁻¹⁷ and is zero
//! beyond. Two parameterizations keep the error small for every integer exponent 0..=128:
//!
//! - for `n` in 2..=16 the table is indexed by `δ = 1 − cos`, the cosine coming from a dot
//!   product: its Q15 error is amplified at most `n` times;
//! - for `n` above 16, where that amplification would cost accuracy, the table is indexed by
//!   `t = sin²`, which [`V3::cross_sq`](crate::math::V3) computes with high relative precision near the
//!   peak, and holds `(1 − t)^(n/2)`.
//!
//! Entries are built with 64-bit integer arithmetic (no float) when the material or light is
//! prepared, each lowered by half the local chord error so that linear interpolation errs on
//! both sides (max error about `8.7/(K−1)²`: 5.4·10⁻⁴ for the default 128 entries); per point it is one multiply for the index and one for the interpolation.

use crate::math::ONE;

/// Values below this (2⁻¹⁷ in Q30) are not worth tabulating.
const NEGLIGIBLE_Q30: u64 = 1 << 13;

/// Largest exponent evaluated with the dot-product parameterization.
const DOT_MAX_EXPONENT: u32 = 16;

/// How a [`PowTable`] is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PowKind {
    /// `x^0 = 1`, including `0^0`.
    One,
    /// `x^1`: the cosine itself.
    Linear,
    /// Table over `δ = 1 − cos` (Q15).
    Dot,
    /// Table over `t = sin²` (Q30), with the sign of the cosine checked separately.
    Cross,
}

/// Fractional bits of a table position in [`PowTable::index_of`] and [`PowTable::at_index`]:
/// positions up to `2·(K − 1)` for `K ≤ 256` stay below 2²⁹.
pub(crate) const INDEX_FRAC: u32 = 20;

/// `m, s` with `(a · m) >> s ≈ a · steps · 2^INDEX_FRAC / end` and `m < 2³²`, so that the
/// product with an argument below 2³² fits 64 bits.
const fn index_mult(steps: u64, end: u32) -> (u64, u32) {
    let end = if end > 1 { end as u64 } else { 1 };
    let mut s = 0;
    while s < 40 && ((steps << (INDEX_FRAC + s + 1)) / end) < (1 << 32) {
        s += 1;
    }
    ((steps << (INDEX_FRAC + s)) / end, s)
}

/// A tabulated power function with `K` entries (`K − 1` interpolation intervals).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PowTable<const K: usize> {
    kind: PowKind,
    /// First argument (in the kind's units) at which the result is taken as zero.
    end: u32,
    pre: u32,
    mult: u32,
    post: u32,
    /// [`PowTable::index_of`]'s multiplier and shift.
    imul: u64,
    ishift: u32,
    entries: [u16; K],
}

const fn mul_q30(a: u64, b: u64) -> u64 {
    (a * b + (1 << 29)) >> 30
}

const fn pow_q30(mut x: u64, mut n: u32) -> u64 {
    let mut r = 1u64 << 30;
    while n > 0 {
        if n & 1 == 1 {
            r = mul_q30(r, x);
        }
        x = mul_q30(x, x);
        n >>= 1;
    }
    r
}

/// The tabulated function at argument `a` (Q30), in Q30.
const fn f_q30(kind: PowKind, n: u32, a: u64) -> u64 {
    let one = 1u64 << 30;
    let a = if a < one { a } else { one };
    match kind {
        // (1 − δ)^n
        PowKind::Dot => pow_q30(one - a, n),
        // (1 − t)^(n/2) = √(1 − t)^n
        _ => pow_q30(isqrt60(one - a), n),
    }
}

/// `⌊√(x · 2³⁰)⌋` for `x ≤ 2³⁰`, digit by digit: exact, as `u64::isqrt`, in a tenth of its
/// code (504 bytes on the M0), for about 30 more steps a call, once per table node.
const fn isqrt60(x: u64) -> u64 {
    let n = x << 30;
    let (mut rem, mut root) = (n, 0u64);
    let mut bit = 1u64 << 60;
    while bit != 0 {
        if rem >= root + bit {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    root
}

impl<const K: usize> PowTable<K> {
    /// `x^0`: no entries needed (a `const` start for [`crate::light::Lighting::empty`]).
    pub(crate) const fn one() -> Self {
        PowTable {
            kind: PowKind::One,
            end: 0,
            pre: 0,
            mult: 0,
            post: 0,
            imul: 0,
            ishift: 0,
            entries: [0; K],
        }
    }

    /// The table for integer exponent `n` (values above 128 are treated as 128).
    ///
    /// `K` must be at least 2; smaller tables fall back to exact zero beyond the peak, which
    /// [`crate::light::Lighting`] rejects before getting here. A `const fn`, as is the
    /// lighting's preparation.
    pub(crate) const fn new(n: u8) -> Self {
        let n = if n < 128 { n as u32 } else { 128 };
        let kind = match n {
            0 => PowKind::One,
            1 => PowKind::Linear,
            2..=DOT_MAX_EXPONENT => PowKind::Dot,
            _ => PowKind::Cross,
        };
        let mut t = PowTable {
            kind,
            end: 0,
            pre: 0,
            mult: 0,
            post: 0,
            imul: 0,
            ishift: 0,
            entries: [0; K],
        };
        if !matches!(kind, PowKind::Dot | PowKind::Cross) || K < 2 {
            return t;
        }
        // Smallest argument (Q30) where the function drops below the negligible level.
        let (mut lo, mut hi) = (0u64, 1u64 << 30);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if f_q30(kind, n, mid) < NEGLIGIBLE_Q30 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        // The argument's own units: Q15 for Dot, Q30 for Cross.
        let end = match kind {
            PowKind::Dot => hi.div_ceil(1 << 15),
            _ => hi,
        } as u32;
        let end_q30 = match kind {
            PowKind::Dot => (end as u64) << 15,
            _ => end as u64,
        };
        let steps = (K - 1) as u64;
        // Node j is evaluated once (it was four times, for the second differences), and
        // entry j − 1 written from it and the two before it.
        let (mut before, mut at) = (0i64, 0i64);
        let mut d2 = 0;
        let mut j = 0;
        while j <= steps + 1 {
            let after = if j <= steps {
                f_q30(kind, n, end_q30 * j / steps) as i64
            } else {
                0
            };
            if j >= 1 && j - 1 < K as u64 {
                let i = j - 1;
                // Both functions are convex, so a chord lies above the curve by up to
                // h²f''/8. Lowering each node by h²f''/16 (from the second difference)
                // centres the interpolation error and halves its maximum; the last node
                // takes its neighbour's. The peak stays exact, so that a mirror direction
                // gives exactly 1.
                if i > 0 && i < steps {
                    d2 = before - 2 * at + after;
                }
                let v = at - d2 / 16;
                let v = if v < 0 {
                    0
                } else if v > 1 << 30 {
                    1 << 30
                } else {
                    v
                };
                t.entries[i as usize] = ((v + (1 << 14)) >> 15) as u16;
            }
            (before, at) = (at, after);
            j += 1;
        }
        // pos (Q15 index) = ((a >> pre) · mult) >> post, with (a >> pre) < 2^16 and
        // mult < 2^15 so that the product fits in 32 bits.
        let pre = (32 - end.leading_zeros()).saturating_sub(16);
        let ap = if end >> pre > 1 {
            (end >> pre) as u64
        } else {
            1
        };
        let mut post = 0u32;
        while post < 40 && ((steps << (16 + post)) / ap) < (1 << 15) {
            post += 1;
        }
        t.end = end;
        t.pre = pre;
        t.post = post;
        t.mult = ((steps << (15 + post)) / ap) as u32;
        (t.imul, t.ishift) = index_mult(steps, end);
        t
    }

    /// The kind of evaluation.
    #[inline(always)]
    pub(crate) fn kind(&self) -> PowKind {
        self.kind
    }

    /// The argument `a` (in the kind's units: `δ` Q15 for [`PowKind::Dot`], `sin²` Q30 for
    /// [`PowKind::Cross`]) as a table position with [`INDEX_FRAC`] fractional bits, clamped
    /// to `[0, 2·(K − 1)]` entries (beyond `K − 1` the result is zero): the form in which
    /// quadratic Phong interpolates it, so that a pixel's look-up needs no multiply.
    pub(crate) fn index_of(&self, a: u32) -> i32 {
        if self.end == 0 {
            return 0;
        }
        let a = u64::from(a.min(self.end.saturating_mul(2)));
        // (K − 1) entries span [0, end): one u64 product and shift, no division per point.
        ((a * self.imul) >> self.ishift) as i32
    }

    /// `max(c, 0)^n` in Q15 at table position `pos` ([`INDEX_FRAC`] fractional bits, from a
    /// quadratic through [`PowTable::index_of`] values): a clamp, two reads, one product.
    /// Positions beyond the table read its last entry (at most 2⁻¹⁵, where the function is
    /// taken as zero).
    #[inline(always)]
    pub(crate) fn at_index(&self, pos: i32) -> u32 {
        // Just below the last entry: the interpolation then ends on it, with no third case.
        let top = ((K.max(2) as i32 - 1) << INDEX_FRAC) - 1;
        let pos = pos.clamp(0, top) as u32;
        let idx = (pos >> INDEX_FRAC) as usize;
        let fr = (pos >> (INDEX_FRAC - 15)) & 0x7FFF;
        match (self.entries.get(idx), self.entries.get(idx + 1)) {
            (Some(&e0), Some(&e1)) => {
                let (e0, e1) = (u32::from(e0), u32::from(e1));
                e0 - (((e0 - e1) * fr + (1 << 14)) >> 15)
            }
            _ => 0,
        }
    }

    /// Table look-up at argument `a` in the kind's units, Q15 result.
    #[inline(always)]
    pub(crate) fn lookup(&self, a: u32) -> u32 {
        if a >= self.end {
            return 0;
        }
        let pos = ((a >> self.pre) * self.mult) >> self.post;
        let idx = (pos >> 15) as usize;
        let fr = pos & 0x7FFF;
        // Both entries by one bounds check; an argument just below `end` may land on the
        // last entry, which then stands alone.
        match self.entries.get(idx..idx + 2) {
            Some(&[e0, e1]) => {
                let (e0, e1) = (u32::from(e0), u32::from(e1));
                // The tabulated functions decrease: e0 ≥ e1.
                e0 - (((e0 - e1) * fr + (1 << 14)) >> 15)
            }
            _ => self.entries.get(idx).map_or(0, |&e| u32::from(e)),
        }
    }

    /// `max(c, 0)^n` in Q15 for a cosine `c` in Q15; `sin2` yields `sin²` in Q30 and is only
    /// called for [`PowKind::Cross`] tables with `c > 0`.
    #[inline(always)]
    pub(crate) fn eval(&self, c: i32, sin2: impl FnOnce() -> u32) -> u32 {
        let c = c.clamp(0, ONE) as u32;
        match self.kind {
            PowKind::One => ONE as u32,
            PowKind::Linear => c,
            PowKind::Dot => self.lookup(ONE as u32 - c),
            PowKind::Cross => {
                if c == 0 {
                    0
                } else {
                    self.lookup(sin2())
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worst error of the table (in units of 1.0) over a dense sweep of angles, with the
    /// arguments computed exactly, so that only tabulation is measured.
    fn worst_table_error<const K: usize>(n: u8) -> f64 {
        let t = PowTable::<K>::new(n);
        let mut worst = 0f64;
        for i in 0..=200_000u32 {
            let theta = core::f64::consts::FRAC_PI_2 * f64::from(i) / 200_000.0;
            let (s, c) = (theta.sin(), theta.cos());
            let cq = (c * 32768.0).round() as i32;
            let tq = (s * s * 2f64.powi(30)).round() as u32;
            let got = f64::from(t.eval(cq, || tq)) / 32768.0;
            // The exact power of the quantized argument the table was given.
            let arg = match t.kind() {
                PowKind::Cross => (1.0 - f64::from(tq) / 2f64.powi(30)).sqrt(),
                _ => f64::from(cq) / 32768.0,
            };
            let want = arg.powi(i32::from(n));
            worst = worst.max((got - want).abs());
        }
        worst
    }

    #[test]
    fn digit_square_root_is_exact() {
        let mut x = 0u64;
        while x <= 1 << 30 {
            assert_eq!(isqrt60(x), (x << 30).isqrt(), "{x}");
            x += 1 + x / 4096;
        }
        for x in [0, 1, 2, 3, (1 << 30) - 1, 1 << 30] {
            assert_eq!(isqrt60(x), (x << 30).isqrt(), "{x}");
        }
    }

    /// A table made in a `const` is the one made at run time.
    #[test]
    fn const_tables_equal_run_time_tables() {
        const T: [PowTable<128>; 4] = [
            PowTable::new(0),
            PowTable::new(5),
            PowTable::new(32),
            PowTable::new(128),
        ];
        for (t, n) in T.iter().zip([0, 5, 32, 128]) {
            let r = PowTable::<128>::new(core::hint::black_box(n));
            assert_eq!(
                (t.kind, t.end, t.entries),
                (r.kind, r.end, r.entries),
                "{n}"
            );
            assert_eq!(
                (t.pre, t.mult, t.post, t.imul, t.ishift),
                (r.pre, r.mult, r.post, r.imul, r.ishift)
            );
        }
    }

    #[test]
    fn kinds_by_exponent() {
        assert_eq!(PowTable::<128>::new(0).kind(), PowKind::One);
        assert_eq!(PowTable::<128>::new(1).kind(), PowKind::Linear);
        assert_eq!(PowTable::<128>::new(16).kind(), PowKind::Dot);
        assert_eq!(PowTable::<128>::new(17).kind(), PowKind::Cross);
        assert_eq!(PowTable::<128>::new(255).kind(), PowKind::Cross);
    }

    #[test]
    fn zero_and_one() {
        let t = PowTable::<128>::new(0);
        assert_eq!(t.eval(-5, || 0), 32768);
        assert_eq!(t.eval(0, || 0), 32768);
        let t = PowTable::<128>::new(1);
        assert_eq!(t.eval(-5, || 0), 0);
        assert_eq!(t.eval(12345, || 0), 12345);
        assert_eq!(t.eval(40000, || 0), 32768);
    }

    #[test]
    fn peak_and_tail() {
        for n in 2..=128u8 {
            let t = PowTable::<128>::new(n);
            assert_eq!(t.eval(ONE, || 0), 32768, "n = {n}");
            assert_eq!(t.eval(0, || 1 << 30), 0, "n = {n}");
            assert_eq!(t.eval(-1, || 1 << 30), 0, "n = {n}");
        }
    }

    #[test]
    fn tabulation_error_within_a_quarter_level_for_every_exponent() {
        let mut worst = (0f64, 0u8);
        for n in 2..=128u8 {
            let e = worst_table_error::<128>(n);
            if e > worst.0 {
                worst = (e, n);
            }
        }
        // 1/1020 = a quarter of one 8-bit level.
        assert!(
            worst.0 < 1.0 / 1020.0,
            "worst {} at n = {}",
            worst.0,
            worst.1
        );
    }

    /// [`PowTable::at_index`] clamps positions beyond the table to its last entry: that entry
    /// must be (almost) the zero the look-up by argument returns there.
    #[test]
    fn last_entry_is_negligible() {
        for n in 2..=128u8 {
            let (t, t16) = (PowTable::<128>::new(n), PowTable::<16>::new(n));
            assert!(t.entries[127] <= 1 && t16.entries[15] <= 1, "n = {n}");
            assert_eq!(t.at_index(i32::MAX), u32::from(t.entries[127]));
            assert_eq!(t.at_index(-5), u32::from(t.entries[0]));
        }
    }

    /// The stepped nodes against each node's own division (the tables' former form), entry
    /// for entry, for every exponent and a few table sizes.
    #[test]
    fn stepped_nodes_equal_divided_nodes() {
        fn direct<const K: usize>(n: u8) -> [u16; K] {
            let t = PowTable::<K>::new(n);
            let mut e = [0u16; K];
            if !matches!(t.kind, PowKind::Dot | PowKind::Cross) {
                return e;
            }
            let n = u32::from(n.min(128));
            let end_q30 = match t.kind {
                PowKind::Dot => u64::from(t.end) << 15,
                _ => u64::from(t.end),
            };
            let steps = (K - 1) as u64;
            let at = |i: u64| f_q30(t.kind, n, end_q30 * i / steps) as i64;
            for (i, e) in e.iter_mut().enumerate() {
                let i = i as u64;
                let d2 = if steps >= 2 && i > 0 {
                    let c = i.min(steps - 1);
                    at(c - 1) - 2 * at(c) + at(c + 1)
                } else {
                    0
                };
                *e = (((at(i) - d2 / 16).clamp(0, 1 << 30) + (1 << 14)) >> 15) as u16;
            }
            e
        }
        for n in 0..=130u8 {
            assert_eq!(PowTable::<128>::new(n).entries, direct::<128>(n), "{n}");
            assert_eq!(PowTable::<2>::new(n).entries, direct::<2>(n), "{n}");
            assert_eq!(PowTable::<3>::new(n).entries, direct::<3>(n), "{n}");
            assert_eq!(PowTable::<33>::new(n).entries, direct::<33>(n), "{n}");
        }
    }

    /// `index_of` against f64's `min(a, 2·end) · (K − 1) · 2²⁰ / end`: never above it, and
    /// below by less than 1.2 (one for the floor, at most 2⁻³ for the multiplier's own floor:
    /// see `index_mult`), over every argument size for several exponents and sizes; 0 for the
    /// kinds without a table.
    #[test]
    fn index_of_is_the_scaled_argument() {
        fn check<const K: usize>(n: u8) {
            let t = PowTable::<K>::new(n);
            let end = f64::from(t.end);
            let scale = (K - 1) as f64 * 2f64.powi(INDEX_FRAC as i32) / end;
            let mut a = 0u32;
            loop {
                let want = f64::from(a).min(2.0 * end) * scale;
                let got = f64::from(t.index_of(a));
                assert!(
                    got <= want + 1e-6 && want - got < 1.2,
                    "n {n} K {K} a {a}: {got} {want}"
                );
                if a == u32::MAX {
                    break;
                }
                a = a.saturating_add(1 + a / 61);
            }
        }
        for n in [2, 3, 5, 16, 17, 40, 128] {
            check::<128>(n);
            check::<16>(n);
            check::<2>(n);
        }
        for n in [0, 1] {
            assert_eq!(PowTable::<128>::new(n).index_of(12_345), 0);
        }
    }

    /// `index_mult`'s documented bound, `m < 2³²` (so that `a · m` fits 64 bits for any `a`
    /// below 2³²), and its accuracy at `a = 2·end`, for the table sizes' step counts and every
    /// power of two as `end` and its neighbours (there the quotient can hit 2³² exactly).
    #[test]
    fn index_multiplier_stays_below_2_32() {
        for steps in [1u64, 2, 15, 127, 255] {
            for k in 0..31 {
                for end in [(1u32 << k) - 1, 1 << k, (1 << k) + 1] {
                    let (m, s) = index_mult(steps, end);
                    assert!(m < 1 << 32, "{steps} {end}: {m} {s}");
                    let end = end.max(1);
                    let a = 2 * u64::from(end);
                    let want =
                        a as f64 * steps as f64 * 2f64.powi(INDEX_FRAC as i32) / f64::from(end);
                    let got = ((a * m) >> s) as f64;
                    assert!(
                        got <= want && want - got < 1.2,
                        "{steps} {end}: {got} {want}"
                    );
                }
            }
        }
    }

    /// `at_index` as f64's linear interpolation between the two entries at `pos / 2²⁰` (the
    /// fraction kept to 15 bits), rounded: within half a step and the fraction's truncation.
    #[test]
    fn at_index_interpolates_the_entries() {
        let mut st = 0xa7_u64;
        for n in [2, 9, 16, 17, 64, 128] {
            let t = PowTable::<128>::new(n);
            for _ in 0..20_000 {
                let pos = (crate::math::test_rng::next(&mut st) % (127 << INDEX_FRAC)) as i32;
                let i = (pos >> INDEX_FRAC) as usize;
                let f = f64::from(pos & ((1 << INDEX_FRAC) - 1)) / 2f64.powi(INDEX_FRAC as i32);
                let (e0, e1) = (f64::from(t.entries[i]), f64::from(t.entries[i + 1]));
                let want = e0 + (e1 - e0) * f;
                let slack = 0.5 + (e0 - e1) / 32_768.0;
                let got = f64::from(t.at_index(pos));
                assert!((got - want).abs() <= slack, "n {n} pos {pos}: {got} {want}");
            }
        }
    }

    #[test]
    fn smaller_tables_are_coarser() {
        let big = worst_table_error::<128>(64);
        let small = worst_table_error::<32>(64);
        assert!(small > 4.0 * big, "{small} vs {big}");
    }
}
