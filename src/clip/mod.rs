//! Clipping and projection: from clip space to subpixel screen vertices.
//!
//! Triangles wholly inside the guard band and the depth range pass untouched. Others are clipped
//! (Sutherland–Hodgman) against the near and far planes and a guard band around the screen,
//! with their attributes interpolated at each crossing; the guard band bounds every screen
//! coordinate so that the rasterizer's integer setup cannot overflow, however large or far
//! off-screen the input. Triangles wholly outside one plane, or wholly beside the screen, are
//! rejected.
//!
//! Where the image allows it (a side below 2^13 subpixels: 511 pixels at 4 subpixel bits) the
//! band is narrow enough that every corner the rasterizer receives lies in its 32-bit set-up's
//! domain, [−2^13, 2^13) subpixels ([`Viewport::narrow`]): a configuration limited to such
//! images then links no 64-bit set-up. Larger images take a band out to about ±2^16 subpixels,
//! which the 64-bit set-up covers.

use crate::math::{bit_length, mul_wide, recip_q24, to_i32, SLOW_MUL64};

/// Outcode bits, one per plane.
pub(crate) const NEAR: u8 = 1;
pub(crate) const FAR: u8 = 2;
pub(crate) const GUARD_LEFT: u8 = 4;
pub(crate) const GUARD_RIGHT: u8 = 8;
pub(crate) const GUARD_BOTTOM: u8 = 16;
pub(crate) const GUARD_TOP: u8 = 32;
/// Beside the screen (not clipped against, only used to reject).
pub(crate) const OFF_LEFT: u8 = 64;
pub(crate) const OFF_RIGHT: u8 = 128;

/// Planes that are clipped against.
pub(crate) const CLIP_PLANES: u8 = NEAR | FAR | GUARD_LEFT | GUARD_RIGHT | GUARD_BOTTOM | GUARD_TOP;

/// A vertex in clip space (16 fractional bits) with `N` attributes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ClipVertex<const N: usize> {
    pub clip: [i64; 4],
    pub attrs: [i32; N],
}

/// A vertex on the screen: subpixel coordinates, depth (16.6 fixed point in [0, 65535]), the
/// clip-space `w` and the attributes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScreenVertex<const N: usize> {
    /// Subpixel x.
    pub x: i32,
    /// Subpixel y (down).
    pub y: i32,
    /// Window depth · 65535, with 6 fractional bits.
    pub z: i32,
    /// Clip-space w, 16.16 (saturated).
    pub w: i32,
    /// Attributes.
    pub attrs: [i32; N],
}

impl<const N: usize> Default for ScreenVertex<N> {
    fn default() -> Self {
        ScreenVertex {
            x: 0,
            y: 0,
            z: 0,
            w: 0,
            attrs: [0; N],
        }
    }
}

/// Fractional bits of the depth attribute.
pub(crate) const Z_FRAC: u32 = 6;
/// Largest depth value (the far plane).
pub(crate) const Z_MAX: i32 = 65535 << Z_FRAC;

/// The rasterizer's 32-bit set-up takes corners with both coordinates in [−NARROW, NARROW)
/// subpixels (`raster::setup::setup_in`).
pub(crate) const NARROW: i32 = 1 << 13;

/// The largest side (in subpixels, `side·2^sub_bits`) of an image that takes the narrow guard
/// band: a band at least as wide as the screen (`guard` ≥ 1), whose points project to at most
/// `(guard + 1)·side/2 + 1/2` subpixels, 1 below [`NARROW`] or less (see [`Viewport::new`]).
pub(crate) const NARROW_SIDE: u32 = (2 * NARROW as u32 - 4) / 2;

/// Whether a `width × height` image at `sub_bits` subpixel bits takes the narrow guard band,
/// inside the 32-bit set-up's domain (see [`Viewport::narrow`]).
pub(crate) const fn fits_narrow(width: u16, height: u16, sub_bits: u32) -> bool {
    let side = if width > height { width } else { height } as u32;
    sub_bits < 16 && side <= NARROW_SIDE >> sub_bits
}

/// The viewport and the guard band derived from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Viewport {
    pub width: u16,
    pub height: u16,
    pub sub_bits: u32,
    /// Guard band half-width in NDC units (an integer in [1, 2^15]).
    pub guard: i64,
    /// Whether every corner the rasterizer receives, inside the band or made by the clipper,
    /// lies in [−[`NARROW`], [`NARROW`]) subpixels on both axes: the points inside the band
    /// by its width, the clipper's corners (which its rounding may put a little beyond the
    /// band) by a clamp in [`Viewport::project`].
    pub narrow: bool,
    /// Bound on `w` for the fast projection: below it, and below 2^27, `(guard + 1)·w` fits
    /// 31 bits (and `2w < 2^28`, as `project_on_screen` requires).
    fast_w: i64,
    /// Bound on `w` below which the fast projection's x and y numerators, at most
    /// `(2k + 1)·w` for `k` the width or height in subpixels, fit 32 bits; 0 where
    /// `k ≥ 2^14` (its 16-bit reciprocal path needs `2k < 2^15`).
    fast32_w: u32,
}

impl Viewport {
    /// A viewport; `width·2^sub_bits` and `height·2^sub_bits` must be at most 2¹⁵ (checked
    /// by the caller).
    pub fn new(width: u16, height: u16, sub_bits: u32) -> Viewport {
        let side = i64::from(width.max(height)) << sub_bits;
        let narrow = fits_narrow(width, height, sub_bits);
        let guard = if narrow {
            // A point with |x_ndc| ≤ guard projects to at most floor((guard + 1)·side/2 + 1/2)
            // subpixels (and at least −(guard − 1)·side/2): the widest such band with
            // (guard + 1)·side ≤ 2^14 − 4 keeps it at most 2^13 − 2, inside [−2^13, 2^13).
            // `side` ≤ NARROW_SIDE makes it at least 1.
            (2 * i64::from(NARROW) - 4) / side.max(1) - 1
        } else {
            // The guard band keeps |x_ndc| ≤ guard so that subpixel coordinates stay within
            // ±(guard + 1)·W/2·S ≤ 2^16: edge-function products then fit 64 bits with room.
            ((1i64 << 15) / (side / 2).max(1)).max(1)
        };
        Viewport {
            width,
            height,
            sub_bits,
            guard,
            narrow,
            fast_w: ((1i64 << 31) / (guard + 2)).min(1 << 27),
            fast32_w: {
                let k = u64::from(width.max(height)) << sub_bits;
                if k < 1 << 14 {
                    ((1u64 << 32) / (2 * k + 1)) as u32
                } else {
                    0
                }
            },
        }
    }

    /// The outcode of a clip-space point.
    #[inline]
    pub fn outcode(&self, c: &[i64; 4]) -> u8 {
        let [x, y, z, w] = *c;
        let g = self.guard_times(w);
        let mut o = 0;
        if z < -w {
            o |= NEAR;
        }
        if z > w {
            o |= FAR;
        }
        if x < -g {
            o |= GUARD_LEFT;
        }
        if x > g {
            o |= GUARD_RIGHT;
        }
        if y < -g {
            o |= GUARD_BOTTOM;
        }
        if y > g {
            o |= GUARD_TOP;
        }
        if x < -w {
            o |= OFF_LEFT;
        }
        if x > w {
            o |= OFF_RIGHT;
        }
        o
    }

    /// `guard · w` without a 64-bit multiply call when `w` fits 32 bits (the guard is at
    /// most 2^15).
    #[inline(always)]
    fn guard_times(&self, w: i64) -> i64 {
        match to_i32(w) {
            Some(w) => mul_small(w, self.guard as u32),
            None => self.guard * w,
        }
    }

    /// The outcode of a clip-space point and, if it lies inside the guard band and the depth
    /// range, its [`Viewport::project`]ion (the default vertex where that gives `None`).
    ///
    /// Points on the screen and in the depth range with `w` in `[2, fast_w)` take the 32-bit
    /// [`Viewport::project_on_screen`]; the others (off the screen: a few per frame, none in
    /// S1) the three divisions of `project`.
    #[inline(always)]
    pub fn code_and_screen(&self, c: &[i64; 4]) -> (u8, ScreenVertex<0>) {
        let [x, y, z, w] = *c;
        // On screen and in the depth range, |x|, |y|, |z| ≤ w sets no bit (the guard is at
        // least 1): three comparisons instead of eight, and 32-bit projection.
        // With w in [2, fast_w): v fits i32 and −w ≤ v ≤ w, in 32-bit operations.
        let w32 = w as i32;
        let within = |v: i64| {
            let v32 = v as i32;
            i64::from(v32) == v && (v32.wrapping_add(w32) as u32) <= (2 * w32) as u32
        };
        let fast = (w.wrapping_sub(2) as u64) < (self.fast_w - 2) as u64;
        if fast && within(x) && within(y) && within(z) {
            if let Some(s) = self.project_on_screen(x as i32, y as i32, z as i32, w as i32) {
                return (0, s);
            }
        }
        self.code_and_screen_slow(c)
    }

    /// [`Viewport::code_and_screen`] of clip coordinates that fit `i32` (from
    /// [`Mat4::perspective_clip32`](crate::transform::Mat4::perspective_clip32)): the same
    /// tests in 32-bit operations.
    #[inline(always)]
    pub fn code_and_screen32(&self, c: [i32; 4]) -> (u8, ScreenVertex<0>) {
        let [x, y, z, w] = c;
        let within = |v: i32| (v.wrapping_add(w) as u32) <= (w.wrapping_mul(2)) as u32;
        let fast = (w.wrapping_sub(2) as u32) < (self.fast_w - 2) as u32;
        if fast && within(x) && within(y) && within(z) {
            if let Some(s) = self.project_on_screen(x, y, z, w) {
                return (0, s);
            }
        }
        self.code_and_screen_slow(&c.map(i64::from))
    }

    /// [`Viewport::code_and_screen`] of a point that its fast path does not take: out of line,
    /// so that its callers (one per vertex-stage loop) share one copy. Its projection is the
    /// clipper's (`project_clip`): a shared-reciprocal projection for off-screen points inside
    /// the guard band, exact too, cost 1 KB of flash on the M0 for a few hundred instructions
    /// per such vertex.
    #[inline(never)]
    pub(crate) fn code_and_screen_slow(&self, c: &[i64; 4]) -> (u8, ScreenVertex<0>) {
        let code = self.outcode(c);
        if code & CLIP_PLANES != 0 {
            return (code, ScreenVertex::default());
        }
        let screen = self.project_clip(c).unwrap_or_default();
        (code, screen)
    }

    /// [`Viewport::project`] of a point with `|x|, |y|, |z| ≤ w` and `w` in `[2, fast_w)`;
    /// `None` (never, by the bounds below) where an estimate is not settled by its remainder.
    ///
    /// The numerators `a·K + w` (`a` in `[0, 2w]`, `K` the width or height in subpixels or
    /// `Z_MAX`) lie in `[0, D·(K + 1))` for `D = 2w`: shifted right by `t = b − 3` (`D` has
    /// `b` bits) they stay below `2^(log2 K + 4)` ≤ `2^26`, so that a reciprocal off by a few
    /// units of its 2^30 (`recip_near`) moves an estimate by less than 2^-2: with the
    /// dropped low bits (< 1/4) and the truncations each estimate is off by at most one,
    /// which one remainder step either way corrects, in wrapping 32-bit arithmetic (the
    /// remainder lies in `[−D, 2D)`, `D < 2^28`).
    #[inline(always)]
    fn project_on_screen(&self, x: i32, y: i32, z: i32, w: i32) -> Option<ScreenVertex<0>> {
        let hw = u32::from(self.width) << self.sub_bits;
        let hh = u32::from(self.height) << self.sub_bits;
        let d = (2 * w) as u32;
        let b = bit_length(d);
        let t = b - 3;
        let r = recip_near(d, b);
        let w = w as u32;
        // a ≤ 2w < 2^28 and k < 2^23: a·k + w < 2^51.
        let div = |n: u64| -> Option<i32> {
            let e = mul_hi(shr_low(n as i64, t) as u32, r);
            let mut rem = (n as u32).wrapping_sub(e.wrapping_mul(d)) as i32;
            let mut q = e as i32;
            if rem < 0 {
                rem = rem.wrapping_add(d as i32);
                q -= 1;
            } else if rem >= d as i32 {
                rem -= d as i32;
                q += 1;
            }
            (0..d as i32).contains(&rem).then_some(q)
        };
        let (ax, ay, az) = (
            (x + w as i32) as u32,
            (w as i32 - y) as u32,
            (z + w as i32) as u32,
        );
        let (sx, sy) = if w < self.fast32_w && !SLOW_MUL64 {
            // One hardware division each (a single instruction on the M4 and RV32IM).
            (((ax * hw + w) / d) as i32, ((ay * hh + w) / d) as i32)
        } else if w < self.fast32_w {
            // a·k + w ≤ (2k + 1)·w < 2^32: 32-bit numerators, and quotients below 2^14 from
            // a 16-bit reciprocal: r within 16 units of 2^(b+29)/d makes r16 at most
            // 2^(b+15)/d and less than one below it. With a' = n >> (b − 1) ≤ 2k < 2^15 the
            // estimate (a'·r16) >> 16 is below n/d by less than 2^(b−1)/d + a'/2^16 + 1 < 2.6:
            // two remainder steps settle it (the check below stands guard).
            let r16 = r.saturating_sub(16) >> 14;
            let div32 = |n: u32| div_r16(n, d, b, r16).map(|q| q as i32);
            (div32(ax * hw + w)?, div32(ay * hh + w)?)
        } else {
            // One copy of the 64-bit division for both (a loop; unrolled it was 36 to 64
            // bytes more on the M0): taken only beyond w = 2^32/(2k + 1) (8.5 at 240 pixels
            // and 4 subpixel bits), for a few instructions of loop per such vertex.
            let mut q = [0; 2];
            for (q, (a, k)) in q.iter_mut().zip([(ax, hw), (ay, hh)]) {
                *q = div(mul_u16(a, k) + u64::from(w))?;
            }
            (q[0], q[1])
        };
        // In [0, Z_MAX] already: no clamp.
        let zz = div_z::<SLOW_MUL64>(az, w, d, b, r)?;
        Some(ScreenVertex {
            x: sx,
            y: sy,
            z: zz,
            w: w as i32,
            attrs: [],
        })
    }

    /// Signed distance to plane `bit` (inside ≥ 0).
    fn distance(&self, c: &[i64; 4], bit: u8) -> i64 {
        let [x, y, z, w] = *c;
        let g = self.guard * w;
        match bit {
            NEAR => z + w,
            FAR => w - z,
            GUARD_LEFT => x + g,
            GUARD_RIGHT => g - x,
            GUARD_BOTTOM => y + g,
            _ => g - y,
        }
    }

    /// Projects a clip-space point inside the guard band and depth range to the screen.
    /// `None` if `w ≤ 0` (possible only for degenerate projections).
    ///
    /// A point inside the band projects inside it, into the narrow domain where the band is
    /// narrow. A corner the clipper made, rounded in clip space, lies beyond the planes it was
    /// cut by (and those its neighbours were) by less than `guard + 1` units of 2^-16 per
    /// cut, so that it projects at most `(guard + 1)·side/2·(1 + 6/w)` subpixels from the
    /// origin (`w` in those units, at least 1): a small fraction of a subpixel beyond the band
    /// for `w` of 1 and more, far beyond it only for a `w` near 0 (within i32 still). The
    /// clamp keeps such a corner in the narrow domain, and moves no other.
    #[inline(always)]
    pub fn project<const N: usize>(&self, v: &ClipVertex<N>) -> Option<ScreenVertex<N>> {
        let mut s = self.project_clip(&v.clip)?;
        if self.narrow {
            s.x = s.x.clamp(-NARROW, NARROW - 1);
            s.y = s.y.clamp(-NARROW, NARROW - 1);
        }
        Some(ScreenVertex {
            x: s.x,
            y: s.y,
            z: s.z,
            w: s.w,
            attrs: v.attrs,
        })
    }

    /// [`Viewport::project`] of the position alone: out of line, so that the vertex stage's
    /// slow path and the clipper share one copy of its three 64-bit divisions.
    #[inline(never)]
    fn project_clip(&self, c: &[i64; 4]) -> Option<ScreenVertex<0>> {
        if c[3] <= 0 {
            return None;
        }
        // A common shift brings w below 2^31 (at least 2^30, where there is one); the ratios
        // do not change.
        let s = (64 - c[3].leading_zeros()).saturating_sub(31);
        let [x, y, z, w] = c.map(|v| v >> s);
        let hw = i64::from(self.width) << self.sub_bits; // W·S
        let hh = i64::from(self.height) << self.sub_bits;
        // Round to nearest: floor((2n + d) / 2d) for n = (x + w)·W·S/2, d = w. In a loop, one
        // copy of the division and its floor (unrolled, three: 40 bytes more on the M0);
        // any value to start with (a zero was a memset call).
        let mut q = [w; 3];
        for (q, (a, k)) in q
            .iter_mut()
            .zip([(x + w, hw), (w - y, hh), (z + w, i64::from(Z_MAX))])
        {
            *q = (a * k + w).div_euclid(2 * w);
        }
        let [sx, sy, zz] = q;
        Some(ScreenVertex {
            x: sx as i32,
            y: sy as i32,
            z: zz.clamp(0, i64::from(Z_MAX)) as i32,
            w: c[3].clamp(1, i64::from(i32::MAX)) as i32,
            attrs: [],
        })
    }
}

/// The low 32 bits of `v >> s` for `s` in 0..32, from the halves of `v` (a variable 64-bit
/// shift is a library call on the M0).
#[inline(always)]
fn shr_low(v: i64, s: u32) -> i32 {
    let (lo, hi) = (v as u32, (v >> 32) as u32);
    // (hi << 1) << (31 − s) is hi << (32 − s), and 0 for s = 0.
    ((lo >> s) | ((hi << 1) << (31 - s))) as i32
}

/// `floor(n / d)` for `d` of `b` bits and `n / 2^(b−1) < 2^15`, from `r16`, at most
/// `2^(b+15)/d` and less than one below it (see `project_on_screen`); `None` if two
/// remainder steps do not settle the estimate (they do within that domain).
#[inline(always)]
fn div_r16(n: u32, d: u32, b: u32, r16: u32) -> Option<u32> {
    let mut q = ((n >> (b - 1)) * r16) >> 16;
    let mut rem = n.wrapping_sub(q.wrapping_mul(d));
    for _ in 0..2 {
        if rem >= d {
            rem -= d;
            q += 1;
        }
    }
    (rem < d).then_some(q)
}

/// `floor((a·Z_MAX + w) / d)` for `d = 2w` of `b` bits (3..=28) and `a` in `[0, d]` (the
/// depth of `project_on_screen`), from `r` within 16 units of `2^(b+29)/d` (`recip_near`);
/// `None` if one remainder step either way does not settle the estimate (it does, by the
/// bound below; `depth_division_settles` checks it over the domain).
///
/// The quotient is `floor(Z_MAX·a/d + 1/2)` (`w/d = 1/2`). With `e ≈ 2^28·a/d` and
/// `Z_MAX = (2^16 − 1)·2^6`, `Z_MAX·a/d + 1/2 = (e − e/2^16 + 2^5)/2^6`: no product but `e`.
/// `a·2^(31−b) < 2^31` (as `a < 2^b`), and its high product with `r` is `a·r/2^(b+1)`:
/// `r`'s relative error below 2^-25 (r ≥ 2^29) moves it by less than 2^28·2^-25 = 8, the
/// truncations by at most 2 (`mul_hi_approx`), the floor of `e/2^16` by 1: the estimate is
/// off by less than 11/2^6 < 1/5 before its floor, so within one of the quotient. The
/// remainder `N − q·d` then lies in `[−d, 2d)` with `|2d| < 2^29`: its low 32 bits, from the
/// numerator's low 32 bits (one wrapping product), are its value. Where 64-bit products are
/// calls, this replaced a 64-bit numerator, a 64-bit shift and a 64-bit product (about 45
/// instructions a vertex on the M0).
#[inline(always)]
fn div_z<const SPLIT: bool>(a: u32, w: u32, d: u32, b: u32, r: u32) -> Option<i32> {
    let e = mul_hi_approx::<SPLIT>(a << (31 - b), r);
    let mut q = (e + (1 << 5) - (e >> 16)) >> 6;
    let n = a.wrapping_mul(Z_MAX as u32).wrapping_add(w);
    let mut rem = n.wrapping_sub(q.wrapping_mul(d)) as i32;
    if rem < 0 {
        rem = rem.wrapping_add(d as i32);
        q = q.wrapping_sub(1);
    } else if rem >= d as i32 {
        rem -= d as i32;
        q += 1;
    }
    (0..d as i32).contains(&rem).then_some(q as i32)
}

/// `floor(a · b / 2^32)` or up to 2 below it, for `a < 2^31` and `b < 2^30 + 2^16`: exact with
/// the 64-bit product, else from three 16-bit products (the low one dropped, which costs at
/// most 1, the carry of the two middle ones' low halves at most 1 more). With `ah < 2^15`,
/// `bh ≤ 2^14`: `ah·bl < 2^31` and `al·bh < 2^30`, their sum fits `u32`.
#[inline(always)]
fn mul_hi_approx<const SPLIT: bool>(a: u32, b: u32) -> u32 {
    if SPLIT {
        let (ah, al) = (a >> 16, a & 0xFFFF);
        let (bh, bl) = (b >> 16, b & 0xFFFF);
        ah * bh + ((ah * bl + al * bh) >> 16)
    } else {
        ((u64::from(a) * u64::from(b)) >> 32) as u32
    }
}

/// `a · b` for `b < 2^16`, exact; two 32-bit products where 64-bit ones are calls.
#[inline(always)]
fn mul_small(a: i32, b: u32) -> i64 {
    if SLOW_MUL64 {
        mul_small_split(a, b)
    } else {
        i64::from(a) * i64::from(b)
    }
}

#[inline(always)]
fn mul_small_split(a: i32, b: u32) -> i64 {
    // |a >> 16| ≤ 2^15 and (a & 0xFFFF) < 2^16: both products fit their types.
    (i64::from((a >> 16) * b as i32) << 16) + i64::from((a & 0xFFFF) as u32 * b)
}

/// `a · k` for `a < 2^28`, `k ≤ 2^15`, exact: two 32-bit products where 64-bit ones are calls.
#[inline(always)]
fn mul_u16(a: u32, k: u32) -> u64 {
    if SLOW_MUL64 {
        (u64::from((a >> 16) * k) << 16) + u64::from((a & 0xFFFF) * k)
    } else {
        u64::from(a) * u64::from(k)
    }
}

/// `floor(a · b / 2^32)` for `a < 2^26`, `b < 2^31`, exact; from 16-bit halves where 64-bit
/// products are calls: with `m = ah·bl + al·bh` (< 2^26 + 2^31) and `l = al·bl`,
/// `a·b = ah·bh·2^32 + m·2^16 + l`, whose floor by 2^32 is `ah·bh + floor((m + floor(l/2^16))
/// / 2^16)`, the sum below 2^32.
#[inline(always)]
fn mul_hi(a: u32, b: u32) -> u32 {
    if SLOW_MUL64 {
        let (ah, al) = (a >> 16, a & 0xFFFF);
        let (bh, bl) = (b >> 16, b & 0xFFFF);
        ah * bh + ((ah * bl + al * bh + ((al * bl) >> 16)) >> 16)
    } else {
        ((u64::from(a) * u64::from(b)) >> 32) as u32
    }
}

/// `floor(2^(b + 29) / d)` for `d` of `b` bits (3..=28) to within a few units of 2^30: a
/// table estimate and one Newton step, without a division (`project_on_screen` needs no more).
#[inline(always)]
fn recip_near(d: u32, b: u32) -> u32 {
    recip_near_with::<SLOW_MUL64>(d, b)
}

/// [`recip_near`] with the split product (`SPLIT`) or the 64-bit one.
#[inline(always)]
fn recip_near_with<const SPLIT: bool>(d: u32, b: u32) -> u32 {
    // With dn = d·2^(32−b) in [2^31, 2^32), 2^(b+29)/d = 2^61/dn ≈ x0 (table, relative error
    // below 2^-13), and the Newton step x0·(1 + ε), ε = (2^61 − dn·x0)/2^61, takes its error
    // term in units of 2^31 (below 2^17 in magnitude): constant shifts only.
    let dn = d << (32 - b);
    let x0 = recip_q24(dn >> 16) << 6;
    let p = if SPLIT {
        mul_hi31_split(dn, x0)
    } else {
        ((u64::from(dn) * u64::from(x0)) >> 31) as u32
    };
    let e = (1u32 << 30).wrapping_sub(p) as i32;
    let step = if SPLIT {
        // x0·e/2^30 from x0's top 15 bits and e/2: x0 ≤ 2^30 and |e| < 2^17 keep the product
        // below 2^31, and the dropped bits cost under 5 units (a 64-bit product is a call).
        ((x0 >> 15) as i32 * (e >> 1)) >> 14
    } else {
        (mul_wide(x0 as i32, e) >> 30) as i32
    };
    (x0 as i32).wrapping_add(step) as u32
}

/// `floor(a · b / 2^31)` for `b ≤ 2^30` and a product below 2^62, to within one, from 16-bit
/// halves (each partial sum halved so that it fits 32 bits).
#[inline(always)]
fn mul_hi31_split(a: u32, b: u32) -> u32 {
    let (ah, al) = (a >> 16, a & 0xFFFF);
    let (bh, bl) = (b >> 16, b & 0xFFFF);
    // ah·bl < 2^32, al·bh ≤ 2^30: the halves' sum is below 2^31 + 2^29 + 2^15.
    let m = ((ah * bl) >> 1) + ((al * bh) >> 1) + ((al * bl) >> 17);
    ((ah * bh) << 1) + (m >> 14)
}

/// The most vertices a clipped triangle can have: 3 plus one per clipping plane.
pub(crate) const MAX_POLY: usize = 9;

/// The crossing of the edge from `a` (inside, distance `da`) to `b` (distance `db`), its
/// attributes interpolated if `attrs` (else left at 0).
fn lerp<const N: usize>(
    a: &ClipVertex<N>,
    b: &ClipVertex<N>,
    da: i64,
    db: i64,
    attrs: bool,
) -> ClipVertex<N> {
    // t = da / (da − db) in (0, 1]; computed from the inside vertex `a` so that an edge shared
    // by two triangles is cut at the same point in both.
    let den = da - db;
    let t = |va: i64, vb: i64| lerp_value(va, vb, da, den);
    let mut out = ClipVertex {
        clip: [0; 4],
        attrs: [0; N],
    };
    for i in 0..4 {
        out.clip[i] = t(a.clip[i], b.clip[i]);
    }
    for i in 0..N {
        if attrs {
            out.attrs[i] = t(i64::from(a.attrs[i]), i64::from(b.attrs[i])) as i32;
        }
    }
    out
}

/// `va + (vb − va)·da/den` for `0 ≤ da ≤ den`, `den > 0`, the quotient truncated as `i128`
/// division truncates it; the product fits i64 because clip coordinates are at most 2^47
/// and da/den ≤ 1 is applied by division. Out of line: inlined for each of a vertex's values
/// it was most of the clipper's flash (2 KB of the 4 a Gouraud firmware spent on clipping),
/// for a call per value on the rare clipped triangle.
#[inline(never)]
fn lerp_value(va: i64, vb: i64, da: i64, den: i64) -> i64 {
    let d = vb - va;
    let (q, r) = (d / den, d % den);
    // |r| < den: the remainder's share, truncated towards zero like the quotient.
    let f = mul_div(r.unsigned_abs(), da as u64, den as u64) as i64;
    va + q * da + if r < 0 { -f } else { f }
}

/// `floor(a·b / c)` for `a < c`, `b ≤ c`, `0 < c < 2^63`, exactly (the result is below `c`).
/// Where the product fits 64 bits (clip coordinates and colours almost always), one 64-bit
/// division; else one remainder step per bit of the smaller factor, in 64-bit additions. This
/// replaced `i128` arithmetic, whose inlined multiply and division were 700 bytes on the M0.
fn mul_div(a: u64, b: u64, c: u64) -> u64 {
    let (a, b) = if a < b { (b, a) } else { (a, b) };
    if a.leading_zeros() + b.leading_zeros() >= 64 {
        return a * b / c;
    }
    // Invariant: (the bits of b taken so far)·a = q·c + r with r < c; r + a and 2r stay below
    // 2c < 2^64.
    let (mut q, mut r) = (0u64, 0u64);
    for i in (0..64 - b.leading_zeros()).rev() {
        q <<= 1;
        r <<= 1;
        if r >= c {
            r -= c;
            q += 1;
        }
        if (b >> i) & 1 == 1 {
            r += a;
            if r >= c {
                r -= c;
                q += 1;
            }
        }
    }
    q
}

/// The attributes of a guard-band crossing for screen-linear interpolation: at the crossing's
/// parameter along the projected edge, `s = t·w_b / w(t)` for the clip-space parameter `t`, or
/// `da·w_b / (da·w_b − db·w_a)`. The guard band is invisible only so: a screen-linear
/// attribute is affine over the projected polygon, and a corner on its edge at the clip-space
/// `t` would bend it (up to 3 levels on a close-up floor of the worst-case suite, #420). The
/// near and far crossings keep `t` (the polygon there is what the model interpolates over, as
/// OpenGL clips), and so does perspective-correct interpolation, which is exact at `t`.
fn screen_lerp<const N: usize>(
    a: &ClipVertex<N>,
    b: &ClipVertex<N>,
    da: i64,
    db: i64,
    mut out: ClipVertex<N>,
) -> ClipVertex<N> {
    let (wa, wb) = (a.clip[3], b.clip[3]);
    if wa <= 0 || wb <= 0 {
        return out;
    }
    // Both products are below 2^94; brought to 62 bits together, their ratio stays within
    // 2^-60 of the exact one.
    let num = wide_mul(da, wb);
    let den = num - wide_mul(db, wa);
    if num < 0 || den <= 0 {
        return out;
    }
    let shift = (128 - den.leading_zeros()).saturating_sub(62);
    let (num, den) = ((num >> shift) as i64, (den >> shift) as i64);
    if den == 0 {
        return out;
    }
    for i in 0..N {
        out.attrs[i] = lerp_value(i64::from(a.attrs[i]), i64::from(b.attrs[i]), num, den) as i32;
    }
    out
}

/// The exact product: out of line, so that the M0 links its four 64-bit products once.
#[inline(never)]
fn wide_mul(a: i64, b: i64) -> i128 {
    i128::from(a) * i128::from(b)
}

/// Two polygons' room for [`clip_polygon`], which clips from one into the other.
pub(crate) type ClipBuffers<const N: usize> = [[ClipVertex<N>; MAX_POLY]; 2];

/// Room for [`clip_polygon`].
pub(crate) fn clip_buffers<const N: usize>() -> ClipBuffers<N> {
    let v = ClipVertex {
        clip: [0; 4],
        attrs: [0; N],
    };
    [[v; MAX_POLY]; 2]
}

/// Clips the triangle against the planes in `planes` (outcode bits); returns the polygon, in
/// `bufs` (empty if fewer than three corners remain). `screen_linear`: the attributes will
/// be interpolated screen-linearly (see [`screen_lerp`] for what that changes at the guard
/// band). `attrs`: the attributes are read (else the crossings' are left at 0: flat shading
/// reads the unclipped triangle's, and a configuration fixed to it then links no attribute
/// interpolation). The planes clip from one buffer into the other, by index: with `heapless`
/// vectors (a push's checks and its returned value, a vector's copy per plane) the clipper was
/// about 300 bytes more on the M0. Out of line: [`clip_convex`] calls it twice.
#[inline(never)]
pub(crate) fn clip_polygon<'b, const N: usize>(
    vp: &Viewport,
    tri: [ClipVertex<N>; 3],
    planes: u8,
    screen_linear: bool,
    attrs: bool,
    bufs: &'b mut ClipBuffers<N>,
) -> &'b [ClipVertex<N>] {
    let [a, b] = bufs;
    a[..3].copy_from_slice(&tri);
    let (mut n, mut in_a) = (3, true);
    for bit in [NEAR, FAR, GUARD_LEFT, GUARD_RIGHT, GUARD_BOTTOM, GUARD_TOP] {
        if planes & bit == 0 {
            continue;
        }
        let screen = screen_linear && bit & (NEAR | FAR) == 0;
        // n ≤ MAX_POLY (see `clip_plane`): `get` takes every corner.
        let (src, dst) = if in_a { (&*a, &mut *b) } else { (&*b, &mut *a) };
        n = clip_plane(vp, src.get(..n).unwrap_or(&[]), dst, bit, screen, attrs);
        in_a = !in_a;
        if n < 3 {
            return &[];
        }
    }
    let out: &[ClipVertex<N>] = if in_a { a } else { b };
    out.get(..n).unwrap_or(&[])
}

/// Clips the triangle by `planes` as [`clip_polygon`] does and hands `piece` each convex
/// polygon to draw: one where only the near and far planes, or only the guard planes, cut it.
/// Where both do, the guard planes cut each triangle of the fan `0, i, i + 1` of the polygon
/// the near and far planes leave: that fan defines the screen-linear attributes there
/// (docs/raster-model.md), and cut triangle by triangle at the guard band it stays the one
/// drawn (a triangle's guard crossings carry its own affine values, see [`screen_lerp`]); cut
/// as a whole, its diagonals changed with the band, 10 levels on a grazing floor of the
/// worst-case suite once the band came near the screen. Out of line and through `dyn`: one
/// copy for both of its callers' passes.
#[inline(never)]
pub(crate) fn clip_convex<const N: usize>(
    vp: &Viewport,
    tri: [ClipVertex<N>; 3],
    planes: u8,
    screen_linear: bool,
    attrs: bool,
    piece: &mut dyn FnMut(&[ClipVertex<N>]),
) {
    let mut bufs = clip_buffers();
    let depth = planes & (NEAR | FAR);
    if depth == 0 || planes == depth {
        piece(clip_polygon(
            vp,
            tri,
            planes,
            screen_linear,
            attrs,
            &mut bufs,
        ));
        return;
    }
    // The near and far planes add at most two corners.
    let mut fan = [tri[0]; 5];
    let poly = clip_polygon(vp, tri, depth, screen_linear, attrs, &mut bufs);
    let n = poly.len().min(fan.len());
    fan[..n].copy_from_slice(&poly[..n]);
    for i in 1..n.saturating_sub(1) {
        let t = [fan[0], fan[i], fan[i + 1]];
        piece(clip_polygon(
            vp,
            t,
            planes & !depth,
            screen_linear,
            attrs,
            &mut bufs,
        ));
    }
}

/// One plane of [`clip_polygon`]: the corners of `src` clipped by plane `bit` into `dst`;
/// returns their number. Out of line, so that it is linked once for both directions, and
/// with distinct buffers as arguments, which a corner's copy needs to be a `memcpy` (with the
/// buffers swapped in place it was a `memmove`, 1.3 KB of builtins otherwise unlinked).
#[inline(never)]
fn clip_plane<const N: usize>(
    vp: &Viewport,
    src: &[ClipVertex<N>],
    dst: &mut [ClipVertex<N>; MAX_POLY],
    bit: u8,
    screen: bool,
    attrs: bool,
) -> usize {
    let cut = |a: &ClipVertex<N>, c: &ClipVertex<N>, da: i64, dc: i64| {
        let v = lerp(a, c, da, dc, attrs);
        if screen && attrs {
            screen_lerp(a, c, da, dc, v)
        } else {
            v
        }
    };
    // A convex polygon gains at most one corner per plane: `m` stays within MAX_POLY
    // (3 + the planes so far), and `get_mut` drops nothing in practice.
    let mut m = 0;
    let mut put = |v: ClipVertex<N>| {
        if let Some(slot) = dst.get_mut(m) {
            *slot = v;
            m += 1;
        }
    };
    let n = src.len();
    for (i, p) in src.iter().enumerate() {
        let q = &src[if i + 1 == n { 0 } else { i + 1 }];
        let (dp, dq) = (vp.distance(&p.clip, bit), vp.distance(&q.clip, bit));
        // One call of `cut` (from the inside corner): inlined here, so that a constant
        // `attrs` or `screen` of the caller's folds into it.
        let crossing = if dp >= 0 {
            put(*p);
            (dq < 0).then_some((p, q, dp, dq))
        } else {
            (dq >= 0).then_some((q, p, dq, dp))
        };
        if let Some((a, c, da, dc)) = crossing {
            put(cut(a, c, da, dc));
        }
    }
    m
}

#[cfg(test)]
mod narrow_tests;

#[cfg(test)]
mod tests {
    use super::*;

    use crate::math::test_rng::next;

    /// A guard-band crossing carries, for screen-linear interpolation, the attribute at its
    /// position along the projected edge (so the guard band changes no pixel's value), and
    /// for perspective-correct interpolation the one at its clip-space parameter; the near
    /// plane's crossing keeps the clip-space parameter either way.
    #[test]
    fn guard_crossings_interpolate_along_the_projected_edge() {
        let vp = Viewport::new(160, 160, 4);
        let one = 1i64 << 16;
        // From inside (x_ndc = 0, w = 3) to far beyond the right guard plane (x_ndc = 60,
        // w = 0.2): the attribute goes from 0 to 2^20.
        let a = ClipVertex {
            clip: [0, 0, 0, 3 * one],
            attrs: [0i32],
        };
        let b = ClipVertex {
            clip: [12 * one, 0, 0, one / 5],
            attrs: [1 << 20],
        };
        let tri = [a, b, a];
        let cut = |linear: bool| {
            let mut bufs = clip_buffers();
            let out = clip_polygon(&vp, tri, GUARD_RIGHT, linear, true, &mut bufs);
            let v = *out.iter().find(|v| v.clip != a.clip).expect("a crossing");
            (v, vp.project(&v).expect("in front"))
        };
        let (v, sv) = cut(true);
        // Its screen x is on the guard plane: the share of the projected edge it covers.
        let sx = |c: &[i64; 4]| (c[0] as f64 / c[3] as f64 + 1.0) * 1280.0;
        let s = (f64::from(sv.x) - sx(&a.clip)) / (sx(&b.clip) - sx(&a.clip));
        let want = s * f64::from(1 << 20);
        assert!(
            (f64::from(v.attrs[0]) - want).abs() <= 2.0 + 2e-4 * want,
            "{} against {want}",
            v.attrs[0]
        );
        // The clip-space parameter would be far off: the crossing is most of the way along
        // the edge in clip space (w falls fast), a small part of it on the screen.
        let (p, _) = cut(false);
        let t = (p.clip[0] - a.clip[0]) as f64 / (b.clip[0] - a.clip[0]) as f64;
        assert!((f64::from(p.attrs[0]) - t * f64::from(1 << 20)).abs() <= 2.0);
        assert!(f64::from(p.attrs[0]) > 2.0 * want, "{} {want}", p.attrs[0]);
        // The near plane keeps the clip-space parameter in both modes.
        let c = ClipVertex {
            clip: [0, 0, -4 * one, 2 * one],
            attrs: [1 << 20],
        };
        for linear in [true, false] {
            let mut bufs = clip_buffers();
            let out = clip_polygon(&vp, [a, c, a], NEAR, linear, true, &mut bufs);
            let v = out.iter().find(|v| v.clip != a.clip).expect("a crossing");
            // z + w: 3 at a, −2 at c: t = 3/5.
            assert!((v.attrs[0] - (3 << 20) / 5).abs() <= 1, "{v:?}");
        }
    }

    /// The clipper's product-quotient against `u128` arithmetic, at every scale of its three
    /// operands (both of its paths) and at the ends of its domain, and the interpolated value
    /// against the `i128` expression it replaced.
    #[test]
    fn mul_div_is_exact() {
        let mut st = 5u64;
        let want = |a: u64, b: u64, c: u64| (u128::from(a) * u128::from(b) / u128::from(c)) as u64;
        let mut slow = 0;
        for i in 0..400_000u32 {
            let c = 1 + (next(&mut st) >> (1 + i % 63));
            let a = next(&mut st) % (c + 1);
            let b = (next(&mut st) >> (i % 64)) % (c + 1);
            assert_eq!(mul_div(a, b, c), want(a, b, c), "{a} {b} {c}");
            slow += usize::from(a.leading_zeros() + b.leading_zeros() < 64);
        }
        assert!(slow > 50_000, "{slow}");
        let top = (1u64 << 63) - 1;
        for (a, b, c) in [
            (top, top, top),
            (top - 1, top, top),
            (1, 1, 1),
            (0, top, top),
            (top, 0, top),
        ] {
            assert_eq!(mul_div(a, b, c), want(a, b, c), "{a} {b} {c}");
        }
        for i in 0..200_000u32 {
            let den = 1 + (next(&mut st) >> (1 + i % 63)) as i64;
            let da = (next(&mut st) % (den as u64 + 1)) as i64;
            let va = (next(&mut st) as i64) >> (16 + i % 48);
            let vb = (next(&mut st) as i64) >> (16 + (i / 7) % 48);
            let d = vb - va;
            let (q, r) = (d / den, d % den);
            let old = va + q * da + (r as i128 * da as i128 / den as i128) as i64;
            assert_eq!(lerp_value(va, vb, da, den), old, "{va} {vb} {da} {den}");
        }
    }

    /// The M0 forms of the products, which the host does not otherwise run.
    #[test]
    fn split_products_are_exact() {
        let mut st = 2u64;
        for i in 0..200_000u32 {
            let a = (next(&mut st) as i32) >> (i % 32);
            let b = (next(&mut st) as u32) >> (16 + i % 16);
            assert_eq!(
                mul_small_split(a, b),
                i64::from(a) * i64::from(b),
                "{a} {b}"
            );
            let v = a >> 3;
            assert_eq!(
                (i64::from(v) << 22) - (i64::from(v) << 6),
                i64::from(v) * i64::from(Z_MAX)
            );
        }
        for a in [i32::MIN, i32::MAX, -1, 0] {
            assert_eq!(mul_small_split(a, 65535), i64::from(a) * 65535);
        }
    }

    #[test]
    fn low_shift() {
        let mut st = 1u64;
        for _ in 0..100_000 {
            let v = next(&mut st) as i64 >> (next(&mut st) % 64);
            let s = (next(&mut st) % 32) as u32;
            assert_eq!(shr_low(v, s), (v >> s) as i32, "{v} {s}");
        }
    }

    /// The M0 forms of the products of `project_on_screen`.
    #[test]
    fn halves_are_exact() {
        let mut st = 4u64;
        for i in 0..200_000u32 {
            let a = next(&mut st) as u32 >> (6 + i % 26);
            let b = next(&mut st) as u32 >> 1;
            let want = ((u64::from(a) * u64::from(b)) >> 32) as u32;
            assert_eq!(mul_hi(a, b), want, "{a} {b}");
            let (a, b) = (a >> 2, b >> (9 + i % 23));
            let k = b >> 7;
            assert_eq!(mul_u16(a, k), u64::from(a) * u64::from(k));
        }
        for (a, b) in [
            ((1 << 26) - 1, (1 << 31) - 1),
            ((1 << 28) - 1, (1 << 23) - 1),
        ] {
            assert_eq!(
                mul_hi(a >> 2, b),
                ((u64::from(a >> 2) * u64::from(b)) >> 32) as u32
            );
        }
    }

    /// `mul_hi_approx` over its domain: the 64-bit form exact, the split one at most 2 below.
    #[test]
    fn approximate_high_product_is_within_two() {
        let mut st = 8u64;
        let amax = (1u32 << 31) - 1;
        let bmax = (1u32 << 30) + (1 << 16) - 1;
        let edges = [0, 1, 0xFFFF, 0x1_0000, 0x1_FFFF, 1 << 29, bmax, amax];
        let check = |a: u32, b: u32| {
            let want = ((u64::from(a) * u64::from(b)) >> 32) as u32;
            assert_eq!(mul_hi_approx::<false>(a, b), want, "{a} {b}");
            let split = mul_hi_approx::<true>(a, b);
            assert!(
                split <= want && want - split <= 2,
                "{a} {b}: {split} {want}"
            );
        };
        for a in edges {
            for b in edges {
                check(a.min(amax), b.min(bmax));
            }
        }
        for i in 0..500_000u32 {
            let a = (next(&mut st) as u32 >> (1 + i % 31)).min(amax);
            let b = (next(&mut st) as u32 >> (2 + i % 30)).min(bmax);
            check(a, b);
        }
    }

    /// `div_z` gives the exact depth quotient for every divisor scale of the fast projection
    /// (`d = 2w` of 3 to 28 bits), depths across `[0, d]` and its ends, from the reciprocal
    /// `recip_near` makes and from every one within its 16 units, split or not.
    #[test]
    fn depth_division_settles() {
        let mut st = 17u64;
        for b in 3..=28u32 {
            let lo = 1u32 << (b - 1);
            let check = |d: u32, a: u32, st: &mut u64| {
                let w = d / 2;
                let want = ((u64::from(a) * Z_MAX as u64 + u64::from(w)) / u64::from(d)) as i32;
                let exact = ((1u64 << (b + 29)) / u64::from(d)) as u32;
                let off = (next(st) % 33) as u32;
                let near = (exact + off).saturating_sub(16);
                for r in [
                    recip_near_with::<true>(d, b),
                    recip_near_with::<false>(d, b),
                    exact - 16,
                    exact + 16,
                    near,
                ] {
                    assert_eq!(div_z::<true>(a, w, d, b, r), Some(want), "{a} {d} {r}");
                    assert_eq!(div_z::<false>(a, w, d, b, r), Some(want), "{a} {d} {r}");
                }
            };
            for i in 0..40_000u32 {
                // Even divisors of b bits: the ends of the scale, then at random.
                let k = 2 * (i / 8 % 64) % lo;
                let d = match i % 8 {
                    0 => lo + k,
                    1 => 2 * lo - 2 - k,
                    _ => (lo | (next(&mut st) as u32 & (lo - 1))) & !1,
                };
                assert_eq!(32 - d.leading_zeros(), b);
                let a = match i % 5 {
                    0 => 0,
                    1 => d,
                    2 => d - (i % 3).min(d),
                    3 => d / 2 + i % 3,
                    _ => (next(&mut st) % (u64::from(d) + 1)) as u32,
                };
                check(d, a, &mut st);
            }
        }
    }

    /// The unsettled reciprocal stays within the few units `project_on_screen` allows.
    #[test]
    fn near_reciprocal_is_within_sixteen_units() {
        let mut st = 6u64;
        for b in 3..=28u32 {
            let lo = 1u32 << (b - 1);
            let span = lo;
            let check = |d: u32| {
                let want = (1i64 << (b + 29)) / i64::from(d);
                for got in [
                    recip_near_with::<false>(d, b),
                    recip_near_with::<true>(d, b),
                ] {
                    let got = i64::from(got);
                    assert!((got - want).abs() <= 16, "{d}: {got} {want}");
                }
                let dn = d << (32 - b);
                let x0 = recip_q24(dn >> 16) << 6;
                let exact = (u64::from(dn) * u64::from(x0)) >> 31;
                let split = u64::from(mul_hi31_split(dn, x0));
                assert!(exact - split <= 1, "{dn} {x0}");
            };
            for k in 0..span.min(4096) {
                check(lo + k);
                check(lo + span - 1 - k);
            }
            for _ in 0..20_000 {
                check(lo | (next(&mut st) as u32 & (span - 1)));
            }
        }
    }

    /// The on-screen fast path settles every point it takes (no fallback), over every scale
    /// of `w`, and gives `project`'s values.
    #[test]
    fn on_screen_projection_always_settles() {
        let mut st = 12u64;
        for vp in [
            Viewport::new(240, 240, 4),
            Viewport::new(2048, 16, 4),
            Viewport::new(1, 1, 8),
            Viewport::new(16384, 3, 1),
        ] {
            for i in 0..300_000u32 {
                let w = (2 + (next(&mut st) >> (36 + i % 28)) as i64).min(vp.fast_w - 1);
                let w = if i % 7 == 0 {
                    vp.fast_w - 1 - (i as i64 % 3)
                } else {
                    w
                };
                let c = |st: &mut u64| (next(st) % (2 * w as u64 + 1)) as i64 - w;
                let (x, y, z) = (c(&mut st), c(&mut st), c(&mut st));
                let p = [x, y, z, w];
                let got = vp.project_on_screen(x as i32, y as i32, z as i32, w as i32);
                let want = vp.project(&ClipVertex { clip: p, attrs: [] });
                assert_eq!(got, want, "{p:?} {vp:?}");
                assert_eq!(vp.outcode(&p), 0);
            }
        }
    }

    /// The 16-bit reciprocal division of the M0's fast projection settles every numerator
    /// of its domain, from the M0's reciprocal, at every scale of `w` and every size.
    #[test]
    fn small_division_settles() {
        let mut st = 21u64;
        for k in [1u32, 239, 3840, 5120, (1 << 14) - 1] {
            let fast32_w = ((1u64 << 32) / (2 * u64::from(k) + 1)) as u32;
            for i in 0..200_000u32 {
                let w = (2 + (next(&mut st) >> (34 + i % 30)) as u32).min(fast32_w - 1);
                let w = if i % 5 == 0 { fast32_w - 1 - i % 3 } else { w };
                let d = 2 * w;
                let b = 32 - d.leading_zeros();
                let r16 = recip_near_with::<true>(d, b).saturating_sub(16) >> 14;
                let a = match i % 3 {
                    0 => 0,
                    1 => d,
                    _ => (next(&mut st) % (u64::from(d) + 1)) as u32,
                };
                let n = a * k + w;
                assert_eq!(div_r16(n, d, b, r16), Some(n / d), "{n} {d} {k}");
            }
        }
    }

    /// The outcode and projection (the on-screen fast path, else the three divisions) against
    /// `outcode` and `project`, over every scale of `w` and points across the guard band, the
    /// depth range and beyond them.
    #[test]
    fn project_point_equals_project() {
        let mut st = 11u64;
        for vp in [
            Viewport::new(240, 240, 4),
            Viewport::new(320, 200, 6),
            Viewport::new(1, 1, 1),
            Viewport::new(4096, 16, 3),
        ] {
            for i in 0..300_000u32 {
                let w = match i % 4 {
                    0 => (next(&mut st) % 64) as i64 - 8,
                    1 => (next(&mut st) >> (34 + i % 30)) as i64,
                    2 => (1i64 << (i % 32)) + (next(&mut st) % 3) as i64 - 1,
                    _ => (next(&mut st) >> 36) as i64,
                };
                let span = |st: &mut u64| {
                    let g = (vp.guard + 2) * w.abs().max(1);
                    let r = (next(st) % (2 * g as u64 + 1)) as i64 - g;
                    // Beyond the guard band too, as far as `project`'s products stay in range.
                    if next(st).is_multiple_of(8) && r.unsigned_abs() < 1 << 20 {
                        r << (next(st) % 20)
                    } else {
                        r
                    }
                };
                // Depth within twice the range either side (project's own domain is the range).
                let dz = 2 * w.abs().max(1);
                let z = (next(&mut st) % (2 * dz as u64 + 1)) as i64 - dz;
                let c = [span(&mut st), span(&mut st), z, w];
                let code = vp.outcode(&c);
                let want = if code & CLIP_PLANES == 0 {
                    vp.project(&ClipVertex { clip: c, attrs: [] })
                        .unwrap_or_default()
                } else {
                    ScreenVertex::default()
                };
                assert_eq!(vp.code_and_screen(&c), (code, want), "{c:?} {vp:?}");
                if c.iter().all(|&v| i32::try_from(v).is_ok()) {
                    let c32 = c.map(|v| v as i32);
                    assert_eq!(vp.code_and_screen32(c32), (code, want), "{c:?} {vp:?}");
                }
            }
            // The corners of the guard band and the depth range, at every scale of w and
            // around the fast path's limit.
            let ws =
                (1..40)
                    .map(|k| 1i64 << k)
                    .chain([2, 3, vp.fast_w - 1, vp.fast_w, vp.fast_w + 1]);
            for w0 in ws {
                for w in [w0 - 1, w0, w0 + 1] {
                    let g = vp.guard * w;
                    for c in [
                        [g, -g, w, w],
                        [-g, g, -w, w],
                        [g - 1, g, 0, w],
                        [-g + 1, -g, w - 1, w],
                        [0, 0, -w + 1, w],
                    ] {
                        let want = vp
                            .project(&ClipVertex { clip: c, attrs: [] })
                            .unwrap_or_default();
                        assert_eq!(vp.code_and_screen(&c), (vp.outcode(&c), want), "{c:?}");
                        if c.iter().all(|&v| i32::try_from(v).is_ok()) {
                            let c32 = c.map(|v| v as i32);
                            assert_eq!(vp.code_and_screen32(c32), (vp.outcode(&c), want));
                        }
                    }
                }
            }
        }
    }
}
