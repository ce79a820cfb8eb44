//! Triangles drawn in pieces: the set-up once into a small `Copy` state ([`Walk`]), then the
//! rows walked band by band, each piece stopping at a band's last row and the next resuming
//! where it stopped.
//!
//! The pieces draw exactly the pixels of [`super::triangle`]: the edges are the same integer
//! walkers stepped over the same rows, and each piece hands its rows, a batch at a time, to the
//! span writers of the whole-frame walk ([`super::walk`]) with the same planes' low words
//! ([`Wrap`]): a span's values come from its row and column, not from values stepped from band
//! to band, so a piece resumes with nothing but its edges. Screen-linear interpolation only: a
//! perspective stepper holds more than planes, too much to carry from band to band.

use super::plane::{Plane, Wrap};
use super::setup::{setup_tri, Edge};
use super::walk::{rows_by_edge, Direct, Each, Memory, SpanSink, Spans};
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Target};

/// A set-up triangle between two rows of its walk: its edges, how to make the edge its lower
/// half starts with, and its depth and `N` attribute planes.
///
/// What a band walker carries for every triangle that continues into the next band, so it is
/// kept small: rows in 16 bits (a viewport has at most 16 384), flags in a byte, and the
/// lower half's new edge not held but set up when the walk reaches it, from the corners
/// (the same call with the same values as [`setup_in`]'s, so the same edge).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk<const N: usize> {
    /// The next row to walk.
    py: u16,
    /// The first row of the lower half.
    mid: u16,
    /// One past the last row.
    hi: u16,
    /// Which edges are set ([`LEFT`], [`RIGHT`]), whether the lower half has a new edge
    /// ([`LOWER`]) and on which side ([`LOWER_LEFT`]: it replaces the left edge, else the
    /// right one); in bits [`LOWER_SHIFT`].. where that edge runs from: set-up corner
    /// `i` (0 to 2) to the next, and [`SWAPPED`]: set-up swapped the input's corners 1 and 2.
    has: u8,
    l: Edge,
    r: Edge,
    z: Wrap,
    a: [Wrap; N],
}

const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const LOWER: u8 = 4;
const LOWER_LEFT: u8 = 8;
/// The first bit of the lower edge's start corner.
const LOWER_SHIFT: u8 = 4;
/// Set-up swapped corners 1 and 2.
const SWAPPED: u8 = 64;

/// Sets up a triangle of screen vertices (any winding) over the rows `rows` of an image into
/// `w`, for a walk in pieces; `false` if it covers no row there (or has no area, or its rows
/// do not fit 16 bits; `w` is then unspecified). Its attributes are
/// interpolated screen-linearly whatever `cfg` says. Into a walk in place rather than
/// returned: a walker's entry is written once, not built on the stack and moved (two copies
/// of about 100 bytes per triangle on the M0).
#[inline(always)]
pub(crate) fn setup_walk<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    w: &mut Walk<N>,
) -> bool {
    let mut edges = [None; 3];
    // By reference, in place (see `walk_linear`).
    let t = setup_tri(cfg, v, rows, &mut edges);
    let Some(t) = &t else {
        return false;
    };
    let [ul, ur, lower] = edges;
    let (p, row_lo, row_mid, row_hi) = (t.p, t.lo, t.mid, t.hi);
    // At most the edge from the middle vertex down starts below it (see `setup_tri`).
    let lower_has = match (lower, t.lower_left) {
        (None, _) => 0,
        (Some(_), true) => LOWER | LOWER_LEFT,
        (Some(_), false) => LOWER,
    };
    // That edge, when there is one, is the one that does not touch the top corner (the top
    // is then unique: a flat top's two corners would start both of the other edges).
    let y_top = p.iter().map(|q| q.1).min().unwrap_or(0);
    let lower_i = (0..3)
        .find(|&i| p[i].1 != y_top && p[(i + 1) % 3].1 != y_top)
        .unwrap_or(0) as u8;
    let flag = |e: &Option<Edge>, f: u8| if e.is_some() { f } else { 0 };
    let row = |r: i32| u16::try_from(r).ok();
    let (Some(py), Some(mid), Some(hi)) = (row(row_lo), row(row_mid), row(row_hi)) else {
        return false;
    };
    (w.py, w.mid, w.hi) = (py, mid, hi);
    w.has = flag(&ul, LEFT)
        | flag(&ur, RIGHT)
        | lower_has
        | lower_i << LOWER_SHIFT
        | if t.swapped { SWAPPED } else { 0 };
    w.l = ul.unwrap_or_default();
    w.r = ur.unwrap_or_default();
    if w.py == w.mid {
        // The walk starts in the lower half: its edge is the one set up here.
        w.install(lower);
    }
    // The planes' low words are all the span writers read: the 32-bit set-up's, where it
    // applies (the same low words as the whole frame's `Plane::new_wrap32`). The depth plane's
    // 32-bit cases inline: for the band walker, whose set-up frame is where the 16 KiB
    // firmware's stack peaks (the call's frame added 64 bytes to it).
    let (v, sb) = (t.corners(v), cfg.sub_bits());
    w.z = Plane::new_wrap32_inline(&p, v.map(|v| v.z), &t.recip, sb, cfg.wide());
    for (k, a) in w.a.iter_mut().enumerate() {
        *a = Plane::new_wrap32(&p, v.map(|v| v.attrs[k]), &t.recip, sb, cfg.wide());
    }
    true
}

impl<const N: usize> Default for Walk<N> {
    fn default() -> Self {
        Walk {
            py: 0,
            mid: 0,
            hi: 0,
            has: 0,
            l: Edge::default(),
            r: Edge::default(),
            z: Wrap::default(),
            a: [Wrap::default(); N],
        }
    }
}

impl<const N: usize> Walk<N> {
    /// Enters the lower half with its new edge `e` (if it has one), which replaces its side's
    /// (the other edge runs on).
    fn install(&mut self, e: Option<Edge>) {
        if let (Some(e), true) = (e, self.has & LOWER != 0) {
            if self.has & LOWER_LEFT != 0 {
                self.l = e;
                self.has |= LEFT;
            } else {
                self.r = e;
                self.has |= RIGHT;
            }
        }
    }

    /// Enters the lower half from the middle of a walk: its new edge is set up from the
    /// triangle's input corners (subpixel positions, in the order given to [`setup_walk`])
    /// as [`setup_in`] set it up: the same edge of the same corners at the same row.
    fn descend<R: RasterCfg>(&mut self, cfg: &R, corners: &impl Fn() -> Option<[(i32, i32); 3]>) {
        if self.has & LOWER == 0 {
            return;
        }
        let e = corners().map(|c| {
            let c = if self.has & SWAPPED != 0 {
                [c[0], c[2], c[1]]
            } else {
                c
            };
            let i = usize::from(self.has >> LOWER_SHIFT & 3) % 3;
            // The row's centre in subpixels, in 32 bits: a viewport's `height·2^sub_bits` is at
            // most 2^15. (In 64 bits the shift was a library call on the M0, which LLVM hoisted
            // into every piece's walk: 17 k instructions of S1 in 8-row bands.)
            let sb = cfg.sub_bits();
            let yc = i64::from(i32::from(self.mid).wrapping_shl(sb) + (1i32.wrapping_shl(sb) >> 1));
            Edge::new_any(c[i], c[(i + 1) % 3], yc, cfg.sub_bits())
        });
        match e {
            Some(_) => self.install(e),
            None => self.has &= !(LEFT | RIGHT),
        }
    }

    /// Walks the rows from where the walk stands to `rows.1` (or the triangle's end), drawing
    /// the spans of rows from `rows.0` on into `target` and `depth` (rows before it are only
    /// stepped). `width`: the image's; `corners`: the triangle's input corners, asked for if
    /// the walk reaches its lower half (`None` leaves that half undrawn); `buf`: room for a
    /// batch of `B` rows, the caller's, so that it is not cleared for every piece (48
    /// instructions a piece on the M0). Returns whether the triangle is done.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn walk<R: RasterCfg, T: Target, S: Shade<N, T::Pixel>, const B: usize>(
        &mut self,
        cfg: &R,
        rows: (i32, i32),
        width: i32,
        target: &mut T,
        depth: &mut DepthBuffer,
        shade: &S,
        corners: &impl Fn() -> Option<[(i32, i32); 3]>,
        buf: &mut [u32; B],
    ) -> bool {
        // The whole frame's span writers (see `super::triangle`).
        let depth_test = cfg.depth_test();
        if T::HAS_MEMORY {
            let tw = target.width();
            let c0 = i32::from(target.rows().start);
            if let Some(color) = target.pixels_mut() {
                let d0 = i32::from(depth.rows().start);
                let (zs, dw) = if depth_test {
                    depth.rows_mut()
                } else {
                    (&mut [][..], 0)
                };
                let mut sink = Direct {
                    mem: Memory {
                        color,
                        cw: tw,
                        c0,
                        depth: zs,
                        dw,
                        d0,
                    },
                    cfg,
                    shade,
                };
                return self.walk_into(cfg, rows, width, &mut sink, corners, buf);
            }
        }
        let mut sink = Each {
            cfg,
            target,
            depth,
            shade,
        };
        self.walk_into(cfg, rows, width, &mut sink, corners, buf)
    }

    /// [`Walk::walk`] into a span writer: the rows drawn go to `sink` in batches of up to
    /// `B` rows, as the whole frame's walk hands them over.
    #[inline(always)]
    fn walk_into<R: RasterCfg, K: SpanSink<N>, const B: usize>(
        &mut self,
        cfg: &R,
        rows: (i32, i32),
        width: i32,
        sink: &mut K,
        corners: &impl Fn() -> Option<[(i32, i32); 3]>,
        buf: &mut [u32; B],
    ) -> bool {
        const { assert!(B > 0, "a batch holds a row at least") };
        let (mid, hi) = (i32::from(self.mid), i32::from(self.hi));
        let stop = rows.1.min(hi);
        let mut py = i32::from(self.py);
        let mut n = 0usize;
        let mut y0 = py;
        while py < stop {
            let end = if py < mid { mid.min(stop) } else { stop };
            if self.has & (LEFT | RIGHT) != LEFT | RIGHT {
                // A half without both edges draws nothing (as in `rows_loop`): the rows of a
                // batch stay consecutive, so it goes out before the walk jumps.
                flush(sink, buf, n, y0, &self.z, &self.a);
                n = 0;
                py = if py < mid { mid } else { hi };
            } else {
                // The edges stepped where they lie: on the M0, copied out and back, they
                // went through memory anyway, as two calls of `memcpy` a piece.
                let (l, r) = (&mut self.l, &mut self.r);
                // Rows above the ones drawn: only stepped.
                while py < end.min(rows.0) {
                    step_both(l, r);
                    py += 1;
                }
                if n == 0 {
                    y0 = py;
                }
                while py < end {
                    // Rows up to the batch's end, in a loop of their own (as in
                    // `walk_linear`): no index to check per row.
                    let k = ((end - py) as usize).min(B - n);
                    let Some(batch) = buf.get_mut(n..n + k) else {
                        break;
                    };
                    if cfg!(target_arch = "arm") {
                        // One edge at a time, as the whole frame's walk on ARM: in one loop
                        // (below) both edges, read through `self`, and the batch's end did
                        // not fit the M4F's registers, some 27 instructions a row with
                        // spills (measured on the M4F: S1-band8 2 109 743 -> 2 098 060,
                        // S1-bands 1 986 308 -> 1 974 261; on the M0 S1-band8 3 023 952 ->
                        // 3 019 721, S1-band8-nodepth 2 468 596 -> 2 462 006). RV32 keeps the
                        // loop below, as its whole-frame walk does.
                        rows_by_edge::<true>(batch, l, r, width);
                    } else {
                        for b in batch {
                            let (lo, hi) = (l.q.max(0), r.q.min(width));
                            // Both within `0..=width`, which is a u16, when the span has a
                            // pixel.
                            *b = if lo < hi {
                                lo as u32 | (hi as u32) << 16
                            } else {
                                0
                            };
                            step_both(l, r);
                        }
                    }
                    n += k;
                    py += k as i32;
                    if n == B {
                        flush(sink, buf, n, y0, &self.z, &self.a);
                        y0 += B as i32;
                        n = 0;
                    }
                }
            }
            if py == mid && py < hi {
                self.descend(cfg, corners);
            }
        }
        flush(sink, buf, n, y0, &self.z, &self.a);
        // Rows of the walk fit 16 bits (set-up checked `hi`), and `py` stops at `hi`.
        self.py = py as u16;
        py >= hi
    }
}

/// The first `n` rows of `buf`, from row `y0`, with the planes `z` and `a`, to `sink` (if
/// any).
#[inline(always)]
fn flush<K: SpanSink<N>, const N: usize, const B: usize>(
    sink: &mut K,
    buf: &[u32; B],
    n: usize,
    y0: i32,
    z: &Wrap,
    a: &[Wrap; N],
) {
    if let Some(spans) = buf.get(..n).filter(|s| !s.is_empty()) {
        sink.spans(&Spans {
            y0,
            spans,
            z: *z,
            a,
        });
    }
}

/// Steps both edges of the band walker: [`super::setup::Edge::step_merged`] on RV32, whose
/// band loops took more instructions with the carry on the branch (measured, RV32 against
/// `Edge::step` here: S1-bands 2 107 716 -> 2 084 050, S1-band8 2 230 399 -> 2 209 083,
/// S1-band8-nodepth 1 771 489 -> 1 749 349); `Edge::step` on ARM, whose band figures this
/// change of source moved nonetheless (S1-band8: M0 -13 k, M4F +18 k, the 16 KiB +15 k).
#[inline(always)]
fn step_both(l: &mut super::setup::Edge, r: &mut super::setup::Edge) {
    if cfg!(target_arch = "riscv32") {
        l.step_merged();
        r.step_merged();
    } else {
        l.step();
        r.step();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy)]
    struct Cfg;

    impl RasterCfg for Cfg {
        fn sub_bits(&self) -> u32 {
            4
        }
        fn depth_test(&self) -> bool {
            false
        }
        fn perspective(&self) -> Option<u32> {
            None
        }
    }

    /// The rows a walk hands over, as `(row, first pixel, one past the last)`.
    struct Rows(heapless::Vec<(i32, u32, u32), 64>);

    impl SpanSink<0> for Rows {
        fn spans(&mut self, s: &Spans<'_, 0>) {
            for (y, &e) in (s.y0..).zip(s.spans) {
                if e & 0xffff < e >> 16 {
                    self.0.push((y, e & 0xffff, e >> 16)).expect("room");
                }
            }
        }
    }

    /// The triangle walked in bands of `band` rows (batches of 4); the rows drawn and the
    /// band whose walk reported the triangle done.
    fn walked(
        band: i32,
        corners: &impl Fn() -> Option<[(i32, i32); 3]>,
    ) -> (heapless::Vec<(i32, u32, u32), 64>, Option<i32>) {
        let v = CORNERS.map(|(x, y)| ScreenVertex {
            x,
            y,
            z: 0,
            w: 1 << 16,
            attrs: [],
        });
        let mut w = Walk::default();
        assert!(setup_walk(&Cfg, [&v[0], &v[1], &v[2]], (0, 48), &mut w));
        // Its rows by hand: row `r` is drawn where its centre `16r + 8` lies within the
        // corners' rows, `ceil((y − 8) / 16)`: 2 (y = 35), 20 (y = 322) and 40 (y = 647).
        assert_eq!((w.py, w.mid, w.hi), (2, 20, 40));
        let (mut rows, mut done) = (Rows(heapless::Vec::new()), None);
        let mut buf = [0u32; 4];
        for b in (0..48).step_by(band as usize) {
            if done.is_none() && w.walk_into(&Cfg, (b, b + band), 64, &mut rows, corners, &mut buf)
            {
                done = Some(b);
            }
        }
        (rows.0, done)
    }

    /// A top corner, the middle one to its right, the bottom one between (subpixels at 4
    /// bits): the lower half's right edge is new.
    const CORNERS: [(i32, i32); 3] = [(163, 35), (650, 322), (330, 647)];

    /// [`Walk::walk`]'s `corners` returning `None` leaves the lower half undrawn and ends the
    /// walk there, whether the lower half starts within a band (bands of 8 rows) or at a
    /// band's first row (10); the upper half draws as with the corners, which draw every row
    /// of both halves.
    #[test]
    fn without_corners_the_lower_half_is_not_drawn() {
        for band in [8, 10] {
            let (all, done) = walked(band, &|| Some(CORNERS));
            assert_eq!(
                all.iter().map(|r| r.0).collect::<heapless::Vec<_, 64>>(),
                (2..40).collect::<heapless::Vec<_, 64>>(),
                "{band}"
            );
            assert_eq!(done, Some(39 / band * band), "{band}");
            let (upper, done) = walked(band, &|| None);
            assert_eq!(upper[..], all[..18], "{band}");
            assert_eq!(done, Some(20 / band * band), "{band}");
        }
    }
}
