//! The shading set-up stage: from a screen triangle and its corner attributes to what the
//! rasterizer steps, per mode. Flat shading lights the triangle once; Gouraud turns the
//! vertex colours into pixel-format levels; Phong hands the rasterizer normals (and positions,
//! where the lighting reads them) and a per-pixel shading, or fits quadratic Phong's terms.
//! What the configuration rules out is never instantiated.

use super::config::Config;
use super::{area2, CachedVertex, FlatNormal, FrontFace, PhongEval, RasterOf, Renderer, Shading};
use crate::clip::ScreenVertex;
use crate::light::{DirectionalOne, Lighting, QuadShade, SPEC_ANY, SPEC_CROSS};
use crate::math::{normalize, normalize_near_unit, V3};
use crate::raster::{self, Flat, Gouraud, LinearSpan, RasterCfg, Shade, F, LEVEL_BIAS, LEVEL_FRAC};
use crate::target::{pixel_from_q15, DepthBuffer, Pixel, Target};

/// Phong shading of a unit normal (no position needed) into pixels `P`; `DIR`: the lighting
/// is directional and only that path is linked. `one`: the lighting as its one directional
/// light, where it is that ([`Lighting::directional_one`]), evaluated inline; the corner
/// normals are then turned into its frame ([`PhongDir::corner`]).
struct PhongDir<'a, P, const L: usize, const K: usize, const DIR: bool> {
    lighting: &'a Lighting<L, K>,
    one: Option<DirectionalOne<'a, K>>,
    pixel: core::marker::PhantomData<P>,
}

impl<'a, P: Pixel, const L: usize, const K: usize, const DIR: bool> PhongDir<'a, P, L, K, DIR> {
    #[cfg(test)]
    fn new(lighting: &'a Lighting<L, K>) -> Self {
        Self::with(lighting, lighting.directional_one(P::SCALE))
    }

    /// With `one`, the lighting's [`Lighting::directional_one`] for `P`'s scale.
    fn with(lighting: &'a Lighting<L, K>, one: Option<DirectionalOne<'a, K>>) -> Self {
        PhongDir {
            lighting,
            one,
            pixel: core::marker::PhantomData,
        }
    }

    /// The attributes the rasterizer interpolates for a corner normal `n` (Q15).
    #[cfg(test)]
    fn corner(&self, n: [i32; 3]) -> [i32; 3] {
        turn(&self.one, n)
    }
}

/// A corner normal `n` (Q15) in the frame of the lighting's one directional light, if `one`.
#[inline(always)]
fn turn<const K: usize>(one: &Option<DirectionalOne<'_, K>>, n: [i32; 3]) -> [i32; 3] {
    match one {
        Some(one) => one.turn(n),
        None => n,
    }
}

/// [`PhongDir`]'s [`Shade::interval_tolerance`] for a format of at most `scale` levels a
/// channel: apart, so that it is linked once, not once per pixel format.
#[inline(never)]
fn phong_tolerance<const L: usize, const K: usize>(
    lighting: &Lighting<L, K>,
    one: &Option<DirectionalOne<'_, K>>,
    c: &[[i64; 3]; 3],
    scale: u32,
) -> [u64; 3] {
    let dot = |i: usize, j: usize| (0..3).map(|k| c[i][k] * c[j][k]).sum::<i64>();
    let m = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)]
        .map(|(i, j)| dot(i, j))
        .into_iter()
        .min()
        .unwrap_or(0);
    let amin = (m.max(0) >> 15).min(1 << 15) as u64;
    if amin == 0 {
        return [0; 3];
    }
    // The corners in the lighting's frame: the turn is its own inverse.
    let n = c.map(|v| {
        let v = [0, 1, 2].map(|k| v[k].clamp(-(1 << 16), 1 << 16) as i32);
        let v = turn(one, v);
        V3::new(v[0], v[1], v[2])
    });
    let gain =
        lighting.normal_gain(|a| super::quad_bound::max_cosine(&n, a).saturating_add(1 << 6));
    let scale = u64::from(scale);
    let e = ((amin << (15 + F)) / (7 * gain.max(1) * scale)).min((amin << (5 + F)) / 2);
    [e; 3]
}

impl<P: Pixel, const L: usize, const K: usize, const DIR: bool> Shade<3, P>
    for PhongDir<'_, P, L, K, DIR>
{
    #[inline(always)]
    fn pixel(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        if let Some(one) = &self.one {
            let [r, g, b] = one.levels::<SPEC_ANY>(a, F, P::SCALE);
            return P::from_levels(r, g, b, x, y);
        }
        let n = normalize_near_unit(V3::new(a[0], a[1], a[2]), F);
        let c = if DIR {
            self.lighting.shade_unit_directional(n)
        } else {
            self.lighting.shade_unit(V3::ZERO, n)
        };
        pixel_from_q15(c, x, y)
    }

    /// The normal's components: a colour change of `gain` (Q15 per unit, see
    /// [`Lighting::normal_gain`], at the triangle's peak specular cosine) per unit change of
    /// the unit normal, which changes by at most `|δ|/|a|` for a change `δ` of the interpolated
    /// vector `a` (projection onto the sphere of radius `|a|` is 1-Lipschitz), `|δ| ≤ √3·e`
    /// for an error `e` per component. Over the triangle `|a|² = Σ βi·βj·ni·nj ≥ min ni·nj`
    /// (weights `β` summing to 1, `i = j` included), and `|a| ≥ min(|a|², 1)`. A quarter of a
    /// level of the format at `e ≤ |a|·2^(15+F) / (4√3·gain·scale)` (4√3 < 7). The peak is
    /// taken over the corner normals' spherical triangle plus 2⁻⁹ in cosine, and `e` is held
    /// to `|a|·2^(5+F)/2` so that the stepped normal moves less than 2⁻¹⁰ from the exact one:
    /// it stays within that margin of the triangle.
    fn interval_tolerance(&self, c: &[[i64; 3]; 3]) -> [u64; 3] {
        let scale = P::SCALE[0].max(P::SCALE[1]).max(P::SCALE[2]).max(1);
        phong_tolerance(self.lighting, &self.one, c, scale)
    }

    // Out of line on every target: the lighting per pixel dwarfs a call.
    #[inline(never)]
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<3>) {
        let y = sp.y;
        match &self.one {
            // The specular kind chosen once per span, not per pixel.
            Some(one) if DEPTH && one.is_cross() => {
                raster::depth_span::<P, 3, HEAVY>(row, zrow, sp, |a, x| {
                    let [r, g, b] = one.levels::<SPEC_CROSS>(a, F, P::SCALE);
                    P::from_levels(r, g, b, x, y)
                })
            }
            Some(one) if DEPTH => raster::depth_span::<P, 3, HEAVY>(row, zrow, sp, |a, x| {
                let [r, g, b] = one.levels::<SPEC_ANY>(a, F, P::SCALE);
                P::from_levels(r, g, b, x, y)
            }),
            // Without depth the same pixel: through the general `pixel` the span dispatched
            // per pixel, and S2 without depth took 1.48x the instructions of S2 (M4F).
            Some(one) if one.is_cross() => {
                let (mut a, mut x) = (sp.v, sp.x0);
                for p in row.iter_mut() {
                    let [r, g, b] = one.levels::<SPEC_CROSS>(&a, F, P::SCALE);
                    *p = P::from_levels(r, g, b, x, y);
                    a = core::array::from_fn(|k| a[k].wrapping_add(sp.d[k]));
                    x = x.wrapping_add(1);
                }
            }
            _ => raster::plain_linear_span::<3, P, Self, DEPTH>(self, row, zrow, sp),
        }
    }

    // Its `pack` is the identity, and its linear spans draw the forward walk's pixels (the
    // cross-specular levels are the dispatching ones where the table is `Cross`).
    #[inline(always)]
    fn exact_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<3>) {
        self.linear_span::<DEPTH>(row, zrow, sp);
    }
}

/// Whether the one-light Phong span keeps a single loop ([`raster::depth_span`]'s `HEAVY`),
/// with the pixel inlined (ARMv6-M has a loop of its own). Measured, fill-Phong instructions a
/// pixel: RV32 209.7 -> 193.4 with the earlier pixel; the M4F kept the pixel out of line
/// while it was larger (182.4 against 190.1), and with the turned frame inlines it
/// (121.4 -> 114.5).
const HEAVY: bool = true;

/// Triangles smaller than this many pixels are Phong shaded exactly even with
/// [`PhongEval::Quadratic`]: their fit would cost more than it saves.
const QUADRATIC_MIN_PIXELS: u64 = 12;

/// What [`Renderer::phong_quadratic`] draws: screen corners, their attributes, the normals'
/// sign, the raster settings, the tolerance (Q15, `None`: unchecked).
type QuadArgs<'a, C> = (
    &'a [ScreenVertex<0>; 3],
    &'a [[i32; 6]; 3],
    i32,
    &'a RasterOf<'a, C>,
    Option<u32>,
);

/// Quadratic Phong: the interpolated terms of `Lighting::quadratic_terms`, two per light,
/// shaded with constants folded for the pixel format.
struct PhongQuad<'a, const K: usize, const M: usize>(QuadShade<'a, K, M>);

impl<P: Pixel, const N: usize, const K: usize, const M: usize> Shade<N, P> for PhongQuad<'_, K, M> {
    #[inline(always)]
    fn pixel(&self, a: &[i32; N], x: u16, y: u16) -> P {
        let [r, g, b] = self.0.levels(a, P::SCALE);
        P::from_levels(r, g, b, x, y)
    }
}

/// Phong shading with the eye position interpolated relative to a triangle's first vertex.
pub(super) struct PhongPos<'a, const L: usize, const K: usize> {
    lighting: &'a Lighting<L, K>,
    base: V3,
    /// Position deltas are stored `>> shift` (and carry `F` more fractional bits).
    shift: u32,
}

impl<P: Pixel, const L: usize, const K: usize> Shade<6, P> for PhongPos<'_, L, K> {
    #[inline(always)]
    fn pixel(&self, a: &[i32; 6], x: u16, y: u16) -> P {
        let n = normalize_near_unit(V3::new(a[0], a[1], a[2]), F);
        let d = |v: i32| -> i32 {
            if self.shift >= F {
                v << (self.shift - F)
            } else {
                v >> (F - self.shift)
            }
        };
        let p = V3::new(
            self.base.x.saturating_add(d(a[3])),
            self.base.y.saturating_add(d(a[4])),
            self.base.z.saturating_add(d(a[5])),
        );
        pixel_from_q15(self.lighting.shade_unit(p, n), x, y)
    }

    // Out of line on every target: the lighting per pixel dwarfs a call.
    #[inline(never)]
    fn linear_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<6>) {
        raster::plain_linear_span::<6, P, Self, DEPTH>(self, row, zrow, sp);
    }

    // Its `pack` is the identity: its linear spans draw the forward walk's pixels.
    #[inline(always)]
    fn exact_span<const DEPTH: bool>(&self, row: &mut [P], zrow: &mut [u16], sp: &LinearSpan<6>) {
        self.linear_span::<DEPTH>(row, zrow, sp);
    }
}

/// The corners of a Phong-shaded triangle without positions: each normal (reversed if
/// `sign` is −1) through `corner`.
#[inline(always)]
fn phong_corners(
    s: &[ScreenVertex<0>; 3],
    attrs: &[[i32; 6]; 3],
    sign: i32,
    corner: impl Fn([i32; 3]) -> [i32; 3],
) -> [ScreenVertex<3>; 3] {
    core::array::from_fn::<ScreenVertex<3>, 3, _>(|k| {
        let a = &attrs[k];
        ScreenVertex {
            x: s[k].x,
            y: s[k].y,
            z: s[k].z,
            w: s[k].w,
            attrs: corner([sign * a[3], sign * a[4], sign * a[5]]),
        }
    })
}

/// A corner of a Gouraud-shaded triangle with its colour as levels of `P`: the front colour
/// (`attrs[0..3]`), or the back one (`3..6`) for `off` = 3.
#[inline(always)]
fn gouraud_corner(
    s: &ScreenVertex<0>,
    attrs: &[i32; 6],
    off: usize,
    scale: [u32; 3],
) -> ScreenVertex<3> {
    // Q15 colour × scale = levels in Q15; to LEVEL_FRAC bits.
    let lv =
        |i: usize| ((attrs[off + i] as u32 * scale[i]) >> (15 - LEVEL_FRAC)) as i32 + LEVEL_BIAS;
    ScreenVertex {
        x: s.x,
        y: s.y,
        z: s.z,
        w: s.w,
        attrs: [lv(0), lv(1), lv(2)],
    }
}

/// The corners of a Gouraud-shaded triangle with their colours as levels of `P`: the front
/// colours (`attrs[k][0..3]`), or the back ones (`3..6`) if `flip`.
#[inline(always)]
pub(super) fn gouraud_vertices<P: Pixel>(
    s: &[ScreenVertex<0>; 3],
    attrs: &[[i32; 6]; 3],
    flip: bool,
) -> [ScreenVertex<3>; 3] {
    gouraud_vertices_in(s, attrs, flip, P::SCALE)
}

/// [`gouraud_vertices`] as levels of a format of `scale` levels.
#[inline(always)]
fn gouraud_vertices_in(
    s: &[ScreenVertex<0>; 3],
    attrs: &[[i32; 6]; 3],
    flip: bool,
    scale: [u32; 3],
) -> [ScreenVertex<3>; 3] {
    let off = if flip { 3 } else { 0 };
    // Written out: through `array::from_fn` the corners went through a call and a copy.
    [
        gouraud_corner(&s[0], &attrs[0], off, scale),
        gouraud_corner(&s[1], &attrs[1], off, scale),
        gouraud_corner(&s[2], &attrs[2], off, scale),
    ]
}

/// [`gouraud_vertices`] of three cached vertices, read in place.
#[inline(always)]
pub(super) fn gouraud_cached(
    v: [&CachedVertex; 3],
    flip: bool,
    scale: [u32; 3],
) -> [ScreenVertex<3>; 3] {
    let off = if flip { 3 } else { 0 };
    v.map(|c| gouraud_corner(&c.screen, &c.attrs, off, scale))
}

/// Quadratic Phong's fitted samples and per-pixel constants, for up to 1, 2 or 4 lights.
pub(super) enum QuadFit<'a, const K: usize> {
    One(&'a [[i32; 6]; 2], QuadShade<'a, K, 1>),
    Two(&'a [[i32; 6]; 4], QuadShade<'a, K, 2>),
    Four(&'a [[i32; 6]; 8], QuadShade<'a, K, 4>),
}

/// What of drawing a triangle depends on the pixel format and the target: the rasterizer's
/// entry per shading. [`Renderer::draw_one`] reaches it statically for a configuration fixed
/// at compile time, and through one indirect call per triangle for one that shares its draw
/// path between formats ([`Config::shares_formats`]): the shading set-up above it is then
/// linked once, not once per pixel format.
pub(super) trait Out<C: Config, const L: usize, const K: usize> {
    /// The format's levels per channel ([`Pixel::SCALE`]).
    fn scale(&self) -> [u32; 3];
    /// A flat-shaded triangle.
    fn flat(&mut self, cfg: &RasterOf<'_, C>, v: [&ScreenVertex<0>; 3], sh: &Flat);
    /// A Gouraud-shaded triangle, its corners' colours in the format's levels.
    fn gouraud(&mut self, cfg: &RasterOf<'_, C>, v: [&ScreenVertex<3>; 3]);
    /// A Phong-shaded triangle whose lighting reads the position.
    fn phong_pos(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: [&ScreenVertex<6>; 3],
        sh: &PhongPos<'_, L, K>,
    );
    /// A Phong-shaded triangle of unit normals (turned into `one`'s frame where it is given).
    fn phong_dir(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: [&ScreenVertex<3>; 3],
        lighting: &Lighting<L, K>,
        one: Option<DirectionalOne<'_, K>>,
    );
    /// A quadratic-Phong triangle; `false` if the rasterizer found it ill-conditioned.
    fn quadratic(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: &[ScreenVertex<0>; 3],
        q: QuadFit<'_, K>,
    ) -> bool;
}

/// [`Out`] into a target and a depth buffer.
pub(super) struct Direct<'a, 'd, T> {
    pub(super) target: &'a mut T,
    pub(super) depth: &'a mut DepthBuffer<'d>,
}

impl<C: Config, const L: usize, const K: usize, T: Target> Out<C, L, K> for Direct<'_, '_, T> {
    #[inline(always)]
    fn scale(&self) -> [u32; 3] {
        T::Pixel::SCALE
    }
    #[inline(always)]
    fn flat(&mut self, cfg: &RasterOf<'_, C>, v: [&ScreenVertex<0>; 3], sh: &Flat) {
        raster::triangle(cfg, v, self.target, self.depth, sh);
    }
    #[inline(always)]
    fn gouraud(&mut self, cfg: &RasterOf<'_, C>, v: [&ScreenVertex<3>; 3]) {
        raster::triangle(cfg, v, self.target, self.depth, &Gouraud);
    }
    #[inline(always)]
    fn phong_pos(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: [&ScreenVertex<6>; 3],
        sh: &PhongPos<'_, L, K>,
    ) {
        // Not linked without the feature, nor where only directional lighting is.
        if cfg!(feature = "phong") && !cfg.config.directional_only() {
            raster::triangle(cfg, v, self.target, self.depth, sh);
        }
    }
    #[inline(always)]
    fn phong_dir(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: [&ScreenVertex<3>; 3],
        lighting: &Lighting<L, K>,
        one: Option<DirectionalOne<'_, K>>,
    ) {
        if !cfg!(feature = "phong") {
            return;
        }
        if cfg.config.directional_only() {
            let sh = PhongDir::<T::Pixel, L, K, true>::with(lighting, one);
            raster::triangle(cfg, v, self.target, self.depth, &sh);
        } else {
            let sh = PhongDir::<T::Pixel, L, K, false>::with(lighting, one);
            raster::triangle(cfg, v, self.target, self.depth, &sh);
        }
    }
    #[inline(always)]
    fn quadratic(
        &mut self,
        cfg: &RasterOf<'_, C>,
        v: &[ScreenVertex<0>; 3],
        q: QuadFit<'_, K>,
    ) -> bool {
        if !cfg!(feature = "quadratic") {
            return false;
        }
        let (t, d) = (&mut *self.target, &mut *self.depth);
        let v = [&v[0], &v[1], &v[2]];
        // A lighting of `L` lights has at most `L`: the larger fits of a small `L` are never
        // instantiated (each is a triangle loop per pixel format).
        match q {
            QuadFit::One(s, sh) => raster::triangle_quadratic(cfg, v, s, t, d, &PhongQuad(sh)),
            QuadFit::Two(s, sh) if L >= 2 => {
                raster::triangle_quadratic(cfg, v, s, t, d, &PhongQuad(sh))
            }
            QuadFit::Four(s, sh) if L >= 3 => {
                raster::triangle_quadratic(cfg, v, s, t, d, &PhongQuad(sh))
            }
            _ => false,
        }
    }
}

impl<const L: usize, const K: usize, C: Config> Renderer<'_, L, K, C> {
    /// Shades and rasterizes one screen triangle with corner attributes `attrs` into `out`;
    /// `source` are the attributes of the unclipped triangle, from which a flat colour is
    /// computed. Returns whether quadratic Phong drew it.
    pub(super) fn draw_one<O: Out<C, L, K> + ?Sized>(
        &self,
        s: &[ScreenVertex<0>; 3],
        attrs: &[[i32; 6]; 3],
        source: [&[i32; 6]; 3],
        back: bool,
        out: &mut O,
    ) -> bool {
        let cfg = self.raster_cfg();
        let scale = out.scale();
        let flip = back && self.lighting.two_sided();
        let shading = match self.config.shading() {
            Shading::Flat if self.config.unlit() => {
                let sh = self.flat_shade_in(source, back, scale);
                out.flat(&cfg, [&s[0], &s[1], &s[2]], &sh);
                return false;
            }
            _ if self.config.unlit() => Shading::Gouraud,
            // Without the feature Phong draws flat: its vertices carry what flat shading reads.
            Shading::Phong if !cfg!(feature = "phong") => Shading::Flat,
            m => m,
        };
        let flip = flip && !self.config.unlit();
        match shading {
            Shading::Flat => {
                let sh = self.flat_shade_in(source, back, scale);
                out.flat(&cfg, [&s[0], &s[1], &s[2]], &sh);
            }
            Shading::Gouraud => {
                let v = gouraud_vertices_in(s, attrs, flip, scale);
                out.gouraud(&cfg, [&v[0], &v[1], &v[2]]);
            }
            Shading::Phong => {
                let sign = if flip { -1 } else { 1 };
                let quadratic = cfg!(feature = "quadratic").then(|| self.config.phong());
                if let Some(PhongEval::Quadratic { tolerance }) = quadratic {
                    let tol = if tolerance == u8::MAX {
                        None
                    } else {
                        // Eighths of a level (1/255) in Q15.
                        Some((u32::from(tolerance) * 4096 + 127) / 255)
                    };
                    let q = (s, attrs, sign, &cfg, tol);
                    // A lighting of `L` lights has at most `L`: the larger fits of a small `L`
                    // are never instantiated.
                    let done = match self.lighting.quadratic_lights() {
                        Some(1) => self
                            .phong_quadratic::<2, 1, O>(q, scale, out, |s, sh| QuadFit::One(s, sh)),
                        Some(2) if L >= 2 => {
                            self.phong_quadratic::<4, 2, O>(q, scale, out, |s, sh| {
                                QuadFit::Two(s, sh)
                            })
                        }
                        Some(3 | 4) if L >= 3 => {
                            self.phong_quadratic::<8, 4, O>(q, scale, out, |s, sh| {
                                QuadFit::Four(s, sh)
                            })
                        }
                        _ => false,
                    };
                    if done {
                        return true;
                    }
                }
                // A directional lighting never reads the position.
                if !self.config.directional_only() && self.lighting.needs_position() {
                    let base = V3::new(attrs[0][0], attrs[0][1], attrs[0][2]);
                    // Deltas to the first corner, shifted to fit 22 bits.
                    let mut maxd = 0u32;
                    for a in attrs.iter() {
                        for i in 0..3 {
                            let d = (i64::from(a[i]) - i64::from(attrs[0][i])).unsigned_abs();
                            maxd = maxd.max(d.min(u64::from(u32::MAX)) as u32);
                        }
                    }
                    let shift = (32 - maxd.leading_zeros()).saturating_sub(22);
                    let v = core::array::from_fn::<ScreenVertex<6>, 3, _>(|k| {
                        let a = &attrs[k];
                        let d =
                            |i: usize| ((i64::from(a[i]) - i64::from(attrs[0][i])) >> shift) as i32;
                        ScreenVertex {
                            x: s[k].x,
                            y: s[k].y,
                            z: s[k].z,
                            w: s[k].w,
                            attrs: [sign * a[3], sign * a[4], sign * a[5], d(0), d(1), d(2)],
                        }
                    });
                    let sh = PhongPos {
                        lighting: self.lighting,
                        base,
                        shift,
                    };
                    out.phong_pos(&cfg, [&v[0], &v[1], &v[2]], &sh);
                } else {
                    let one = self.lighting.directional_one(scale);
                    let v = phong_corners(s, attrs, sign, |n| turn(&one, n));
                    out.phong_dir(&cfg, [&v[0], &v[1], &v[2]], self.lighting, one);
                }
            }
        }
        false
    }

    /// The colour of a flat-shaded (or unlit flat) triangle from the attributes of its
    /// unclipped corners, as levels of `P`.
    #[inline(always)]
    pub(super) fn flat_shade<P: Pixel>(&self, source: [&[i32; 6]; 3], back: bool) -> Flat {
        self.flat_shade_in(source, back, P::SCALE)
    }

    /// [`Renderer::flat_shade`] as levels of a format of `scale` levels.
    #[inline(always)]
    pub(super) fn flat_shade_in(
        &self,
        source: [&[i32; 6]; 3],
        back: bool,
        scale: [u32; 3],
    ) -> Flat {
        if self.config.unlit() {
            let c = source[2];
            let l = |i: usize| (c[i] as u32 * scale[i] + (1 << 14)) >> 15;
            return Flat([l(0), l(1), l(2)]);
        }
        let c = self.flat_color(source, back);
        let l = |i: usize| (c[i] * scale[i] + (1 << 14)) >> 15;
        Flat([l(0), l(1), l(2)])
    }

    /// The lit colour (Q15) of a flat-shaded triangle: apart from [`Renderer::flat_shade`] so
    /// that it is linked once, not once per pixel format.
    fn flat_color(&self, source: [&[i32; 6]; 3], back: bool) -> [u32; 3] {
        let flip = back && self.lighting.two_sided();
        // Lighting at the provoking (last) vertex with the chosen normal.
        let a = source[2];
        let eye = V3::new(a[0], a[1], a[2]);
        let mut n = match self.flat_normal() {
            FlatNormal::Provoking => V3::new(a[3], a[4], a[5]),
            FlatNormal::Face => self.face_normal(source),
        };
        if flip {
            n = n.neg();
        }
        self.shade_point(eye, n)
    }

    /// Quadratic Phong for one screen triangle (`N` = 2 × lights, padded with zero terms):
    /// corners, their attributes, the normals' sign, the raster settings and the tolerance
    /// (Q15). `false` if the fit failed its check or the rasterizer found it ill-conditioned:
    /// nothing was drawn.
    fn phong_quadratic<const N: usize, const M: usize, O: Out<C, L, K> + ?Sized>(
        &self,
        q: QuadArgs<'_, C>,
        scale: [u32; 3],
        out: &mut O,
        fit: impl for<'a> FnOnce(&'a [[i32; 6]; N], QuadShade<'a, K, M>) -> QuadFit<'a, K>,
    ) -> bool {
        let Some(samples) = self.quadratic_fit::<N>(q) else {
            return false;
        };
        let (s, cfg) = (q.0, q.3);
        let sh = self.lighting.quadratic_shade::<M>(scale);
        out.quadratic(cfg, s, fit(&samples, sh))
    }

    /// Quadratic Phong's samples of a triangle's terms, if the triangle takes the fit and the
    /// fit passes its check: the part of [`Renderer::phong_quadratic`] that does not depend on
    /// the pixel format, kept out of line so that it is linked once per light count, not once
    /// per format too.
    #[inline(never)]
    fn quadratic_fit<const N: usize>(
        &self,
        (s, attrs, sign, cfg, tol): QuadArgs<'_, C>,
    ) -> Option<[[i32; 6]; N]> {
        // Below a dozen pixels the fit and its check cost more than exact evaluation saves
        // (measured on the M4F: about 3 000 instructions a triangle against about 250 a pixel).
        let xy = |v: &ScreenVertex<0>| (v.x, v.y);
        let area = area2(xy(&s[0]), xy(&s[1]), xy(&s[2])).unsigned_abs();
        if area < (2 * QUADRATIC_MIN_PIXELS) << (2 * cfg.sub_bits()) {
            return None;
        }
        let n = attrs.map(|a| V3::new(sign * a[3], sign * a[4], sign * a[5]));
        // The normal at the screen point with barycentric weights ∝ `c`: the weighted mean of
        // the corners' normals, or with perspective-correct interpolation the mean weighted by
        // c_i/w_i (∝ c_i·w_j·w_k).
        let at = |c: [i64; 3]| -> V3 {
            let wt = match cfg.perspective() {
                None => c,
                Some(_) => {
                    let w = s.map(|v| i64::from(v.w.max(1)));
                    let sh = (64 - w[0].max(w[1]).max(w[2]).leading_zeros()).saturating_sub(15);
                    let w = w.map(|v| v >> sh);
                    [c[0] * w[1] * w[2], c[1] * w[0] * w[2], c[2] * w[0] * w[1]]
                }
            };
            // Bring the weights to 14 bits so that every sum of products fits 32 bits.
            let m = wt.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
            let sh = (64 - m.leading_zeros()).saturating_sub(14);
            let wt = wt.map(|v| (v >> sh) as i32);
            let comp = |f: fn(V3) -> i32| wt[0] * f(n[0]) + wt[1] * f(n[1]) + wt[2] * f(n[2]);
            normalize(V3::new(comp(|v| v.x), comp(|v| v.y), comp(|v| v.z)))
        };
        let normals = [
            n[0],
            n[1],
            n[2],
            at([1, 1, 0]),
            at([0, 1, 1]),
            at([1, 0, 1]),
        ];
        let mut samples = [[0i32; 6]; N];
        for j in 0..N / 2 {
            for (k, nk) in normals.iter().enumerate() {
                let t = self.lighting.quadratic_terms(j, *nk);
                samples[2 * j][k] = t[0];
                samples[2 * j + 1][k] = t[1];
            }
        }
        if let Some(tol) = tol {
            if !super::quad_bound::within(self.lighting, &n, &samples, at, tol) {
                return None;
            }
        }
        Some(samples)
    }

    /// The unit face normal from the corners' eye positions, oriented to the front side.
    ///
    /// The edge vectors from corner 0 are brought to 30 bits so that the cross product fits
    /// i64, and the cross product to 31 so that it fits i32, each by the shift its largest
    /// component needs: the bit length of the magnitudes ORed, which is the largest's (no
    /// maximum's comparisons), and the shifted edges as `i32`, one word a factor (in 64 bits
    /// their pairs were spilled around each product: 972 bytes on the M0, now 880).
    fn face_normal(&self, attrs: [&[i32; 6]; 3]) -> V3 {
        let e = |k: usize, i: usize| i64::from(attrs[k][i]) - i64::from(attrs[0][i]);
        let d = [e(1, 0), e(1, 1), e(1, 2), e(2, 0), e(2, 1), e(2, 2)];
        let o = d.iter().fold(0, |o, v| o | v.unsigned_abs());
        // Below 2^30 once shifted.
        let s = excess_bits(o, 30);
        let d = d.map(|v| (v >> s) as i32);
        let m = |a: i32, b: i32| i64::from(a) * i64::from(b);
        let c = [
            m(d[1], d[5]) - m(d[2], d[4]),
            m(d[2], d[3]) - m(d[0], d[5]),
            m(d[0], d[4]) - m(d[1], d[3]),
        ];
        let o = c.iter().fold(0, |o, v| o | v.unsigned_abs());
        let s = excess_bits(o, 31);
        let n = normalize(V3::new(
            (c[0] >> s) as i32,
            (c[1] >> s) as i32,
            (c[2] >> s) as i32,
        ));
        if self.front_face == FrontFace::Ccw {
            n
        } else {
            n.neg()
        }
    }
}

/// The bits of `v` beyond `bits`, if any: the right shift that brings it below `2^bits`.
fn excess_bits(v: u64, bits: u32) -> u32 {
    (64 - v.leading_zeros()).saturating_sub(bits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{Light, LightModel, Material, Specular};
    use crate::math::test_rng::Rng;
    use crate::math::{Rgb, Vec3};
    use embedded_graphics_core::pixelcolor::Rgb888;

    fn unit(rng: &mut Rng) -> [f64; 3] {
        loop {
            let v = [0; 3].map(|_| rng.range(-1000, 1001) as f64 / 1000.0);
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.2 && l <= 1.0 {
                return v.map(|c| c / l);
            }
        }
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn norm(a: [f64; 3]) -> [f64; 3] {
        let l = dot(a, a).sqrt();
        a.map(|c| c / l)
    }

    /// The face normal as it was computed before its compact form (the maximum magnitude's
    /// leading zeros rather than the ORed magnitudes' bit length, the shifted edges in 64
    /// bits), over eye positions out to i32's ends and both windings: the same normals.
    #[test]
    fn face_normal_equals_its_plain_form() {
        let plain = |attrs: [[i32; 6]; 3]| {
            let e = |k: usize, i: usize| i64::from(attrs[k][i]);
            let d1 = [e(1, 0) - e(0, 0), e(1, 1) - e(0, 1), e(1, 2) - e(0, 2)];
            let d2 = [e(2, 0) - e(0, 0), e(2, 1) - e(0, 1), e(2, 2) - e(0, 2)];
            let m = d1
                .iter()
                .chain(d2.iter())
                .map(|v| v.unsigned_abs())
                .max()
                .unwrap();
            let s = (64 - m.leading_zeros() as i32 - 30).max(0);
            let (d1, d2) = (d1.map(|v| v >> s), d2.map(|v| v >> s));
            let c = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let m = c.iter().map(|v| v.unsigned_abs()).max().unwrap();
            let s = (64 - m.leading_zeros() as i32 - 31).max(0);
            normalize(V3::new(
                (c[0] >> s) as i32,
                (c[1] >> s) as i32,
                (c[2] >> s) as i32,
            ))
        };
        let lights = [Light::directional(
            Vec3::from_f32(0.0, 0.0, 1.0).expect("v"),
        )];
        let lighting: Lighting<1, 128> =
            Lighting::new(&LightModel::opengl(), &lights, &Material::DEFAULT).expect("l");
        let mut r = Renderer::new(&lighting, 16, 16).expect("renderer");
        let mut rng = Rng(0x9b05_688c_2b3e_6c1f);
        for i in 0..200_000u32 {
            let reach = [1i64 << 4, 1 << 12, 1 << 18, 1 << 24, 1 << 31][i as usize % 5];
            let base = rng.range(-(1 << 31), 1 << 31);
            let attrs = [0; 3].map(|_| {
                let mut a = [0i32; 6];
                for v in &mut a[..3] {
                    *v = (base + rng.range(-reach, reach)).clamp(-(1 << 31), (1 << 31) - 1) as i32;
                }
                a
            });
            r.front_face = if i % 2 == 0 {
                FrontFace::Ccw
            } else {
                FrontFace::Cw
            };
            let want = plain(attrs);
            let want = if i % 2 == 0 { want } else { want.neg() };
            assert_eq!(
                r.face_normal([&attrs[0], &attrs[1], &attrs[2]]),
                want,
                "{attrs:?}"
            );
        }
    }

    /// The Phong interval tolerance means what it says: moving the interpolated normal by it
    /// in every component moves the colour by at most a quarter of a level, in an f64 model of
    /// the lighting written from `docs/lighting-model.md` (one or two white directional lights,
    /// infinite viewer, either specular form, shininess up to 128), at random points of
    /// random triangles of nearby corner normals, away from the `N·L` gate. And not vacuously:
    /// the largest change found is 0.246 level (a normal near the specular peak, where the
    /// slope the tolerance assumes is reached).
    #[test]
    fn phong_tolerance_bounds_the_colour_change() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut worst = 0f64;
        for i in 0..400 {
            let nl = 1 + i % 2;
            let all = [unit(&mut rng), unit(&mut rng)];
            let dirs = &all[..nl];
            let lights = all.map(|d| {
                Light::directional(
                    Vec3::from_f32(d[0] as f32, d[1] as f32, d[2] as f32).expect("v"),
                )
            });
            let lights = &lights[..nl];
            let shininess = [1u8, 8, 32, 64, 128][i % 5];
            let reflection = i % 3 == 0;
            let mut model = LightModel::opengl();
            if reflection {
                model.specular = Specular::Reflection;
            }
            let material = Material {
                specular: Rgb::WHITE,
                shininess,
                ..Material::DEFAULT
            };
            let lighting: Lighting<2, 128> =
                Lighting::new(&model, lights, &material).expect("lighting");
            let sh = PhongDir::<Rgb888, 2, 128, true>::new(&lighting);
            // Corner normals near a centre (closer for the higher exponents' tests).
            let centre = unit(&mut rng);
            let spread = [0.05, 0.2, 0.5][i % 3];
            let n: [[f64; 3]; 3] = [0; 3].map(|_| {
                let d = unit(&mut rng);
                norm([0, 1, 2].map(|k| centre[k] + spread * d[k]))
            });
            let q15 = n.map(|v| v.map(|c| (c * 32768.0).round() as i32));
            let corners = q15.map(|v| sh.corner(v).map(i64::from));
            let [e, _, _] = Shade::<3, Rgb888>::interval_tolerance(&sh, &corners);
            let e = e as f64 / f64::from(1u32 << (15 + F));
            let nf = q15.map(|v| v.map(|c| f64::from(c) / 32768.0));
            let v = [0.0, 0.0, 1.0];
            // The lighting's own constants: global ambient 0.2 times ambient 0.2, diffuse 0.8,
            // white specular.
            let colour = |m: [f64; 3]| -> Option<f64> {
                let m = norm(m);
                let mut c = 0.04;
                for l in dirs {
                    let ndl = dot(m, *l);
                    if ndl.abs() < 1e-3 {
                        return None;
                    }
                    if ndl <= 0.0 {
                        continue;
                    }
                    let s = if reflection {
                        let r = [0, 1, 2].map(|k| 2.0 * ndl * m[k] - l[k]);
                        dot(r, v)
                    } else {
                        dot(m, norm([l[0] + v[0], l[1] + v[1], l[2] + v[2]]))
                    };
                    c += 0.8 * ndl + s.max(0.0).powi(i32::from(shininess));
                }
                Some(c.min(1.0) * 255.0)
            };
            for _ in 0..200 {
                let b = [0; 3].map(|_| rng.range(0, 1001) as f64);
                let s = b[0] + b[1] + b[2] + 1e-9;
                let a = [0, 1, 2].map(|k| (0..3).map(|j| b[j] * nf[j][k]).sum::<f64>() / s);
                let sign = [0; 3].map(|_| if rng.range(0, 2) == 0 { -e } else { e });
                let a2 = [0, 1, 2].map(|k| a[k] + sign[k]);
                if let (Some(c1), Some(c2)) = (colour(a), colour(a2)) {
                    let d = (c1 - c2).abs();
                    assert!(d <= 0.25 + 1e-9, "{dirs:?} n {shininess} {n:?}: {d}");
                    worst = worst.max(d);
                }
            }
        }
        assert!(worst > 0.1, "largest change {worst}");
    }
}
