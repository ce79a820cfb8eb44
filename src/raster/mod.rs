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

/// `floor(2⁶² / a)` for `a` in `(2³¹, 2³²)`, without a 64-bit division (a library call of
/// some hundred instructions on the M0 and the M4 alike): a 32-bit division for 16 bits, one
/// Newton step, and an exact correction by the remainder.
fn div_2_62(a: u32) -> u32 {
    // An under-estimate of 2⁴⁸/a from the top 16 bits rounded up.
    let t = u32::MAX / ((a >> 16) + 1);
    let a64 = u64::from(a);
    let q0 = u64::from(t) << 14;
    // 2⁶² − q0·a ≥ 0 and below 2⁴⁹; times 2⁴⁸/a over 2⁴⁸ is the missing part of q.
    let r = (1u64 << 62) - q0 * a64;
    let mut q = q0 + (((r >> 16) * u64::from(t)) >> 32);
    // q·a < 2⁶³: the remainder fits i64.
    let mut rem = (1i64 << 62) - (q * a64) as i64;
    while rem < 0 {
        q -= 1;
        rem += a64 as i64;
    }
    while rem >= a64 as i64 {
        q += 1;
        rem -= a64 as i64;
    }
    q as u32
}

impl Recip {
    fn new(area: i64) -> Recip {
        let a = area.unsigned_abs().max(1);
        if let Ok(a) = u32::try_from(a) {
            // floor(2⁶²/a) to 31 significant bits: with a normalized to [2³¹, 2³²) by z
            // bits, that is floor(2⁶²/(a·2^z)) and the exponent 62 − z; a power of two
            // has one bit more in its quotient, so one shift more.
            let z = a.leading_zeros();
            let an = a << z;
            return if an == 1 << 31 {
                Recip {
                    m: 1 << 30,
                    e: 61 - z as i32,
                }
            } else {
                Recip {
                    m: i64::from(div_2_62(an)),
                    e: 62 - z as i32,
                }
            };
        }
        let inv = (1u64 << 62) / a;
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
    #[inline(always)]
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

/// Fractional bits of the barycentric gradients in the quadratic fit.
const LQ: u32 = 24;

/// The barycentric coordinates `λ1`, `λ2` of a triangle as functions of the pixel offset
/// `(u, w)` from a reference pixel: `λi = gx[i−1]·u + gy[i−1]·w + gc[i−1]`, in Q24.
#[derive(Clone, Copy, Debug)]
struct Bary {
    gx: [i64; 2],
    gy: [i64; 2],
    gc: [i64; 2],
    /// The reference pixel.
    xr: i32,
    yr: i32,
}

impl Bary {
    /// For corners `p` (coverage order) with reference pixel the one holding `p[0]`; `None` for
    /// a sliver thinner than a quarter pixel, whose gradients would leave no headroom.
    fn new(p: &[(i64, i64); 3], recip: &Recip, sub_bits: u32) -> Option<Bary> {
        let (x0, y0) = p[0];
        let (dx1, dy1) = (p[1].0 - x0, p[1].1 - y0);
        let (dx2, dy2) = (p[2].0 - x0, p[2].1 - y0);
        let (xr, yr) = (x0 >> sub_bits, y0 >> sub_bits);
        let half = 1i64 << (sub_bits - 1);
        // The reference pixel's centre relative to p[0], in subpixels: within one pixel.
        let (ex, ey) = ((xr << sub_bits) + half - x0, (yr << sub_bits) + half - y0);
        let k = LQ + sub_bits;
        let gx = [recip.scaled(dy2, k), recip.scaled(-dy1, k)];
        let gy = [recip.scaled(-dx2, k), recip.scaled(dx1, k)];
        let gc = [
            recip.scaled(ex * dy2 - ey * dx2, LQ),
            recip.scaled(ey * dx1 - ex * dy1, LQ),
        ];
        let lim = 4 << LQ;
        let ok = gx.iter().chain(gy.iter()).all(|g| g.abs() <= lim)
            && gc.iter().all(|g| g.abs() <= 2 * lim);
        ok.then_some(Bary {
            gx,
            gy,
            gc,
            xr: xr.clamp(-(1 << 20), 1 << 20) as i32,
            yr: yr.clamp(-(1 << 20), 1 << 20) as i32,
        })
    }
}

/// `round(v / 2^LQ)`.
fn rnd(v: i64) -> i64 {
    (v + (1 << (LQ - 1))) >> LQ
}

/// A quadratic `a·u² + b·u·w + c·w² + d·u + e·w + g` over pixel offsets `(u, w)` from the
/// reference pixel, with integer coefficients: evaluated and stepped in 32-bit wrapping
/// arithmetic it is exact modulo 2³², like a [`Track`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Quad {
    a: i32,
    b: i32,
    c: i32,
    d: i32,
    e: i32,
    g: i32,
}

impl Quad {
    /// The quadratic through `vals` = the values at the corners 0, 1, 2 and at the midpoints
    /// of the edges 01, 02, 12 (coverage order); `None` if its coefficients are beyond the
    /// range the fit is exact in (values that jump, not a smooth function).
    ///
    /// In barycentric form, `f = v0 + p1·λ1 + p2·λ2 + q11·λ1² + q12·λ1·λ2 + q22·λ2²`; with
    /// `λ` linear in `(u, w)` the pixel coefficients are quadratic forms of the gradients.
    fn fit(b: &Bary, vals: [i64; 6]) -> Option<Quad> {
        let [v0, v1, v2, m01, m02, m12] = vals;
        let q11 = 2 * (v1 + v0 - 2 * m01);
        let q22 = 2 * (v2 + v0 - 2 * m02);
        let p1 = v1 - v0 - q11;
        let p2 = v2 - v0 - q22;
        let q12 = 4 * (m12 - v0) - 2 * (p1 + p2) - q11 - q22;
        // With |q|, |p| ≤ 2³¹ and |g| ≤ 2²⁷ (Q24) every product below stays within 2⁶²:
        // M·g ≤ 1.5·2³⁴, k·(M·g) ≤ 1.5·2⁶².
        let lim = 1i64 << 31;
        if [q11, q22, q12, p1, p2, v0].iter().any(|v| v.abs() > lim) {
            return None;
        }
        // M·g for the symmetric M = [[q11, q12/2], [q12/2, q22]], back in value units.
        let mg = |g: [i64; 2]| {
            let h = |v: i64| (v + (1 << LQ)) >> (LQ + 1);
            [
                h(2 * q11 * g[0] + q12 * g[1]),
                h(q12 * g[0] + 2 * q22 * g[1]),
            ]
        };
        let dot = |k: [i64; 2], m: [i64; 2]| rnd(k[0] * m[0] + k[1] * m[1]);
        let (mx, my, mc) = (mg(b.gx), mg(b.gy), mg(b.gc));
        let pv = [p1, p2];
        let c = |v: i64| v as i32;
        Some(Quad {
            a: c(dot(b.gx, mx)),
            b: c(2 * dot(b.gy, mx)),
            c: c(dot(b.gy, my)),
            d: c(dot(b.gx, pv) + 2 * dot(b.gx, mc)),
            e: c(dot(b.gy, pv) + 2 * dot(b.gy, mc)),
            g: c(v0 + dot(b.gc, pv) + dot(b.gc, mc)),
        })
    }

    /// The value at offset `(u, w)`, modulo 2³².
    #[cfg(test)]
    fn at(&self, u: i32, w: i32) -> i32 {
        let m = i32::wrapping_mul;
        m(
            m(self.a, u).wrapping_add(m(self.b, w)).wrapping_add(self.d),
            u,
        )
        .wrapping_add(m(m(self.c, w).wrapping_add(self.e), w))
        .wrapping_add(self.g)
    }
}

/// Quadratics stepped by second-order forward differences: per pixel two additions each, per
/// row a few multiplies to start the span (Bishop–Weimer style).
struct Quadratic<const N: usize> {
    q: [Quad; N],
    xr: i32,
    yr: i32,
    /// Per row `w`: `β = b·w + d` (the linear coefficient in `u`), `γ = c·w² + e·w + g`
    /// and its next difference.
    beta: [i32; N],
    gamma: [i32; N],
    dgamma: [i32; N],
    x: i32,
    cur: [i32; N],
    dif: [i32; N],
}

impl<const N: usize> Quadratic<N> {
    fn new(q: [Quad; N], b: &Bary) -> Self {
        Quadratic {
            q,
            xr: b.xr,
            yr: b.yr,
            beta: [0; N],
            gamma: [0; N],
            dgamma: [0; N],
            x: 0,
            cur: [0; N],
            dif: [0; N],
        }
    }
}

impl<const N: usize> Stepper<N> for Quadratic<N> {
    #[inline(always)]
    fn row(&mut self, x: i32, y: i32, _dx: i32, first: bool) {
        let m = i32::wrapping_mul;
        if first {
            let w = y.wrapping_sub(self.yr);
            for k in 0..N {
                let q = &self.q[k];
                self.beta[k] = m(q.b, w).wrapping_add(q.d);
                self.gamma[k] = m(m(q.c, w).wrapping_add(q.e), w).wrapping_add(q.g);
                self.dgamma[k] = m(q.c, w.wrapping_mul(2).wrapping_add(1)).wrapping_add(q.e);
            }
        } else {
            for k in 0..N {
                let q = &self.q[k];
                self.beta[k] = self.beta[k].wrapping_add(q.b);
                self.gamma[k] = self.gamma[k].wrapping_add(self.dgamma[k]);
                self.dgamma[k] = self.dgamma[k].wrapping_add(q.c.wrapping_mul(2));
            }
        }
        self.x = x;
    }
    #[inline(always)]
    fn begin_span(&mut self, _len: i32) {
        let m = i32::wrapping_mul;
        let u = self.x.wrapping_sub(self.xr);
        for k in 0..N {
            let a = self.q[k].a;
            self.cur[k] = m(m(a, u).wrapping_add(self.beta[k]), u).wrapping_add(self.gamma[k]);
            self.dif[k] = m(a, u.wrapping_mul(2).wrapping_add(1)).wrapping_add(self.beta[k]);
        }
    }
    #[inline(always)]
    fn current(&self) -> &[i32; N] {
        &self.cur
    }
    #[inline(always)]
    fn step(&mut self) {
        for k in 0..N {
            self.cur[k] = self.cur[k].wrapping_add(self.dif[k]);
            self.dif[k] = self.dif[k].wrapping_add(self.q[k].a.wrapping_mul(2));
        }
    }
}

/// Draws one triangle whose `N` attributes are quadratics through their values at the
/// corners and at the edge midpoints: `samples[k]` = attribute `k` at vertices 0, 1, 2 and at
/// the midpoints of the edges 01, 12, 20 (input order). Returns `false`, drawing nothing, if
/// the fit is ill-conditioned (a sliver, or values that are not smooth): the caller then
/// draws it another way.
#[inline(never)]
pub(crate) fn triangle_quadratic<const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &Raster,
    v: [&ScreenVertex<0>; 3],
    samples: &[[i32; 6]; N],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) -> bool {
    let Some(su) = setup(cfg, v, target, depth) else {
        return true;
    };
    let Some(bary) = Bary::new(&su.p, &su.recip, cfg.sub_bits) else {
        return false;
    };
    // Midpoint of input vertices i and j in `samples`.
    let mid = |i: usize, j: usize| match (i.min(j), i.max(j)) {
        (0, 1) => 3,
        (1, 2) => 4,
        _ => 5,
    };
    let o = su.order;
    let mut q = [Quad::default(); N];
    for (qk, s) in q.iter_mut().zip(samples) {
        let at = |i: usize| i64::from(s[i]);
        let vals = [
            at(o[0]),
            at(o[1]),
            at(o[2]),
            at(mid(o[0], o[1])),
            at(mid(o[0], o[2])),
            at(mid(o[1], o[2])),
        ];
        let Some(fit) = Quad::fit(&bary, vals) else {
            return false;
        };
        *qk = fit;
    }
    let mut st = Quadratic::new(q, &bary);
    rows_loop(
        cfg, su.row_lo, su.width, &su.halves, &su.zplane, &mut st, target, depth, shade,
    );
    true
}

/// A triangle after the coverage setup: its rows, edges and depth plane, and what attribute
/// set-up needs (the corners in coverage order and the reciprocal of the area).
struct Setup {
    /// Subpixel corners, counter-clockwise on screen (y down).
    p: [(i64, i64); 3],
    /// `order[k]`: which input vertex is corner `k`.
    order: [usize; 3],
    recip: Recip,
    row_lo: i64,
    width: i32,
    halves: [(i64, i64, Option<Edge>, Option<Edge>); 2],
    zplane: Plane,
}

/// The coverage setup of a triangle (any winding), or `None` if it covers no row of the target.
#[inline(always)]
fn setup<const N: usize, T: Target>(
    cfg: &Raster,
    v: [&ScreenVertex<N>; 3],
    target: &T,
    depth: &DepthBuffer,
) -> Option<Setup> {
    let pt = |v: &ScreenVertex<N>| (i64::from(v.x), i64::from(v.y));
    let (mut p, mut order) = ([pt(v[0]), pt(v[1]), pt(v[2])], [0usize, 1, 2]);
    let mut area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
    if area == 0 {
        return None;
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
        return None;
    }
    let width = i32::from(target.width().min(depth.width()));

    // Split at the middle vertex: above it and below it each side is one edge, so a row
    // costs two edge steps. (For a convex triangle, the edge spanning a row is the one that
    // bounds it: the other edge of that side lies outside there.)
    let mut ys = [p[0].1, p[1].1, p[2].1];
    ys.sort_unstable();
    let (y_top, y_mid, y_bot) = (ys[0], ys[1], ys[2]);
    let row_mid = ceil_shr(y_mid - half, cfg.sub_bits).clamp(row_lo, row_hi);
    // One pass over the edges: each non-horizontal one bounds the upper half (it starts at
    // the top) or the lower one, on the left (it runs upwards: the corners are clockwise on
    // screen) or the right. An edge spanning the whole height serves both halves: it is set
    // up once (below the middle vertex, `None` means "keep stepping the upper half's edge").
    // Edges of an empty half are not set up, except that one.
    let (mut upper, mut lower) = ([None, None], [None, None]);
    for i in 0..3 {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        if a.1 == b.1 {
            continue;
        }
        let side = usize::from(b.1 >= a.1);
        let (lo, hi) = (a.1.min(b.1), a.1.max(b.1));
        let ends = ((a.0 as i32, a.1 as i32), (b.0 as i32, b.1 as i32));
        if lo == y_top {
            if row_lo < row_mid || hi == y_bot {
                upper[side] = Some(Edge::new(ends.0, ends.1, row_lo * sub + half, sub));
            }
        } else if hi == y_bot && row_mid < row_hi {
            lower[side] = Some(Edge::new(ends.0, ends.1, row_mid * sub + half, sub));
        }
    }
    let halves = [
        (row_lo, row_mid, upper[0], upper[1]),
        (row_mid, row_hi, lower[0], lower[1]),
    ];
    let recip = Recip::new(area);
    let zs = order.map(|i| i64::from(v[i].z));
    let zplane = Plane::new(p, zs, &recip, cfg.sub_bits);
    Some(Setup {
        p,
        order,
        recip,
        row_lo,
        width,
        halves,
        zplane,
    })
}

/// Draws one triangle of screen vertices (any winding; degenerate ones draw nothing) with its
/// attributes interpolated linearly (screen-space or perspective-correct).
#[inline(never)]
pub(crate) fn triangle<const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &Raster,
    v: [&ScreenVertex<N>; 3],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) {
    let Some(Setup {
        p,
        order,
        recip,
        row_lo,
        width,
        halves,
        zplane,
    }) = setup(cfg, v, target, depth)
    else {
        return;
    };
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
    let Some(zrow) = depth.span_mut(y, x0, x1) else {
        return;
    };
    let zshift = Z_FRAC + F;
    let step = |a: &mut A, z: &mut i32| {
        *z = z.wrapping_add(dz);
        a.step();
    };
    if let Some(row) = target.span_mut(y, x0, x1) {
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

#[cfg(test)]
mod tests {
    use super::*;

    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            crate::math::test_rng::next(&mut self.0)
        }
        fn range(&mut self, lo: i64, hi: i64) -> i64 {
            lo + (self.next() % (hi - lo) as u64) as i64
        }
    }

    /// Rows and spans as the rasterizer walks them: the stepped values equal the quadratic's
    /// direct evaluation at every pixel, for any coefficients (modulo 2³², exactly).
    #[test]
    fn quadratic_stepping_is_exact_modulo_two_to_the_32() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..200 {
            let mut c = || rng.next() as i32;
            let q = Quad {
                a: c(),
                b: c(),
                c: c(),
                d: c(),
                e: c(),
                g: c(),
            };
            let bary = Bary {
                gx: [0; 2],
                gy: [0; 2],
                gc: [0; 2],
                xr: rng.range(-50, 300) as i32,
                yr: rng.range(-50, 300) as i32,
            };
            let mut st = Quadratic::new([q], &bary);
            let y0 = rng.range(0, 200) as i32;
            for (i, y) in (y0..y0 + 40).enumerate() {
                let x = rng.range(0, 240) as i32;
                let len = rng.range(1, 60) as i32;
                st.row(x, y, 0, i == 0);
                st.begin_span(len);
                for px in x..x + len {
                    let want = q.at(px - bary.xr, y - bary.yr);
                    assert_eq!(st.current()[0], want, "pixel ({px}, {y})");
                    st.step();
                }
            }
        }
    }

    /// The fitted quadratic reproduces a quadratic given in barycentric form at every pixel
    /// centre of a random triangle, against an f64 evaluation of that form.
    #[test]
    fn fit_reproduces_barycentric_quadratics() {
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        let mut worst = 0f64;
        let mut fits = 0;
        for _ in 0..400 {
            let sub_bits = rng.range(1, 9) as u32;
            let s = 1i64 << sub_bits;
            let size = rng.range(2, 120) * s;
            let ox = rng.range(0, 100) * s;
            let oy = rng.range(0, 100) * s;
            let mut p = [(0i64, 0i64); 3];
            for v in p.iter_mut() {
                *v = (ox + rng.range(0, size), oy + rng.range(0, size));
            }
            let mut area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
            if area == 0 {
                continue;
            }
            if area < 0 {
                p.swap(1, 2);
                area = -area;
            }
            let recip = Recip::new(area);
            let Some(bary) = Bary::new(&p, &recip, sub_bits) else {
                continue;
            };
            // A smooth function's values: within ±2²⁸, second differences moderate.
            let base = rng.range(-(1 << 28), 1 << 28);
            let mut val = || base + rng.range(-(1 << 26), 1 << 26);
            let vals = [val(), val(), val(), val(), val(), val()];
            let q = Quad::fit(&bary, vals).expect("smooth values fit");
            fits += 1;
            let [v0, v1, v2, m01, m02, m12] = vals.map(|v| v as f64);
            let q11 = 2.0 * (v1 + v0 - 2.0 * m01);
            let q22 = 2.0 * (v2 + v0 - 2.0 * m02);
            let p1 = v1 - v0 - q11;
            let p2 = v2 - v0 - q22;
            let q12 = 4.0 * (m12 - v0) - 2.0 * (p1 + p2) - q11 - q22;
            let (x0, y0) = (p[0].0 as f64, p[0].1 as f64);
            let (dx1, dy1) = (p[1].0 as f64 - x0, p[1].1 as f64 - y0);
            let (dx2, dy2) = (p[2].0 as f64 - x0, p[2].1 as f64 - y0);
            let a = area as f64;
            let xs = p.map(|v| v.0);
            let ys = p.map(|v| v.1);
            let (xl, xh) = (xs.iter().min().unwrap() / s, xs.iter().max().unwrap() / s);
            let (yl, yh) = (ys.iter().min().unwrap() / s, ys.iter().max().unwrap() / s);
            for py in yl..=yh {
                for px in xl..=xh {
                    let (cx, cy) = ((px * s + s / 2) as f64 - x0, (py * s + s / 2) as f64 - y0);
                    let l1 = (cx * dy2 - cy * dx2) / a;
                    let l2 = (cy * dx1 - cx * dy1) / a;
                    if l1 < 0.0 || l2 < 0.0 || l1 + l2 > 1.0 {
                        continue;
                    }
                    let want =
                        v0 + p1 * l1 + p2 * l2 + q11 * l1 * l1 + q12 * l1 * l2 + q22 * l2 * l2;
                    let (u, w) = (px as i32 - bary.xr, py as i32 - bary.yr);
                    let got = f64::from(q.at(u, w));
                    // Each coefficient is rounded to a unit: half a unit times its monomial,
                    // and as much again for the rounding inside the fit;
                    let r = f64::from(u.abs() + w.abs() + 1);
                    // the gradients' Q24 rounding moves each λ by up to 2⁻²⁵ per pixel of
                    // offset, times ∂f/∂λ: up to 2³¹ for these (random, not smooth) values.
                    let e = (got - want).abs() / (r * r + 4.0 + 128.0 * r);
                    worst = worst.max(e);
                }
            }
        }
        assert!(fits > 300, "{fits} fits");
        // In value units (2²⁹ = 1.0 for N·L): at 100 pixels from the reference pixel about
        // 10⁴ units, 2·10⁻⁵, a two-hundredth of an 8-bit level.
        assert!(worst <= 1.0, "error {worst} × the bound");
    }

    /// The reciprocal without a 64-bit division is the one with it, bit for bit.
    #[test]
    fn reciprocal_equals_the_division() {
        let reference = |area: i64| {
            let inv = (1u64 << 62) / area.unsigned_abs().max(1);
            let s = (64 - inv.leading_zeros()).saturating_sub(31);
            ((inv >> s) as i64, 62 - s as i32)
        };
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut areas: [i64; 64] = core::array::from_fn(|i| 1i64 << (i % 40));
        areas[40..]
            .iter_mut()
            .enumerate()
            .for_each(|(i, a)| *a = (1i64 << (i + 8)) - 1);
        let randoms = (0..20000).map(|_| {
            let bits = rng.range(1, 33) as u32;
            rng.range(1, 1i64 << bits)
        });
        for a in areas
            .into_iter()
            .chain(randoms)
            .chain([0, 1, 2, 3, u32::MAX as i64, -7])
        {
            let r = Recip::new(a);
            assert_eq!((r.m, r.e), reference(a), "area {a}");
        }
    }

    #[test]
    fn slivers_and_jumps_are_refused() {
        // A triangle a sixteenth of a pixel high over 100 pixels.
        let p = [(0, 0), (1600, 1), (800, 1)];
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
        assert!(area > 0);
        assert!(Bary::new(&p, &Recip::new(area), 4).is_none());
        let p = [(0, 0), (160, 0), (0, 160)];
        let b = Bary::new(&p, &Recip::new(160 * 160), 4).expect("a fine triangle");
        let flat = Quad::fit(&b, [5 << 20; 6]).expect("constant");
        assert_eq!((flat.a, flat.b, flat.c, flat.d, flat.e), (0, 0, 0, 0, 0));
        assert_eq!(flat.g, 5 << 20);
        // Values that are not from a smooth function: the second differences exceed 2³¹.
        assert!(Quad::fit(&b, [0, 1 << 30, 0, -(1 << 30), 1 << 30, -(1 << 30)]).is_none());
    }
}
