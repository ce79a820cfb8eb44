//! Triangle set-up: the exact edge walkers of the top-left rule, the one reciprocal of the
//! area, and the coverage set-up that splits a triangle at its middle vertex.

use super::plane::Plane;
use super::RasterCfg;
use crate::clip::ScreenVertex;
use crate::math::{mul_wide, to_i32, ARMV6M, SLOW_MUL64};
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

/// Whether `|v| < 2^k` (for `k` below 62).
#[inline(always)]
fn within(v: i64, k: u32) -> bool {
    (v + ((1 << k) - 1)) as u64 <= (2 << k) - 2
}

/// `ceil(n / 2^k)`.
pub(super) fn ceil_shr(n: i64, k: u32) -> i64 {
    -((-n) >> k)
}

/// `ceil(n / d)` and the remainder `ceil·d − n` in `[0, d)`, for `d > 0`.
pub(super) fn ceil_div(n: i64, d: i64) -> (i64, i64) {
    let q = n.div_euclid(d) + i64::from(n.rem_euclid(d) != 0);
    (q, q * d - n)
}

impl Edge {
    /// The edge `a → b` (non-horizontal) at the scanline centre `yc`, for subpixels of
    /// `sub = 2^sub_bits`.
    pub(super) fn new(a: (i32, i32), b: (i32, i32), yc: i64, sub_bits: u32) -> Edge {
        let (dx, dy) = (
            i64::from(b.0) - i64::from(a.0),
            i64::from(b.1) - i64::from(a.1),
        );
        // The bound at a scanline is a property of the line, not of the end it is measured
        // from: from the upper end, `t = yc − y_top` is at least 0 (every edge is first met
        // at or below its upper end) and, unless a band cut the triangle, below one subpixel
        // scale, which spares a division (see `small`).
        let (top, sdx, d) = if dy > 0 { (a, dx, dy) } else { (b, -dx, -dy) };
        let t = yc - i64::from(top.1);
        if sub_bits <= 15 && within(sdx, 14) && d < 1 << 14 && (0..1 << 15).contains(&t) {
            return Edge::small::<false>(top.0, sdx as i32, d as i32, t as i32, sub_bits);
        }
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

    /// [`Edge::new`] for corners within ±2^13 subpixels (every coordinate), as nearly all
    /// triangles on a small display have: the same edge, from 32-bit arithmetic throughout
    /// (there `|dx|, d < 2^14`, so the only condition left for [`Edge::small`] is `t`'s).
    #[inline(always)]
    pub(super) fn new_small(a: (i32, i32), b: (i32, i32), yc: i32, sub_bits: u32) -> Edge {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (top, sdx, d) = if dy > 0 { (a, dx, dy) } else { (b, -dx, -dy) };
        let t = yc.wrapping_sub(top.1);
        if sub_bits <= 15 && (0..1 << 15).contains(&t) {
            return Edge::small::<true>(top.0, sdx, d, t, sub_bits);
        }
        Edge::new(a, b, i64::from(yc), sub_bits)
    }

    /// [`Edge::new`] from the upper end `(x, y_top)` of an edge `dx` subpixels wide and `d`
    /// high, at `t = yc − y_top`, for `|dx|, d < 2^14`, `t` in `[0, 2^15)`, `sub_bits ≤ 15`, in
    /// 32 bits and one division. With `dx = a·D + b` (b in [0, D)) and `M = a·t + ax − S/2 =
    /// Mh·S + Ml` (Ml in [0, S)), the numerator of `new` is `num = dx·t + D·(ax − S/2) =
    /// den·Mh + R` with `R = D·Ml + b·t` in `[0, D·(S + t))`: for `t < S`, `R < 2·den` and
    /// `ceil(R / den)` is 0, 1 or 2. Every term stays below 2^30. `NEAR`: `|x| < 2^13`, so
    /// that `|q| < 2^15` needs no clamp.
    #[inline(always)]
    fn small<const NEAR: bool>(x: i32, dx: i32, d: i32, t: i32, sub_bits: u32) -> Edge {
        let sub = 1i32 << sub_bits;
        let ox = x & !(sub - 1);
        let ax = x.wrapping_sub(ox);
        let den = d << sub_bits;
        let (a, b) = div_steep::<ARMV6M>(dx, d);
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

    #[inline(always)]
    pub(super) fn step(&mut self) {
        self.q = self.q.wrapping_add(self.step_q);
        self.r -= self.step_r;
        if self.r < 0 {
            self.r += self.den;
            self.q = self.q.wrapping_add(1);
        }
    }
}

/// `dx = a·d + b` with `b` in `[0, d)`, for `d > 0`. `SHORTCUT`: where a division is a
/// library call (ARMv6-M), an edge steeper than 45° (`|dx| < d`) takes none.
#[inline(always)]
fn div_steep<const SHORTCUT: bool>(dx: i32, d: i32) -> (i32, i32) {
    if SHORTCUT && (0..d).contains(&dx) {
        (0, dx)
    } else if SHORTCUT && (-d..0).contains(&dx) {
        (-1, dx + d)
    } else {
        let a = dx.div_euclid(d);
        (a, dx - a * d)
    }
}

/// `1/A` for a triangle's doubled area `A > 0` as `m · 2^-e` with `m` below 2³¹: the one
/// division of the triangle setup; every gradient is then a multiplication.
#[derive(Clone, Copy, Debug)]
pub(super) struct Recip {
    m: i64,
    e: i32,
}

/// Gradients are bounded: slivers of tiny area have huge ones, and bounded, every product
/// with a distance (below 2¹⁸ subpixels) stays within i64; a sliver covers a pixel or two.
pub(super) const G: i64 = 1 << 44;

/// `floor(2⁶² / a)` for `a` in `(2³¹, 2³²)`, without a 64-bit division (a library call of
/// some hundred instructions on the M0 and the M4 alike): a 32-bit division for 16 bits, one
/// Newton step, and an exact correction by the remainder.
pub(super) fn div_2_62(a: u32) -> u32 {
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

impl Recip {
    pub(super) fn new(area: i64) -> Recip {
        let a = area.unsigned_abs().max(1);
        if let Ok(a) = u32::try_from(a) {
            // floor(2⁶²/a) to 31 significant bits: with a normalized to [2³¹, 2³²) by z
            // bits, that is floor(2⁶²/(a·2^z)) and the exponent 62 − z; a power of two
            // has one bit more in its quotient, so one shift more.
            let z = a.leading_zeros();
            let an = a << z;
            return if an == 1 << 31 {
                Recip {
                    m: 1 << 30,
                    e: 61 - z as i32,
                }
            } else {
                Recip {
                    m: i64::from(div_2_62(an)),
                    e: 62 - z as i32,
                }
            };
        }
        let inv = (1u64 << 62) / a;
        let s = (64 - inv.leading_zeros()).saturating_sub(31);
        Recip {
            m: (inv >> s) as i64,
            e: 62 - s as i32,
        }
    }

    /// `round(n · 2^k / A)`, clamped to ±`G`. Both factors are cut to 31 significant bits:
    /// a relative error below 2⁻²⁹.
    pub(super) fn scaled(&self, n: i64, k: u32) -> i64 {
        if n == 0 {
            return 0;
        }
        let an = n.unsigned_abs();
        // The common case, in 32-bit steps: a numerator below 2^31 (no cut) and a shift of
        // 33 to 63 bits, which leaves only the product's high word (below 2^30: no clamp).
        // floor((p + 2^(s−1)) / 2^s) = floor((floor(p / 2^(s−1)) + 1) / 2), and with s − 1 ≥ 32,
        // floor(p / 2^(s−1)) = floor(hi / 2^(s−33)).
        let sh = self.e - k as i32;
        if an < 1 << 31 && (33..64).contains(&sh) {
            let hi = (mul_wide(an as i32, self.m as i32) >> 32) as u32;
            let v = i64::from(((hi >> (sh - 33) as u32) + 1) >> 1);
            return if n < 0 { -v } else { v };
        }
        // Most numerators have 31 bits or fewer: no count of leading zeros (a library call on
        // the M0) for them.
        let sn = if an < 1 << 31 {
            0
        } else {
            (64 - an.leading_zeros()) - 31
        };
        // Both factors are below 2^31.
        let prod = mul_wide(sar64(an as i64, sn) as i32, self.m as i32);
        let sh = self.e - sn as i32 - k as i32;
        let v = if sh > 0 {
            // floor((p + 2^(s−1)) / 2^s) = floor((floor(p / 2^(s−1)) + 1) / 2).
            (sar64(prod, sh as u32 - 1) + 1) >> 1
        } else if sh > -18 && prod < (G >> -sh) {
            prod << -sh
        } else {
            G
        };
        let v = v.min(G);
        if n < 0 {
            -v
        } else {
            v
        }
    }
}

/// A triangle after the coverage setup: its rows, edges and depth plane, and what attribute
/// set-up needs (the corners in coverage order and the reciprocal of the area).
pub(super) struct Setup {
    /// Subpixel corners, counter-clockwise on screen (y down).
    pub(super) p: [(i64, i64); 3],
    /// `order[k]`: which input vertex is corner `k`.
    pub(super) order: [usize; 3],
    pub(super) recip: Recip,
    pub(super) row_lo: i64,
    pub(super) width: i32,
    pub(super) halves: [(i64, i64, Option<Edge>, Option<Edge>); 2],
    /// The depth plane, exact modulo 2³² only (its low words, see [`Plane::new_wrap`]).
    pub(super) zplane: Plane,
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

/// [`setup`] within the rows `rows.0..rows.1` of a target `width` pixels wide: the coverage
/// set-up of a triangle drawn in pieces ([`super::resume`]) spans the whole image.
#[inline(always)]
pub(super) fn setup_in<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
) -> Option<Setup> {
    let pt = |v: &ScreenVertex<N>| (i64::from(v.x), i64::from(v.y));
    let (mut p, mut order) = ([pt(v[0]), pt(v[1]), pt(v[2])], [0usize, 1, 2]);
    let mut area =
        mul64(p[1].0 - p[0].0, p[2].1 - p[0].1) - mul64(p[2].0 - p[0].0, p[1].1 - p[0].1);
    if area == 0 {
        return None;
    }
    if area < 0 {
        p.swap(1, 2);
        order.swap(1, 2);
        area = -area;
    }
    let sub = 1i64 << cfg.sub_bits();
    let half = sub / 2;
    // Rows whose centre lies in [ymin, ymax), clipped to the target's band.
    let ymin = p.iter().map(|q| q.1).min().unwrap_or(0);
    let ymax = p.iter().map(|q| q.1).max().unwrap_or(0);
    let row_lo = ceil_shr(ymin - half, cfg.sub_bits()).max(rows.0);
    let row_hi = ceil_shr(ymax - half, cfg.sub_bits()).min(rows.1);
    if row_lo >= row_hi {
        return None;
    }

    // Split at the middle vertex: above it and below it each side is one edge, so a row
    // costs two edge steps. (For a convex triangle, the edge spanning a row is the one that
    // bounds it: the other edge of that side lies outside there.)
    let mut ys = [p[0].1, p[1].1, p[2].1];
    ys.sort_unstable();
    let (y_top, y_mid, y_bot) = (ys[0], ys[1], ys[2]);
    let row_mid = ceil_shr(y_mid - half, cfg.sub_bits()).clamp(row_lo, row_hi);
    // One pass over the edges: each non-horizontal one bounds the upper half (it starts at
    // the top) or the lower one, on the left (it runs upwards: the corners are clockwise on
    // screen) or the right. An edge spanning the whole height serves both halves: it is set
    // up once (below the middle vertex, `None` means "keep stepping the upper half's edge").
    // Edges of an empty half are not set up, except that one.
    let (mut upper, mut lower) = ([None, None], [None, None]);
    let near = p
        .iter()
        .all(|q| q.0.unsigned_abs() < 1 << 13 && q.1.unsigned_abs() < 1 << 13);
    let edge = |a: (i32, i32), b: (i32, i32), row: i64| {
        let yc = row * sub + half;
        // With every corner within ±2^13, the rows lie within ±(2^13 / S + 1) and `yc`
        // within ±(2^13 + S): it fits i32.
        if near && sub <= 1 << 15 {
            Edge::new_small(a, b, yc as i32, cfg.sub_bits())
        } else {
            Edge::new(a, b, yc, cfg.sub_bits())
        }
    };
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
                upper[side] = Some(edge(ends.0, ends.1, row_lo));
            }
        } else if hi == y_bot && row_mid < row_hi {
            lower[side] = Some(edge(ends.0, ends.1, row_mid));
        }
    }
    let halves = [
        (row_lo, row_mid, upper[0], upper[1]),
        (row_mid, row_hi, lower[0], lower[1]),
    ];
    let recip = Recip::new(area);
    let zs = order.map(|i| i64::from(v[i].z));
    // The depth plane is stepped modulo 2³² only.
    let zplane = Plane::from(Plane::new_wrap(p, zs, &recip, cfg.sub_bits()));
    Some(Setup {
        p,
        order,
        recip,
        row_lo,
        width,
        halves,
        zplane,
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
        for (dx, d) in [(0, 1), (-1, 1), (5, 6), (-6, 6), (-7, 6), (6, 6)] {
            assert_eq!(
                div_steep::<true>(dx, d),
                (dx.div_euclid(d), dx.rem_euclid(d))
            );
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
            assert_eq!((r.m, r.e), reference(a), "area {a}");
        }
    }
}
