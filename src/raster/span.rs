//! Rows and spans: the loop over a triangle's rows and the per-pixel loops, with the shadings
//! whose pixels need no lighting (flat and Gouraud).

use super::plane::{Plane, Stepper, Track};
use super::setup::Edge;
use super::walk::{Memory, Spans, ARMV7M};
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
    // Without the depth test a span reads no depth: a band drawn without a depth buffer
    // passes an empty one, and a target without memory then takes the span's length from
    // `x1`, not from the depth row.
    let zrow = match depth.span_mut(y, x0, x1) {
        Some(z) => z,
        None if !cfg.depth_test() => &mut [],
        None => return,
    };
    if let Some(d) = a.linear_step() {
        let v = *a.current();
        let sp = LinearSpan { z, dz, v, d, x0, y };
        match row {
            Some(row) if cfg.depth_test() => shade.linear_span::<true>(row, zrow, &sp),
            Some(row) => shade.linear_span::<false>(row, zrow, &sp),
            None if T::SENDS_RUNS => {
                let (pv, pd) = shade.pack(v, d);
                let mut src = Packed {
                    v: pv,
                    d: pd,
                    exact: v,
                    dx: d,
                    left: PACK_RUN,
                    shade,
                };
                runs(cfg.depth_test(), target, zrow, (z, dz, x0, x1, y), &mut src);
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
        runs(cfg.depth_test(), target, zrow, (z, dz, x0, x1, y), &mut src);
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
/// [`Shade::linear_span`] steps them (packed afresh from the exact values every
/// [`PACK_RUN`] pixels), so that a target without memory receives the same pixels as a
/// framebuffer.
struct Packed<'a, const N: usize, S> {
    v: [i32; N],
    d: [i32; N],
    /// The exact values at the current run's first pixel, and their steps.
    exact: [i32; N],
    dx: [i32; N],
    /// Pixels left in the current run.
    left: usize,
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
        self.left -= 1;
        if self.left == 0 {
            for k in 0..N {
                let run = self.dx[k].wrapping_mul(PACK_RUN as i32);
                self.exact[k] = self.exact[k].wrapping_add(run);
            }
            (self.v, self.d) = Shade::<N, P>::pack(self.shade, self.exact, self.dx);
            self.left = PACK_RUN;
        }
    }
}

/// A span `x0..x1` of row `y` to a target without memory, from depth `z` (stepped by `dz`):
/// runs of visible pixels, each sent once. With the depth test the span ends where `zrow`
/// does; without it `zrow` is not read (it may be empty).
#[inline(always)]
fn runs<T: Target, V: Values<T::Pixel>>(
    depth_test: bool,
    target: &mut T,
    zrow: &mut [u16],
    (mut z, dz, x0, x1, y): (i32, i32, u16, u16, u16),
    src: &mut V,
) {
    let constant = src.constant();
    let mut buf = [T::Pixel::from_levels(0, 0, 0, 0, 0); RUN];
    let mut n = 0usize;
    let mut start = x0;
    let mut zs = zrow.iter_mut();
    for x in x0..x1 {
        let visible = if depth_test {
            let Some(zd) = zs.next() else { break };
            let zz = depth_of(z);
            let closer = zz < *zd;
            if closer {
                *zd = zz;
            }
            closer
        } else {
            true
        };
        if visible {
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
    if crate::math::ARMV6M && HEAVY {
        // Forward and clamped on ARMv6-M: there the back walk's set-up (a multiply per value
        // and span) outweighed its gain per pixel of a large pixel.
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
    } else if crate::math::ARMV6M {
        clamped_loop::<P, N>(row, zrow, at, px);
    } else {
        depth_loop::<P, N, true>(row, zrow, at, px);
    }
}

/// [`depth_span`] in one loop, the depth clamped everywhere: for the compact walks
/// ([`super::compact`]), whose flat span then links one loop, not two (the clamped one apart
/// on ARMv6-M: 132 bytes on the M0), for an instruction or two a pixel.
#[inline(always)]
pub(crate) fn depth_span_clamped<P, const N: usize>(
    row: &mut [P],
    zrow: &mut [u16],
    sp: &LinearSpan<N>,
    px: impl FnMut(&[i32; N], u16) -> P,
) {
    if let Some((row, zrow, at)) = at_last(row, zrow, sp) {
        depth_loop::<P, N, true>(row, zrow, at, px);
    }
}

/// The span's rows cut to one length and its values at its last pixel (`depth_loop`'s
/// start), if it has one: [`depth_span`]'s (written out there: through this, the run-time
/// configurations' spans were laid out otherwise, `all` 104 bytes larger).
#[inline(always)]
#[allow(clippy::type_complexity)]
fn at_last<'r, P, const N: usize>(
    row: &'r mut [P],
    zrow: &'r mut [u16],
    sp: &LinearSpan<N>,
) -> Option<(
    &'r mut [P],
    &'r mut [u16],
    (i32, i32, [i32; N], [i32; N], u16),
)> {
    let n = row.len().min(zrow.len());
    let (row, zrow) = (&mut row[..n], &mut zrow[..n]);
    // Spans are at most `u16::MAX` pixels long.
    let k = n.checked_sub(1)? as i32;
    let z = sp.z.wrapping_add(sp.dz.wrapping_mul(k));
    let v = core::array::from_fn(|j| sp.v[j].wrapping_add(sp.d[j].wrapping_mul(k)));
    Some((row, zrow, (z, sp.dz, v, sp.d, sp.x0)))
}

/// [`depth_loop`] with the clamp, in a function of its own on ARMv6-M: with both loops in
/// one function, LLVM hoisted the pixel's masks (no Thumb-1 immediates) out of both and
/// reloaded them from the stack in each (measured on the M0, Gouraud: 25 instructions a
/// drawn pixel against 23); alone, the loop makes them with two shifts.
#[cold]
#[inline(never)]
fn clamped_loop<P, const N: usize>(
    row: &mut [P],
    zrow: &mut [u16],
    at: (i32, i32, [i32; N], [i32; N], u16),
    px: impl FnMut(&[i32; N], u16) -> P,
) {
    depth_loop::<P, N, true>(row, zrow, at, px);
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
        if !crate::math::ARMV6M || N > 0 {
            // Not unrolled: unrolled, LLVM kept a copy of every step per lane and spilled
            // them (measured on the M4F, Gouraud: 35 instructions a pixel against 24; on
            // the M0, whose seven free low registers hold the loop only just, 4 lanes
            // spilled every value). An empty asm statement costs no instruction and, being
            // a call, keeps LLVM's ARM unroller off the loop. The M0's flat loop, which
            // steps the depth only, gains from unrolling (measured: fill-flat 12.75
            // instructions a pixel unrolled, 13.5 not).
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
    if let Some(p) = last {
        core::hint::black_box(p);
    }
}

/// [`eager_depth_span`]'s loop (as [`depth_loop`]'s, the pixel made first); returns the last
/// pixel made. `row` and `zrow` have the same length, at least 1.
///
/// 15 instructions a drawn pixel on the M4F (the IT counted), about the least this shape
/// allows: 4 for the pixel, 6 for the depth test and stores, 3 steps, 2 for the index. Tried
/// and lost (session 11, measured on the M4F against S1 1 733 718 and fill-Gouraud 990 185):
/// the pixel used on the occluded path (`black_box` there) rather than after the loop, which
/// moved the green mask back into the loop (16 a pixel: S1 +24 k, fill +57 k); the last pixel
/// returned to the caller and used once a batch, the callee's frame kept for its spills (S1
/// +15 k); unrolled twice by hand with the odd pixel peeled, whose index LLVM's strength
/// reduction split, with bounds checks and spills (S1 +355 k); counting `k..=0` instead of
/// from `n` (the same code).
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

/// The pixels of a span into `row` and, with the depth test (`DEPTH`), `zrow`: without it
/// `zrow` may be empty and is not read.
#[inline(always)]
fn span_len<P, const DEPTH: bool>(row: &[P], zrow: &[u16]) -> usize {
    if DEPTH {
        row.len().min(zrow.len())
    } else {
        row.len()
    }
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

    #[inline(always)]
    fn compact_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<0>) {
        self.compact_flat_span::<P, DEPTH>(row, zrow, sp);
    }
}

impl Flat {
    /// [`Shade::compact_span`] of flat shading: [`Flat::flat_span`] with the depth-tested
    /// constant colour in one clamped loop ([`depth_span_clamped`]).
    #[inline(always)]
    fn compact_flat_span<P: Pixel, const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        sp: &LinearSpan<0>,
    ) {
        match Shade::<0, P>::constant(self) {
            Some(c) if DEPTH => depth_span_clamped::<P, 0>(row, zrow, sp, |_, _| c),
            _ => self.flat_span::<P, DEPTH>(row, zrow, sp),
        }
    }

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
/// only 8).
const fn packs<P: Pixel>() -> bool {
    P::SCALE[0] < 32 && P::SCALE[2] < 32
}

/// Bits of a channel with `scale + 1` levels.
const fn bits(scale: u32) -> u32 {
    32 - scale.leading_zeros()
}

/// Fractional bits of a channel with `scale + 1` levels in a 16-bit half word.
const fn half_frac(scale: u32) -> u32 {
    16 - bits(scale)
}

/// `v` (with [`GOURAUD_FRAC`] fractional bits) to `frac` bits, rounded to nearest.
#[inline(always)]
fn to_frac(v: i32, frac: u32) -> i32 {
    let s = GOURAUD_FRAC - frac;
    v.wrapping_add(1 << (s - 1)) >> s
}

/// Fractional bits of the Gouraud levels in the span (vertex levels plus the planes' `F`).
const GOURAUD_FRAC: u32 = LEVEL_FRAC + F;

/// RGB565's levels ([`Pixel::SCALE`]), whose packing the batch loops have built in.
const RGB565_SCALE: [u32; 3] = [31, 63, 31];

/// The right shifts that make the packed red-blue word's blue and red halves
/// ([`Gouraud::packed_span`]) from the planes' values, for RGB565 (the batch loops').
pub(super) const RB_SHIFTS: [u32; 2] = [
    GOURAUD_FRAC - half_frac(RGB565_SCALE[2]),
    GOURAUD_FRAC - half_frac(RGB565_SCALE[0]),
];

/// Longest run of pixels stepped from one packing ([`Shade::pack`]): a longer span is packed
/// afresh from its exact values every `PACK_RUN` pixels, which bounds the packed channels'
/// drift (see [`Gouraud`]'s `linear_span`) whatever the span's length.
pub(crate) const PACK_RUN: usize = 256;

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

    /// Red and blue in one word (`b·2¹⁶ + r`, 11 fractional bits each, the values
    /// truncated, which keeps their integer parts, and the steps rounded); green in the other
    /// with its integer part in the top bits (exact: shifted left, the sum's top bits are the
    /// unshifted sum's integer part modulo the channel's range), so that one shift takes it.
    #[inline(always)]
    fn pack(&self, v: [i32; 3], d: [i32; 3]) -> ([i32; 3], [i32; 3]) {
        if !packs::<P>() {
            return (v, d);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let gs = 32 - GOURAUD_FRAC - bits(P::SCALE[1]);
        let pack = |r: i32, b: i32| (b << 16).wrapping_add(r);
        let rb = pack(v[0] >> (GOURAUD_FRAC - fr), v[2] >> (GOURAUD_FRAC - fb));
        let drb = pack(to_frac(d[0], fr), to_frac(d[2], fb));
        ([rb, v[1] << gs, 0], [drb, d[1] << gs, 0])
    }

    #[inline(always)]
    fn pixel_packed(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        if !packs::<P>() {
            return self.pixel(a, x, y);
        }
        let (rb, g) = (a[0] as u32, a[1] as u32 >> (32 - bits(P::SCALE[1])));
        if P::SCALE[0] == 31 && P::SCALE[1] == 63 && P::SCALE[2] == 31 {
            // Red's integer part already sits in bits 15–11 of the word, blue's in 31–27:
            // two operations and green's field make the RGB565 word. (Red as `rb >> 11 << 11`,
            // two shifts on ARMv6-M where 0xF800 takes two instructions to make: InstCombine
            // turns it back into this mask, the same code.)
            let bits = (rb & 0xF800) | (rb >> 27) | (g << 5);
            return P::from_rgb565(bits, x, y);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let rmask = (1u32 << (16 - fr)) - 1;
        P::from_levels((rb >> fr) & rmask, g, rb >> (16 + fb), x, y)
    }

    /// Linear spans into formats with 5-bit red and blue ([`packs`]) step them in one word
    /// ([`Shade::pack`]), each in a 16-bit half with 11 fractional bits, by one addition:
    /// the word is the integer `b·2¹⁶ + r`, exact, and since both stay within
    /// `[0, 2¹⁶)` at covered pixels (the half-level bias keeps them above 0, clamped colours
    /// below the top) each half is its channel. Green keeps its own word at full precision.
    ///
    /// The bound on the packed channels: a run starts from the exact values truncated (less
    /// than 2⁻¹¹ level below them, integer parts kept) and its steps, rounded, are within
    /// 2⁻¹² level of the exact ones; runs are at most [`PACK_RUN`] (256) pixels, so red and
    /// blue stay within 257·2⁻¹² ≈ 0.063 level of their exact values over a span of any
    /// length (a pixel differs from the exact one, by one level, only where the exact value
    /// is that close to a level's boundary; `tests::long_packed_spans_stay_near_exact`).
    /// Green is exact.
    // Out of line on every target: inlined into the span writer on ARMv6-M, the loop
    // kept its counter, depth and green in memory and reloaded two masks (32 instructions
    // a drawn pixel, against 23 out of line).
    #[inline(never)]
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<3>) {
        self.gouraud_span::<P, DEPTH>(row, zrow, sp);
    }

    // One function out of line (see `linear_span`), from the planes to the pixels: the
    // span's values stay in registers (measured on the M4F, S1: inlined into the span
    // writer, the pixel loop reloaded its steps from memory, 22 instructions a pixel). The
    // planes' exact values (not `Spans::linear_span`'s packed ones): `gouraud_span` packs
    // them.
    #[inline(never)]
    fn plane_span<const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        planes: &Spans<'_, 3>,
        y: i32,
        x0: u16,
    ) {
        let n = span_len::<P, DEPTH>(row, zrow);
        if packs::<P>() && n > PACK_RUN {
            // Apart, so that a short span's values never pass through memory.
            return self.long_span::<P>(row, zrow, &exact_span(planes, y, x0), n, DEPTH);
        }
        self.gouraud_span::<P, DEPTH>(row, zrow, &exact_span(planes, y, x0));
    }
    /// A batch's spans, all in one function out of line, the pixel loop inline: the steps
    /// are packed once per batch, and a span's values go from the planes to the loop
    /// without a call (measured, S1 against a call of `plane_span` per span: M0 -5 %, RV32
    /// -4 %). Not on the M4F, whose loop then no longer fits its registers (S1 +10 %; +5 %
    /// with the loop out of line).
    #[inline(never)]
    fn plane_spans<const DEPTH: bool>(&self, mem: &mut Memory<'_, P>, s: &Spans<'_, 3>) {
        if packs::<P>() && ARMV7M && DEPTH {
            let b = Batch::new::<P>(self, s);
            if super::batch_asm::M4F && self.batch_loop::<P, true>(mem, s, &b) {
                return;
            }
            return mem.each::<3, true, false>(s, |row, zrow, y, x0| {
                self.batch_span::<P>(row, zrow, &b, (y as u32) << 16 | u32::from(x0))
            });
        }
        if !packs::<P>() || ARMV7M {
            return mem.each::<3, DEPTH, false>(s, |row, zrow, y, x0| {
                Shade::<3, P>::plane_span::<DEPTH>(self, row, zrow, s, y, x0)
            });
        }
        let b = Batch::new::<P>(self, s);
        if crate::math::ARMV6M && self.batch_loop::<P, DEPTH>(mem, s, &b) {
            return;
        }
        mem.each::<3, DEPTH, true>(s, |row, zrow, y, x0| {
            self.packed_span::<P, DEPTH>(row, zrow, &b, y, x0)
        });
    }
}

impl Gouraud {
    /// Batch `s` through the assembly batch loop of the M0 or the M4F
    /// ([`Memory::gouraud565`]), for a format that packs as RGB565 does: `false`, drawing
    /// nothing, where it does not run. The spans it leaves are long or dip below depth 0 at
    /// an end: `packed_span` draws both as `clamped_span` does (its inline copy here cost 356
    /// bytes of the M0's flash); without depth, only long ones, through `long_span`.
    #[inline(always)]
    fn batch_loop<P: Pixel, const DEPTH: bool>(
        &self,
        mem: &mut Memory<'_, P>,
        s: &Spans<'_, 3>,
        b: &Batch<'_>,
    ) -> bool {
        if P::SCALE != RGB565_SCALE {
            return false;
        }
        let mut rows = super::batch_asm::Rows::new(b.c, b.gx, b.gy, b.d, s.y0);
        let left = |row: &mut [P], zrow: &mut [u16], y, x0| {
            if DEPTH {
                self.clamped_span::<P>(row, zrow, b.s, y, x0)
            } else {
                let n = row.len();
                self.long_span::<P>(row, zrow, &exact_span(b.s, y, x0), n, false)
            }
        };
        mem.gouraud565::<DEPTH>(s, &mut rows, left)
    }
}

/// The exact values of the planes of `planes` along row `y` from pixel `x0`.
#[inline(always)]
fn exact_span<const N: usize>(planes: &Spans<'_, N>, y: i32, x0: u16) -> LinearSpan<N> {
    let x = i32::from(x0);
    LinearSpan {
        z: planes.z.at(x, y),
        dz: planes.z.gx,
        v: planes.a.map(|p| p.at(x, y)),
        d: planes.a.map(|p| p.gx),
        x0,
        y: y as u16,
    }
}

/// What the spans of a batch share, for [`Gouraud::batch_span`] and
/// [`Gouraud::packed_span`]: the planes (green's shifted as [`Shade::pack`] shifts it) and
/// the packed steps.
struct Batch<'a> {
    s: &'a Spans<'a, 3>,
    d: [i32; 2],
    /// The planes' coefficients (as in [`super::plane::Wrap`]: the value at pixel (0, 0),
    /// the x and y steps) of depth, red, green (shifted) and blue, each kind in one array:
    /// read from one `Wrap` per plane, the M4F's span set-up spilled more of them to the
    /// stack (measured, S1: 1.4 % more instructions on the M4F, 0.2 % on the M0).
    c: [i32; 4],
    gx: [i32; 4],
    gy: [i32; 4],
}

impl<'a> Batch<'a> {
    #[inline(always)]
    fn new<P: Pixel>(shade: &Gouraud, s: &'a Spans<'a, 3>) -> Batch<'a> {
        let (_, d) = Shade::<3, P>::pack(shade, [0; 3], s.a.map(|p| p.gx));
        // Green's packed value is its value shifted left: so are its coefficients, in
        // wrapping arithmetic the same value at every pixel.
        let gs = 32 - GOURAUD_FRAC - bits(P::SCALE[1]);
        let [r, g, b] = *s.a;
        let z = s.z;
        Batch {
            s,
            d: [d[0], d[1]],
            c: [z.c, r.c, g.c << gs, b.c],
            gx: [z.gx, r.gx, g.gx << gs, b.gx],
            gy: [z.gy, r.gy, g.gy << gs, b.gy],
        }
    }

    /// Plane `p` (0 depth, 1 red, 2 green shifted, 3 blue) at pixel `(x, y)`.
    #[inline(always)]
    fn at(&self, p: usize, x: i32, y: i32) -> i32 {
        self.c[p]
            .wrapping_add(self.gx[p].wrapping_mul(x))
            .wrapping_add(self.gy[p].wrapping_mul(y))
    }

    /// Red and blue packed ([`Shade::pack`]) at pixel `(x, y)`.
    #[inline(always)]
    fn rb<P: Pixel>(&self, x: i32, y: i32) -> i32 {
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        (self.at(3, x, y) >> (GOURAUD_FRAC - fb) << 16)
            .wrapping_add(self.at(1, x, y) >> (GOURAUD_FRAC - fr))
    }
}

impl Gouraud {
    /// A depth-tested span of a batch on the M4F (`yx`: its row in the high half, its first
    /// pixel in the low), into a format that packs: the values at its last pixel, where
    /// [`eager_loop`] starts, made from the planes there (depth, green) or from the first
    /// pixel's packed value (red and blue, stepped packed as in [`Gouraud::gouraud_span`]).
    /// The same pixels as [`Shade::plane_span`], in some 35 instructions a span fewer.
    ///
    /// Out of line (session 11, M4F): fused with the batch's row loop in one function (the
    /// batch's rows sliced once), the row loop's state stayed in registers and the pixel
    /// loop's steps went to the stack, with a bounds check a pixel (S1 +240 k); inline, LLVM
    /// outlined the calling closure instead (S1 +22 k).
    #[inline(never)]
    fn batch_span<P: Pixel>(&self, row: &mut [P], zrow: &mut [u16], b: &Batch<'_>, yx: u32) {
        let n = row.len();
        let (y, x0) = ((yx >> 16) as i32, yx as u16);
        let Some(zrow) = zrow.get_mut(..n) else {
            return;
        };
        // One test for both rare cases: no pixel (`n - 1` wraps) and a long span, which
        // `long_span` draws (nothing for no pixel).
        let k = n.wrapping_sub(1);
        if k >= PACK_RUN {
            return self.long_span::<P>(row, zrow, &exact_span(b.s, y, x0), n, true);
        }
        let k = k as i32;
        let (x, xl) = (i32::from(x0), i32::from(x0) + k);
        let [zc, rc, gc, bc] = b.c;
        let [zx, rx, gx, bx] = b.gx;
        let [zy, ry, gy, by] = b.gy;
        let at = |c: i32, dx: i32, dy: i32, x: i32| {
            c.wrapping_add(dx.wrapping_mul(x))
                .wrapping_add(dy.wrapping_mul(y))
        };
        let z = at(zc, zx, zy, xl);
        let zs = z.wrapping_sub(zx.wrapping_mul(k));
        if (z | zs) < 0 {
            return self.clamped_span::<P>(row, zrow, b.s, y, x0);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let rb = (at(bc, bx, by, x) >> (GOURAUD_FRAC - fb) << 16)
            .wrapping_add(at(rc, rx, ry, x) >> (GOURAUD_FRAC - fr));
        let v = [rb.wrapping_add(b.d[0].wrapping_mul(k)), at(gc, gx, gy, xl)];
        let yy = y as u16;
        let mut px =
            |v: &[i32; 2], x: u16| Shade::<3, P>::pixel_packed(self, &[v[0], v[1], 0], x, yy);
        let last = eager_loop::<P, 2, false>(row, zrow, (z, zx, v, b.d, x0), &mut px);
        // As in `eager_depth_span`.
        if let Some(p) = last {
            core::hint::black_box(p);
        }
    }

    /// A span of a batch along row `y` from pixel `x0`, into a format that packs
    /// ([`packs`]): [`Gouraud::gouraud_span`]'s pixels, with its rare cases (a long span, a
    /// depth that may dip below 0) out of line, so that the common one keeps its values in
    /// registers. Depth-tested, the values are made at the span's last pixel, where the back
    /// walk starts (see [`Gouraud::batch_span`]).
    #[inline(always)]
    fn packed_span<P: Pixel, const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        b: &Batch<'_>,
        y: i32,
        x0: u16,
    ) {
        let n = span_len::<P, DEPTH>(row, zrow);
        // As in `batch_span`: one test for no pixel and a long span.
        let k = n.wrapping_sub(1);
        if k >= PACK_RUN {
            return self.long_span::<P>(row, zrow, &exact_span(b.s, y, x0), n, DEPTH);
        }
        let yy = y as u16;
        let px = |v: &[i32; 2], x: u16| Shade::<3, P>::pixel_packed(self, &[v[0], v[1], 0], x, yy);
        let x = i32::from(x0);
        let d = b.d;
        if !DEPTH {
            let (mut v, mut x) = ([b.rb::<P>(x, y), b.at(2, x, y)], x0);
            for p in row.iter_mut() {
                *p = px(&v, x);
                // Not unrolled (see `gouraud_span`).
                core::hint::black_box(());
                v[0] = v[0].wrapping_add(d[0]);
                v[1] = v[1].wrapping_add(d[1]);
                x = x.wrapping_add(1);
            }
            return;
        }
        let (row, zrow) = (&mut row[..n], &mut zrow[..n]);
        // Below `PACK_RUN`.
        let k = k as i32;
        let xl = x + k;
        let [zc, rc, gc, bc] = b.c;
        let [zx, rx, gx, bx] = b.gx;
        let [zy, ry, gy, by] = b.gy;
        let at = |c: i32, dx: i32, dy: i32, x: i32| {
            c.wrapping_add(dx.wrapping_mul(x))
                .wrapping_add(dy.wrapping_mul(y))
        };
        let z = at(zc, zx, zy, xl);
        if (z | z.wrapping_sub(zx.wrapping_mul(k))) < 0 {
            return self.clamped_span::<P>(row, zrow, b.s, y, x0);
        }
        let (fr, fb) = (half_frac(P::SCALE[0]), half_frac(P::SCALE[2]));
        let rb = (at(bc, bx, by, x) >> (GOURAUD_FRAC - fb) << 16)
            .wrapping_add(at(rc, rx, ry, x) >> (GOURAUD_FRAC - fr));
        let end = [rb.wrapping_add(d[0].wrapping_mul(k)), at(gc, gx, gy, xl)];
        let at = (z, zx, end, d, x0);
        if crate::math::ARMV6M {
            depth_loop::<P, 2, false>(row, zrow, at, px);
        } else {
            let mut px = px;
            let last = eager_loop::<P, 2, false>(row, zrow, at, &mut px);
            if let Some(p) = last {
                core::hint::black_box(p);
            }
        }
    }

    /// [`Gouraud::packed_span`] where the depth may be below 0 at an end of the span: through
    /// `long_span`, whose one run is then the span from its exact values (the same
    /// `linear_span` call; with a copy of its own, 174 bytes more on the M0). A call of its
    /// own, with the planes rather than the span's values: built at the call, they cost the
    /// common span's loop registers (S1 +11 k instructions on the M0, +4 k on the M4F).
    #[cold]
    #[inline(never)]
    fn clamped_span<P: Pixel>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        planes: &Spans<'_, 3>,
        y: i32,
        x0: u16,
    ) {
        self.long_span::<P>(row, zrow, &exact_span(planes, y, x0), row.len(), true);
    }

    /// A span from its exact values (`sp`), packed; longer than [`PACK_RUN`] pixels, in runs
    /// of that length, each packed from the exact values at its first pixel.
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
        let n = span_len::<P, DEPTH>(row, zrow);
        if n > PACK_RUN {
            return self.long_span::<P>(row, zrow, sp, n, DEPTH);
        }
        let (v, d) = Shade::<3, P>::pack(self, sp.v, sp.d);
        let run = LinearSpan {
            z: sp.z,
            dz: sp.dz,
            v: [v[0], v[1]],
            d: [d[0], d[1]],
            x0: sp.x0,
            y: sp.y,
        };
        let y = sp.y;
        let px = |v: &[i32; 2], x: u16| Shade::<3, P>::pixel_packed(self, &[v[0], v[1], 0], x, y);
        if DEPTH {
            eager_depth_span::<P, 2>(row, zrow, &run, px);
        } else {
            let (mut v, mut x) = (run.v, run.x0);
            for p in row.iter_mut() {
                *p = px(&v, x);
                // Not unrolled (see `depth_loop`): on the M0, unrolled four times, the loop
                // kept its green and steps in memory.
                core::hint::black_box(());
                v[0] = v[0].wrapping_add(run.d[0]);
                v[1] = v[1].wrapping_add(run.d[1]);
                x = x.wrapping_add(1);
            }
        }
    }

    /// A span of `n` pixels, in runs of at most [`PACK_RUN`], each from the exact values at
    /// its first pixel: the spans longer than that, and the short ones whose depth may dip
    /// below 0 at an end ([`Gouraud::clamped_span`]: one run). Apart, so that the short spans' path carries
    /// no state across runs (with the runs' loop inline, the M4F's span took 40 instructions
    /// more to set up). `depth`: the depth test is on; an argument rather than a constant,
    /// so that one function serves both.
    #[cold]
    #[inline(never)]
    fn long_span<P: Pixel>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        sp: &LinearSpan<3>,
        n: usize,
        depth: bool,
    ) {
        let mut at = 0usize;
        while at < n {
            let len = (n - at).min(PACK_RUN);
            let k = at as i32;
            let run = LinearSpan {
                z: sp.z.wrapping_add(sp.dz.wrapping_mul(k)),
                dz: sp.dz,
                v: core::array::from_fn(|j| sp.v[j].wrapping_add(sp.d[j].wrapping_mul(k))),
                d: sp.d,
                x0: sp.x0.wrapping_add(at as u16),
                y: sp.y,
            };
            let Some(row) = row.get_mut(at..at + len) else {
                return;
            };
            if depth {
                let Some(zrow) = zrow.get_mut(at..at + len) else {
                    return;
                };
                Shade::<3, P>::linear_span::<true>(self, row, zrow, &run);
            } else {
                Shade::<3, P>::linear_span::<false>(self, row, &mut [], &run);
            }
            at += len;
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

    /// One Gouraud span of `n` pixels from level `a` to level `b` per channel (RGB565 scales,
    /// half-level bias included, as the set-up makes them), with its exact values.
    fn long_span(rng: &mut Rng, n: usize) -> LinearSpan<3> {
        const ONE: i64 = 1 << GOURAUD_FRAC;
        let mut v = [0i32; 3];
        let mut d = [0i32; 3];
        for (c, scale) in [31i64, 63, 31].into_iter().enumerate() {
            // Levels within [0, scale] at both ends, plus the bias: every pixel's value is
            // within [bias, scale + bias], below the channel's 2^bits.
            let bias = i64::from(LEVEL_BIAS) << F;
            let a = rng.range(0, scale * ONE) + bias;
            let b = rng.range(0, scale * ONE) + bias;
            // Truncated towards `a`: the last pixel stays between the ends.
            d[c] = ((b - a) / (n as i64 - 1)) as i32;
            v[c] = a as i32;
        }
        LinearSpan {
            z: 0,
            dz: 0,
            v,
            d,
            x0: 0,
            y: 0,
        }
    }

    /// Drift bound of the packed red and blue, in units of 2^-20 level: 257·2^-12 level (see
    /// Gouraud's `linear_span`).
    const DRIFT: i64 = 257 << (GOURAUD_FRAC - 12);

    /// Spans of 1025 to 4096 pixels, drawn by the packed Gouraud span (with and without the
    /// depth test), against the exact values `v + k·d`: green exact, red and blue within the
    /// documented drift of the exact value (a level off only where the exact value is that
    /// close to a level's boundary). The same spans stepped from a single packing (no
    /// re-packing every `PACK_RUN` pixels) do leave that bound: the spans are long enough to
    /// tell.
    #[test]
    fn long_packed_spans_stay_near_exact() {
        use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
        let mut rng = Rng(0x10_2048);
        let (mut off, mut unrepacked_off, mut total) = (0u64, 0u64, 0u64);
        let mut row = [Rgb565::BLACK; 4096];
        let mut zrow = [0u16; 4096];
        for case in 0..300 {
            let n = rng.range(1025, 4097) as usize;
            let sp = long_span(&mut rng, n);
            for depth in [false, true] {
                zrow[..n].fill(u16::MAX);
                if depth {
                    Shade::<3, Rgb565>::linear_span::<true>(
                        &Gouraud,
                        &mut row[..n],
                        &mut zrow[..n],
                        &sp,
                    );
                } else {
                    Shade::<3, Rgb565>::linear_span::<false>(&Gouraud, &mut row[..n], &mut [], &sp);
                }
                let (pv, pd) = Shade::<3, Rgb565>::pack(&Gouraud, sp.v, sp.d);
                for (k, p) in row[..n].iter().enumerate() {
                    let exact = |c: usize| i64::from(sp.v[c]) + i64::from(sp.d[c]) * k as i64;
                    let near = |c: usize, got: u8| {
                        let (lo, hi) = (exact(c) - DRIFT, exact(c) + DRIFT);
                        (lo >> GOURAUD_FRAC..=hi >> GOURAUD_FRAC).contains(&i64::from(got))
                    };
                    assert_eq!(
                        i64::from(p.g()),
                        exact(1) >> GOURAUD_FRAC,
                        "case {case}, pixel {k} of {n}: green"
                    );
                    assert!(
                        near(0, p.r()) && near(2, p.b()),
                        "case {case}, pixel {k} of {n}: {p:?}, exact {:?}",
                        [0, 1, 2].map(|c| exact(c) as f64 / (1u64 << GOURAUD_FRAC) as f64)
                    );
                    let want = |c: usize| exact(c) >> GOURAUD_FRAC;
                    off += u64::from(i64::from(p.r()) != want(0))
                        + u64::from(i64::from(p.b()) != want(2));
                    total += 2;
                    // The single packing's value at this pixel.
                    let rb = (pv[0] as u32).wrapping_add((pd[0] as u32).wrapping_mul(k as u32));
                    let one =
                        Shade::<3, Rgb565>::pixel_packed(&Gouraud, &[rb as i32, pv[1], 0], 0, 0);
                    unrepacked_off += u64::from(!(near(0, one.r()) && near(2, one.b())));
                }
            }
        }
        // A level is off where the exact value lies within the drift of a boundary: about
        // the mean drift, 128·2⁻¹³ (measured: 1.56 % of these levels).
        assert!(off * 50 < total, "{off} of {total} levels off");
        assert!(
            unrepacked_off > 0,
            "no span drifts without re-packing: too short to test"
        );
    }

    /// A target without memory receives a long Gouraud span as runs ([`runs`] over
    /// [`Packed`]), packed afresh every `PACK_RUN` pixels as the framebuffer's span is: the
    /// same pixels.
    #[test]
    fn long_runs_equal_the_framebuffer_span() {
        use crate::target::Target;
        use core::ops::Range;
        use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
        struct Runs {
            row: [Rgb565; 4096],
        }
        impl Target for Runs {
            type Pixel = Rgb565;
            const HAS_MEMORY: bool = false;
            fn width(&self) -> u16 {
                4096
            }
            fn rows(&self) -> Range<u16> {
                0..1
            }
            fn fill_run(&mut self, _: u16, x: u16, len: u16, p: Rgb565) {
                self.row[usize::from(x)..][..usize::from(len)].fill(p);
            }
            fn write_run(&mut self, _: u16, x: u16, pixels: &[Rgb565]) {
                self.row[usize::from(x)..][..pixels.len()].copy_from_slice(pixels);
            }
        }
        let mut rng = Rng(0x10_4096);
        let mut row = [Rgb565::BLACK; 4096];
        let mut target = Runs {
            row: [Rgb565::BLACK; 4096],
        };
        for case in 0..40 {
            let n = rng.range(300, 4097) as usize;
            let sp = long_span(&mut rng, n);
            Shade::<3, Rgb565>::linear_span::<false>(&Gouraud, &mut row[..n], &mut [], &sp);
            let (v, d) = Shade::<3, Rgb565>::pack(&Gouraud, sp.v, sp.d);
            let mut src = Packed {
                v,
                d,
                exact: sp.v,
                dx: sp.d,
                left: PACK_RUN,
                shade: &Gouraud,
            };
            let mut zrow = [u16::MAX; 4096];
            runs(
                false,
                &mut target,
                &mut zrow[..n],
                (0, 0, 0, n as u16, 0),
                &mut src,
            );
            assert!(row[..n] == target.row[..n], "case {case}: {n} pixels");
        }
    }
}
