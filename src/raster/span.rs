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
    let mut prev = 0i32;
    let (mut cur_l, mut cur_r) = (None, None);
    for &(from, to, left, right) in halves {
        cur_l = left.or(cur_l);
        cur_r = right.or(cur_r);
        let (Some(l), Some(r)) = (cur_l.as_mut(), cur_r.as_mut()) else {
            continue;
        };
        for py in from..to {
            let (lo, hi) = (l.q.max(0), r.q.min(width));
            let y = py as i32;
            let first = py == row_lo;
            let dx = lo.wrapping_sub(prev);
            zt.row(zplane, lo, y, dx, first);
            st.row(lo, y, dx, first);
            prev = lo;
            if lo < hi {
                st.begin_span(hi - lo);
                span(
                    cfg, py as u16, lo as u16, hi as u16, zt.row, zt.gx, st, target, depth, shade,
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
    let Some(zrow) = depth.span_mut(y, x0, x1) else {
        return;
    };
    let zshift = Z_FRAC + F;
    let step = |a: &mut A, z: &mut i32| {
        *z = z.wrapping_add(dz);
        a.step();
    };
    let row = if T::HAS_MEMORY {
        target.span_mut(y, x0, x1)
    } else {
        None
    };
    if let Some(row) = row {
        if cfg.depth_test() {
            for (x, (px, zd)) in (x0..).zip(row.iter_mut().zip(zrow.iter_mut())) {
                let zz = (z.max(0) >> zshift) as u16;
                if zz < *zd {
                    *zd = zz;
                    *px = shade.pixel(a.current(), x, y);
                }
                step(a, &mut z);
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
    if !T::SENDS_RUNS {
        return;
    }
    // No memory: runs of visible pixels, each sent once.
    let constant = shade.constant();
    let mut buf = [T::Pixel::from_levels(0, 0, 0, 0, 0); RUN];
    let mut n = 0usize;
    let mut start = x0;
    for (x, zd) in (x0..).zip(zrow.iter_mut()) {
        let zz = (z.max(0) >> zshift) as u16;
        if !cfg.depth_test() || zz < *zd {
            if cfg.depth_test() {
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
                buf[n] = shade.pixel(a.current(), x, y);
            }
            n += 1;
        } else if n > 0 {
            emit(target, y, start, n, constant, &buf);
            n = 0;
        }
        step(a, &mut z);
    }
    if n > 0 {
        emit(target, y, start, n, constant, &buf);
    }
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

impl<P: Pixel> Shade<3, P> for Gouraud {
    #[inline(always)]
    fn pixel(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        // The vertex levels carry half a level (see `LEVEL_BIAS`), so truncation rounds. At
        // covered pixels each value is a convex combination of non-negative vertex levels up to
        // a few units of gradient rounding, far less than that half: no clamp is needed.
        const S: u32 = LEVEL_FRAC + F;
        P::from_levels(
            (a[0] as u32) >> S,
            (a[1] as u32) >> S,
            (a[2] as u32) >> S,
            x,
            y,
        )
    }
}
