//! Rows and spans: the loop over a triangle's rows and the per-pixel loops, with the shadings
//! whose pixels need no lighting (flat and Gouraud).

use super::plane::{Plane, Stepper, Track};
use super::setup::Edge;
use super::walk::Spans;
use super::{RasterCfg, Shade, F};
use crate::clip::Z_FRAC;
use crate::target::{DepthBuffer, Pixel, Target};

#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn rows_loop<
    R: RasterCfg,
    const N: usize,
    T: Target,
    S: Shade<N, T::Pixel>,
    A: Stepper<N>,
>(
    cfg: &R,
    row_lo: i64,
    width: i32,
    halves: &[(i64, i64, Option<Edge>, Option<Edge>); 2],
    zplane: &Plane,
    st: &mut A,
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let mut zt = Track::new(zplane);
    // Rows lie within the target's (u16) rows: i32 throughout, no 64-bit counter. Every row
    // steps the planes from the previous row's start, the first from x = 0 one row up, so
    // that the loop has no first-row case.
    let y0 = row_lo as i32;
    zt.row(zplane, 0, y0 - 1, 0, true);
    st.row(0, y0 - 1, 0, true);
    let mut prev = 0i32;
    let (mut cur_l, mut cur_r) = (None, None);
    for &(from, to, left, right) in halves {
        cur_l = left.or(cur_l);
        cur_r = right.or(cur_r);
        let (Some(l), Some(r)) = (cur_l.as_mut(), cur_r.as_mut()) else {
            continue;
        };
        for y in from as i32..to as i32 {
            let (lo, hi) = (l.q.max(0), r.q.min(width));
            let dx = lo.wrapping_sub(prev);
            zt.row(zplane, lo, y, dx, false);
            st.row(lo, y, dx, false);
            prev = lo;
            if lo < hi {
                st.begin_span(hi - lo);
                span(
                    cfg, y as u16, lo as u16, hi as u16, zt.row, zt.gx, st, target, depth, shade,
                );
            }
            l.step();
            r.step();
        }
    }
}

/// Largest run buffered for targets without memory.
pub(super) const RUN: usize = 64;

#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn span<
    R: RasterCfg,
    const N: usize,
    T: Target,
    S: Shade<N, T::Pixel>,
    A: Stepper<N>,
>(
    cfg: &R,
    y: u16,
    x0: u16,
    x1: u16,
    mut z: i32,
    dz: i32,
    a: &mut A,
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let row = if T::HAS_MEMORY {
        target.span_mut(y, x0, x1)
    } else {
        None
    };
    // Without the depth test a span into memory reads no depth: a band drawn without a
    // depth buffer passes an empty one.
    let zrow = match depth.span_mut(y, x0, x1) {
        Some(z) => z,
        None if !cfg.depth_test() && row.is_some() => &mut [],
        None => return,
    };
    if let Some(d) = a.linear_step() {
        let (v, d) = shade.pack(*a.current(), d);
        let sp = LinearSpan { z, dz, v, d, x0, y };
        match row {
            Some(row) if cfg.depth_test() => shade.linear_span::<true>(row, zrow, &sp),
            Some(row) => shade.linear_span::<false>(row, zrow, &sp),
            None if T::SENDS_RUNS => {
                let mut src = Packed { v, d, shade };
                runs(cfg.depth_test(), target, zrow, (z, dz, x0, y), &mut src);
            }
            None => {}
        }
        return;
    }
    if let Some(row) = row {
        if cfg.depth_test() {
            for (x, (px, zd)) in (x0..).zip(row.iter_mut().zip(zrow.iter_mut())) {
                let zz = depth_of(z);
                if zz < *zd {
                    *zd = zz;
                    *px = shade.pixel(a.current(), x, y);
                }
                z = z.wrapping_add(dz);
                a.step();
            }
        } else {
            // Without the depth test OpenGL neither reads nor writes depth.
            for (x, px) in (x0..).zip(row.iter_mut()) {
                *px = shade.pixel(a.current(), x, y);
                a.step();
            }
        }
        return;
    }
    if T::SENDS_RUNS {
        let mut src = Stepped { a, shade };
        runs(cfg.depth_test(), target, zrow, (z, dz, x0, y), &mut src);
    }
}

/// Pixels along a span, for the loop that gathers runs.
trait Values<P> {
    fn pixel(&self, x: u16, y: u16) -> P;
    fn constant(&self) -> Option<P>;
    fn step(&mut self);
}

/// A stepper's values, shaded.
struct Stepped<'a, const N: usize, A: Stepper<N>, S> {
    a: &'a mut A,
    shade: &'a S,
}

impl<const N: usize, P: Pixel, A: Stepper<N>, S: Shade<N, P>> Values<P> for Stepped<'_, N, A, S> {
    #[inline(always)]
    fn pixel(&self, x: u16, y: u16) -> P {
        self.shade.pixel(self.a.current(), x, y)
    }
    fn constant(&self) -> Option<P> {
        self.shade.constant()
    }
    #[inline(always)]
    fn step(&mut self) {
        self.a.step();
    }
}

/// Linear values in the shading's packed form ([`Shade::pack`]), stepped as
/// [`Shade::linear_span`] steps them, so that a target without memory receives the same
/// pixels as a framebuffer.
struct Packed<'a, const N: usize, S> {
    v: [i32; N],
    d: [i32; N],
    shade: &'a S,
}

impl<const N: usize, P: Pixel, S: Shade<N, P>> Values<P> for Packed<'_, N, S> {
    #[inline(always)]
    fn pixel(&self, x: u16, y: u16) -> P {
        self.shade.pixel_packed(&self.v, x, y)
    }
    fn constant(&self) -> Option<P> {
        self.shade.constant()
    }
    #[inline(always)]
    fn step(&mut self) {
        for k in 0..N {
            self.v[k] = self.v[k].wrapping_add(self.d[k]);
        }
    }
}

/// A span to a target without memory, from depth `z` (stepped by `dz`) at `(x0, y)`: runs of
/// visible pixels, each sent once.
#[inline(always)]
fn runs<T: Target, V: Values<T::Pixel>>(
    depth_test: bool,
    target: &mut T,
    zrow: &mut [u16],
    (mut z, dz, x0, y): (i32, i32, u16, u16),
    src: &mut V,
) {
    let constant = src.constant();
    let mut buf = [T::Pixel::from_levels(0, 0, 0, 0, 0); RUN];
    let mut n = 0usize;
    let mut start = x0;
    for (x, zd) in (x0..).zip(zrow.iter_mut()) {
        let zz = depth_of(z);
        if !depth_test || zz < *zd {
            if depth_test {
                *zd = zz;
            }
            if n == 0 {
                start = x;
            }
            if constant.is_none() {
                if n == RUN {
                    target.write_run(y, start, &buf);
                    start += RUN as u16;
                    n = 0;
                }
                buf[n] = src.pixel(x, y);
            }
            n += 1;
        } else if n > 0 {
            emit(target, y, start, n, constant, &buf);
            n = 0;
        }
        z = z.wrapping_add(dz);
        src.step();
    }
    if n > 0 {
        emit(target, y, start, n, constant, &buf);
    }
}

/// Where a span of values linear along it starts: the depth and the attributes at its first
/// pixel and their steps per pixel.
#[derive(Clone, Copy)]
pub(crate) struct LinearSpan<const N: usize> {
    pub z: i32,
    pub dz: i32,
    pub v: [i32; N],
    pub d: [i32; N],
    pub x0: u16,
    pub y: u16,
}

/// [`Shade::linear_span`] with every value stepped on its own (the default).
#[inline(always)]
pub(crate) fn plain_linear_span<const N: usize, P: Pixel, S: Shade<N, P>, const DEPTH: bool>(
    shade: &S,
    row: &mut [P],
    zrow: &mut [u16],
    sp: &LinearSpan<N>,
) {
    let y = sp.y;
    if DEPTH {
        depth_span::<P, N, false>(row, zrow, sp, |v, x| shade.pixel_packed(v, x, y));
    } else {
        let (mut v, d, mut x) = (sp.v, sp.d, sp.x0);
        for px in row.iter_mut() {
            *px = shade.pixel_packed(&v, x, y);
            for k in 0..N {
                v[k] = v[k].wrapping_add(d[k]);
            }
            x = x.wrapping_add(1);
        }
    }
}

/// A depth-tested span of linear values (`sp`): `px(values, x)` at every pixel that passes,
/// written with its depth.
///
/// The loop runs from the last pixel to the first, every value stepped back by one
/// subtraction from its value there (`v + k·d` in wrapping arithmetic: the very value `k`
/// forward steps give, so the pixels are those of a forward walk). Counting down, one index
/// addresses both rows and ends the loop (in the M4F's code: two instructions a pixel fewer
/// than a forward walk's two pointers and counter).
///
/// Where the depth is non-negative at both ends of the span it is at every pixel between
/// (it is linear), and the loop drops the clamp ([`depth_of`]); otherwise (a triangle
/// touching the near plane, where gradient rounding may take the plane a few units below 0)
/// the loop keeps it. `HEAVY`: the pixel costs far more than the clamp, and the loop keeps
/// it everywhere: one loop, into which LLVM then inlines the pixel (with two loops it calls
/// a large pixel out of line).
#[inline(always)]
pub(crate) fn depth_span<P, const N: usize, const HEAVY: bool>(
    row: &mut [P],
    zrow: &mut [u16],
    sp: &LinearSpan<N>,
    mut px: impl FnMut(&[i32; N], u16) -> P,
) {
    if crate::math::ARMV6M && N > 0 {
        // Forward and clamped on ARMv6-M: there the back walk's set-up (a multiply per value
        // and span) outweighed its gain per pixel on S1's short spans (measured: S1 +1.6%).
        let (mut z, mut v, mut x) = (sp.z, sp.v, sp.x0);
        for (p, zd) in row.iter_mut().zip(zrow.iter_mut()) {
            let zz = depth_of(z);
            if zz < *zd {
                *zd = zz;
                *p = px(&v, x);
            }
            z = z.wrapping_add(sp.dz);
            // Indexed: stepped through a zip, S1 cost 1% more on the M0 (measured).
            #[allow(clippy::needless_range_loop)]
            for k in 0..N {
                v[k] = v[k].wrapping_add(sp.d[k]);
            }
            x = x.wrapping_add(1);
        }
        return;
    }
    let n = row.len().min(zrow.len());
    let (row, zrow) = (&mut row[..n], &mut zrow[..n]);
    let Some(k) = n.checked_sub(1) else {
        return;
    };
    // Spans are at most `u16::MAX` pixels long.
    let k = k as i32;
    let z = sp.z.wrapping_add(sp.dz.wrapping_mul(k));
    let v = core::array::from_fn(|j| sp.v[j].wrapping_add(sp.d[j].wrapping_mul(k)));
    let at = (z, sp.dz, v, sp.d, sp.x0);
    if HEAVY {
        depth_loop::<P, N, true>(row, zrow, at, px);
    } else if sp.z >= 0 && z >= 0 {
        depth_loop::<P, N, false>(row, zrow, at, px);
    } else {
        depth_loop::<P, N, true>(row, zrow, at, px);
    }
}

/// [`depth_span`]'s loop, from the values `(z, dz, v, d, x0)` at the last pixel; `CLAMP`:
/// the depth may be negative. `row` and `zrow` have the same length.
#[inline(always)]
fn depth_loop<P, const N: usize, const CLAMP: bool>(
    row: &mut [P],
    zrow: &mut [u16],
    (mut z, dz, mut v, d, x0): (i32, i32, [i32; N], [i32; N], u16),
    mut px: impl FnMut(&[i32; N], u16) -> P,
) {
    let mut i = row.len().min(zrow.len());
    while i > 0 {
        i -= 1;
        // In 32 bits, compared unshortened: a shifted compare on ARM, and beyond the 16-bit
        // range (which a covered pixel never reaches) the test fails rather than wraps.
        let zz = if CLAMP { z.max(0) } else { z } as u32 >> (Z_FRAC + F);
        if zz < u32::from(zrow[i]) {
            zrow[i] = zz as u16;
            row[i] = px(&v, x0.wrapping_add(i as u16));
        } else {
            // Laid out aside, so that a drawn pixel runs straight through (one branch fewer).
            cold();
        }
        if !crate::math::ARMV6M {
            // Not unrolled: unrolled, LLVM kept a copy of every step per lane and spilled
            // them (measured on the M4F, Gouraud: 35 instructions a pixel against 24). An
            // empty asm statement costs no instruction and, being a call, keeps LLVM's
            // ARM unroller off the loop.
            core::hint::black_box(());
        }
        z = z.wrapping_sub(dz);
        for k in 0..N {
            v[k] = v[k].wrapping_sub(d[k]);
        }
    }
}

/// [`depth_span`] for a pixel that costs a few instructions (Gouraud's): on the M4 the pixel
/// is made before the depth test, so that only the two stores and the depth's shift depend on
/// it (one IT block; made inside it, the pixel took a second: 17 instructions a pixel
/// against 15). The pixels drawn are the same. On ARMv6-M, which has no IT blocks and
/// branches over the stores either way, [`depth_span`] itself.
#[inline(always)]
pub(super) fn eager_depth_span<P: Copy, const N: usize>(
    row: &mut [P],
    zrow: &mut [u16],
    sp: &LinearSpan<N>,
    mut px: impl FnMut(&[i32; N], u16) -> P,
) {
    if crate::math::ARMV6M {
        return depth_span::<P, N, false>(row, zrow, sp, px);
    }
    let n = row.len().min(zrow.len());
    let (row, zrow) = (&mut row[..n], &mut zrow[..n]);
    let Some(k) = n.checked_sub(1) else {
        return;
    };
    let k = k as i32;
    let z = sp.z.wrapping_add(sp.dz.wrapping_mul(k));
    let v: [i32; N] = core::array::from_fn(|j| sp.v[j].wrapping_add(sp.d[j].wrapping_mul(k)));
    let at = (z, sp.dz, v, sp.d, sp.x0);
    let last = if sp.z >= 0 && z >= 0 {
        eager_loop::<P, N, false>(row, zrow, at, &mut px)
    } else {
        eager_loop::<P, N, true>(row, zrow, at, &mut px)
    };
    // The last pixel made is used: else LLVM makes each pixel only where it is stored.
    core::hint::black_box(last);
}

/// [`eager_depth_span`]'s loop (as [`depth_loop`]'s, the pixel made first); returns the last
/// pixel made. `row` and `zrow` have the same length, at least 1.
#[inline(always)]
fn eager_loop<P: Copy, const N: usize, const CLAMP: bool>(
    row: &mut [P],
    zrow: &mut [u16],
    (mut z, dz, mut v, d, x0): (i32, i32, [i32; N], [i32; N], u16),
    px: &mut impl FnMut(&[i32; N], u16) -> P,
) -> Option<P> {
    let mut i = row.len().min(zrow.len());
    let mut last = None;
    while i > 0 {
        i -= 1;
        let zz = if CLAMP { z.max(0) } else { z } as u32 >> (Z_FRAC + F);
        let p = px(&v, x0.wrapping_add(i as u16));
        if zz < u32::from(zrow[i]) {
            zrow[i] = zz as u16;
            row[i] = p;
        } else {
            // Aside, so that a drawn pixel runs straight on to the steps (one branch fewer).
            cold();
        }
        last = Some(p);
        core::hint::black_box(());
        z = z.wrapping_sub(dz);
        for k in 0..N {
            v[k] = v[k].wrapping_sub(d[k]);
        }
    }
    last
}

/// Marks the branch that calls it as the unlikely one (a stable `core::hint::cold_path`).
#[cold]
#[inline(always)]
fn cold() {}

/// Depth at a pixel from its stepped value: the plane's value may fall a few units below 0
/// through gradient rounding.
#[inline(always)]
pub(crate) fn depth_of(z: i32) -> u16 {
    (z.max(0) >> (Z_FRAC + F)) as u16
}

pub(super) fn emit<T: Target>(
    target: &mut T,
    y: u16,
    x: u16,
    n: usize,
    c: Option<T::Pixel>,
    buf: &[T::Pixel],
) {
    match c {
        Some(p) => target.fill_run(y, x, n as u16, p),
        None => target.write_run(y, x, &buf[..n.min(buf.len())]),
    }
}

/// One colour for the whole triangle (flat shading), as levels: formats that dither still
/// vary per pixel.
pub(crate) struct Flat(pub [u32; 3]);

impl<P: Pixel> Shade<0, P> for Flat {
    #[inline(always)]
    fn pixel(&self, _: &[i32; 0], x: u16, y: u16) -> P {
        P::from_levels(self.0[0], self.0[1], self.0[2], x, y)
    }
    fn constant(&self) -> Option<P> {
        (!P::DITHERED).then(|| P::from_levels(self.0[0], self.0[1], self.0[2], 0, 0))
    }

    /// The colour made once, outside the loop, unless the format dithers: the loop then
    /// only tests depths and stores. Out of line but on ARMv6-M, as for Gouraud (measured on
    /// the M4F: inlined into the row loop, 14.1 instructions a pixel; out of line, 10.2).
    #[cfg_attr(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        inline(always)
    )]
    #[cfg_attr(
        not(all(target_arch = "arm", not(target_has_atomic = "32"))),
        inline(never)
    )]
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<0>) {
        self.flat_span::<P, DEPTH>(row, zrow, sp);
    }

    // One function out of line but on ARMv6-M (see `linear_span`), from the planes to the
    // pixels: the span's values stay in registers (measured on the M4F, S1: inlined into the
    // span writer, the pixel loop reloaded its steps from memory, 22 instructions a pixel).
    #[cfg_attr(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        inline(always)
    )]
    #[cfg_attr(
        not(all(target_arch = "arm", not(target_has_atomic = "32"))),
        inline(never)
    )]
    fn plane_span<const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        planes: &Spans<'_, 0>,
        y: i32,
        x0: u16,
    ) {
        let sp = planes.linear_span::<P, Self>(self, y, x0);
        self.flat_span::<P, DEPTH>(row, zrow, &sp);
    }
}

impl Flat {
    #[inline(always)]
    fn flat_span<P: Pixel, const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        sp: &LinearSpan<0>,
    ) {
        match Shade::<0, P>::constant(self) {
            Some(c) if DEPTH => depth_span::<P, 0, false>(row, zrow, sp, |_, _| c),
            Some(c) => row.fill(c),
            None => plain_linear_span::<0, P, Self, DEPTH>(self, row, zrow, sp),
        }
    }
}

/// Gouraud shading: the three channels' levels interpolated (with `LEVEL_FRAC` fractional
/// bits at the vertices, `F` more in the span).
pub(crate) struct Gouraud;

/// Fractional bits of the per-vertex levels for Gouraud shading.
pub(crate) const LEVEL_FRAC: u32 = 12;

/// Half a level, added to every Gouraud vertex level: interpolation carries it to every
/// pixel exactly (the planes' gradients do not change), so the span rounds by truncating.
pub(crate) const LEVEL_BIAS: i32 = 1 << (LEVEL_FRAC - 1);

/// Whether Gouraud spans into `P` pack red and blue into one word: where those channels have
/// at most 5 bits, which leaves 11 fractional bits in each half (8-bit channels would keep
/// only 8, and drift by up to a fifth of a level over a long span).
const fn packs<P: Pixel>() -> bool {
    P::SCALE[0] < 32 && P::SCALE[2] < 32
}

/// Fractional bits of a channel with `scale + 1` levels in a 16-bit half word.
const fn half_frac(scale: u32) -> u32 {
    16 - (32 - scale.leading_zeros())
}

/// `v` (with [`GOURAUD_FRAC`] fractional bits) to `frac` bits, rounded to nearest.
#[inline(always)]
fn to_frac(v: i32, frac: u32) -> i32 {
    let s = GOURAUD_FRAC - frac;
    (v + (1 << (s - 1))) >> s
}

/// Fractional bits of the Gouraud levels in the span (vertex levels plus the planes' `F`).
const GOURAUD_FRAC: u32 = LEVEL_FRAC + F;

impl<P: Pixel> Shade<3, P> for Gouraud {
    /// A quarter of a level of the format: the interpolated values are the levels.
    fn interval_tolerance(&self, _corners: &[[i64; 3]; 3]) -> [u64; 3] {
        [1 << (GOURAUD_FRAC - 2); 3]
    }

    #[inline(always)]
    fn pixel(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        // The vertex levels carry half a level (see `LEVEL_BIAS`), so truncation rounds. At
        // covered pixels each value is a convex combination of non-negative vertex levels up to
        // a few units of gradient rounding, far less than that half: no clamp is needed.
        const S: u32 = GOURAUD_FRAC;
        P::from_levels(
            (a[0] as u32) >> S,
            (a[1] as u32) >> S,
            (a[2] as u32) >> S,
            x,
            y,
        )
    }

    #[inline(always)]
    fn pack(&self, v: [i32; 3], d: [i32; 3]) -> ([i32; 3], [i32; 3]) {
        if !packs::<P>() {
            return (v, d);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let pack = |r: i32, b: i32| (b << 16).wrapping_add(r);
        let rb = pack(v[0] >> (GOURAUD_FRAC - fr), v[2] >> (GOURAUD_FRAC - fb));
        let drb = pack(to_frac(d[0], fr), to_frac(d[2], fb));
        ([rb, v[1], 0], [drb, d[1], 0])
    }

    #[inline(always)]
    fn pixel_packed(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        if !packs::<P>() {
            return self.pixel(a, x, y);
        }
        let (rb, g) = (a[0] as u32, a[1] as u32);
        if P::SCALE[0] == 31 && P::SCALE[1] == 63 && P::SCALE[2] == 31 {
            // Red's integer part already sits in bits 15–11 of the word, blue's in 31–27:
            // two operations and green's field make the RGB565 word.
            let bits = (rb & 0xF800) | (rb >> 27) | (((g >> GOURAUD_FRAC) & 0x3F) << 5);
            return P::from_rgb565(bits, x, y);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let rmask = (1u32 << (16 - fr)) - 1;
        P::from_levels((rb >> fr) & rmask, g >> GOURAUD_FRAC, rb >> (16 + fb), x, y)
    }

    /// Linear spans into formats with 5-bit red and blue ([`packs`]) step them in one word
    /// ([`Shade::pack`]), each in a 16-bit half with 11 fractional bits, by one addition:
    /// the word is the integer `b·2¹⁶ + r`, exact, and since both stay within
    /// `[0, 2¹⁶)` at covered pixels (the half-level bias keeps them above 0, clamped colours
    /// below the top) each half is its channel. Green keeps its own word at full precision.
    /// The span starts from the exact values, truncated (which keeps their integer parts);
    /// the shortened steps drift by at most 2⁻¹² level a pixel, 0.06 level over 240 pixels.
    // Inline on ARMv6-M, whose eight low registers spill the loop either way, so that a
    // short span does not pay for a call (measured: S1 +3% out of line on the M0).
    #[cfg_attr(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        inline(always)
    )]
    #[cfg_attr(
        not(all(target_arch = "arm", not(target_has_atomic = "32"))),
        inline(never)
    )]
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<3>) {
        self.gouraud_span::<P, DEPTH>(row, zrow, sp);
    }

    // One function out of line but on ARMv6-M (see `linear_span`), from the planes to the
    // pixels: the span's values stay in registers (measured on the M4F, S1: inlined into the
    // span writer, the pixel loop reloaded its steps from memory, 22 instructions a pixel).
    #[cfg_attr(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        inline(always)
    )]
    #[cfg_attr(
        not(all(target_arch = "arm", not(target_has_atomic = "32"))),
        inline(never)
    )]
    fn plane_span<const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        planes: &Spans<'_, 3>,
        y: i32,
        x0: u16,
    ) {
        let sp = planes.linear_span::<P, Self>(self, y, x0);
        self.gouraud_span::<P, DEPTH>(row, zrow, &sp);
    }
}

impl Gouraud {
    #[inline(always)]
    fn gouraud_span<P: Pixel, const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        sp: &LinearSpan<3>,
    ) {
        if !packs::<P>() {
            return plain_linear_span::<3, P, Self, DEPTH>(self, row, zrow, sp);
        }
        if DEPTH {
            let sp2 = LinearSpan {
                z: sp.z,
                dz: sp.dz,
                v: [sp.v[0], sp.v[1]],
                d: [sp.d[0], sp.d[1]],
                x0: sp.x0,
                y: sp.y,
            };
            eager_depth_span::<P, 2>(row, zrow, &sp2, |v, x| {
                Shade::<3, P>::pixel_packed(self, &[v[0], v[1], 0], x, sp.y)
            });
        } else {
            plain_linear_span::<3, P, Self, DEPTH>(self, row, zrow, sp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::test_rng::Rng;

    /// The back walk of [`depth_span`] (and [`eager_depth_span`]'s) draws what a forward walk
    /// with the clamped depth of every pixel draws, including spans whose depth dips below 0
    /// at one end.
    #[test]
    fn back_walk_equals_forward_walk() {
        let mut rng = Rng(11);
        for case in 0..8000 {
            let n = rng.range(0, 300) as usize;
            // Depths a covered pixel takes: 0..=65535 and a few units beyond from gradient
            // rounding; a third of the spans start or end just below 0.
            let unit = 1i64 << (Z_FRAC + F);
            let mut depth = || match rng.range(0, 3) {
                0 => rng.range(-40, 40),
                _ => rng.range(0, 65536 * unit),
            };
            let (z, end) = (depth(), depth());
            let dz = ((end - z) / (n as i64 - 1).max(1)) as i32;
            let z = z as i32;
            let v = [rng.range(-1 << 30, 1 << 30) as i32, rng.next() as i32];
            let d = [rng.range(-1 << 20, 1 << 20) as i32, rng.next() as i32 >> 8];
            let sp = LinearSpan {
                z,
                dz,
                v,
                d,
                x0: rng.range(0, 100) as u16,
                y: 3,
            };
            let mut zinit = [0u16; 300];
            for zi in zinit.iter_mut() {
                *zi = rng.range(0, 65536) as u16;
            }
            let px = |v: &[i32; 2], x: u16| (v[0] ^ v[1].rotate_left(7) ^ i32::from(x)) as u32;
            let (mut row, mut zrow) = ([0u32; 300], zinit);
            let (mut row2, mut zrow2) = ([0u32; 300], zinit);
            depth_span::<u32, 2, false>(&mut row[..n], &mut zrow[..n], &sp, px);
            depth_span::<u32, 2, true>(&mut row2[..n], &mut zrow2[..n], &sp, px);
            assert!(
                row == row2 && zrow == zrow2,
                "case {case}: heavy loop differs"
            );
            let (mut want, mut wz) = ([0u32; 300], zinit);
            let (mut z, mut v) = (sp.z, sp.v);
            for (i, (w, zd)) in want.iter_mut().zip(wz.iter_mut()).take(n).enumerate() {
                let zz = depth_of(z);
                if zz < *zd {
                    *zd = zz;
                    *w = px(&v, sp.x0 + i as u16);
                }
                z = z.wrapping_add(dz);
                for (v, d) in v.iter_mut().zip(d) {
                    *v = v.wrapping_add(d);
                }
            }
            assert!(
                row == want && zrow == wz,
                "case {case}: {n} pixels from z {}",
                sp.z
            );
            let (mut row3, mut zrow3) = ([0u32; 300], zinit);
            eager_depth_span::<u32, 2>(&mut row3[..n], &mut zrow3[..n], &sp, px);
            assert!(
                row3 == want && zrow3 == wz,
                "case {case}: the eager loop differs"
            );
        }
    }
}
