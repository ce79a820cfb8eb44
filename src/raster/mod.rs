//! Triangle setup and spans: exact integer coverage with the top-left rule, plane-equation
//! gradients, and span loops stepped by additions.
//!
//! Coverage follows `docs/raster-model.md` exactly. Each edge is walked from scanline to
//! scanline by an integer DDA (quotient and remainder), so the first and last pixel of every
//! span are the exact ceiling divisions of the edge equations: triangles that share an edge
//! cover each pixel on it once. Attributes are plane equations `V = C + Gx·px + Gy·py`, set up
//! once per triangle, evaluated once per span and stepped by `Gx` per pixel.
//!
//! The span loop is generic over the shading ([`Shade`]) and the pixel format, so each
//! combination is its own loop with no per-pixel branch on the mode.

use crate::clip::{ScreenVertex, Z_FRAC};
use crate::target::{DepthBuffer, Pixel, Target};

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
}

/// One edge walked scanline by scanline: `q` is the first pixel at or right of the edge
/// (left edges: first covered; right edges: first uncovered).
#[derive(Clone, Copy, Debug)]
struct Edge {
    q: i32,
    r: i32,
    den: i32,
    step_q: i32,
    step_r: i32,
}

/// `ceil(n / 2^k)`.
fn ceil_shr(n: i64, k: u32) -> i64 {
    -((-n) >> k)
}

/// `ceil(n / d)` and the remainder `ceil·d − n` in `[0, d)`, for `d > 0`.
fn ceil_div(n: i64, d: i64) -> (i64, i64) {
    let q = n.div_euclid(d) + i64::from(n.rem_euclid(d) != 0);
    (q, q * d - n)
}

impl Edge {
    /// The edge `a → b` (non-horizontal) at the scanline centre `yc`.
    fn new(a: (i32, i32), b: (i32, i32), yc: i64, sub: i64) -> Edge {
        let (dx, dy) = (
            i64::from(b.0) - i64::from(a.0),
            i64::from(b.1) - i64::from(a.1),
        );
        // Translating by whole pixels leaves coverage unchanged: measure from the pixel corner
        // at or left of `a`, so that edges up to 1024 pixels long fit 32-bit arithmetic (one
        // hardware division on the M4, a short library call rather than a 64-bit one on the M0).
        // `sub` is a power of two: a mask floors to the pixel corner.
        let ox = i64::from(a.0) & !(sub - 1);
        let (ax, ay) = (i64::from(a.0) - ox, i64::from(a.1));
        let sigma = if dy > 0 { 1 } else { -1 };
        let d = dy.abs();
        let den = sub * d;
        // num = σ·dx·(yc − ay) + D·(ax − S/2); bound = ceil(num / (S·D)).
        let num = sigma * dx * (yc - ay) + d * (ax - sub / 2);
        // Per scanline num grows by σ·dx·S = a·den + b with b in [0, den).
        let inc = sigma * dx * sub;
        let small = |v: i64| v.unsigned_abs() < 1 << 30;
        let (q, r, a, b) = if small(num) && small(den) && small(inc) {
            let (num, den, inc) = (num as i32, den as i32, inc as i32);
            let fl = num.div_euclid(den);
            let q = fl + i32::from(fl * den != num);
            let a = inc.div_euclid(den);
            (
                i64::from(q),
                i64::from(q * den - num),
                i64::from(a),
                i64::from(inc - a * den),
            )
        } else {
            let (q, r) = ceil_div(num, den);
            let a = inc.div_euclid(den);
            (q, r, a, inc - a * den)
        };
        Edge {
            q: (q + ox / sub).clamp(-(1 << 30), 1 << 30) as i32,
            r: r as i32,
            den: den as i32,
            step_q: a as i32,
            step_r: b as i32,
        }
    }

    #[inline(always)]
    fn step(&mut self) {
        self.q = self.q.wrapping_add(self.step_q);
        self.r -= self.step_r;
        if self.r < 0 {
            self.r += self.den;
            self.q = self.q.wrapping_add(1);
        }
    }
}

/// `1/A` for a triangle's doubled area `A > 0` as `m · 2^-e` with `m` below 2³¹: the one
/// division of the triangle setup; every gradient is then a multiplication.
#[derive(Clone, Copy, Debug)]
struct Recip {
    m: i64,
    e: i32,
}

/// Gradients are bounded: slivers of tiny area have huge ones, and bounded, every product
/// with a distance (below 2¹⁸ subpixels) stays within i64; a sliver covers a pixel or two.
const G: i64 = 1 << 44;

impl Recip {
    fn new(area: i64) -> Recip {
        let inv = (1u64 << 62) / area.unsigned_abs().max(1);
        let s = (64 - inv.leading_zeros()).saturating_sub(31);
        Recip {
            m: (inv >> s) as i64,
            e: 62 - s as i32,
        }
    }

    /// `round(n · 2^k / A)`, clamped to ±`G`. Both factors are cut to 31 significant bits:
    /// a relative error below 2⁻²⁹.
    fn scaled(&self, n: i64, k: u32) -> i64 {
        if n == 0 {
            return 0;
        }
        let an = n.unsigned_abs();
        let sn = (64 - an.leading_zeros()).saturating_sub(31);
        let prod = (an >> sn) as i64 * self.m;
        let sh = self.e - sn as i32 - k as i32;
        let v = if sh > 0 {
            (prod + (1 << (sh - 1))) >> sh
        } else if sh > -18 && prod < (G >> -sh) {
            prod << -sh
        } else {
            G
        };
        let v = v.min(G);
        if n < 0 {
            -v
        } else {
            v
        }
    }
}

/// A plane equation `V(px, py) = C + Gx·px + Gy·py` over pixel indices, values with `F` extra
/// fractional bits.
#[derive(Clone, Copy, Debug, Default)]
struct Plane {
    c: i64,
    /// The x gradient (stepping uses it modulo 2³², see [`Track`]).
    gx_exact: i64,
    gy: i64,
}

impl Plane {
    /// From the vertex values (in coverage order) over the subpixel triangle.
    fn new(p: [(i64, i64); 3], a: [i64; 3], recip: &Recip, sub_bits: u32) -> Plane {
        let (x0, y0) = p[0];
        let (dx1, dy1) = (p[1].0 - x0, p[1].1 - y0);
        let (dx2, dy2) = (p[2].0 - x0, p[2].1 - y0);
        let (da1, da2) = (a[1] - a[0], a[2] - a[0]);
        // Per subpixel: ∂a/∂x = (da1·dy2 − da2·dy1)/A, ∂a/∂y = (da2·dx1 − da1·dx2)/A; per
        // pixel times S, with F extra bits. Rounded to nearest.
        let gx = recip.scaled(da1 * dy2 - da2 * dy1, F + sub_bits);
        let gy = recip.scaled(da2 * dx1 - da1 * dx2, F + sub_bits);
        let half = 1i64 << (sub_bits - 1);
        // V at the centre of pixel (0, 0): a0 + (gx·(S/2 − x0) + gy·(S/2 − y0))/S.
        let c = (a[0] << F) + ((gx * (half - x0) + gy * (half - y0)) >> sub_bits);
        Plane {
            c,
            gx_exact: gx,
            gy,
        }
    }

    /// The value at a pixel modulo 2³² (see [`Track`]).
    fn at_wrapping(&self, px: i32, py: i32) -> i32 {
        let v = self
            .c
            .wrapping_add(self.gx_exact.wrapping_mul(i64::from(px)))
            .wrapping_add(self.gy.wrapping_mul(i64::from(py)));
        v as i32
    }

    #[inline(always)]
    fn at(&self, px: i32, py: i32) -> i32 {
        let v = self.c + self.gx_exact * i64::from(px) + self.gy * i64::from(py);
        v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }
}

/// Rasterization settings for one triangle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Raster {
    pub sub_bits: u32,
    pub depth_test: bool,
    /// Perspective-correct attributes, exact every `2^log2` pixels and linear between;
    /// `None` for screen-space linear interpolation.
    pub perspective: Option<u32>,
}

/// Attribute values along the rows and spans of a triangle.
trait Stepper<const N: usize> {
    /// Moves to the start of row `y` at `x`, `dx` pixels right of the previous row's start
    /// (`first` for the triangle's first row).
    fn row(&mut self, x: i32, y: i32, dx: i32, first: bool);
    /// Starts a span at the current row start, `len` pixels long.
    fn begin_span(&mut self, len: i32);
    fn current(&self) -> &[i32; N];
    fn step(&mut self);
}

/// A plane's value followed from row to row by additions.
///
/// The plane `C + Gx·px + Gy·py` has integer coefficients, so stepping it in 32-bit wrapping
/// arithmetic is exact modulo 2³²: wherever the true value fits 32 bits (at every covered
/// pixel), the stepped value equals it, with no drift over any number of rows.
#[derive(Clone, Copy, Debug, Default)]
struct Track {
    row: i32,
    gx: i32,
    gy: i32,
}

impl Track {
    fn new(p: &Plane) -> Track {
        Track {
            row: 0,
            gx: p.gx_exact as i32,
            gy: p.gy as i32,
        }
    }

    #[inline(always)]
    fn row(&mut self, p: &Plane, x: i32, y: i32, dx: i32, first: bool) {
        self.row = if first {
            p.at_wrapping(x, y)
        } else {
            self.row
                .wrapping_add(self.gy)
                .wrapping_add(self.gx.wrapping_mul(dx))
        };
    }
}

/// Screen-space linear: plane equations stepped by their gradients.
struct Linear<'a, const N: usize> {
    planes: &'a [Plane; N],
    t: [Track; N],
    a: [i32; N],
}

impl<const N: usize> Stepper<N> for Linear<'_, N> {
    #[inline(always)]
    fn row(&mut self, x: i32, y: i32, dx: i32, first: bool) {
        for k in 0..N {
            self.t[k].row(&self.planes[k], x, y, dx, first);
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
}

/// Perspective-correct: the barycentric weights `λi·qi / Σ λj·qj` (`qi ∝ 1/wi`) are exact at
/// the ends of `2^log2`-pixel segments (one division each, per segment, not per pixel) and the
/// attributes linear between them.
struct Perspective<const N: usize> {
    /// Planes of `λi·qi`.
    lq: [Plane; 3],
    a0: [i64; N],
    d1: [i64; N],
    d2: [i64; N],
    log2: u32,
    x: i32,
    y: i32,
    end: i32,
    seg: i32,
    left: u32,
    cur: [i32; N],
    next: [i32; N],
    inc: [i32; N],
}

impl<const N: usize> Perspective<N> {
    fn at(&self, x: i32) -> [i32; N] {
        let p = self.lq.map(|pl| i64::from(pl.at(x, self.y)).max(0));
        let s = (p[0] + p[1] + p[2]).max(1);
        let b1 = (p[1] << 16) / s;
        let b2 = (p[2] << 16) / s;
        core::array::from_fn(|k| {
            let v = (self.a0[k] << F) + (((b1 * self.d1[k] + b2 * self.d2[k]) << F) >> 16);
            v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
        })
    }

    /// The next exact point: `2^log2` pixels on, or the span's last pixel if nearer, so that
    /// no segment reaches outside the triangle (where the weights extrapolate badly).
    fn segment(&mut self) {
        let n = (self.end - self.x).clamp(1, 1 << self.log2);
        self.next = self.at(self.x + n);
        for k in 0..N {
            let d = i64::from(self.next[k]) - i64::from(self.cur[k]);
            self.inc[k] = if n == 1 << self.log2 {
                d >> self.log2
            } else {
                d / i64::from(n)
            } as i32;
        }
        self.left = n as u32;
        self.seg = n;
    }
}

impl<const N: usize> Stepper<N> for Perspective<N> {
    fn row(&mut self, x: i32, y: i32, _dx: i32, _first: bool) {
        self.x = x;
        self.y = y;
    }
    fn begin_span(&mut self, len: i32) {
        // The last pixel: segments end there at the latest.
        self.end = self.x + len - 1;
        self.cur = self.at(self.x);
        self.segment();
    }
    #[inline(always)]
    fn current(&self) -> &[i32; N] {
        &self.cur
    }
    #[inline(always)]
    fn step(&mut self) {
        self.left -= 1;
        if self.left == 0 {
            self.x += self.seg;
            self.cur = self.next;
            self.segment();
        } else {
            for k in 0..N {
                self.cur[k] = self.cur[k].wrapping_add(self.inc[k]);
            }
        }
    }
}

/// A non-horizontal edge before setup: its ends, whether it bounds rows on the left, and its
/// y range.
type Side = ((i32, i32), (i32, i32), bool, i64, i64);

/// Draws one triangle of screen vertices (any winding; degenerate ones draw nothing).
pub(crate) fn triangle<const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &Raster,
    v: [&ScreenVertex<N>; 3],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let pt = |v: &ScreenVertex<N>| (i64::from(v.x), i64::from(v.y));
    let (mut p, mut order) = ([pt(v[0]), pt(v[1]), pt(v[2])], [0usize, 1, 2]);
    let mut area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
    if area == 0 {
        return;
    }
    if area < 0 {
        p.swap(1, 2);
        order.swap(1, 2);
        area = -area;
    }
    let sub = 1i64 << cfg.sub_bits;
    let half = sub / 2;
    // Rows whose centre lies in [ymin, ymax), clipped to the target's band.
    let ymin = p.iter().map(|q| q.1).min().unwrap_or(0);
    let ymax = p.iter().map(|q| q.1).max().unwrap_or(0);
    let rows = target.rows();
    let band = depth.rows();
    let row_lo = ceil_shr(ymin - half, cfg.sub_bits).max(i64::from(rows.start.max(band.start)));
    let row_hi = ceil_shr(ymax - half, cfg.sub_bits).min(i64::from(rows.end.min(band.end)));
    if row_lo >= row_hi {
        return;
    }
    let width = i32::from(target.width().min(depth.width()));

    // Split at the middle vertex: above it and below it each side is one edge, so a row
    // costs two edge steps. (For a convex triangle, the edge spanning a row is the one that
    // bounds it: the other edge of that side lies outside there.)
    let mut ys = [p[0].1, p[1].1, p[2].1];
    ys.sort_unstable();
    let (y_top, y_mid, y_bot) = (ys[0], ys[1], ys[2]);
    let row_mid = ceil_shr(y_mid - half, cfg.sub_bits).clamp(row_lo, row_hi);
    let mut sides: [Option<Side>; 3] = [None; 3];
    for (i, e) in sides.iter_mut().enumerate() {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        if a.1 != b.1 {
            *e = Some((
                (a.0 as i32, a.1 as i32),
                (b.0 as i32, b.1 as i32),
                b.1 < a.1,
                a.1.min(b.1),
                a.1.max(b.1),
            ));
        }
    }
    // An edge spanning the whole height serves both halves: it is set up once (below the
    // middle vertex, `None` means "keep stepping the upper half's edge").
    let pick = |left: bool, upper: bool, row: i64| -> Option<Edge> {
        let mut found = None;
        for &(a, b, l, lo, hi) in sides.iter().flatten() {
            let wanted = if upper {
                lo == y_top
            } else {
                hi == y_bot && lo != y_top
            };
            if l == left && wanted {
                found = Some(Edge::new(a, b, row * sub + half, sub));
            }
        }
        found
    };
    let halves = [
        (
            row_lo,
            row_mid,
            pick(true, true, row_lo),
            pick(false, true, row_lo),
        ),
        (
            row_mid,
            row_hi,
            pick(true, false, row_mid),
            pick(false, false, row_mid),
        ),
    ];
    let recip = Recip::new(area);
    let zs = order.map(|i| i64::from(v[i].z));
    let zplane = Plane::new(p, zs, &recip, cfg.sub_bits);
    let mut planes = [Plane::default(); N];
    for (k, pl) in planes.iter_mut().enumerate() {
        let a = order.map(|i| i64::from(v[i].attrs[k]));
        *pl = Plane::new(p, a, &recip, cfg.sub_bits);
    }

    match cfg.perspective {
        Some(log2) if N > 0 => {
            // q_i = w_min / w_i in Q16: only ratios matter.
            let wmin = order
                .iter()
                .map(|&i| i64::from(v[i].w.max(1)))
                .min()
                .unwrap_or(1);
            let q = order.map(|i| (wmin << 16) / i64::from(v[i].w.max(1)));
            let lq = [0, 1, 2].map(|j| {
                let mut vals = [0i64; 3];
                vals[j] = q[j];
                Plane::new(p, vals, &recip, cfg.sub_bits)
            });
            let raw = order.map(|i| v[i].attrs.map(i64::from));
            let mut st = Perspective {
                lq,
                a0: raw[0],
                d1: core::array::from_fn(|k| raw[1][k] - raw[0][k]),
                d2: core::array::from_fn(|k| raw[2][k] - raw[0][k]),
                log2: log2.min(8),
                x: 0,
                y: 0,
                end: 0,
                seg: 1,
                left: 1,
                cur: [0; N],
                next: [0; N],
                inc: [0; N],
            };
            rows_loop(
                cfg, row_lo, width, &halves, &zplane, &mut st, target, depth, shade,
            );
        }
        _ => {
            let mut st = Linear {
                planes: &planes,
                t: planes.map(|p| Track::new(&p)),
                a: [0; N],
            };
            rows_loop(
                cfg, row_lo, width, &halves, &zplane, &mut st, target, depth, shade,
            );
        }
    }
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rows_loop<const N: usize, T: Target, S: Shade<N, T::Pixel>, A: Stepper<N>>(
    cfg: &Raster,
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
const RUN: usize = 64;

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn span<const N: usize, T: Target, S: Shade<N, T::Pixel>, A: Stepper<N>>(
    cfg: &Raster,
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
    let Some(zrow) = depth.row(y) else { return };
    let Some(zrow) = zrow.get_mut(usize::from(x0)..usize::from(x1)) else {
        return;
    };
    let zshift = Z_FRAC + F;
    let step = |a: &mut A, z: &mut i32| {
        *z = z.wrapping_add(dz);
        a.step();
    };
    if let Some(row) = target.row(y) {
        let Some(row) = row.get_mut(usize::from(x0)..usize::from(x1)) else {
            return;
        };
        if cfg.depth_test {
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
    // No memory: runs of visible pixels, each sent once.
    let constant = shade.constant();
    let mut buf = [T::Pixel::from_levels(0, 0, 0, 0, 0); RUN];
    let mut n = 0usize;
    let mut start = x0;
    for (x, zd) in (x0..).zip(zrow.iter_mut()) {
        let zz = (z.max(0) >> zshift) as u16;
        if !cfg.depth_test || zz < *zd {
            if cfg.depth_test {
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

fn emit<T: Target>(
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

impl<P: Pixel> Shade<3, P> for Gouraud {
    #[inline(always)]
    fn pixel(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        const S: u32 = LEVEL_FRAC + F;
        // At covered pixels the value is a convex combination of non-negative vertex levels
        // up to a few units of gradient rounding, far less than the rounding half added: no
        // clamp is needed.
        let l = |v: i32| (v.wrapping_add(1 << (S - 1)) as u32) >> S;
        P::from_levels(l(a[0]), l(a[1]), l(a[2]), x, y)
    }
}
