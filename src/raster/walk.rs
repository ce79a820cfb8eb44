//! The row walk of a screen-linear triangle, split from the span writing: the walker steps the
//! edges and records each row's span, a batch of rows at a time, and hands the batch with the
//! triangle's planes to a span writer ([`SpanSink`]) behind one indirect call.
//!
//! The walker depends on the attribute count only, not on the pixel format, the target or the
//! shading: one walker serves every format, and only the span writers are instantiated per
//! format. Split so, each loop has the registers to itself: the edge walk keeps both edges in
//! registers, and the span writer computes a span's first values from the planes' low words
//! ([`Wrap`]) with two multiply-adds each, so no value is stepped from row to row.

use super::batch_asm;
use super::plane::{Plane, Stepper, Wrap};
use super::setup::setup_tri;
use super::span::{span, LinearSpan};
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Pixel, Target};

/// Rows per batch: S1's triangles span about 18 rows, so that with 16 most took two batches,
/// each with the span writer's call and its loads of the planes (measured, S1 against 16:
/// M0 -24 k, RV32 -19 k instructions; 24 rows and 64 gave the M0 -16 k and -11 k; the
/// buffer, filled with a run-time value, takes no library call at 32). On the M4F 20
/// (from 16: S1 1 689 770 -> 1 682 730, fill-Gouraud's raster 921 758 -> 920 670), not 32
/// (S1 -29 k more): the bands' pieces are at most 8 rows and gain nothing, and their ratio to
/// the full frame has a limit of 1.25x (S1-band8 was 1.242x at 16, 1.247x at 20, 1.264x at
/// 32, before the bands' culling took 38 k off).
const BATCH: usize = if ARMV7M { 20 } else { 32 };

/// ARMv7-M (the M4F), told from ARMv6-M by its compare-and-swap atomics: its span writers
/// take another shape (see [`Memory::each`] and Gouraud's `plane_spans`).
pub(super) const ARMV7M: bool = cfg!(all(target_arch = "arm", target_has_atomic = "32"));

/// A batch of a triangle's rows, for a span writer.
pub(crate) struct Spans<'a, const N: usize> {
    /// The first row.
    pub(super) y0: i32,
    /// Per row from `y0`: the first pixel in the low half, one past the last in the high
    /// half; 0 for a row with no pixel.
    pub(super) spans: &'a [u32],
    /// The depth plane.
    pub(super) z: Wrap,
    /// The attribute planes.
    pub(super) a: &'a [Wrap; N],
}

impl<const N: usize> Spans<'_, N> {
    /// The span of row `y` from pixel `x0`: the planes' values there, packed by `shade`.
    #[inline(always)]
    pub(super) fn linear_span<P: Pixel, S: Shade<N, P>>(
        &self,
        shade: &S,
        y: i32,
        x0: u16,
    ) -> LinearSpan<N> {
        let x = i32::from(x0);
        let (v, d) = shade.pack(self.a.map(|p| p.at(x, y)), self.a.map(|p| p.gx));
        LinearSpan {
            z: self.z.at(x, y),
            dz: self.z.gx,
            v,
            d,
            x0,
            y: y as u16,
        }
    }
}

/// Writes the spans of a batch of rows.
pub(super) trait SpanSink<const N: usize> {
    fn spans(&mut self, s: &Spans<'_, N>);
}

/// Sets up a triangle (screen-linear attributes) within the rows `rows.0..rows.1` of an image
/// `width` pixels wide and walks its rows into `sink`.
#[inline(never)]
pub(super) fn walk_linear<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
    sink: &mut dyn SpanSink<N>,
) {
    let mut edges = [None; 3];
    // By reference, in place: moved out, its reciprocal (which the planes' set-up reads by
    // reference) was copied (M0).
    let t = setup_tri(cfg, v, rows, &mut edges);
    let Some(t) = &t else {
        return;
    };
    let (v, sb, wide) = (t.corners(v), cfg.sub_bits(), cfg.wide());
    // In 32 bits: no 64-bit differences to check. A compact walk's one plane (here into a
    // target without memory) through its compact form, as in `walk_depth`; not elsewhere:
    // where the pipeline has the wide set-up, `new_wrap32` is linked for its other modes,
    // and the compact form was a second copy (dynamic565 +354 bytes).
    let z = if super::compact::<R, N>(cfg) {
        Plane::new_wrap32_alone(&t.p, v.map(|v| v.z), &t.recip, sb, wide)
    } else {
        Plane::new_wrap32(&t.p, v.map(|v| v.z), &t.recip, sb, wide)
    };
    let a: [Wrap; N] = core::array::from_fn(|k| {
        Plane::new_wrap32(&t.p, v.map(|v| v.attrs[k]), &t.recip, sb, wide)
    });
    // Any value would do (every entry is written before it is read); one known only at run
    // time rather than zero, which is a memset, a library call (some 50 instructions per
    // triangle on the M0, 41 on the M4F) where a few stores inline are fewer.
    let mut buf = [width as u32; BATCH];
    let mut n = 0usize;
    let mut y0 = 0i32;
    // The upper half's edges, then the lower half's: its new edge, if any, in its side's
    // place (indices into `edges` rather than copies of them).
    let (mut from, mut to, mut il, mut ir) = (t.lo, t.mid, 0, 1);
    for half in 0..2 {
        if half == 1 {
            (from, to) = (t.mid, t.hi);
            if edges[2].is_some() {
                (il, ir) = if t.lower_left { (2, 1) } else { (0, 2) };
            }
        }
        // A half without both edges draws nothing (as in `rows_loop`); the halves are
        // adjacent, so a batch begun in the upper one runs on into the lower.
        let (Some(mut el), Some(mut er)) = (edges[il], edges[ir]) else {
            continue;
        };
        if n == 0 {
            y0 = from;
        }
        let mut y = from;
        while y < to {
            // Rows up to the batch's end, in a loop of their own: no index to check per row.
            let k = ((to - y) as usize).min(BATCH - n);
            // A slice rather than `take(k)`: one pointer ends the loop, not two counters.
            let Some(rows) = buf.get_mut(n..n + k) else {
                break;
            };
            if !cfg!(target_arch = "arm") {
                // Both edges in one loop where registers are many (measured, S1: RV32 1.1 %
                // fewer instructions than below).
                for b in rows {
                    let (lo, hi) = (el.q.max(0), er.q.min(width));
                    // Both within `0..=width`, which is a u16, when the span has a pixel.
                    *b = if lo < hi {
                        lo as u32 | (hi as u32) << 16
                    } else {
                        0
                    };
                    el.step();
                    er.step();
                }
            } else {
                rows_by_edge::<false>(rows, &mut el, &mut er, width);
            }
            n += k;
            y += k as i32;
            if n == BATCH {
                sink.spans(&Spans {
                    y0,
                    spans: &buf,
                    z,
                    a: &a,
                });
                y0 += BATCH as i32;
                n = 0;
            }
        }
        (edges[il], edges[ir]) = (Some(el), Some(er));
    }
    if n > 0 {
        sink.spans(&Spans {
            y0,
            spans: &buf[..n.min(BATCH)],
            z,
            a: &a,
        });
    }
}

/// [`walk_linear`] of a triangle without attributes (flat shading) into memory, for the
/// pipelines without the wide set-up: each row's span written as the edges step it, with no
/// batch, no span writer behind a `dyn` call and no planes but depth's. A flat span's loop is
/// a few instructions, and the batches' machinery, which keeps the Gouraud and Phong loops'
/// registers to themselves, cost more flash than the whole walk does here (the flat no-clip
/// probe 558 bytes less on the M0, inlined into `triangle`, whose call it is). The same
/// spans, each with its exact values.
#[inline(always)]
pub(super) fn walk_depth<R: RasterCfg, const N: usize, P: Pixel, S: Shade<N, P>>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
    mem: &mut Memory<'_, P>,
    shade: &S,
) {
    if cfg.depth_test() {
        walk_depth_with::<R, N, P, S, true>(cfg, v, rows, width, mem, shade);
    } else {
        walk_depth_with::<R, N, P, S, false>(cfg, v, rows, width, mem, shade);
    }
}

/// [`walk_depth`]; `DEPTH`: the depth test is on.
#[inline(always)]
fn walk_depth_with<R: RasterCfg, const N: usize, P: Pixel, S: Shade<N, P>, const DEPTH: bool>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
    mem: &mut Memory<'_, P>,
    shade: &S,
) {
    let mut edges = [None; 3];
    let t = setup_tri(cfg, v, rows, &mut edges);
    let Some(t) = &t else {
        return;
    };
    let v = t.corners(v);
    let z = Plane::new_wrap32_alone(&t.p, v.map(|v| v.z), &t.recip, cfg.sub_bits(), cfg.wide());
    // The halves' edges as in `walk_linear`.
    let (mut from, mut to, mut il, mut ir) = (t.lo, t.mid, 0, 1);
    for half in 0..2 {
        if half == 1 {
            (from, to) = (t.mid, t.hi);
            if edges[2].is_some() {
                (il, ir) = if t.lower_left { (2, 1) } else { (0, 2) };
            }
        }
        let (Some(mut el), Some(mut er)) = (edges[il], edges[ir]) else {
            continue;
        };
        for y in from..to {
            let (lo, hi) = (el.q.max(0), er.q.min(width));
            // Both within `0..=width`, which is a u16, when the span has a pixel.
            if lo < hi {
                let (x0, x1) = (lo as u16, hi as u16);
                if let Some((row, zrow)) = mem.span::<DEPTH>(y, x0, x1) {
                    let sp = LinearSpan {
                        z: z.at(lo, y),
                        dz: z.gx,
                        v: [0; N],
                        d: [0; N],
                        x0,
                        y: y as u16,
                    };
                    shade.compact_span::<DEPTH>(row, zrow, &sp);
                }
            }
            el.step();
            er.step();
        }
        (edges[il], edges[ir]) = (Some(el), Some(er));
    }
}

/// The batch entries `rows` of the rows the edges `el` (left) and `er` (right) cross next,
/// stepping them, one edge at a time: each loop then keeps its edge in registers (both in one
/// loop, ARMv6-M kept them in memory: measured, S1 on the M0 0.2 % fewer instructions this
/// way, on the M4F 0.2 %).
#[inline(always)]
pub(super) fn rows_by_edge<const MERGED: bool>(
    rows: &mut [u32],
    el: &mut super::setup::Edge,
    er: &mut super::setup::Edge,
    width: i32,
) {
    for b in rows.iter_mut() {
        // Within `0..2^30`.
        *b = el.q.max(0) as u32;
        step::<MERGED>(el);
    }
    for b in rows {
        let (lo, hi) = (*b as i32, er.q.min(width));
        // Both within `0..=width`, which is a u16, when the span has a pixel.
        *b = if lo < hi {
            lo as u32 | (hi as u32) << 16
        } else {
            0
        };
        step::<MERGED>(er);
    }
}

/// [`Edge::step`](super::setup::Edge::step), or with `MERGED` its merged form
/// ([`Edge::step_merged`](super::setup::Edge::step_merged)).
#[inline(always)]
fn step<const MERGED: bool>(e: &mut super::setup::Edge) {
    if MERGED {
        e.step_merged();
    } else {
        e.step();
    }
}

/// The span of a batch entry, if it has pixels.
#[inline(always)]
fn span_of(s: u32) -> Option<(u16, u16)> {
    let (lo, hi) = (s as u16, (s >> 16) as u16);
    (lo < hi).then_some((lo, hi))
}

/// A target's memory ([`Target::pixels_mut`]) and a depth buffer's ([`DepthBuffer::rows_mut`]),
/// for span writers.
pub(crate) struct Memory<'t, P> {
    pub(super) color: &'t mut [P],
    /// The target's width and first row.
    pub(super) cw: u16,
    pub(super) c0: i32,
    /// Without the depth test: empty.
    pub(super) depth: &'t mut [u16],
    /// Its stride: 0 where every row shares one ([`DepthBuffer::shared_row`]), as
    /// [`DepthBuffer::span_mut`] has it.
    pub(super) dw: u16,
    pub(super) d0: i32,
}

impl<P> Memory<'_, P> {
    /// The spans' width bound for a batch of `rows` rows whose first starts at `co` pixels
    /// into the colour buffer and `zo` into the depth buffer: the narrower of the two
    /// buffers' rows (at most `cw`), if every row of the batch holds that many pixels in both
    /// (`None` otherwise, and for no row). One test a batch, where slicing tested each span's
    /// two ranges (some 17 instructions a span on the M0, whose S1 has 8 832 spans of 3.7
    /// pixels on average).
    #[inline(always)]
    fn batch_width<const DEPTH: bool>(&self, rows: usize, co: usize, zo: usize) -> Option<usize> {
        // 16-bit factors: a product within 32 bits, one instruction (a checked product of
        // `usize`s is a library call on the M0).
        let last = u32::from(u16::try_from(rows.checked_sub(1)?).ok()?);
        let at = |stride: u16| last * u32::from(stride);
        let mut w = usize::from(self.cw);
        if DEPTH {
            // A shared row (stride 0) is the whole buffer; a row of a strided one its stride.
            let dw = usize::from(self.dw);
            w = w.min(if dw == 0 { self.depth.len() } else { dw });
            let end = zo.checked_add(w)?.checked_add(at(self.dw) as usize)?;
            if end > self.depth.len() {
                return None;
            }
        }
        let end = co.checked_add(w)?.checked_add(at(self.cw) as usize)?;
        (end <= self.color.len()).then_some(w)
    }

    /// Gouraud's RGB565 spans of batch `s` through the batch loop
    /// ([`batch_asm::batch565`], without `DEPTH` [`batch_asm::batch565_nodepth`]) with
    /// `rows`, the spans it leaves (long, or with a depth below 0) through `f` as
    /// [`Memory::each`] calls it. `false`, drawing nothing, where that loop does not run (a
    /// target without one, or a format that is not RGB565's words).
    #[inline(always)]
    pub(super) fn gouraud565<const DEPTH: bool>(
        &mut self,
        s: &Spans<'_, 3>,
        rows: &mut batch_asm::Rows,
        mut f: impl FnMut(&mut [P], &mut [u16], i32, u16),
    ) -> bool
    where
        P: Pixel,
    {
        if P::as_rgb565_words(self.color).is_none() {
            return false;
        }
        // The set-up keeps rows within both buffers'.
        let (Ok(rc), Ok(rd)) = (
            usize::try_from(s.y0 - self.c0),
            usize::try_from(s.y0 - self.d0),
        ) else {
            return true;
        };
        let (cw, dw) = (usize::from(self.cw), usize::from(self.dw));
        let (co, zo) = (rc * cw, rd * dw);
        // As in `each`: a batch that is not within both buffers (none) draws nothing.
        let Some(w) = self.batch_width::<DEPTH>(s.spans.len(), co, zo) else {
            return true;
        };
        let frame = batch_asm::Frame { co, cw, zo, dw, w };
        let mut from = 0;
        loop {
            let Some(words) = P::as_rgb565_words(self.color) else {
                return true;
            };
            // SAFETY: `batch_width` returned `w` (at most `cw`, below 2^16) only if the
            // batch's last row `r − 1` holds `co + (r − 1)·cw + w ≤ color.len()` and, with
            // DEPTH, `zo + (r − 1)·dw + w ≤ depth.len()`; every row `j < r` has smaller
            // offsets. `words` is the colour buffer's words, of its length.
            #[allow(unsafe_code)]
            let done = unsafe {
                if DEPTH {
                    batch_asm::batch565(words, self.depth, &frame, s.spans, from, rows)
                } else {
                    batch_asm::batch565_nodepth(words, &frame, s.spans, from, rows)
                }
            };
            let Some(j) = done else {
                return false;
            };
            let Some(&e) = s.spans.get(j) else {
                return true;
            };
            // The span the loop left, as `each` has it (checked: this is rare).
            let (lo, hi) = (e as u16, (e >> 16) as u16);
            let (l, h) = (usize::from(lo), usize::from(hi).min(w));
            let (c, z) = (co + j * cw + l, zo + j * dw + l);
            if l < h {
                let zrow = if DEPTH {
                    self.depth.get_mut(z..z + (h - l))
                } else {
                    Some(&mut [][..])
                };
                if let (Some(row), Some(zrow)) = (self.color.get_mut(c..c + (h - l)), zrow) {
                    f(row, zrow, s.y0 + j as i32, lo);
                }
            }
            from = j + 1;
        }
    }

    /// The pixels and depths (empty without `DEPTH`) of the span `lo..hi` of row `y`, if
    /// both buffers hold it: [`Memory::each`]'s slices for one row.
    #[inline(always)]
    fn span<const DEPTH: bool>(
        &mut self,
        y: i32,
        lo: u16,
        hi: u16,
    ) -> Option<(&mut [P], &mut [u16])> {
        let (rc, rd) = (
            usize::try_from(y - self.c0).ok()?,
            usize::try_from(y - self.d0).ok()?,
        );
        let (l, h) = (usize::from(lo), usize::from(hi));
        let (co, zo) = (rc * usize::from(self.cw), rd * usize::from(self.dw));
        let zrow = if DEPTH {
            self.depth.get_mut(zo + l..zo + h)?
        } else {
            &mut [][..]
        };
        Some((self.color.get_mut(co + l..co + h)?, zrow))
    }

    /// Calls `f(row, zrow, y, x0)` with the pixels and depths of every span of `s` that has
    /// pixels; `DEPTH`: the depth test is on (else `zrow` is empty). `TAILS`: the slices as
    /// below for a writer whose loop is inline (Gouraud's `plane_spans`); else as on the M4F
    /// (measured on the M0 with a call of `plane_span` per span, fill-flat: 13.1
    /// instructions a pixel the other way, 11.7 this way).
    #[inline(always)]
    pub(super) fn each<const N: usize, const DEPTH: bool, const TAILS: bool>(
        &mut self,
        s: &Spans<'_, N>,
        mut f: impl FnMut(&mut [P], &mut [u16], i32, u16),
    ) {
        // The set-up keeps rows within both buffers'.
        let (Ok(rc), Ok(rd)) = (
            usize::try_from(s.y0 - self.c0),
            usize::try_from(s.y0 - self.d0),
        ) else {
            return;
        };
        let (cw, dw) = (usize::from(self.cw), usize::from(self.dw));
        let (mut co, mut zo) = (rc * cw, rd * dw);
        // On the M4F only, whose span writer calls the span out of line: where the writer
        // has the span's loop inline, it then kept less in registers (measured, S1: M4F
        // 1.6 % fewer instructions; M0 3.3 % and RV32 4 % more; the M0 again in session 11:
        // +60 k, 2.2 %).
        if ARMV7M && self.rows::<N, DEPTH>(s, co, zo, &mut f) {
            return;
        }
        if ARMV7M || !TAILS {
            // Both slices taken before either is tested: on the M4F the tests then merge
            // into one conditional block (measured: S1 1.4 % fewer instructions than
            // below; on the M0 2.4 % more).
            for (y, &e) in (s.y0..).zip(s.spans) {
                if let Some((lo, hi)) = span_of(e) {
                    let (l, h) = (usize::from(lo), usize::from(hi));
                    let zrow = if DEPTH {
                        self.depth.get_mut(zo + l..zo + h)
                    } else {
                        Some(&mut [][..])
                    };
                    if let (Some(row), Some(zrow)) = (self.color.get_mut(co + l..co + h), zrow) {
                        f(row, zrow, y, lo);
                    }
                }
                co += cw;
                zo += dw;
            }
            return;
        }
        // With the depth test only: without it a span's one range took fewer tests than the
        // batch's (measured, the microbit's S1 in 8-row bands without depth: +0.5 % with).
        if crate::math::ARMV6M && DEPTH {
            // The set-up keeps every span within both buffers: a batch that is not (none)
            // draws nothing.
            let Some(w) = self.batch_width::<DEPTH>(s.spans.len(), co, zo) else {
                return;
            };
            for (y, &e) in (s.y0..).zip(s.spans) {
                let (c, z) = (co, zo);
                co += cw;
                zo += dw;
                let (lo, hi) = (e as u16, (e >> 16) as u16);
                let (l, h) = (usize::from(lo), usize::from(hi).min(w));
                if l >= h {
                    continue;
                }
                let n = h - l;
                // SAFETY: `batch_width` returned `w` only if the batch's last row `r − 1` (`r =
                // s.spans.len()`) holds `co₀ + (r − 1)·cw + w ≤ color.len()` and, with DEPTH,
                // `zo₀ + (r − 1)·dw + w ≤ depth.len()`, computed without overflow. This is row
                // `j < r`: `c = co₀ + j·cw` and `z = zo₀ + j·dw` are at most those, and `l < h
                // ≤ w`: `c + l + n = c + h ≤ color.len()` and `z + h ≤ depth.len()` (DEPTH
                // holds here), so both
                // ranges lie within their slices. Each slice is an exclusive borrow of its
                // buffer (two distinct fields), used only until `f` returns.
                #[allow(unsafe_code)]
                let (row, zrow) = unsafe {
                    (
                        core::slice::from_raw_parts_mut(self.color.as_mut_ptr().add(c + l), n),
                        core::slice::from_raw_parts_mut(self.depth.as_mut_ptr().add(z + l), n),
                    )
                };
                f(row, zrow, y, lo);
            }
            return;
        }
        for (y, &e) in (s.y0..).zip(s.spans) {
            let (c, z) = (co, zo);
            co += cw;
            zo += dw;
            let Some((lo, hi)) = span_of(e) else {
                continue;
            };
            let (l, h) = (usize::from(lo), usize::from(hi));
            // Both of one length, which the span writer then knows.
            let n = usize::from(hi - lo);
            let (row, zrow) = if crate::math::ARMV6M {
                // Without the depth test only (depth-tested batches take the path above). The
                // slice as a tail and its head: tests that LLVM keeps as branches on ARMv6-M,
                // where it turned the range's into flags in registers (measured with depth:
                // S1 4 % fewer instructions on the M0; on RV32 1.5 % more; with `checked_add(h)`
                // ends instead, the pixel loop spilled, 8 % more).
                let (cl, clen) = (c + l, self.color.len());
                if cl > clen || n > clen - cl {
                    continue;
                }
                let Some(row) = self.color.get_mut(cl..).and_then(|r| r.get_mut(..n)) else {
                    continue;
                };
                (row, &mut [][..])
            } else {
                let Some(row) = self.color.get_mut(c + l..c + h) else {
                    continue;
                };
                let zrow = if DEPTH {
                    let Some(zrow) = self.depth.get_mut(z + l..z + h) else {
                        continue;
                    };
                    zrow
                } else {
                    &mut [][..]
                };
                (row, zrow)
            };
            f(row, zrow, y, lo);
        }
    }
}

impl<P> Memory<'_, P> {
    /// [`Memory::each`] where both buffers have rows of one width (the depth buffer's not
    /// shared): the batch's rows taken whole from each buffer, with one bounds check per
    /// buffer, and each span from its rows with one more (the rows of one length, both
    /// slices' checks are the same). `false`, doing nothing, for other buffers or rows out of
    /// them.
    #[inline(always)]
    fn rows<const N: usize, const DEPTH: bool>(
        &mut self,
        s: &Spans<'_, N>,
        co: usize,
        zo: usize,
        f: &mut impl FnMut(&mut [P], &mut [u16], i32, u16),
    ) -> bool {
        let w = usize::from(self.cw);
        if w == 0 || (DEPTH && usize::from(self.dw) != w) {
            return false;
        }
        let len = s.spans.len() * w;
        let Some(color) = self.color.get_mut(co..co + len) else {
            return false;
        };
        // Each row at its offset in the batch's rows rather than as a chunk of them: a chunk
        // iterator tests the rows left against the width every row, the offset only its span's
        // end against the rows'. The walker clips every span to `width`, at most `w`, so that
        // a span stays within its row; the slice's test keeps it within the buffers whatever.
        // (Sliced from the row's offset first, `get_mut(off..)` then the span, so that the
        // span's own `lo < hi` stood for the range's order: S1 +24 k on the M4F.)
        let mut off = 0usize;
        if !DEPTH {
            for (y, &e) in (s.y0..).zip(s.spans) {
                if let Some((lo, hi)) = span_of(e) {
                    let r = off + usize::from(lo)..off + usize::from(hi);
                    if let Some(row) = color.get_mut(r) {
                        f(row, &mut [][..], y, lo);
                    }
                }
                off += w;
            }
            return true;
        }
        let Some(depth) = self.depth.get_mut(zo..zo + len) else {
            return false;
        };
        // With the depth test, the rows as chunks of both buffers, zipped: the zip of chunk
        // iterators is counted once (trusted random access), not tested per row, and each
        // chunk is known to be `w` long, so that a span's one test is its end against `w`
        // for both slices (measured on the M4F against the offsets above: S1 1 694 142 ->
        // 1 689 770, about a row's instruction; fill-Gouraud's raster 922 502 -> 921 758).
        // The row from the index, not from `(s.y0..)` zipped: a `RangeFrom` has no trusted
        // random access, and the zip with it would be stepped one iterator at a time.
        for (i, ((row, zrow), &e)) in color
            .chunks_exact_mut(w)
            .zip(depth.chunks_exact_mut(w))
            .zip(s.spans)
            .enumerate()
        {
            if let Some((lo, hi)) = span_of(e) {
                let r = usize::from(lo)..usize::from(hi);
                if let (Some(row), Some(zrow)) = (row.get_mut(r.clone()), zrow.get_mut(r)) {
                    // Within the batch's rows, which are `u16`.
                    f(row, zrow, s.y0 + i as i32, lo);
                }
            }
        }
        true
    }
}

/// Writes spans straight into a target's memory: per row, one slice of each buffer, bounds
/// checked once. The depth test is asked of the configuration, not copied into a field:
/// behind `walk_linear`'s `dyn` sink a copied flag is a run-time value, and a configuration
/// fixed to one answer linked both writers (the Gouraud probe 734 bytes more).
pub(super) struct Direct<'t, 's, P, S, R> {
    pub(super) mem: Memory<'t, P>,
    pub(super) cfg: &'s R,
    pub(super) shade: &'s S,
}

impl<P: Pixel, S, R: RasterCfg, const N: usize> SpanSink<N> for Direct<'_, '_, P, S, R>
where
    S: Shade<N, P>,
{
    fn spans(&mut self, s: &Spans<'_, N>) {
        if self.cfg.depth_test() {
            self.shade.plane_spans::<true>(&mut self.mem, s);
        } else {
            self.shade.plane_spans::<false>(&mut self.mem, s);
        }
    }
}

/// Writes spans through the [`Target`] methods, one row at a time ([`span`]): targets without
/// memory, or that record the rows written.
pub(super) struct Each<'a, 'd, R, T, S> {
    pub(super) cfg: &'a R,
    pub(super) target: &'a mut T,
    pub(super) depth: &'a mut DepthBuffer<'d>,
    pub(super) shade: &'a S,
}

impl<R: RasterCfg, T: Target, S, const N: usize> SpanSink<N> for Each<'_, '_, R, T, S>
where
    S: Shade<N, T::Pixel>,
{
    fn spans(&mut self, s: &Spans<'_, N>) {
        let d = s.a.map(|p| p.gx);
        for (y, &e) in (s.y0..).zip(s.spans) {
            if let Some((lo, hi)) = span_of(e) {
                let x = i32::from(lo);
                let mut st = Fixed {
                    v: s.a.map(|p| p.at(x, y)),
                    d,
                };
                span(
                    self.cfg,
                    y as u16,
                    lo,
                    hi,
                    s.z.at(x, y),
                    s.z.gx,
                    &mut st,
                    self.target,
                    self.depth,
                    self.shade,
                );
            }
        }
    }
}

/// A span's values from its first pixel, stepped by constant increments.
struct Fixed<const N: usize> {
    v: [i32; N],
    d: [i32; N],
}

impl<const N: usize> Stepper<N> for Fixed<N> {
    fn row(&mut self, _x: i32, _y: i32, _dx: i32, _first: bool) {}
    fn begin_span(&mut self, _len: i32) {}
    #[inline(always)]
    fn current(&self) -> &[i32; N] {
        &self.v
    }
    #[inline(always)]
    fn step(&mut self) {
        for k in 0..N {
            self.v[k] = self.v[k].wrapping_add(self.d[k]);
        }
    }
    #[inline(always)]
    fn linear_step(&self) -> Option<[i32; N]> {
        Some(self.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::test_rng::Rng;

    /// `batch_width` grants a width only where every row of the batch holds it in both
    /// buffers, and grants it wherever they do: checked against the rows' ends one by one in
    /// 128-bit arithmetic, over strides and offsets to the ends of their ranges (shared depth
    /// rows among them), so that the unchecked slicing that trusts it stays in bounds.
    #[test]
    fn batch_width_is_the_width_every_row_holds() {
        let mut rng = Rng(0x5be0_cd19_137e_2179);
        let (mut color, mut depth) = ([0u16; 64], [0u16; 64]);
        let mut granted = 0;
        for i in 0..200_000u32 {
            let pick = |rng: &mut Rng, small: i64, big: i64| {
                if i % 3 == 0 {
                    rng.range(0, big)
                } else {
                    rng.range(0, small)
                }
            };
            let clen = pick(&mut rng, 65, 65) as usize;
            let dlen = pick(&mut rng, 65, 65) as usize;
            let cw = pick(&mut rng, 12, 65_536) as u16;
            let dw = if i % 4 == 0 {
                0
            } else {
                pick(&mut rng, 12, 65_536) as u16
            };
            let rows = pick(&mut rng, 6, 70_000) as usize;
            let co = pick(&mut rng, 40, i64::from(u32::MAX)) as usize;
            let zo = if dw == 0 {
                0
            } else {
                pick(&mut rng, 40, i64::from(u32::MAX)) as usize
            };
            let m = Memory {
                color: &mut color[..clen],
                cw,
                c0: 0,
                depth: &mut depth[..dlen],
                dw,
                d0: 0,
            };
            for depth_test in [false, true] {
                let got = if depth_test {
                    m.batch_width::<true>(rows, co, zo)
                } else {
                    m.batch_width::<false>(rows, co, zo)
                };
                // The widest span every row holds: the colour row, and the depth row (its
                // whole buffer when shared).
                let mut w = u128::from(cw);
                if depth_test {
                    w = w.min(if dw == 0 {
                        dlen as u128
                    } else {
                        u128::from(dw)
                    });
                }
                let fits = rows > 0
                    && (0..rows.min(3) as u128).chain([rows as u128 - 1]).all(|j| {
                        let c_end = co as u128 + j * u128::from(cw) + w;
                        let z_end = zo as u128 + j * u128::from(dw) + w;
                        c_end <= clen as u128 && (!depth_test || z_end <= dlen as u128)
                    });
                // Beyond 2^16 rows the test declines (no batch has that many).
                let want = (fits && rows <= 1 << 16).then_some(w as usize);
                assert_eq!(
                    got, want,
                    "rows {rows} co {co} zo {zo} cw {cw} dw {dw} lens {clen} {dlen} depth {depth_test}"
                );
                granted += usize::from(got.is_some());
            }
        }
        assert!(granted > 20_000, "{granted}");
    }
}
