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
use super::setup::{setup_in_with, Edge, Setup};
use super::span::span;
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Target};

/// A set-up triangle between two rows of its walk: its edges, how to make the edge its lower
/// half starts with, and its depth and `N` attribute values at the start of the row last
/// walked.
///
/// What a band walker carries for every triangle that continues into the next band, so it is
/// kept small: rows in 16 bits (a viewport has at most 16 384), flags in a byte, and the
/// lower half's new edge not held but set up when the walk reaches it, from the corners
/// (the same call with the same values as [`setup_in`]'s, so the same edge).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk<const N: usize> {
    /// The start of the row last walked.
    prev: i32,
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
    /// Whether the tracks stand at row `py` already (the first row, set up by
    /// [`setup_walk`]). A `bool` also gives the walker's enum its tag for free.
    fresh: bool,
    l: Edge,
    r: Edge,
    zt: Track,
    t: [Track; N],
}

const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const LOWER: u8 = 4;
const LOWER_LEFT: u8 = 8;
/// The first bit of the lower edge's start corner.
const LOWER_SHIFT: u8 = 4;
/// Set-up swapped corners 1 and 2.
const SWAPPED: u8 = 64;

/// Sets up a triangle of screen vertices (any winding) over the rows `rows` of an image
/// `width` pixels wide into `w`, for a walk in pieces; `false` if it covers no row there (or
/// has no area, or its rows do not fit 16 bits; `w` is then unspecified). Its attributes are
/// interpolated screen-linearly whatever `cfg` says. Into a walk in place rather than
/// returned: a walker's entry is written once, not built on the stack and moved (two copies
/// of about 100 bytes per triangle on the M0).
#[inline(always)]
pub(crate) fn setup_walk<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
    w: &mut Walk<N>,
) -> bool {
    let Some(Setup {
        p,
        order,
        recip,
        row_lo,
        width: _,
        halves,
        zplane,
    }) = setup_in_with::<true, R, N>(cfg, v, rows, width)
    else {
        return false;
    };
    let [(_, row_mid, ul, ur), (_, row_hi, ll, lr)] = halves;
    // At most the edge from the middle vertex down starts below it (see `setup`).
    let lower_has = match (ll, lr) {
        (Some(_), Some(_)) => return false,
        (Some(_), None) => LOWER | LOWER_LEFT,
        (None, Some(_)) => LOWER,
        (None, None) => 0,
    };
    // That edge, when there is one, is the one that does not touch the top corner (the top
    // is then unique: a flat top's two corners would start both of the other edges).
    let y_top = p.iter().map(|q| q.1).min().unwrap_or(0);
    let lower_i = (0..3)
        .find(|&i| p[i].1 != y_top && p[(i + 1) % 3].1 != y_top)
        .unwrap_or(0) as u8;
    let flag = |e: &Option<Edge>, f: u8| if e.is_some() { f } else { 0 };
    let row = |r: i64| u16::try_from(r).ok();
    let (Some(py), Some(mid), Some(hi)) = (row(row_lo), row(row_mid), row(row_hi)) else {
        return false;
    };
    (w.py, w.mid, w.hi) = (py, mid, hi);
    w.has = flag(&ul, LEFT)
        | flag(&ur, RIGHT)
        | lower_has
        | lower_i << LOWER_SHIFT
        | if order[1] == 2 { SWAPPED } else { 0 };
    w.fresh = true;
    w.l = ul.unwrap_or_default();
    w.r = ur.unwrap_or_default();
    if w.py == w.mid {
        // The walk starts in the lower half: its edge is the one set up here.
        w.install(ll.or(lr));
    }
    // The first row's values from the planes, as `rows_loop` takes them; the planes are not
    // kept.
    let lo = if w.has & LEFT != 0 { w.l.q.max(0) } else { 0 };
    let y = i32::from(w.py);
    w.zt = Track::new(&zplane);
    w.zt.row(&zplane, lo, y, 0, true);
    // The planes' low words are all a track steps: the 32-bit set-up's, where it applies.
    for (k, t) in w.t.iter_mut().enumerate() {
        let a = order.map(|i| v[i].attrs[k]);
        let plane = Plane::from(Plane::new_wrap32(p, a, &recip, cfg.sub_bits()));
        *t = Track::new(&plane);
        t.row(&plane, lo, y, 0, true);
    }
    w.prev = lo;
    true
}

impl<const N: usize> Default for Walk<N> {
    fn default() -> Self {
        Walk {
            prev: 0,
            py: 0,
            mid: 0,
            hi: 0,
            has: 0,
            fresh: false,
            l: Edge::default(),
            r: Edge::default(),
            zt: Track::default(),
            t: [Track::default(); N],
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
            let sub = 1i64 << cfg.sub_bits();
            let yc = i64::from(self.mid) * sub + sub / 2;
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
    /// the walk reaches its lower half (`None` leaves that half undrawn). Returns whether the
    /// triangle is done.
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
        corners: &impl Fn() -> Option<[(i32, i32); 3]>,
    ) -> bool {
        let stop = rows.1.min(i32::from(self.hi));
        let mut st = Tracks {
            t: self.t,
            a: [0; N],
        };
        let mut py = i32::from(self.py);
        let (mid, hi) = (i32::from(self.mid), i32::from(self.hi));
        while py < stop {
            if self.has & (LEFT | RIGHT) != LEFT | RIGHT {
                // A half without both edges draws nothing (as in `rows_loop`).
                py = if py < mid { mid } else { hi };
                if py == mid {
                    self.descend(cfg, corners);
                }
                continue;
            }
            let (lo, hi) = (self.l.q.max(0), self.r.q.min(width));
            let y = py;
            let first = self.fresh;
            self.fresh = false;
            let dx = lo.wrapping_sub(self.prev);
            // Without the depth test the spans read no depth: its track is not stepped.
            if !first && cfg.depth_test() {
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
            py += 1;
            if py == mid {
                self.descend(cfg, corners);
            }
        }
        // Rows of the walk fit 16 bits (set-up checked `hi`), and `py` stops at `hi`.
        self.py = py as u16;
        self.t = st.t;
        py >= hi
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
