//! The pipeline: vertex stage → clipping and culling → setup → spans, for meshes and for single
//! triangles.
//!
//! [`Renderer`] holds the state (matrices, viewport, shading mode, culling, depth test) and
//! borrows a prepared [`Lighting`]. Meshes go through a caller-provided vertex cache: each
//! vertex is transformed and lit once ([`Renderer::process`]), then the triangles are drawn
//! from the cache ([`Renderer::draw_processed`]) as often as there are bands.

use crate::clip::{clip_polygon, ClipVertex, ScreenVertex, Viewport, CLIP_PLANES, MAX_POLY};
use crate::geometry::Mesh;
use crate::light::{Lighting, QuadShade};
use crate::math::{normalize, normalize_near_unit, row_point, Vec3, V3};
use crate::raster::{self, Flat, Gouraud, Raster, Shade, F, LEVEL_BIAS, LEVEL_FRAC};
use crate::target::{pixel_from_q15, DepthBuffer, Pixel, Target};
use crate::transform::{Mat4, NormalMatrix, VertexPlan};

/// How triangles are shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// One lighting evaluation per triangle.
    Flat,
    /// Lighting per vertex, colours interpolated.
    Gouraud,
    /// Normals interpolated, lighting per pixel.
    Phong,
}

/// Which faces are discarded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// None.
    None,
    /// Back faces.
    Back,
    /// Front faces.
    Front,
}

/// The winding of front faces in window coordinates (y up, as in OpenGL).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrontFace {
    /// Counter-clockwise (OpenGL's default).
    Ccw,
    /// Clockwise.
    Cw,
}

/// How attributes are interpolated across a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Screen-space linear (the classical scanline method): additions only.
    Linear,
    /// Perspective-correct (OpenGL's behaviour), exact every `2^log2_step` pixels (0..=8) and
    /// linear between; each exact point costs two divisions.
    Perspective {
        /// Log2 of the correction interval in pixels.
        log2_step: u8,
    },
}

/// How Phong shading evaluates the lighting across a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhongEval {
    /// The full lighting at every pixel from the interpolated, renormalized normal.
    Exact,
    /// Second-order forward differences (Bishop–Weimer style): per light, `N·L` and the
    /// specular argument (of the renormalized normal) are fitted per triangle by the quadratic
    /// through their exact values at the corners and at the edge midpoints, and stepped by two
    /// additions each per pixel; the power is a table read.
    ///
    /// Each triangle's fit is checked against the exact lighting at four more points (the
    /// centroid, where a cubic's interior error peaks, and a quarter of the way along each
    /// edge): if the colours differ there by more than `tolerance` eighths of an 8-bit level,
    /// the triangle is evaluated exactly instead. `u8::MAX` skips the check.
    ///
    /// For directional lights without spot cones and an infinite viewer (the terms then depend
    /// on the normal alone), up to 4 lights; other lightings, triangles under 12 pixels (where
    /// the fit costs more than it saves) and slivers thinner than a quarter pixel are evaluated
    /// exactly.
    Quadratic {
        /// Largest colour difference at the check points, in eighths of a level.
        tolerance: u8,
    },
}

impl PhongEval {
    /// Quadratic Phong that falls back to exact evaluation where its fit is off by more than
    /// half a level at a check point.
    pub const QUADRATIC: PhongEval = PhongEval::Quadratic { tolerance: 4 };
}

/// Numeric presets: each is a configuration on the time-against-error fronts measured by
/// `docs/tradeoff.md` (errors against the f64 reference, cost in emulated instructions).
///
/// The power-table size is the `K` of [`Lighting`]: 128 in all three (the tables' cost is
/// memory and preparation time, not frame time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Quadratic Phong checked at half a level ([`PhongEval::QUADRATIC`]), screen-linear,
    /// 4 subpixel bits: the cheap end of the Phong fronts. On the benchmark sphere it takes
    /// 45 % fewer instructions than exact Phong on the Cortex-M4F (31 % on the M0) for a mean
    /// error of 0.026 level instead of 0.004, max 1; on the coarser demo meshes max 1–2.
    Fast,
    /// [`Renderer::new`]'s settings: exact Phong, screen-linear, 4 subpixel bits: within one
    /// level of the screen-linear reference in every mode (mean ≤ 0.016).
    Balanced,
    /// Perspective-correct interpolation exact every 4 pixels and exact Phong: within one level
    /// of OpenGL's perspective-correct result on the benchmark sphere (mean 0.005; screen-linear
    /// is off by 0.12 on average and up to 30 levels on a floor at a grazing angle), for several
    /// times the frame cost (two divisions every 4 pixels: see `docs/tradeoff.md`).
    PerspectiveCorrect,
}

/// The normal of a flat-shaded triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlatNormal {
    /// The geometric normal of the triangle (facets show).
    Face,
    /// The provoking (last) vertex's normal, as OpenGL does.
    Provoking,
}

/// Why drawing could not start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// The image size and subpixel bits do not fit the rasterizer's 16-bit screen
    /// coordinates: a size is 0, or `max(width, height) · 2^subpixel_bits` exceeds 2¹⁵, or the
    /// subpixel bits are outside 1..=8. Sizes up to 2048 take 4 bits, up to 4096 3, up to 8192
    /// 2 and up to 16384 1 ([`Renderer::new`] picks the most that fit); larger images must be
    /// drawn as tiles of at most 16384 pixels a side (a projection per tile).
    Viewport,
    /// The vertex cache is shorter than the mesh's vertex count.
    CacheTooSmall {
        /// Entries needed.
        needed: usize,
        /// Entries given.
        given: usize,
    },
}

/// What a draw call did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Triangles submitted.
    pub triangles: u32,
    /// Rejected wholly outside the view volume or beside the screen.
    pub rejected: u32,
    /// Discarded by face culling (or degenerate on screen).
    pub culled: u32,
    /// Needed clipping.
    pub clipped: u32,
    /// Sent to the rasterizer (after clipping, counting each piece).
    pub rasterized: u32,
    /// Of those, Phong shaded by quadratic Phong ([`PhongEval::Quadratic`]); the other Phong
    /// shaded ones were evaluated exactly.
    pub quadratic: u32,
}

/// One vertex after the vertex stage, as kept in the caller's cache.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CachedVertex {
    pub(crate) screen: ScreenVertex<0>,
    pub(crate) code: u8,
    /// Gouraud: front and back colours (Q15). Flat and Phong: eye position (16.16) and unit
    /// normal (Q15). Unlit: the colour, twice.
    pub(crate) attrs: [i32; 6],
}

/// A triangle after clipping and projection, as the rasterizer sees it (for tests and tools).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CapturedTriangle {
    /// The mesh triangle it comes from.
    pub source: usize,
    /// Screen corners.
    pub corners: [CapturedCorner; 3],
    /// Whether the triangle is back-facing.
    pub back_facing: bool,
}

/// A corner of a [`CapturedTriangle`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CapturedCorner {
    /// Subpixel x.
    pub x: i32,
    /// Subpixel y (down).
    pub y: i32,
    /// Window depth · 65535, 6 fractional bits.
    pub z: i32,
    /// Clip-space w, 16.16.
    pub w: i32,
    /// Barycentric weights (Q16, summing to about 65536) of the source triangle's three
    /// vertices: not `[65536, 0, 0]`-like only where clipping cut the triangle.
    pub weights: [i32; 3],
}

/// The pipeline state.
pub struct Renderer<'l, const L: usize = 8, const K: usize = 128> {
    lighting: &'l Lighting<L, K>,
    modelview: Mat4,
    normals: NormalMatrix,
    /// The projection matrix.
    pub projection: Mat4,
    viewport: Viewport,
    /// The shading mode.
    pub shading: Shading,
    /// Face culling.
    pub cull: Cull,
    /// Front-face winding.
    pub front_face: FrontFace,
    /// Depth test (less) and depth writes.
    pub depth_test: bool,
    /// The normal used by flat shading.
    pub flat_normal: FlatNormal,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// How Phong shading evaluates the lighting.
    pub phong: PhongEval,
    /// Lighting off: vertices carry their own colours (immediate mode's `color`).
    pub(crate) unlit: bool,
}

/// Clip coordinates (16.16 in `i64`) of an eye-space point: exact for any matrix and any
/// point, below 2⁴⁸ in magnitude, which is the clipping stage's domain.
fn clip_of(proj: &Mat4, eye: V3) -> [i64; 4] {
    proj.m.map(|r| row_point(&r, eye))
}

/// Twice the signed area of three screen points (y down).
fn area2(a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> i64 {
    let (ax, ay) = (i64::from(a.0), i64::from(a.1));
    (i64::from(b.0) - ax) * (i64::from(c.1) - ay) - (i64::from(c.0) - ax) * (i64::from(b.1) - ay)
}

/// Phong shading of a unit normal (no position needed).
struct PhongDir<'a, const L: usize, const K: usize>(&'a Lighting<L, K>);

impl<P: Pixel, const L: usize, const K: usize> Shade<3, P> for PhongDir<'_, L, K> {
    #[inline(always)]
    fn pixel(&self, a: &[i32; 3], x: u16, y: u16) -> P {
        let n = normalize_near_unit(V3::new(a[0], a[1], a[2]), F);
        pixel_from_q15(self.0.shade_unit(V3::ZERO, n), x, y)
    }
}

/// Triangles smaller than this many pixels are Phong shaded exactly even with
/// [`PhongEval::Quadratic`]: their fit would cost more than it saves.
const QUADRATIC_MIN_PIXELS: u64 = 12;

/// What [`Renderer::phong_quadratic`] draws: screen corners, their attributes, the normals'
/// sign, the raster settings, the tolerance (Q15, `None`: unchecked).
type QuadArgs<'a> = (
    &'a [ScreenVertex<0>; 3],
    &'a [[i32; 6]; 3],
    i32,
    &'a Raster,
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
struct PhongPos<'a, const L: usize, const K: usize> {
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
}

impl<'l, const L: usize, const K: usize> Renderer<'l, L, K> {
    /// A renderer for a `width × height` image with the most subpixel bits (up to 4) that the
    /// size allows (4 up to 2048 pixels a side, 3 up to 4096, 2 up to 8192, 1 up to 16384),
    /// identity matrices, Gouraud shading, back-face culling, depth test on, face normals for
    /// flat shading. `Err` for a zero size or a side beyond 16384 (see
    /// [`RenderError::Viewport`]).
    pub fn new(lighting: &'l Lighting<L, K>, width: u16, height: u16) -> Result<Self, RenderError> {
        let mut r = Renderer {
            lighting,
            modelview: Mat4::IDENTITY,
            normals: Mat4::IDENTITY.normal_matrix(),
            projection: Mat4::IDENTITY,
            viewport: Viewport::new(1, 1, 4),
            shading: Shading::Gouraud,
            cull: Cull::Back,
            front_face: FrontFace::Ccw,
            depth_test: true,
            flat_normal: FlatNormal::Face,
            interpolation: Interpolation::Linear,
            phong: PhongEval::Exact,
            unlit: false,
        };
        // The most bits, from 4 down, for which the larger side fits; where none does (a side
        // beyond 16384) or the size is 0, set_viewport refuses it.
        let side = u32::from(width.max(height));
        let bits = (1..=4).rev().find(|b| side << b <= 1 << 15).unwrap_or(4);
        r.set_viewport(width, height, bits)?;
        Ok(r)
    }

    /// Applies a [`Preset`]: interpolation, Phong evaluation and 4 subpixel bits (for the
    /// current image size, which must allow them).
    pub fn apply_preset(&mut self, preset: Preset) -> Result<(), RenderError> {
        let (w, h) = (self.viewport.width, self.viewport.height);
        self.set_viewport(w, h, 4)?;
        (self.interpolation, self.phong) = match preset {
            Preset::Fast => (Interpolation::Linear, PhongEval::QUADRATIC),
            Preset::Balanced => (Interpolation::Linear, PhongEval::Exact),
            Preset::PerspectiveCorrect => (
                Interpolation::Perspective { log2_step: 2 },
                PhongEval::Exact,
            ),
        };
        Ok(())
    }

    /// Sets the image size and the subpixel precision (1..=8 bits; `size · 2^bits ≤ 2¹⁵`).
    pub fn set_viewport(
        &mut self,
        width: u16,
        height: u16,
        subpixel_bits: u32,
    ) -> Result<(), RenderError> {
        let ok = (1..=8).contains(&subpixel_bits)
            && width > 0
            && height > 0
            && (u32::from(width.max(height)) << subpixel_bits) <= 1 << 15;
        if !ok {
            return Err(RenderError::Viewport);
        }
        self.viewport = Viewport::new(width, height, subpixel_bits);
        Ok(())
    }

    /// Sets the model-view matrix (and derives the normal matrix from it).
    pub fn set_modelview(&mut self, m: Mat4) {
        self.modelview = m;
        self.normals = m.normal_matrix();
    }

    /// The model-view matrix.
    pub fn modelview(&self) -> &Mat4 {
        &self.modelview
    }

    /// The lighting in use.
    pub fn lighting(&self) -> &'l Lighting<L, K> {
        self.lighting
    }

    fn raster_cfg(&self) -> Raster {
        Raster {
            sub_bits: self.viewport.sub_bits,
            depth_test: self.depth_test,
            perspective: match self.interpolation {
                Interpolation::Linear => None,
                Interpolation::Perspective { log2_step } => Some(u32::from(log2_step.min(8))),
            },
        }
    }

    /// Eye position (16.16) and clip coordinates of a model-space point.
    fn eye_clip(&self, p: Vec3) -> (V3, [i64; 4]) {
        let eye = self.modelview.eye_point(p.bits());
        (eye, clip_of(&self.projection, eye))
    }

    /// The vertex stage for one vertex with a given colour (used when lighting is off).
    pub(crate) fn vertex_colored(&self, p: Vec3, n: Vec3, color: crate::math::Rgb) -> CachedVertex {
        let plan = VertexPlan::GENERAL;
        if !self.unlit {
            return self.vertex(p, n, plan);
        }
        let mut v = self.vertex(p, Vec3::ZERO, plan);
        let c = color.q15().map(|c| c as i32);
        v.attrs = [c[0], c[1], c[2], c[0], c[1], c[2]];
        v
    }

    /// The vertex stage for one vertex.
    #[inline(always)]
    fn vertex(&self, p: Vec3, n: Vec3, plan: VertexPlan) -> CachedVertex {
        let p = p.bits();
        let eye = if plan.translation {
            // e = p·2^16 + t·2^16 exactly: round16 of it is p + t, saturated.
            let t = &self.modelview.m;
            V3::new(
                p.x.saturating_add(t[0][3]),
                p.y.saturating_add(t[1][3]),
                p.z.saturating_add(t[2][3]),
            )
        } else {
            self.modelview.eye_point(p)
        };
        let clip = if plan.perspective {
            self.projection.perspective_clip(eye)
        } else {
            clip_of(&self.projection, eye)
        };
        let (code, screen) = self.viewport.code_and_screen(&clip);
        let n = self.normals.apply(n.bits());
        let attrs = match self.shading {
            _ if self.unlit => [0; 6],
            Shading::Gouraud => {
                let f = self.lighting.shade_unit_inline(eye, n);
                let b = if self.lighting.two_sided() {
                    self.lighting.shade_unit(eye, n.neg())
                } else {
                    f
                };
                [f[0], f[1], f[2], b[0], b[1], b[2]].map(|c| c as i32)
            }
            _ => [eye.x, eye.y, eye.z, n.x, n.y, n.z],
        };
        CachedVertex {
            screen,
            code,
            attrs,
        }
    }

    /// Runs the vertex stage over `mesh` into `cache` (transform, normals, per-vertex lighting
    /// for Gouraud shading).
    pub fn process(&self, mesh: &Mesh, cache: &mut [CachedVertex]) -> Result<(), RenderError> {
        let n = mesh.positions().len();
        let Some(cache) = cache.get_mut(..n) else {
            return Err(RenderError::CacheTooSmall {
                needed: n,
                given: cache.len(),
            });
        };
        let plan = VertexPlan::new(&self.modelview, &self.projection);
        for ((c, &p), &nr) in cache.iter_mut().zip(mesh.positions()).zip(mesh.normals()) {
            *c = self.vertex(p, nr, plan);
        }
        Ok(())
    }

    /// Transforms, lights and draws `mesh` (see [`Renderer::process`] and
    /// [`Renderer::draw_processed`]).
    pub fn draw_mesh<T: Target>(
        &self,
        mesh: &Mesh,
        cache: &mut [CachedVertex],
        target: &mut T,
        depth: &mut DepthBuffer,
    ) -> Result<DrawStats, RenderError> {
        self.process(mesh, cache)?;
        self.draw_processed(mesh, cache, target, depth)
    }

    /// Draws `mesh` from a cache filled by [`Renderer::process`] with the same state.
    pub fn draw_processed<T: Target>(
        &self,
        mesh: &Mesh,
        cache: &[CachedVertex],
        target: &mut T,
        depth: &mut DepthBuffer,
    ) -> Result<DrawStats, RenderError> {
        let n = mesh.positions().len();
        let Some(cache) = cache.get(..n) else {
            return Err(RenderError::CacheTooSmall {
                needed: n,
                given: cache.len(),
            });
        };
        let mut stats = DrawStats::default();
        for tri in mesh.triangles() {
            let idx = tri.map(usize::from);
            let (Some(a), Some(b), Some(c)) =
                (cache.get(idx[0]), cache.get(idx[1]), cache.get(idx[2]))
            else {
                continue;
            };
            let p = mesh.positions();
            let pos = [&p[idx[0]], &p[idx[1]], &p[idx[2]]];
            self.draw_cached(
                [a, b, c],
                pos,
                [&a.attrs, &b.attrs, &c.attrs],
                target,
                depth,
                &mut stats,
            );
        }
        Ok(stats)
    }

    /// Draws one triangle whose vertices went through the vertex stage. `pos` are the
    /// model-space positions (needed only if it must be clipped); `source` the attributes a flat
    /// colour is computed from (its last entry is the provoking vertex).
    pub(crate) fn draw_cached<T: Target>(
        &self,
        v: [&CachedVertex; 3],
        pos: [&Vec3; 3],
        source: [&[i32; 6]; 3],
        target: &mut T,
        depth: &mut DepthBuffer,
        stats: &mut DrawStats,
    ) {
        stats.triangles += 1;
        let [a, b, c] = v;
        if a.code & b.code & c.code != 0 {
            stats.rejected += 1;
            return;
        }
        if (a.code | b.code | c.code) & CLIP_PLANES == 0 {
            // Culling first: about half of a closed mesh goes no further, so nothing is copied
            // for it.
            let xy = |c: &CachedVertex| (c.screen.x, c.screen.y);
            let ar = area2(xy(a), xy(b), xy(c));
            let Some(back) = self.facing(ar) else {
                stats.culled += 1;
                return;
            };
            stats.rasterized += 1;
            let s = [a.screen, b.screen, c.screen];
            let attrs = [a.attrs, b.attrs, c.attrs];
            stats.quadratic += u32::from(self.draw_one(&s, &attrs, source, back, target, depth));
        } else {
            stats.clipped += 1;
            let clips = pos.map(|p| self.eye_clip(*p).1);
            let (drawn, culled, quadratic) = self.draw_clipped(
                clips,
                v.map(|c| c.attrs),
                source,
                a.code | b.code | c.code,
                target,
                depth,
                |_| {},
            );
            stats.rasterized += drawn;
            stats.culled += culled;
            stats.quadratic += quadratic;
        }
    }

    /// Back-facing flag for a screen area, or `None` if culled or degenerate.
    fn facing(&self, area: i64) -> Option<bool> {
        if area == 0 {
            return None;
        }
        // y-down screen: A < 0 is counter-clockwise with y up.
        let ccw = area < 0;
        let front = ccw == (self.front_face == FrontFace::Ccw);
        match self.cull {
            Cull::Back if !front => None,
            Cull::Front if front => None,
            _ => Some(!front),
        }
    }

    /// Clips a triangle (clip coordinates and cached attributes) and draws the pieces. The
    /// attributes are extended with barycentric weights (Q16) so that `capture` can report them.
    #[allow(clippy::too_many_arguments)]
    fn draw_clipped<T: Target>(
        &self,
        clips: [[i64; 4]; 3],
        attrs: [[i32; 6]; 3],
        source: [&[i32; 6]; 3],
        codes: u8,
        target: &mut T,
        depth: &mut DepthBuffer,
        mut capture: impl FnMut(&[ScreenVertex<9>; 3]),
    ) -> (u32, u32, u32) {
        let mut tri = [ClipVertex {
            clip: [0; 4],
            attrs: [0i32; 9],
        }; 3];
        for k in 0..3 {
            tri[k].clip = clips[k];
            tri[k].attrs[..6].copy_from_slice(&attrs[k]);
            tri[k].attrs[6 + k] = 1 << 16;
        }
        let mut poly = heapless::Vec::<ClipVertex<9>, MAX_POLY>::new();
        clip_polygon(&self.viewport, tri, codes & CLIP_PLANES, &mut poly);
        let mut s = heapless::Vec::<ScreenVertex<9>, MAX_POLY>::new();
        for v in &poly {
            match self.viewport.project(v) {
                Some(p) => {
                    let _ = s.push(p);
                }
                None => return (0, 0, 0),
            }
        }
        if s.len() < 3 {
            return (0, 0, 0);
        }
        // Facing from the clipped polygon on screen (as OpenGL does): its signed area.
        let mut area = 0i64;
        for i in 1..s.len() - 1 {
            area += area2((s[0].x, s[0].y), (s[i].x, s[i].y), (s[i + 1].x, s[i + 1].y));
        }
        let Some(back) = self.facing(area) else {
            return (0, 1, 0);
        };
        let (mut drawn, mut quadratic) = (0, 0);
        for i in 1..s.len() - 1 {
            let t = [s[0], s[i], s[i + 1]];
            capture(&t);
            let sv = t.map(|v| ScreenVertex::<0> {
                x: v.x,
                y: v.y,
                z: v.z,
                w: v.w,
                attrs: [],
            });
            let at = t.map(|v| {
                let mut a = [0i32; 6];
                a.copy_from_slice(&v.attrs[..6]);
                a
            });
            quadratic += u32::from(self.draw_one(&sv, &at, source, back, target, depth));
            drawn += 1;
        }
        (drawn, 0, quadratic)
    }

    /// Shades and rasterizes one screen triangle with corner attributes `attrs`; `source` are
    /// the attributes of the unclipped triangle, from which a flat colour is computed. Returns
    /// whether quadratic Phong drew it.
    fn draw_one<T: Target>(
        &self,
        s: &[ScreenVertex<0>; 3],
        attrs: &[[i32; 6]; 3],
        source: [&[i32; 6]; 3],
        back: bool,
        target: &mut T,
        depth: &mut DepthBuffer,
    ) -> bool {
        let cfg = self.raster_cfg();
        let flip = back && self.lighting.two_sided();
        let shading = match self.shading {
            Shading::Flat if self.unlit => {
                let c = source[2];
                let l = |i: usize| (c[i] as u32 * T::Pixel::SCALE[i] + (1 << 14)) >> 15;
                let sh = Flat([l(0), l(1), l(2)]);
                raster::triangle(&cfg, [&s[0], &s[1], &s[2]], target, depth, &sh);
                return false;
            }
            _ if self.unlit => Shading::Gouraud,
            m => m,
        };
        let flip = flip && !self.unlit;
        match shading {
            Shading::Flat => {
                // Lighting at the provoking (last) vertex with the chosen normal.
                let a = source[2];
                let eye = V3::new(a[0], a[1], a[2]);
                let mut n = match self.flat_normal {
                    FlatNormal::Provoking => V3::new(a[3], a[4], a[5]),
                    FlatNormal::Face => self.face_normal(source),
                };
                if flip {
                    n = n.neg();
                }
                let c = self.lighting.shade_unit(eye, n);
                let l = |i: usize| (c[i] * T::Pixel::SCALE[i] + (1 << 14)) >> 15;
                let sh = Flat([l(0), l(1), l(2)]);
                raster::triangle(&cfg, [&s[0], &s[1], &s[2]], target, depth, &sh);
            }
            Shading::Gouraud => {
                let off = if flip { 3 } else { 0 };
                let v = core::array::from_fn::<ScreenVertex<3>, 3, _>(|k| {
                    let lv = |i: usize| {
                        // Q15 colour × scale = levels in Q15; to LEVEL_FRAC bits.
                        ((attrs[k][off + i] as u32 * T::Pixel::SCALE[i]) >> (15 - LEVEL_FRAC))
                            as i32
                            + LEVEL_BIAS
                    };
                    ScreenVertex {
                        x: s[k].x,
                        y: s[k].y,
                        z: s[k].z,
                        w: s[k].w,
                        attrs: [lv(0), lv(1), lv(2)],
                    }
                });
                raster::triangle(&cfg, [&v[0], &v[1], &v[2]], target, depth, &Gouraud);
            }
            Shading::Phong => {
                let sign = if flip { -1 } else { 1 };
                if let PhongEval::Quadratic { tolerance } = self.phong {
                    let tol = if tolerance == u8::MAX {
                        None
                    } else {
                        // Eighths of a level (1/255) in Q15.
                        Some((u32::from(tolerance) * 4096 + 127) / 255)
                    };
                    let q = (s, attrs, sign, &cfg, tol);
                    let done = match self.lighting.quadratic_lights() {
                        Some(1) => self.phong_quadratic::<2, 1, T>(q, target, depth),
                        Some(2) => self.phong_quadratic::<4, 2, T>(q, target, depth),
                        Some(3 | 4) => self.phong_quadratic::<8, 4, T>(q, target, depth),
                        _ => false,
                    };
                    if done {
                        return true;
                    }
                }
                if self.lighting.needs_position() {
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
                    raster::triangle(&cfg, [&v[0], &v[1], &v[2]], target, depth, &sh);
                } else {
                    let v = core::array::from_fn::<ScreenVertex<3>, 3, _>(|k| {
                        let a = &attrs[k];
                        ScreenVertex {
                            x: s[k].x,
                            y: s[k].y,
                            z: s[k].z,
                            w: s[k].w,
                            attrs: [sign * a[3], sign * a[4], sign * a[5]],
                        }
                    });
                    raster::triangle(
                        &cfg,
                        [&v[0], &v[1], &v[2]],
                        target,
                        depth,
                        &PhongDir(self.lighting),
                    );
                }
            }
        }
        false
    }

    /// Quadratic Phong for one screen triangle (`N` = 2 × lights, padded with zero terms):
    /// corners, their attributes, the normals' sign, the raster settings and the tolerance
    /// (Q15). `false` if the fit failed its check or the rasterizer found it ill-conditioned:
    /// nothing was drawn.
    fn phong_quadratic<const N: usize, const M: usize, T: Target>(
        &self,
        (s, attrs, sign, cfg, tol): QuadArgs<'_>,
        target: &mut T,
        depth: &mut DepthBuffer,
    ) -> bool {
        // Below a dozen pixels the fit and its check cost more than exact evaluation saves
        // (measured on the M4F: about 3 000 instructions a triangle against about 250 a pixel).
        let xy = |v: &ScreenVertex<0>| (v.x, v.y);
        let area = area2(xy(&s[0]), xy(&s[1]), xy(&s[2])).unsigned_abs();
        if area < (2 * QUADRATIC_MIN_PIXELS) << (2 * cfg.sub_bits) {
            return false;
        }
        let n = attrs.map(|a| V3::new(sign * a[3], sign * a[4], sign * a[5]));
        // The normal at the screen point with barycentric weights ∝ `c`: the weighted mean of
        // the corners' normals, or with perspective-correct interpolation the mean weighted by
        // c_i/w_i (∝ c_i·w_j·w_k).
        let at = |c: [i64; 3]| -> V3 {
            let wt = match cfg.perspective {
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
            // The quadratic at the check points from its Lagrange form (weights in ninths and
            // eighths), against the exact terms there.
            let v = |q: &[i32; 6], i: usize| i64::from(q[i]);
            let centroid = |q: &[i32; 6]| {
                let sum = -(v(q, 0) + v(q, 1) + v(q, 2)) + 4 * (v(q, 3) + v(q, 4) + v(q, 5));
                (sum / 9) as i32
            };
            // A quarter of the way from corner i to corner j, along the edge with midpoint m.
            let quarter = |q: &[i32; 6], i: usize, j: usize, m: usize| {
                ((3 * v(q, i) - v(q, j) + 6 * v(q, m)) / 8) as i32
            };
            let checks: [([i64; 3], [usize; 3]); 4] = [
                ([1, 1, 1], [0, 0, 0]),
                ([3, 1, 0], [0, 1, 3]),
                ([0, 3, 1], [1, 2, 4]),
                ([1, 0, 3], [2, 0, 5]),
            ];
            for (k, (c, e)) in checks.iter().enumerate() {
                let nc = at(*c);
                let mut gap = 0u32;
                for j in 0..N / 2 {
                    let (qd, qs) = (&samples[2 * j], &samples[2 * j + 1]);
                    let fit = if k == 0 {
                        [centroid(qd), centroid(qs)]
                    } else {
                        [quarter(qd, e[0], e[1], e[2]), quarter(qs, e[0], e[1], e[2])]
                    };
                    let exact = self.lighting.quadratic_terms(j, nc);
                    gap += self.lighting.quadratic_gap(j, exact, fit);
                }
                if gap > tol {
                    return false;
                }
            }
        }
        let sh = PhongQuad(self.lighting.quadratic_shade::<M>(T::Pixel::SCALE));
        raster::triangle_quadratic(cfg, [&s[0], &s[1], &s[2]], &samples, target, depth, &sh)
    }

    /// The unit face normal from the corners' eye positions, oriented to the front side.
    fn face_normal(&self, attrs: [&[i32; 6]; 3]) -> V3 {
        let e = |k: usize, i: usize| i64::from(attrs[k][i]);
        let d1 = [e(1, 0) - e(0, 0), e(1, 1) - e(0, 1), e(1, 2) - e(0, 2)];
        let d2 = [e(2, 0) - e(0, 0), e(2, 1) - e(0, 1), e(2, 2) - e(0, 2)];
        // Bring the deltas to 30 bits so the cross product fits i64.
        let m = d1
            .iter()
            .chain(d2.iter())
            .map(|v| v.unsigned_abs())
            .max()
            .unwrap_or(0);
        let s = (64 - m.leading_zeros() as i32 - 30).max(0);
        let d1 = d1.map(|v| v >> s);
        let d2 = d2.map(|v| v >> s);
        let c = [
            d1[1] * d2[2] - d1[2] * d2[1],
            d1[2] * d2[0] - d1[0] * d2[2],
            d1[0] * d2[1] - d1[1] * d2[0],
        ];
        let m = c.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let s = (64 - m.leading_zeros() as i32 - 31).max(0);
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

    /// Reports every triangle of `mesh` as the rasterizer would receive it, after culling,
    /// clipping and projection (the colour work is skipped). For tests and host tools.
    pub fn capture(&self, mesh: &Mesh, mut f: impl FnMut(&CapturedTriangle)) {
        let corner = |v: &ScreenVertex<9>| CapturedCorner {
            x: v.x,
            y: v.y,
            z: v.z,
            w: v.w,
            weights: [v.attrs[6], v.attrs[7], v.attrs[8]],
        };
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let idx = tri.map(usize::from);
            let pts = idx.map(|i| mesh.positions()[i]);
            let clips = pts.map(|p| self.eye_clip(p).1);
            let codes = clips.map(|c| self.viewport.outcode(&c));
            if codes[0] & codes[1] & codes[2] != 0 {
                continue;
            }
            let mut tri9 = [ClipVertex {
                clip: [0; 4],
                attrs: [0i32; 9],
            }; 3];
            for k in 0..3 {
                tri9[k].clip = clips[k];
                tri9[k].attrs[6 + k] = 1 << 16;
            }
            let or = codes[0] | codes[1] | codes[2];
            if or & CLIP_PLANES == 0 {
                let s = tri9.map(|v| self.viewport.project(&v).unwrap_or_default());
                let ar = area2((s[0].x, s[0].y), (s[1].x, s[1].y), (s[2].x, s[2].y));
                if let Some(back) = self.facing(ar) {
                    f(&CapturedTriangle {
                        source: t,
                        corners: s.map(|v| corner(&v)),
                        back_facing: back,
                    });
                }
                continue;
            }
            let mut poly = heapless::Vec::<ClipVertex<9>, MAX_POLY>::new();
            clip_polygon(&self.viewport, tri9, or & CLIP_PLANES, &mut poly);
            let s: heapless::Vec<ScreenVertex<9>, MAX_POLY> = poly
                .iter()
                .filter_map(|v| self.viewport.project(v))
                .collect();
            if s.len() < 3 || s.len() != poly.len() {
                continue;
            }
            let mut area = 0i64;
            for i in 1..s.len() - 1 {
                area += area2((s[0].x, s[0].y), (s[i].x, s[i].y), (s[i + 1].x, s[i + 1].y));
            }
            if let Some(back) = self.facing(area) {
                for i in 1..s.len() - 1 {
                    f(&CapturedTriangle {
                        source: t,
                        corners: [corner(&s[0]), corner(&s[i]), corner(&s[i + 1])],
                        back_facing: back,
                    });
                }
            }
        }
    }
}
