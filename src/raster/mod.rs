//! Triangle setup and spans: exact integer coverage with the top-left rule, plane-equation
//! gradients, and span loops stepped by additions.
//!
//! Coverage follows `docs/raster-model.md` exactly. Each edge is walked from scanline to
//! scanline by an integer DDA (quotient and remainder), so the first and last pixel of every
//! span are the exact ceiling divisions of the edge equations: triangles that share an edge
//! cover each pixel on it once. Attributes are plane equations `V = C + Gx·px + Gy·py`, set up
//! once per triangle and stepped by additions from row to row and pixel to pixel, exact modulo
//! 2³². Quadratic Phong's terms are quadratics in `(px, py)` with integer coefficients, fitted
//! per triangle and stepped by second-order forward differences, exact in the same way.
//!
//! The span loop is generic over the shading (`Shade`) and the pixel format, so each
//! combination is its own loop with no per-pixel branch on the mode.

mod batch_asm;
mod interval;
mod perspective;
mod plane;
mod quadratic;
mod resume;
mod setup;
mod span;
mod walk;

pub(crate) use quadratic::triangle_quadratic;
pub(crate) use resume::{setup_walk, Walk};
pub(crate) use span::{
    depth_span, plain_linear_span, Flat, Gouraud, LinearSpan, LEVEL_BIAS, LEVEL_FRAC,
};

use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Pixel, Target};
use setup::{setup, Setup};
use span::rows_loop;

/// Extra fractional bits of interpolated attributes and depth.
pub(crate) const F: u32 = 8;

/// What a shading mode computes per pixel from its `N` interpolated attributes.
pub(crate) trait Shade<const N: usize, P: Pixel> {
    /// The pixel at `(x, y)` with the interpolated attributes (each with `F` extra bits).
    fn pixel(&self, attrs: &[i32; N], x: u16, y: u16) -> P;
    /// The pixel, if it is the same everywhere (flat shading into an undithered format): spans
    /// to targets without memory then go out as one-colour runs.
    fn constant(&self) -> Option<P> {
        None
    }
    /// How far (in the interpolated units, with `F` extra bits) each attribute may stray from
    /// its perspective-correct value for the pixel to stay within a quarter level of what
    /// exact interpolation gives, over the triangle with these corner attributes: what bounds
    /// perspective correction's intervals. By default 0: exact at every pixel wherever `w`
    /// varies along the rows.
    fn interval_tolerance(&self, _corners: &[[i64; N]; 3]) -> [u64; N] {
        [0; N]
    }
    /// The values a linear span steps, from the exact values at its first pixel and their
    /// exact steps (by default these themselves): a shading may pack them.
    #[inline(always)]
    fn pack(&self, v: [i32; N], d: [i32; N]) -> ([i32; N], [i32; N]) {
        (v, d)
    }
    /// The pixel from values in [`Shade::pack`]'s form.
    #[inline(always)]
    fn pixel_packed(&self, attrs: &[i32; N], x: u16, y: u16) -> P {
        self.pixel(attrs, x, y)
    }
    /// A span of values linear along it, into memory: out of line, so that its loop has the
    /// registers to itself (inlined into the triangle's row loop, LLVM spilled the stepped
    /// values and reloaded them per pixel), every value in a register and one addition per
    /// value and pixel. `DEPTH`: the depth test is on (without it, `zrow` may be empty and
    /// is not to be read).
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
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<N>)
    where
        Self: Sized,
    {
        span::plain_linear_span::<N, P, Self, DEPTH>(self, row, zrow, sp);
    }
    /// [`Shade::linear_span`] for the compact walks ([`compact`]): by default the same. A
    /// shading may take a smaller form there.
    #[inline(always)]
    fn compact_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<N>)
    where
        Self: Sized,
    {
        self.linear_span::<DEPTH>(row, zrow, sp);
    }
    /// A span of values linear along it (`sp`), into memory, each pixel [`Shade::pixel`] of the
    /// exact values `sp.v + k·sp.d` (in wrapping arithmetic), tested and written as a forward
    /// per-pixel walk does: what the runs of a perspective-correct triangle take (see
    /// [`perspective`]), where the values are not those of [`Shade::pack`]. A shading whose
    /// `pack` is the identity may answer with its [`Shade::linear_span`].
    // Indexed: stepped through a zip or `from_fn`, the probes' perspective code was 70 to 130
    // bytes larger (measured on the M0).
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn exact_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<N>)
    where
        Self: Sized,
    {
        let (mut z, mut v, y) = (sp.z, sp.v, sp.y);
        if DEPTH {
            for (x, (px, zd)) in (sp.x0..).zip(row.iter_mut().zip(zrow.iter_mut())) {
                let zz = span::depth_of(z);
                if zz < *zd {
                    *zd = zz;
                    *px = self.pixel(&v, x, y);
                }
                z = z.wrapping_add(sp.dz);
                for k in 0..N {
                    v[k] = v[k].wrapping_add(sp.d[k]);
                }
            }
        } else {
            // Without the depth test OpenGL neither reads nor writes depth.
            for (x, px) in (sp.x0..).zip(row.iter_mut()) {
                *px = self.pixel(&v, x, y);
                for k in 0..N {
                    v[k] = v[k].wrapping_add(sp.d[k]);
                }
            }
        }
    }
    /// The span of row `y` from pixel `x0` whose values are the planes of `planes` (the span
    /// writer of a batch of rows, [`walk`]): by default their values there, packed, to
    /// [`Shade::linear_span`]. A shading whose loop is small does it all in one function out of
    /// line, so that the span's state never passes through memory.
    #[inline(always)]
    fn plane_span<const DEPTH: bool>(
        &self,
        row: &mut [P],
        zrow: &mut [u16],
        planes: &walk::Spans<'_, N>,
        y: i32,
        x0: u16,
    ) where
        Self: Sized,
    {
        let sp = planes.linear_span(self, y, x0);
        self.linear_span::<DEPTH>(row, zrow, &sp);
    }
    /// The spans of a batch of rows into memory: by default one [`Shade::plane_span`] each. A
    /// shading may take the batch whole, to set up what its spans share once.
    #[inline(always)]
    fn plane_spans<const DEPTH: bool>(&self, mem: &mut walk::Memory<'_, P>, s: &walk::Spans<'_, N>)
    where
        Self: Sized,
    {
        mem.each::<N, DEPTH, false>(s, |row, zrow, y, x0| {
            self.plane_span::<DEPTH>(row, zrow, s, y, x0)
        });
    }
}

/// Rasterization settings. A configuration fixed at compile time answers with constants, so
/// the paths it does not take (depth test off, perspective correction) are not linked.
pub(crate) trait RasterCfg: Copy {
    /// Fractional bits of the screen coordinates.
    fn sub_bits(&self) -> u32;
    /// Depth test (less) and depth writes.
    fn depth_test(&self) -> bool;
    /// Perspective-correct attributes, exact every `2^log2` pixels and linear between;
    /// `None` for screen-space linear interpolation.
    fn perspective(&self) -> Option<u32>;
    /// Whether corners beyond the 32-bit set-up's domain ([−2^13, 2^13) subpixels) are set
    /// up (in 64-bit arithmetic). If not, a triangle with such a corner draws nothing: for a
    /// pipeline that proves none reaches the set-up ([`crate::clip::Viewport::narrow`]),
    /// which then does not link the 64-bit set-up.
    fn wide(&self) -> bool {
        true
    }
}

/// Whether triangles of `N` attributes take the compact forms of the walk: flat shading (no
/// attributes) in a pipeline without the wide set-up (a configuration fixed at compile time,
/// [`crate::pipeline::config::Small`], whose firmware links this walk alone). Its span loop
/// is a few instructions and its one plane is depth's, so that the forms that save the
/// Gouraud and Phong walks instructions cost it more flash than they save: here the rows go
/// straight to memory without batches or a `dyn` span writer ([`walk::walk_depth`]), depth
/// takes one general form in plain 64-bit operations ([`plane::Plane::new_wrap32_alone`]),
/// the edges are set up in a loop and divide by the library's division, the area's
/// reciprocal takes one quotient bit a step on the M0 (the library's 64-bit division
/// elsewhere), and the span is one clamped loop
/// ([`Shade::compact_span`]): flat no-clip probe 10 920 -> 8 092 bytes on the M0 with the
/// shading's changes, for a Fixed flat S3 frame 8.9 % slower on the M0 (M4F 7.8 %, RV32
/// 0.4 %). The pipelines with the wide set-up link the general walk for their other modes,
/// and keep it.
#[inline(always)]
pub(super) fn compact<R: RasterCfg, const N: usize>(cfg: &R) -> bool {
    N == 0 && !cfg.wide()
}

/// Draws one triangle of screen vertices (any winding; degenerate ones draw nothing) with its
/// attributes interpolated linearly (screen-space or perspective-correct).
///
/// Screen-linear triangles are walked by [`walk::walk_linear`], and perspective-correct ones
/// into memory by [`perspective::walk_perspective`], each the same for every target and
/// shading: what depends on them is the span writer only.
#[inline(never)]
pub(crate) fn triangle<R: RasterCfg, const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let (tr, dr) = (target.rows(), depth.rows());
    let rows = (
        i64::from(tr.start.max(dr.start)),
        i64::from(tr.end.min(dr.end)),
    );
    let tw = target.width();
    let width = i32::from(tw.min(depth.width()));
    if N > 0 && cfg.perspective().is_some() {
        if T::HAS_MEMORY && !T::SENDS_RUNS {
            let mut sink = perspective::Memory {
                cfg,
                target,
                depth,
                shade,
            };
            return perspective::walk_perspective(cfg, v, rows, width, &mut sink);
        }
        return triangle_perspective(cfg, v, target, depth, shade);
    }
    let depth_test = cfg.depth_test();
    if T::HAS_MEMORY {
        if let Some(color) = target.pixels_mut() {
            // Without the depth test no depth is read: an empty row (see `linear_span`).
            let (zs, stride) = if depth_test {
                depth.rows_mut()
            } else {
                (&mut [][..], 0)
            };
            let mut mem = walk::Memory {
                color,
                cw: tw,
                c0: i32::from(tr.start),
                depth: zs,
                dw: stride,
                d0: i32::from(dr.start),
            };
            if compact::<R, N>(cfg) {
                return walk::walk_depth(cfg, v, rows, width, &mut mem, shade);
            }
            let mut sink = walk::Direct { mem, cfg, shade };
            return walk::walk_linear(cfg, v, rows, width, &mut sink);
        }
    }
    let mut sink = walk::Each {
        cfg,
        target,
        depth,
        shade,
    };
    walk::walk_linear(cfg, v, rows, width, &mut sink);
}

/// [`triangle`] with perspective-correct attributes into a target that sends runs, per pixel.
#[inline(never)]
fn triangle_perspective<R: RasterCfg, const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let Some(s) = setup(cfg, v, target, depth) else {
        return;
    };
    let mut st = perspective::state(cfg, v, &s, |raw| shade.interval_tolerance(raw));
    let Setup {
        row_lo,
        width,
        halves,
        zplane,
        ..
    } = s;
    rows_loop(
        cfg, row_lo, width, &halves, &zplane, &mut st, target, depth, shade,
    );
}

#[cfg(test)]
mod tests;
