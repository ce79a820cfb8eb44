//! Rows and spans: the loop over a triangle's rows and the per-pixel loops, with the shadings
//! whose pixels need no lighting (flat and Gouraud).

use super::plane::{Plane, Stepper, Track};
use super::setup::Edge;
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
    let LinearSpan {
        mut z,
        dz,
        mut v,
        d,
        x0,
        y,
    } = *sp;
    let mut x = x0;
    if DEPTH {
        for_each_pixel(N == 0, row, zrow, |p, zd| {
            let zz = depth_of(z);
            if zz < *zd {
                *zd = zz;
                *p = shade.pixel_packed(&v, x, y);
            }
            z = z.wrapping_add(dz);
            for k in 0..N {
                v[k] = v[k].wrapping_add(d[k]);
            }
            x = x.wrapping_add(1);
        });
    } else {
        for px in row.iter_mut() {
            *px = shade.pixel_packed(&v, x, y);
            for k in 0..N {
                v[k] = v[k].wrapping_add(d[k]);
            }
            x = x.wrapping_add(1);
        }
    }
}

/// Calls `f` on the pixels of a span and their depths, in order, in the loop shape that suits
/// the target (measured): on ARMv6-M, and for spans that step no attribute (`few_values`), a
/// plain loop, which LLVM unrolls four times; elsewhere a
/// loop stepped by a value LLVM cannot see, so that it cannot count the turns and does not
/// unroll (unrolled, a Gouraud span on the M4F held more values than there are registers and
/// spilled them: 35 instructions a pixel against 24).
#[inline(always)]
fn for_each_pixel<P>(
    few_values: bool,
    row: &mut [P],
    zrow: &mut [u16],
    mut f: impl FnMut(&mut P, &mut u16),
) {
    if crate::math::ARMV6M || few_values {
        for (p, zd) in row.iter_mut().zip(zrow.iter_mut()) {
            f(p, zd);
        }
        return;
    }
    let n = row.len().min(zrow.len());
    let (row, zrow) = (&mut row[..n], &mut zrow[..n]);
    let one = core::hint::black_box(1);
    let mut i = 0;
    while i < n {
        f(&mut row[i], &mut zrow[i]);
        i += one;
    }
}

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
        let pack = |r: i32, b: i32| (r << 16).wrapping_add(b);
        let rb = pack(v[0] >> (GOURAUD_FRAC - fr), v[2] >> (GOURAUD_FRAC - fb));
        let drb = pack(to_frac(d[0], fr), to_frac(d[2], fb));
        ([rb, v[1], 0], [drb, d[1], 0])
    }

    #[inline(always)]
    fn pixel_packed(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        if !packs::<P>() {
            return self.pixel(a, x, y);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let (rb, g) = (a[0] as u32, a[1] as u32);
        let bmask = (1u32 << (16 - fb)) - 1;
        P::from_levels(rb >> (16 + fr), g >> GOURAUD_FRAC, (rb >> fb) & bmask, x, y)
    }

    /// Linear spans into formats with 5-bit red and blue ([`packs`]) step them in one word
    /// ([`Shade::pack`]), each in a 16-bit half with 11 fractional bits, by one addition: the word is the integer `r·2¹⁶ + b`, exact, and since both stay within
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
        if !packs::<P>() {
            return plain_linear_span::<3, P, Self, DEPTH>(self, row, zrow, sp);
        }
        let (mut rb, drb) = (sp.v[0], sp.d[0]);
        let (mut g, dg) = (sp.v[1], sp.d[1]);
        let (mut z, dz, y) = (sp.z, sp.dz, sp.y);
        let mut x = sp.x0;
        let px = |rb: i32, g: i32, x: u16| self.pixel_packed(&[rb, g, 0], x, y);
        if DEPTH {
            for_each_pixel(false, row, zrow, |p, zd| {
                let zz = depth_of(z);
                if zz < *zd {
                    *zd = zz;
                    *p = px(rb, g, x);
                }
                z = z.wrapping_add(dz);
                rb = rb.wrapping_add(drb);
                g = g.wrapping_add(dg);
                x = x.wrapping_add(1);
            });
        } else {
            for p in row.iter_mut() {
                *p = px(rb, g, x);
                rb = rb.wrapping_add(drb);
                g = g.wrapping_add(dg);
                x = x.wrapping_add(1);
            }
        }
    }
}
