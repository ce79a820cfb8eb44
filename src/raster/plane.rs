//! Plane equations over pixels and the steppers that follow attributes along rows and spans:
//! screen-linear (additions only) and perspective-correct (exact every `2^k` pixels).

use super::interval::Interval;
use super::setup::{mul64, sar64, Near, Recip};
use super::F;

/// A plane equation `V(px, py) = C + Gx·px + Gy·py` over pixel indices, values with `F` extra
/// fractional bits.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Plane {
    c: i64,
    /// The x gradient (stepping uses it modulo 2³², see [`Track`]).
    gx_exact: i64,
    gy: i64,
}

impl Plane {
    /// From the vertex values (in coverage order) over the subpixel triangle.
    #[inline(always)]
    pub(super) fn new(p: [(i64, i64); 3], a: [i64; 3], recip: &Recip, sub_bits: u32) -> Plane {
        let (x0, y0) = p[0];
        let (dx1, dy1) = (p[1].0 - x0, p[1].1 - y0);
        let (dx2, dy2) = (p[2].0 - x0, p[2].1 - y0);
        let (da1, da2) = (a[1] - a[0], a[2] - a[0]);
        // Per subpixel: ∂a/∂x = (da1·dy2 − da2·dy1)/A, ∂a/∂y = (da2·dx1 − da1·dx2)/A; per
        // pixel times S, with F extra bits. Rounded to nearest.
        let gx = recip.scaled(mul64(da1, dy2) - mul64(da2, dy1), F + sub_bits);
        let gy = recip.scaled(mul64(da2, dx1) - mul64(da1, dx2), F + sub_bits);
        let half = i64::from(1i32 << (sub_bits - 1));
        // V at the centre of pixel (0, 0): a0 + (gx·(S/2 − x0) + gy·(S/2 − y0))/S.
        let c = (a[0] << F) + sar64(mul64(gx, half - x0) + mul64(gy, half - y0), sub_bits);
        Plane {
            c,
            gx_exact: gx,
            gy,
        }
    }

    /// [`Plane::new`]'s low words ([`Wrap`]) for 32-bit values over 32-bit corners, from its
    /// value at the pixel holding the first corner rather than at pixel (0, 0): the same plane
    /// modulo 2³², in smaller products.
    ///
    /// `V(px, py) = C + Gx·px + Gy·py` with `C = a0·2^F + floor((Gx·(S/2 − x0) + Gy·(S/2 −
    /// y0)) / S)`; Gx·S·px and Gy·S·py are multiples of S, so `V(px, py) = a0·2^F + floor((Gx·(px·S
    /// + S/2 − x0) + Gy·(py·S + S/2 − y0)) / S)`. At `(px, py) = (floor(x0 / S), floor(y0 / S))`
    /// both offsets lie in (−S/2, S/2]; `C` modulo 2³² follows by two wrapping products.
    ///
    /// As every caller has them: no 64-bit differences to check (on the M0, they took both
    /// registers and stack). The corners by reference: by value, each plane's set-up copied
    /// them ahead of the test that skips their use (24 instructions a plane on the M4F).
    ///
    /// `wide`: the pipeline has the wide set-up ([`super::RasterCfg::wide`]), which takes the
    /// planes past the 32-bit bounds in 64-bit arithmetic; without it, those of its (near)
    /// triangles take [`Plane::near_far`], and no 64-bit plane is linked.
    #[inline(always)]
    pub(super) fn new_wrap32(
        p: &[(i32, i32); 3],
        a: [i32; 3],
        recip: &Recip,
        sub_bits: u32,
        wide: bool,
    ) -> Wrap {
        if let Some(t) = &recip.near {
            if let (Some(da1), Some(da2)) = (a[1].checked_sub(a[0]), a[2].checked_sub(a[0])) {
                match Plane::new_wrap_near(t, a[0], da1, da2, recip) {
                    Ok(w) => return w,
                    Err(Some(n)) => return Plane::near_corner(t, a[0], n, None, recip),
                    Err(None) => {}
                }
            }
            if !wide {
                return Plane::near_far(t, a, recip);
            }
        } else if !wide {
            // Not reached: without the wide set-up, every triangle set up is near
            // ([`super::setup::setup_tri`]). Left out, the 64-bit form is not linked.
            return Wrap { c: 0, gx: 0, gy: 0 };
        }
        Plane::new_wrap_wide(p, a.map(i64::from), recip, sub_bits)
    }

    /// [`Plane::new_wrap32`] of a triangle whose only plane this is (flat shading's depth):
    /// near triangles through one general form, the numerators in 64 bits from 32-bit
    /// products and the gradients rounded by [`Recip::grad_far`], which are exact wherever
    /// `new_wrap32`'s faster forms are. Those forms, out of line for the attribute planes
    /// that share them, cost more flash than they save on one plane a triangle (the flat
    /// no-clip probe 920 bytes on the M0).
    #[inline(always)]
    pub(super) fn new_wrap32_alone(
        p: &[(i32, i32); 3],
        a: [i32; 3],
        recip: &Recip,
        sub_bits: u32,
        wide: bool,
    ) -> Wrap {
        match &recip.near {
            Some(t) => Plane::near_any(t, a, recip),
            // As in `new_wrap32`.
            None if !wide => Wrap { c: 0, gx: 0, gy: 0 },
            None => Plane::new_wrap_wide(p, a.map(i64::from), recip, sub_bits),
        }
    }

    /// [`Plane::new_wrap32_alone`] of a near triangle: any 32-bit values (their differences
    /// below 2^33, the numerators below 2^47, as in [`Plane::near_far`]), in plain 64-bit
    /// operations, short calls on the M0 (with the 32-bit forms of `near_far`, `grad_far` and
    /// `at_corner` there, 152 bytes more).
    #[inline(never)]
    fn near_any(t: &Near, a: [i32; 3], recip: &Recip) -> Wrap {
        let [dx1, dy1, dx2, dy2] = t.d.map(i64::from);
        let (da1, da2) = (
            i64::from(a[1]) - i64::from(a[0]),
            i64::from(a[2]) - i64::from(a[0]),
        );
        Wrap::at_corner_by::<false>(
            i64::from(a[0]),
            recip.grad_far::<false>(da1 * dy2 - da2 * dy1, t),
            recip.grad_far::<false>(da2 * dx1 - da1 * dx2, t),
            i64::from(t.ex),
            i64::from(t.ey),
            t.px,
            t.py,
            u32::from(t.sb),
        )
    }

    /// [`Plane::new_wrap32`] in 64-bit arithmetic, for the triangles and values beyond the
    /// 32-bit bounds: rare, so out of line (inlined, its terms were computed ahead of the
    /// test that skips them) and in plain 64-bit operations, which are short calls.
    /// The corners by reference: by value, the caller built their copy ahead of the test
    /// that skips this call (some 30 instructions a plane on the M4F).
    #[inline(never)]
    fn new_wrap_wide(p: &[(i32, i32); 3], a: [i64; 3], recip: &Recip, sub_bits: u32) -> Wrap {
        let p = p.map(|(x, y)| (i64::from(x), i64::from(y)));
        let (da1, da2) = (a[1] - a[0], a[2] - a[0]);
        let (x0, y0) = p[0];
        let (dx1, dy1) = (p[1].0 - x0, p[1].1 - y0);
        let (dx2, dy2) = (p[2].0 - x0, p[2].1 - y0);
        let nx = da1 * dy2 - da2 * dy1;
        let ny = da2 * dx1 - da1 * dx2;
        let gx = recip.scaled(nx, F + sub_bits);
        let gy = recip.scaled(ny, F + sub_bits);
        let half = i64::from(1i32 << (sub_bits - 1));
        let (px, py) = (x0 >> sub_bits, y0 >> sub_bits);
        let (ex, ey) = (
            half - (x0 - (px << sub_bits)),
            half - (y0 - (py << sub_bits)),
        );
        Wrap::at_corner(a[0], gx, gy, ex, ey, px as i32, py as i32, sub_bits)
    }

    /// [`Plane::new_wrap32`] of a triangle set up in 32 bits ([`Near`]) whose value differences
    /// and gradient numerators fit i32 (every plane of a small triangle, depth included), if
    /// its gradients take [`Recip::grad32`] (all but small triangles); else the numerators, if
    /// they fit, for [`Plane::near_corner`]. Out of line: one copy serves every attribute
    /// plane. The other cases are not called from here but by the caller, so that their
    /// frames do not add to this one (the 16 KiB firmware's stack peaks in a set-up).
    #[inline(never)]
    fn new_wrap_near(
        t: &Near,
        a0: i32,
        da1: i32,
        da2: i32,
        recip: &Recip,
    ) -> Result<Wrap, Option<(i32, i32)>> {
        Plane::near_inline(t, a0, da1, da2, recip)
    }

    /// [`Plane::new_wrap32`] with its 32-bit cases inline: for the band walker's depth plane
    /// (the set-up's `INLINE_Z`), whose frame then has no call's on top of it (the 16 KiB
    /// firmware's stack peaks in that set-up, 64 bytes lower so).
    #[inline(always)]
    pub(super) fn new_wrap32_inline(
        p: &[(i32, i32); 3],
        a: [i32; 3],
        recip: &Recip,
        sub_bits: u32,
        wide: bool,
    ) -> Wrap {
        if let (Some(t), Some(da1), Some(da2)) =
            (&recip.near, a[1].checked_sub(a[0]), a[2].checked_sub(a[0]))
        {
            match Plane::near_inline(t, a[0], da1, da2, recip) {
                Ok(w) => return w,
                Err(Some(n)) => return Plane::corner_inline(t, a[0], n, recip, sub_bits),
                Err(None) => {}
            }
        }
        if !wide {
            // As in `new_wrap32`.
            return match &recip.near {
                Some(t) => Plane::near_far(t, a, recip),
                None => Wrap { c: 0, gx: 0, gy: 0 },
            };
        }
        Plane::new_wrap_wide(p, a.map(i64::from), recip, sub_bits)
    }

    /// [`Plane::new_wrap_near`] inline.
    #[inline(always)]
    fn near_inline(
        t: &Near,
        a0: i32,
        da1: i32,
        da2: i32,
        recip: &Recip,
    ) -> Result<Wrap, Option<(i32, i32)>> {
        let (nx, ny) = t.numerators(da1, da2).ok_or(None)?;
        if let (Some(gx), Some(gy)) = (recip.grad32(nx, t), recip.grad32(ny, t)) {
            if let Some(w) = Wrap::near(t, a0, gx, gy) {
                return Ok(w);
            }
        }
        Err(Some((nx, ny)))
    }

    /// [`Plane::new_wrap32`] of a triangle set up in 32 bits from its gradient numerators
    /// `n`, or from `far`, 64-bit ones below 2^47 ([`Plane::near_far`]'s). By reference and
    /// apart, rather than `n` in 64 bits: the 32-bit ones, nearly all, are passed as before
    /// (in 64 bits, the 16 KiB firmware's banded S1 took 0.5 % more instructions), and where
    /// no caller passes `far` (with the wide set-up, which takes those planes) its path is
    /// not linked.
    #[inline(never)]
    fn near_corner(
        t: &Near,
        a0: i32,
        n: (i32, i32),
        far: Option<&(i64, i64)>,
        recip: &Recip,
    ) -> Wrap {
        // Small triangles (`sh ≤ 32`): nearly every numerator still takes the 32-bit
        // product ([`Near::grad_hi`]), the others the 64-bit one of `round_signed`.
        let g = |n: i32| match t.grad_hi(n, recip) {
            Some(g) => i64::from(g),
            None => recip.grad(n, t),
        };
        let (gx, gy) = match far {
            // `grad_far` is `scaled`, which both of those equal where they apply.
            Some(&(nx, ny)) => (recip.grad_far::<true>(nx, t), recip.grad_far::<true>(ny, t)),
            None => (g(n.0), g(n.1)),
        };
        Wrap::at_corner(
            i64::from(a0),
            gx,
            gy,
            i64::from(t.ex),
            i64::from(t.ey),
            t.px,
            t.py,
            u32::from(t.sb),
        )
    }

    /// [`Plane::new_wrap32`] of a triangle set up in 32 bits whose value differences or
    /// gradient numerators do not fit i32 (values some 2^17 apart and more, as depth can
    /// be), for the pipelines without the wide set-up (the others take
    /// [`Plane::new_wrap_wide`]): its numerators in 64 bits (below 2^47), from 32-bit
    /// products, for [`Plane::near_corner`]. So these pipelines link no 64-bit plane.
    #[cold]
    #[inline(never)]
    fn near_far(t: &Near, a: [i32; 3], recip: &Recip) -> Wrap {
        let [dx1, dy1, dx2, dy2] = t.d;
        let (da1, da2) = (
            i64::from(a[1]) - i64::from(a[0]),
            i64::from(a[2]) - i64::from(a[0]),
        );
        let n = (
            cross_wide(da1, dy2, da2, dy1),
            cross_wide(da2, dx1, da1, dx2),
        );
        Plane::near_corner(t, a[0], (0, 0), Some(&n), recip)
    }

    /// [`Plane::near_corner`] inline, from the 64-bit products only: for the band walker's
    /// depth plane, whose set-up is inline in its frame (with [`Near::grad_hi`] here, S1's
    /// banded scenes took 1.6 % more instructions on RV32).
    #[inline(always)]
    fn corner_inline(t: &Near, a0: i32, n: (i32, i32), recip: &Recip, sub_bits: u32) -> Wrap {
        Wrap::at_corner(
            i64::from(a0),
            recip.grad(n.0, t),
            recip.grad(n.1, t),
            i64::from(t.ex),
            i64::from(t.ey),
            t.px,
            t.py,
            sub_bits,
        )
    }

    /// The plane's low words (see [`Wrap`]).
    #[cfg(test)]
    pub(super) fn wrap(&self) -> Wrap {
        Wrap {
            c: self.c as i32,
            gx: self.gx_exact as i32,
            gy: self.gy as i32,
        }
    }

    /// The value at a pixel modulo 2³² (see [`Track`]).
    fn at_wrapping(&self, px: i32, py: i32) -> i32 {
        // The low words of the coefficients give the low word of the value.
        (self.c as i32)
            .wrapping_add((self.gx_exact as i32).wrapping_mul(px))
            .wrapping_add((self.gy as i32).wrapping_mul(py))
    }

    #[inline(always)]
    fn at(&self, px: i32, py: i32) -> i32 {
        let v = self.c + self.gx_exact * i64::from(px) + self.gy * i64::from(py);
        v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }
}

/// `a·u − b·v` for `|a|, |b| ≤ 2^32` and `|u|, |v| < 2^14`, in 32-bit products (64-bit ones
/// are calls on the M0): with `a = ah·2^16 + al` (`al` in `[0, 2^16)`, `|ah| ≤ 2^16`),
/// `ah·u − bh·v` and `al·u − bl·v` are below 2^31 in magnitude.
#[inline(always)]
fn cross_wide(a: i64, u: i32, b: i64, v: i32) -> i64 {
    let (ah, bh) = ((a >> 16) as i32, (b >> 16) as i32);
    let (al, bl) = ((a & 0xFFFF) as i32, (b & 0xFFFF) as i32);
    (i64::from(ah * u - bh * v) << 16) + i64::from(al * u - bl * v)
}

/// A plane's coefficients modulo 2³²: its value at any pixel, `c + gx·px + gy·py` in
/// wrapping arithmetic, is exact wherever the true value fits 32 bits (as for [`Track`]), so a
/// span's first value is two multiply-adds from its row and column, with no state carried
/// from row to row.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Wrap {
    pub(super) c: i32,
    pub(super) gx: i32,
    pub(super) gy: i32,
}

impl From<Wrap> for Plane {
    /// A plane with the low words only: the same wherever it is used modulo 2³² (through
    /// [`Track`] or [`Wrap`]), not for [`Plane::at`].
    #[inline(always)]
    fn from(w: Wrap) -> Plane {
        Plane {
            c: i64::from(w.c),
            gx_exact: i64::from(w.gx),
            gy: i64::from(w.gy),
        }
    }
}

impl Wrap {
    /// [`Wrap::at_corner`] of a near triangle `t` in 32 bits, if both gradients are below
    /// 2^30 / S (else `None`).
    #[inline(always)]
    fn near(t: &Near, a0: i32, gx: i32, gy: i32) -> Option<Wrap> {
        let lim = 1u32 << (30 - t.sb);
        if gx.unsigned_abs() >= lim || gy.unsigned_abs() >= lim {
            return None;
        }
        // As in `at_corner`, all in 32 bits.
        let frac = (gx * t.ex + gy * t.ey) >> t.sb;
        let vr = a0.wrapping_shl(F).wrapping_add(frac);
        Some(Wrap {
            c: vr
                .wrapping_sub(gx.wrapping_mul(t.px))
                .wrapping_sub(gy.wrapping_mul(t.py)),
            gx,
            gy,
        })
    }

    /// The plane of value `a0` at a corner, gradients `gx, gy` (per pixel, `F` extra bits),
    /// whose pixel `(px, py)` has its centre `(ex, ey)` subpixels from it (each in
    /// `(−S/2, S/2]`); see [`Plane::new_wrap32`]. Inline into its out-of-line callers (the
    /// triangles that take it, small or beyond the 32-bit bounds, are few): with a frame of
    /// its own on top of theirs, the 16 KiB firmware's stack peaked there.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn at_corner(
        a0: i64,
        gx: i64,
        gy: i64,
        ex: i64,
        ey: i64,
        px: i32,
        py: i32,
        sub_bits: u32,
    ) -> Wrap {
        Wrap::at_corner_by::<true>(a0, gx, gy, ex, ey, px, py, sub_bits)
    }

    /// [`Wrap::at_corner`]; `SHORT`: with its 32-bit form where the gradients allow it, else
    /// in plain 64-bit operations always (the compact walks' one plane).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn at_corner_by<const SHORT: bool>(
        a0: i64,
        gx: i64,
        gy: i64,
        ex: i64,
        ey: i64,
        px: i32,
        py: i32,
        sub_bits: u32,
    ) -> Wrap {
        // |ex|, |ey| ≤ S/2: with gradients below 2^30 / S the sum is below 2^30, and the
        // floor division a shift in i32. Only the low word of `vr` is needed.
        let lim = 1u64 << (30 - sub_bits.min(30));
        let frac = if SHORT && gx.unsigned_abs() < lim && gy.unsigned_abs() < lim {
            ((gx as i32) * (ex as i32) + (gy as i32) * (ey as i32)) >> sub_bits
        } else {
            // Slivers only: plain 64-bit operations (short calls on the M0).
            ((gx * ex + gy * ey) >> sub_bits) as i32
        };
        let vr = (a0 as i32).wrapping_shl(F).wrapping_add(frac);
        let (gx, gy) = (gx as i32, gy as i32);
        Wrap {
            c: vr
                .wrapping_sub(gx.wrapping_mul(px))
                .wrapping_sub(gy.wrapping_mul(py)),
            gx,
            gy,
        }
    }

    /// The value at pixel `(px, py)` modulo 2³².
    #[inline(always)]
    pub(super) fn at(&self, px: i32, py: i32) -> i32 {
        self.c
            .wrapping_add(self.gx.wrapping_mul(px))
            .wrapping_add(self.gy.wrapping_mul(py))
    }
}

/// Attribute values along the rows and spans of a triangle.
pub(super) trait Stepper<const N: usize> {
    /// Moves to the start of row `y` at `x`, `dx` pixels right of the previous row's start
    /// (`first` for the triangle's first row).
    fn row(&mut self, x: i32, y: i32, dx: i32, first: bool);
    /// Starts a span at the current row start, `len` pixels long.
    fn begin_span(&mut self, len: i32);
    fn current(&self) -> &[i32; N];
    fn step(&mut self);
    /// The per-pixel increments, if the values are linear along every span: the span loop
    /// then keeps them in registers rather than stepping the stepper through memory.
    #[inline(always)]
    fn linear_step(&self) -> Option<[i32; N]> {
        None
    }
}

/// A plane's value followed from row to row by additions.
///
/// The plane `C + Gx·px + Gy·py` has integer coefficients, so stepping it in 32-bit wrapping
/// arithmetic is exact modulo 2³²: wherever the true value fits 32 bits (at every covered
/// pixel), the stepped value equals it, with no drift over any number of rows.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Track {
    pub(super) row: i32,
    pub(super) gx: i32,
    gy: i32,
}

impl Track {
    pub(super) fn new(p: &Plane) -> Track {
        Track {
            row: 0,
            gx: p.gx_exact as i32,
            gy: p.gy as i32,
        }
    }

    #[inline(always)]
    pub(super) fn row(&mut self, p: &Plane, x: i32, y: i32, dx: i32, first: bool) {
        self.row = if first {
            p.at_wrapping(x, y)
        } else {
            self.row
                .wrapping_add(self.gy)
                .wrapping_add(self.gx.wrapping_mul(dx))
        };
    }
}

/// Perspective-correct: the barycentric weights `λi·qi / Σ λj·qj` (`qi ∝ 1/wi`) are exact at
/// the ends of segments of at most `2^log2` pixels (one division each, per segment, not per
/// pixel) and the attributes linear between them; each segment is as long as
/// [`Interval`]'s bound allows for the attributes' tolerances.
pub(super) struct Perspective<const N: usize> {
    /// Planes of `λi·qi`.
    lq: [Plane; 3],
    a0: [i64; N],
    d1: [i64; N],
    d2: [i64; N],
    iv: Interval,
    x: i32,
    y: i32,
    end: i32,
    seg: i32,
    left: u32,
    /// `Σ λi·qi` at the current segment's start and end (see [`Perspective::at`]).
    s_cur: i64,
    s_next: i64,
    cur: [i32; N],
    next: [i32; N],
    inc: [i32; N],
}

impl<const N: usize> Perspective<N> {
    /// For the corners `p` (coverage order) with their clip-space `w` and attributes, each
    /// attribute to stay within `tol` (in the stepped units: `F` extra bits) of its value
    /// exact at every pixel.
    pub(super) fn new(
        p: [(i64, i64); 3],
        w: [i32; 3],
        raw: [[i64; N]; 3],
        tol: [u64; N],
        recip: &Recip,
        sub_bits: u32,
        log2: u32,
    ) -> Self {
        // q_i = w_min / w_i in Q16: only ratios matter.
        let w = w.map(|w| i64::from(w.max(1)));
        let wmin = w[0].min(w[1]).min(w[2]);
        let q = w.map(|w| (wmin << 16) / w);
        let lq = [0, 1, 2].map(|j| {
            let mut vals = [0i64; 3];
            vals[j] = q[j];
            Plane::new(p, vals, recip, sub_bits)
        });
        let range = core::array::from_fn(|k| {
            let (a, b, c) = (raw[0][k], raw[1][k], raw[2][k]);
            (a.max(b).max(c) - a.min(b).min(c)).unsigned_abs() << F
        });
        let iv = Interval::new(lq.map(|pl| pl.gx_exact), range, tol, log2.min(8));
        Perspective {
            lq,
            a0: raw[0],
            d1: core::array::from_fn(|k| raw[1][k] - raw[0][k]),
            d2: core::array::from_fn(|k| raw[2][k] - raw[0][k]),
            iv,
            x: 0,
            y: 0,
            end: 0,
            seg: 1,
            left: 1,
            s_cur: 0,
            s_next: 0,
            cur: [0; N],
            next: [0; N],
            inc: [0; N],
        }
    }

    /// The values at pixel `x` of the row, and `Σ λi·qi` there before the weights are clamped
    /// (linear along the row, as [`Interval`] takes it).
    fn at(&self, x: i32) -> ([i32; N], i64) {
        let p = self.lq.map(|pl| i64::from(pl.at(x, self.y)));
        let lin = p[0] + p[1] + p[2];
        let p = p.map(|v| v.max(0));
        let s = (p[0] + p[1] + p[2]).max(1);
        let b1 = (p[1] << 16) / s;
        let b2 = (p[2] << 16) / s;
        let v = core::array::from_fn(|k| {
            let v = (self.a0[k] << F) + (((b1 * self.d1[k] + b2 * self.d2[k]) << F) >> 16);
            v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
        });
        (v, lin)
    }

    /// The next exact point: as far on as the bound allows from here, or the span's last pixel
    /// if nearer, so that no segment reaches outside the triangle (where the weights
    /// extrapolate badly).
    fn segment(&mut self) {
        let log2 = self.iv.log2_at(self.s_cur);
        let n = (self.end - self.x).clamp(1, 1 << log2);
        (self.next, self.s_next) = self.at(self.x + n);
        for k in 0..N {
            let d = i64::from(self.next[k]) - i64::from(self.cur[k]);
            self.inc[k] = if n == 1 << log2 {
                d >> log2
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
        (self.cur, self.s_cur) = self.at(self.x);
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
            self.s_cur = self.s_next;
            self.segment();
        } else {
            for k in 0..N {
                self.cur[k] = self.cur[k].wrapping_add(self.inc[k]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::test_rng::Rng;

    /// [`Plane::new_wrap32`] is [`Plane::new`] modulo 2³², at pixel (0, 0) and wherever a row
    /// walk reaches, over coordinates out to the guard band (±2^17 subpixels), attribute
    /// ranges of depth (2^22) and beyond, slivers whose gradients clamp, and every subpixel
    /// precision.
    #[test]
    fn wrap_is_the_plane_modulo_2_32() {
        let mut rng = Rng(0x6a09_e667_f3bc_c908);
        let mut checked = 0;
        for i in 0..300_000u32 {
            let sub_bits = [4, 4, 1, 2, 6, 8, 15][i as usize % 7];
            let reach = [1i64 << 8, 1 << 12, 1 << 16, 1 << 17][i as usize / 7 % 4];
            let mut c = || rng.range(-reach, reach + 1);
            let mut p = [(c(), c()), (c(), c()), (c(), c())];
            if i % 5 == 0 {
                // A sliver: the third corner near the line through the first two.
                p[2] = (
                    p[1].0 + (p[1].0 - p[0].0) / 3 + i64::from(i % 3),
                    p[1].1 + (p[1].1 - p[0].1) / 3,
                );
            }
            let area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
            if area == 0 {
                continue;
            }
            let arange = [1i64 << 8, 1 << 20, 1 << 22, 1 << 30][i as usize / 3 % 4];
            let a = [0; 3].map(|_| rng.range(-arange, arange + 1));
            let recip = Recip::new(area);
            let full = Plane::new(p, a, &recip, sub_bits);
            // Within i32: the 32-bit form's values.
            let w = Plane::new_wrap32(
                &p.map(|(x, y)| (x as i32, y as i32)),
                a.map(|a| a as i32),
                &recip,
                sub_bits,
                true,
            );
            let want = full.wrap();
            assert_eq!(
                (w.gx, w.gy),
                (want.gx, want.gy),
                "{p:?} {a:?} sub {sub_bits}"
            );
            for (px, py) in [
                (0, 0),
                (1, -1),
                (239, 239),
                (-5000, 3),
                (i as i32 % 70_000, 17),
            ] {
                assert_eq!(
                    w.at(px, py),
                    full.at_wrapping(px, py),
                    "{p:?} {a:?} at {px} {py}"
                );
            }
            checked += 1;
        }
        assert!(checked > 250_000);
    }

    /// Perspective correction's segments keep every attribute within its tolerance of the
    /// values exact at every pixel ([`Interval`]'s bound), plus the rounding of the two
    /// exact points, over random triangles with `w` ratios up to 1000, grazing slivers and
    /// attribute ranges of levels and normals; and the bound is not so loose that it buys
    /// nothing: over a third of the spans start with a segment longer than a pixel (measured
    /// 34 %, with tolerances down to 16 units and `w` ratios up to 1000), and the worst error
    /// found is 30 % of the tolerance (the curvature's half of it 60 %).
    #[test]
    fn segments_stay_within_the_tolerance() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut worst, mut long, mut spans) = (0f64, 0u64, 0u64);
        for i in 0..3000u32 {
            let sub_bits = 4;
            let reach = [1i64 << 8, 1 << 10, 1 << 12][i as usize % 3];
            let mut c = || rng.range(0, reach);
            let p = [(c(), c()), (c(), c()), (c(), c())];
            let area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
            if area == 0 {
                continue;
            }
            let wr = [2i64, 10, 100, 1000][i as usize / 3 % 4];
            let w = [0; 3].map(|_| rng.range(1 << 12, (1 << 12) * wr) as i32);
            let arange = [1i64 << 12, 1 << 15, 1 << 20][i as usize / 12 % 3];
            let raw = [0; 3].map(|_| [0; 3].map(|_| rng.range(-arange, arange + 1)));
            let tol = [1u64 << rng.range(4, 20); 3];
            let recip = Recip::new(area);
            let mut st = Perspective::<3>::new(p, w, raw, tol, &recip, sub_bits, 8);
            let eps: [i64; 3] = core::array::from_fn(|k| {
                let d = (raw[1][k] - raw[0][k]).abs() + (raw[2][k] - raw[0][k]).abs();
                (d >> (16 - F)) + 4
            });
            let side = (reach >> sub_bits) as i32 + 1;
            for y in 0..side {
                st.y = y;
                let inside = |st: &Perspective<3>, x: i32| st.lq.iter().all(|pl| pl.at(x, y) > 0);
                let Some(x0) = (0..side).find(|&x| inside(&st, x)) else {
                    continue;
                };
                let x1 = (x0..side)
                    .take_while(|&x| inside(&st, x))
                    .last()
                    .unwrap_or(x0);
                st.row(x0, y, 0, true);
                st.begin_span(x1 - x0 + 1);
                spans += 1;
                long += u64::from(st.seg > 1);
                for x in x0..=x1 {
                    let (exact, _) = st.at(x);
                    for k in 0..3 {
                        let e = (i64::from(st.current()[k]) - i64::from(exact[k])).abs();
                        assert!(
                            e <= tol[k] as i64 + 2 * eps[k],
                            "{p:?} {w:?} {raw:?} tol {tol:?} at {x} {y}: {e}"
                        );
                        worst = worst.max((e - 2 * eps[k]) as f64 / tol[k] as f64);
                    }
                    if x < x1 {
                        st.step();
                    }
                }
            }
        }
        assert!(
            long * 4 > spans,
            "{long} of {spans} spans with long segments"
        );
        assert!(worst > 0.1, "worst error {worst} of the tolerance");
    }
}
