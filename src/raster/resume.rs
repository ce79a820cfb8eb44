//! Triangles drawn in pieces: the set-up once into a small `Copy` state ([`Walk`]), then the
//! rows walked band by band, each piece stopping at a band's last row and the next resuming
//! where it stopped.
//!
//! The pieces draw exactly the pixels of [`super::triangle`]: the edges are the same integer
//! walkers stepped over the same rows, and the attribute tracks are stepped in the same wrapping
//! arithmetic, which is exact modulo 2³² from whichever row it starts (see
//! [`super::plane::Track`]). Screen-linear interpolation only: a perspective stepper holds
//! planes, too large to carry from band to band.

use super::plane::{Plane, Stepper, Track};
use super::setup::{setup_in, Edge, Setup};
use super::span::span;
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Target};

/// A set-up triangle between two rows of its walk: its edges, the edge its lower half starts
/// with, and its depth and `N` attribute values at the start of the row last walked.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk<const N: usize> {
    /// The next row to walk.
    py: i32,
    /// The first row of the lower half.
    mid: i32,
    /// One past the last row.
    hi: i32,
    /// The start of the row last walked.
    prev: i32,
    /// Whether the tracks stand at row `py` already (the first row, set up by [`setup_walk`]).
    fresh: bool,
    /// Which edges are set: [`LEFT`], [`RIGHT`], [`LOWER`] (the lower half's new edge) and
    /// [`LOWER_LEFT`] (it replaces the left edge, else the right one). Flags rather than
    /// `Option`s: 12 bytes less per triangle carried between bands.
    has: u8,
    l: Edge,
    r: Edge,
    lower: Edge,
    zt: Track,
    t: [Track; N],
}

const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const LOWER: u8 = 4;
const LOWER_LEFT: u8 = 8;

/// Sets up a triangle of screen vertices (any winding) over the rows `rows` of an image
/// `width` pixels wide, for a walk in pieces; `None` if it covers no row there (or has no
/// area). Its attributes are interpolated screen-linearly whatever `cfg` says.
#[inline(always)]
pub(crate) fn setup_walk<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
) -> Option<Walk<N>> {
    let Setup {
        p,
        order,
        recip,
        row_lo,
        width: _,
        halves,
        zplane,
    } = setup_in(cfg, v, rows, width)?;
    let [(_, row_mid, ul, ur), (_, row_hi, ll, lr)] = halves;
    // At most the edge from the middle vertex down starts below it (see `setup`).
    let (lower, lower_has) = match (ll, lr) {
        (Some(_), Some(_)) => return None,
        (Some(e), None) => (e, LOWER | LOWER_LEFT),
        (None, Some(e)) => (e, LOWER),
        (None, None) => (Edge::default(), 0),
    };
    let flag = |e: &Option<Edge>, f: u8| if e.is_some() { f } else { 0 };
    let mut w = Walk {
        py: row_lo as i32,
        mid: row_mid as i32,
        hi: row_hi as i32,
        prev: 0,
        fresh: true,
        has: flag(&ul, LEFT) | flag(&ur, RIGHT) | lower_has,
        l: ul.unwrap_or_default(),
        r: ur.unwrap_or_default(),
        lower,
        zt: Track::new(&zplane),
        t: [Track::default(); N],
    };
    if w.py == w.mid {
        w.descend();
    }
    // The first row's values from the planes, as `rows_loop` takes them; the planes are not
    // kept.
    let lo = if w.has & LEFT != 0 { w.l.q.max(0) } else { 0 };
    let y = w.py;
    w.zt.row(&zplane, lo, y, 0, true);
    for k in 0..N {
        let a = order.map(|i| i64::from(v[i].attrs[k]));
        let plane = Plane::new(p, a, &recip, cfg.sub_bits());
        w.t[k] = Track::new(&plane);
        w.t[k].row(&plane, lo, y, 0, true);
    }
    w.prev = lo;
    Some(w)
}

impl<const N: usize> Walk<N> {
    /// Enters the lower half: its new edge replaces its side's (the other edge runs on).
    fn descend(&mut self) {
        if self.has & LOWER != 0 {
            if self.has & LOWER_LEFT != 0 {
                self.l = self.lower;
                self.has |= LEFT;
            } else {
                self.r = self.lower;
                self.has |= RIGHT;
            }
        }
    }

    /// Walks the rows from where the walk stands to `rows.1` (or the triangle's end), drawing
    /// the spans of rows from `rows.0` on into `target` and `depth` (rows before it are only
    /// stepped). `width`: the image's. Returns whether the triangle is done.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn walk<R: RasterCfg, T: Target, S: Shade<N, T::Pixel>>(
        &mut self,
        cfg: &R,
        rows: (i32, i32),
        width: i32,
        target: &mut T,
        depth: &mut DepthBuffer,
        shade: &S,
    ) -> bool {
        let stop = rows.1.min(self.hi);
        let mut st = Tracks {
            t: self.t,
            a: [0; N],
        };
        while self.py < stop {
            if self.has & (LEFT | RIGHT) != LEFT | RIGHT {
                // A half without both edges draws nothing (as in `rows_loop`).
                self.py = if self.py < self.mid {
                    self.mid
                } else {
                    self.hi
                };
                if self.py == self.mid {
                    self.descend();
                }
                continue;
            }
            let (lo, hi) = (self.l.q.max(0), self.r.q.min(width));
            let y = self.py;
            let first = self.fresh;
            self.fresh = false;
            let dx = lo.wrapping_sub(self.prev);
            if !first {
                self.zt.row(&Plane::default(), lo, y, dx, false);
            }
            st.row(lo, y, dx, first);
            self.prev = lo;
            if lo < hi && y >= rows.0 {
                st.begin_span(hi - lo);
                span(
                    cfg,
                    y as u16,
                    lo as u16,
                    hi as u16,
                    self.zt.row,
                    self.zt.gx,
                    &mut st,
                    target,
                    depth,
                    shade,
                );
            }
            self.l.step();
            self.r.step();
            self.py += 1;
            if self.py == self.mid {
                self.descend();
            }
        }
        self.t = st.t;
        self.py >= self.hi
    }
}

/// The attribute tracks of a [`Walk`] as a screen-linear stepper (what `Linear` is for
/// planes): a row step is the track's own, the first row's values are already in place.
struct Tracks<const N: usize> {
    t: [Track; N],
    a: [i32; N],
}

impl<const N: usize> Stepper<N> for Tracks<N> {
    #[inline(always)]
    fn row(&mut self, x: i32, y: i32, dx: i32, first: bool) {
        if !first {
            for t in self.t.iter_mut() {
                t.row(&Plane::default(), x, y, dx, false);
            }
        }
    }
    #[inline(always)]
    fn begin_span(&mut self, _len: i32) {
        for k in 0..N {
            self.a[k] = self.t[k].row;
        }
    }
    #[inline(always)]
    fn current(&self) -> &[i32; N] {
        &self.a
    }
    #[inline(always)]
    fn step(&mut self) {
        for k in 0..N {
            self.a[k] = self.a[k].wrapping_add(self.t[k].gx);
        }
    }
    #[inline(always)]
    fn linear_step(&self) -> Option<[i32; N]> {
        Some(self.t.map(|t| t.gx))
    }
}
