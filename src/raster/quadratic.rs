//! Quadratic Phong's raster side: barycentric gradients, the quadratic through six samples,
//! and its stepping by second-order forward differences (Bishop–Weimer style).

use super::plane::{Stepper, Track};
use super::setup::{Recip, Setup};
use super::span;
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Target};

/// Fractional bits of the barycentric gradients in the quadratic fit.
pub(super) const LQ: u32 = 24;

/// The barycentric coordinates `λ1`, `λ2` of a triangle as functions of the pixel offset
/// `(u, w)` from a reference pixel: `λi = gx[i−1]·u + gy[i−1]·w + gc[i−1]`, in Q24.
#[derive(Clone, Copy, Debug)]
pub(super) struct Bary {
    pub(super) gx: [i64; 2],
    gy: [i64; 2],
    gc: [i64; 2],
    /// The reference pixel.
    xr: i32,
    yr: i32,
}

impl Bary {
    /// For corners `p` (coverage order) with reference pixel the one holding `p[0]`; `None` for
    /// a sliver thinner than a quarter pixel, whose gradients would leave no headroom.
    pub(super) fn new(p: &[(i64, i64); 3], recip: &Recip, sub_bits: u32) -> Option<Bary> {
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
pub(super) fn rnd(v: i64) -> i64 {
    (v + (1 << (LQ - 1))) >> LQ
}

/// A quadratic `a·u² + b·u·w + c·w² + d·u + e·w + g` over pixel offsets `(u, w)` from the
/// reference pixel, with integer coefficients: evaluated and stepped in 32-bit wrapping
/// arithmetic it is exact modulo 2³², like a [`Track`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Quad {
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
pub(super) struct Quadratic<const N: usize> {
    pub(super) q: [Quad; N],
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
    pub(super) fn new(q: [Quad; N], b: &Bary) -> Self {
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

/// One span's quadratic values: at its first pixel, their first differences there, and the
/// differences' own step (twice the `u²` coefficients), stepped as [`Quadratic`] steps them.
#[derive(Clone, Copy)]
pub(super) struct QuadSpan<const N: usize> {
    cur: [i32; N],
    dif: [i32; N],
    a2: [i32; N],
}

impl<const N: usize> Stepper<N> for QuadSpan<N> {
    fn row(&mut self, _x: i32, _y: i32, _dx: i32, _first: bool) {}
    fn begin_span(&mut self, _len: i32) {}
    #[inline(always)]
    fn current(&self) -> &[i32; N] {
        &self.cur
    }
    #[inline(always)]
    fn step(&mut self) {
        for k in 0..N {
            self.cur[k] = self.cur[k].wrapping_add(self.dif[k]);
            self.dif[k] = self.dif[k].wrapping_add(self.a2[k]);
        }
    }
}

/// Writes the spans of a quadratic triangle: the part that depends on the pixel format, the
/// target and the shading, behind one indirect call per span.
pub(super) trait QuadSink<const N: usize> {
    /// Pixels `x0..x1` of row `y`, the depth from `z` at `x0` stepped by `dz`.
    fn span(&mut self, span: (u16, u16, u16), z: i32, dz: i32, q: &QuadSpan<N>);
}

/// Draws one triangle whose `N` attributes are quadratics through their values at the
/// corners and at the edge midpoints: `samples[k]` = attribute `k` at vertices 0, 1, 2 and at
/// the midpoints of the edges 01, 12, 20 (input order). Returns `false`, drawing nothing, if
/// the fit is ill-conditioned (a sliver, or values that are not smooth): the caller then
/// draws it another way.
#[inline(never)]
pub(crate) fn triangle_quadratic<R: RasterCfg, const N: usize, T: Target, S: Shade<N, T::Pixel>>(
    cfg: &R,
    v: [&ScreenVertex<0>; 3],
    samples: &[[i32; 6]; N],
    target: &mut T,
    depth: &mut DepthBuffer,
    shade: &S,
) -> bool {
    let (tr, dr) = (target.rows(), depth.rows());
    let rows = (
        i64::from(tr.start.max(dr.start)),
        i64::from(tr.end.min(dr.end)),
    );
    let width = i32::from(target.width().min(depth.width()));
    let mut sink = Each {
        cfg,
        target,
        depth,
        shade,
    };
    walk_quadratic(cfg, v, samples, rows, width, &mut sink)
}

/// [`triangle_quadratic`]'s set-up, fit and row walk within the rows `rows.0..rows.1` of an
/// image `width` pixels wide, each span to `sink`. Apart from the span writing, so that it
/// depends on the raster settings and the attribute count only and is linked once for every
/// pixel format, target and shading (per format, the whole triangle was some 3.9 KB on the
/// M0).
#[inline(never)]
fn walk_quadratic<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<0>; 3],
    samples: &[[i32; 6]; N],
    rows: (i64, i64),
    width: i32,
    sink: &mut dyn QuadSink<N>,
) -> bool {
    let Some(su) = super::perspective::setup_positions(cfg, &[*v[0], *v[1], *v[2]], rows, width)
    else {
        return true;
    };
    let Some(bary) = Bary::new(&su.p, &su.recip, cfg.sub_bits()) else {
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
    let a2 = q.map(|q| q.a.wrapping_mul(2));
    let mut st = Quadratic::new(q, &bary);
    let Setup {
        row_lo,
        width,
        halves,
        zplane,
        ..
    } = su;
    // The rows as `span::rows_loop` walks them.
    let mut zt = Track::new(&zplane);
    let y0 = row_lo as i32;
    zt.row(&zplane, 0, y0 - 1, 0, true);
    st.row(0, y0 - 1, 0, true);
    let mut prev = 0i32;
    let (mut cur_l, mut cur_r) = (None, None);
    for &(from, to, left, right) in &halves {
        cur_l = left.or(cur_l);
        cur_r = right.or(cur_r);
        let (Some(l), Some(r)) = (cur_l.as_mut(), cur_r.as_mut()) else {
            continue;
        };
        for y in from as i32..to as i32 {
            let (lo, hi) = (l.q.max(0), r.q.min(width));
            let dx = lo.wrapping_sub(prev);
            zt.row(&zplane, lo, y, dx, false);
            st.row(lo, y, dx, false);
            prev = lo;
            if lo < hi {
                st.begin_span(hi - lo);
                let sp = QuadSpan {
                    cur: st.cur,
                    dif: st.dif,
                    a2,
                };
                // Within `0..=width`, a u16, as the row.
                sink.span((y as u16, lo as u16, hi as u16), zt.row, zt.gx, &sp);
            }
            l.step();
            r.step();
        }
    }
    true
}

/// Writes a quadratic triangle's spans through [`span::span`]: into a target's memory or as
/// runs, as the other steppers' spans.
struct Each<'a, 'd, R, T, S> {
    cfg: &'a R,
    target: &'a mut T,
    depth: &'a mut DepthBuffer<'d>,
    shade: &'a S,
}

impl<R: RasterCfg, T: Target, S, const N: usize> QuadSink<N> for Each<'_, '_, R, T, S>
where
    S: Shade<N, T::Pixel>,
{
    fn span(&mut self, (y, x0, x1): (u16, u16, u16), z: i32, dz: i32, q: &QuadSpan<N>) {
        let mut st = *q;
        span::span(
            self.cfg,
            y,
            x0,
            x1,
            z,
            dz,
            &mut st,
            self.target,
            self.depth,
            self.shade,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::math::test_rng::Rng;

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
