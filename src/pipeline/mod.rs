//! The pipeline: vertex stage → clipping and culling → setup → spans, for meshes and for single
//! triangles.
//!
//! [`Renderer`] holds the state (matrices, viewport, shading mode, culling, depth test) and
//! borrows a prepared [`Lighting`]. Meshes go through a caller-provided vertex cache: each
//! vertex is transformed and lit once ([`Renderer::process`]), then the triangles are drawn
//! from the cache ([`Renderer::draw_processed`]) as often as there are bands.

mod bands;
pub mod config;
mod quad_bound;
mod shading;
#[cfg(test)]
mod tests;

pub use bands::{
    ActiveTriangle, BandWalker, Frame, FrameVertex, GouraudVertex, GouraudVertexNoDepth,
};

use core::cell::Cell;

use crate::clip::{
    clip_convex, fits_narrow, ClipVertex, ScreenVertex, Viewport, CLIP_PLANES, MAX_POLY,
};
use crate::geometry::Mesh;
use crate::light::Lighting;
use crate::math::{row_point, Vec3, SLOW_MUL64, V3};
use crate::raster::RasterCfg;
use crate::target::{DepthBuffer, Target};
use crate::transform::{Mat4, NormalMatrix, VertexPlan};
use config::{Config, Dynamic};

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
    /// Perspective-correct (OpenGL's behaviour): exact at points at most `2^log2_step` pixels
    /// apart (0..=8) and linear between; each exact point costs two divisions. The points
    /// are closer where linear interpolation between them could leave a pixel more than a
    /// quarter of a level from exact-at-every-pixel (a bound on the change of `1/w` per
    /// triangle, `docs/raster-model.md`): for Gouraud and for Phong with a directional
    /// lighting; Phong with a local viewer or local lights is exact at every pixel where `w`
    /// varies along the rows.
    Perspective {
        /// Log2 of the longest correction interval in pixels.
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
    /// Each triangle's fit is bounded before it is drawn: the fit's remainder per term
    /// (estimated from ten more points, twice its largest value there), amplified by the
    /// power's slope at the triangle's peak (the largest specular cosine over the corner
    /// normals' spherical triangle, found exactly), summed over the lights. If that bound
    /// exceeds `tolerance` eighths of an 8-bit level, the triangle is evaluated exactly
    /// instead. The bound is an estimate (the remainder is sampled): over 1 000 seeded random
    /// scenes with coarse meshes, close-ups, grazing views and shininess up to 128
    /// (`tests/phong_quadratic_bound.rs`) no pixel was further from exact Phong than the
    /// tolerance plus one level of rounding, apart from pixels at the `N·L > 0` gate, where
    /// the specular term switches off. `u8::MAX` skips the check.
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
    /// 4 subpixel bits. Its per-triangle bound holds it within one level over the 1 000
    /// random hard scenes of `docs/worst-cases.md`, with a somewhat higher mean error.
    /// It saves time only where triangles cover many pixels: on the benchmark sphere (about
    /// 120 pixels a triangle) exact Phong's path for one directional light is cheaper on every
    /// emulated target (the README's time-against-error table has the counts), so there
    /// prefer [`Preset::Balanced`].
    Fast,
    /// [`Renderer::new`]'s settings: exact Phong, screen-linear, 4 subpixel bits: within one
    /// level of the screen-linear reference in every mode (mean ≤ 0.016).
    Balanced,
    /// Perspective-correct interpolation with exact points at most 16 pixels apart, closer
    /// where the interval bound requires (`docs/raster-model.md`: a quarter of a level for
    /// Gouraud and for Phong with a directional lighting; Phong with a local viewer or local
    /// lights is exact at every pixel where `w` varies), and exact Phong: within one level of
    /// the perspective-correct reference away from the spot and `N·L` discontinuities over the
    /// 1 000 random hard scenes of `docs/worst-cases.md`, for several times the frame cost of
    /// screen-linear interpolation (two divisions per exact point).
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
    /// The configuration links only the directional lighting path
    /// ([`config::Directional`]) and the lighting is not such ([`Lighting::is_directional`]).
    Lighting,
    /// The vertex cache is shorter than the mesh's vertex count.
    CacheTooSmall {
        /// Entries needed.
        needed: usize,
        /// Entries given.
        given: usize,
    },
    /// The bins of a prepared frame ([`Renderer::prepare_frame`]) are too short: one entry
    /// per visible triangle and two per band, plus one.
    BinsTooSmall {
        /// Entries needed.
        needed: usize,
        /// Entries given.
        given: usize,
    },
    /// The vertex form of a prepared frame does not hold what the renderer draws
    /// ([`FrameVertex::holds`]).
    VertexForm,
    /// A band that the frame does not have, a target or depth buffer that does not hold its
    /// rows, no depth buffer for the depth test, no band rows, or a mesh of more than 32 767
    /// triangles for a prepared frame.
    Band,
    /// A [`BandWalker`] had no free entry to set up a triangle in.
    ActiveFull {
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
    /// Of those, not drawn because the configuration does not clip ([`config::NoClip`]).
    pub dropped: u32,
    /// Sent to the rasterizer (after clipping, counting each piece).
    pub rasterized: u32,
    /// Of those, Phong shaded by quadratic Phong ([`PhongEval::Quadratic`]); the other Phong
    /// shaded ones were evaluated exactly.
    pub quadratic: u32,
}

/// One vertex after the vertex stage, as kept in the caller's cache.
// In this order the outcode lies at byte 16, within reach of the M0's byte loads with an
// immediate offset (below 32), which the culling loop reads three times per triangle, and
// `decided` takes two of the three bytes of padding after it: the size stays 44 bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C)]
pub struct CachedVertex {
    pub(crate) screen: ScreenVertex<0>,
    pub(crate) code: u8,
    /// What [`Renderer::process`]'s culling decided for the mesh triangles `4i..4i + 4` (`i`
    /// this vertex's index), four bits each from the lowest ([`Decided`]); zero where it
    /// decided nothing. A cache entry per vertex and one decision per triangle: a mesh of
    /// up to four triangles per vertex has all its triangles decided (a closed mesh has
    /// about two).
    pub(crate) decided: u16,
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
///
/// `C` decides what a draw call does ([`config`]): by default [`Dynamic`], whose fields
/// (`shading`, `interpolation`, `depth_test`, `phong`) are reached through the renderer
/// itself and may change between draws; or a [`config::Fixed`] configuration, which links only
/// its own paths.
pub struct Renderer<'l, const L: usize = 8, const K: usize = 128, C: Config = Dynamic> {
    lighting: &'l Lighting<L, K>,
    modelview: Mat4,
    normals: NormalMatrix,
    /// The projection matrix.
    pub projection: Mat4,
    viewport: Viewport,
    config: C,
    /// Face culling.
    pub cull: Cull,
    /// Front-face winding.
    pub front_face: FrontFace,
    /// The normal used by flat shading.
    pub flat_normal: FlatNormal,
}

impl<const L: usize, const K: usize> core::ops::Deref for Renderer<'_, L, K, Dynamic> {
    type Target = Dynamic;
    fn deref(&self) -> &Dynamic {
        &self.config
    }
}

impl<const L: usize, const K: usize> core::ops::DerefMut for Renderer<'_, L, K, Dynamic> {
    fn deref_mut(&mut self) -> &mut Dynamic {
        &mut self.config
    }
}

/// The raster settings of a renderer: its subpixel bits and its configuration's answers.
/// The configuration by reference: [`Dynamic`]'s seven bytes were copied per triangle by a
/// `memcpy` call on the M0.
#[derive(Clone, Copy)]
struct RasterOf<'a, C> {
    sub_bits: u32,
    config: &'a C,
}

impl<C: Config> RasterCfg for RasterOf<'_, C> {
    #[inline(always)]
    fn sub_bits(&self) -> u32 {
        self.sub_bits
    }
    #[inline(always)]
    fn depth_test(&self) -> bool {
        self.config.depth_test()
    }
    #[inline(always)]
    fn perspective(&self) -> Option<u32> {
        match self.config.interpolation() {
            _ if !cfg!(feature = "perspective") => None,
            Interpolation::Linear => None,
            Interpolation::Perspective { log2_step } => Some(u32::from(log2_step.min(8))),
        }
    }
    /// Small images only: `set_viewport` took only a narrow guard band, inside whose
    /// domain every corner lies.
    #[inline(always)]
    fn wide(&self) -> bool {
        self.config.large_images()
    }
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

/// Culling's answer for each winding of a screen triangle (see [`Renderer::facing`]), as
/// the [`Decided`] value of a triangle of that winding that needs no clipping: culled, drawn
/// front-facing or drawn back-facing.
#[derive(Clone, Copy)]
pub(super) struct FacingRule {
    /// For a negative area (counter-clockwise with y up).
    neg: u16,
    /// For a positive area.
    pos: u16,
    /// The viewport takes the narrow guard band ([`Viewport::narrow`]): every vertex that needs
    /// no clipping lies within ±2^13 subpixels, and the area is taken in 32 bits
    /// ([`area_sign_narrow`]).
    narrow: bool,
}

/// What the draw loop does with a triangle from the vertex cache.
enum Kept {
    /// Wholly outside one plane, or beside the screen.
    Rejected,
    /// Culled, or of zero area.
    Culled,
    /// Drawn without clipping; back-facing or not.
    Front(bool),
    /// Crosses a clipping plane: clipped, then culled by the clipped polygon.
    Clip,
}

/// A value of the sign of `a` (zero only for zero): the high word, with the low word's
/// non-zero bit for a positive area below 2^32. Culling reads only the sign, which costs a
/// 32-bit test where 64-bit comparisons take two.
#[inline(always)]
pub(super) fn sign_of(a: i64) -> i32 {
    ((a >> 32) as i32) | i32::from(a as u32 != 0)
}

impl FacingRule {
    /// The [`Decided`] value for a triangle of a screen area (any value of its sign, see
    /// [`sign_of`]) that needs no clipping.
    #[inline(always)]
    fn decide(&self, area: i32) -> u16 {
        if area < 0 {
            self.neg
        } else if area > 0 {
            self.pos
        } else {
            Decided::CULLED
        }
    }

    /// Back-facing flag for a screen area (any value of its sign, see [`sign_of`]), or
    /// `None` if culled or degenerate.
    #[inline(always)]
    pub(super) fn facing(&self, area: i32) -> Option<bool> {
        match self.decide(area) {
            Decided::FRONT => Some(false),
            Decided::BACK => Some(true),
            _ => None,
        }
    }

    /// The decision of `draw_cached` for three cached vertices (see [`decide`]); `SMALL`:
    /// the configuration takes small images only, hence the narrow band.
    #[inline(always)]
    fn classify<const SMALL: bool>(
        &self,
        a: &CachedVertex,
        b: &CachedVertex,
        c: &CachedVertex,
    ) -> Kept {
        match decide::<SMALL>(*self, a, b, c) {
            Decided::REJECTED => Kept::Rejected,
            Decided::CLIP => Kept::Clip,
            Decided::FRONT => Kept::Front(false),
            Decided::BACK => Kept::Front(true),
            _ => Kept::Culled,
        }
    }
}

/// The [`Decided`] value of three cached vertices: rejected wholly outside one plane,
/// clipped, or else culled or drawn by the sign of their area on screen ([`area_sign`]).
/// Out of line on ARMv6-M, the one copy for every draw path: the corners' six coordinates and
/// three outcodes then take the M0's registers afresh, where inside the loops over the
/// triangles they were spilled and reloaded. Inline elsewhere, where the loops have the
/// registers (the M4F's marking pass took 16 instructions a triangle more with the call).
/// The marking pass ([`mark_kept`]) inlines [`decide_inline`] on every target.
#[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
#[cfg_attr(
    not(all(target_arch = "arm", not(target_has_atomic = "32"))),
    inline(always)
)]
fn decide<const SMALL: bool>(
    facing: FacingRule,
    a: &CachedVertex,
    b: &CachedVertex,
    c: &CachedVertex,
) -> u16 {
    // `SMALL` folds the narrow band in: the rule's field, passed to this call, is read at
    // run time, and both areas were linked (60 bytes on the M0).
    let rule = FacingRule {
        narrow: SMALL || facing.narrow,
        ..facing
    };
    decide_inline(rule, a, b, c)
}

/// [`decide`], inline.
#[inline(always)]
fn decide_inline(facing: FacingRule, a: &CachedVertex, b: &CachedVertex, c: &CachedVertex) -> u16 {
    if a.code & b.code & c.code != 0 {
        return Decided::REJECTED;
    }
    if (a.code | b.code | c.code) & CLIP_PLANES != 0 {
        return Decided::CLIP;
    }
    let area = if facing.narrow {
        area_sign_narrow(a, b, c)
    } else {
        area_sign(a, b, c)
    };
    facing.decide(area)
}

/// [`area_sign`] where the viewport takes the narrow guard band: the exact [`area2`] in
/// 32-bit operations, for every target.
///
/// Bound: a vertex that needs no clipping has `|x|, |y| ≤ guard·w` (its outcode), and projects
/// to at most `floor((guard + 1)·side/2 + 1/2) ≤ 2^13 − 2` subpixels from the origin either
/// way (`Viewport::new`: `(guard + 1)·side ≤ 2^14 − 4`); `project_clip`'s common shift of
/// a `w` beyond 2^31 moves the ratio by less than 2^-30, a subpixel at most. So every
/// coordinate lies in (−2^13, 2^13), each difference in (−2^14, 2^14), each product in
/// (−2^28, 2^28) and their difference in `i32` (`narrow_vertices_take_32_bit_areas` checks the
/// bound over the band). Wrapping operations: cache entries that no projection made give
/// some sign, never a panic.
#[inline(always)]
fn area_sign_narrow(a: &CachedVertex, b: &CachedVertex, c: &CachedVertex) -> i32 {
    let (ax, ay) = (a.screen.x, a.screen.y);
    let d1x = b.screen.x.wrapping_sub(ax);
    let d1y = c.screen.y.wrapping_sub(ay);
    let d2x = c.screen.x.wrapping_sub(ax);
    let d2y = b.screen.y.wrapping_sub(ay);
    d1x.wrapping_mul(d1y).wrapping_sub(d2x.wrapping_mul(d2y))
}

/// The sign of [`area2`] of three cached vertices inside the guard band (see [`sign_of`]).
/// There every coordinate lies within ±(guard + 1)·max(W, H)·2^S/2 ≤ 3·2^14, so that the
/// differences fit `i32`; where 64-bit products are calls and every coordinate lies in
/// [0, 2^15) (on screen), the area is taken in 32 bits: the differences lie in
/// (−2^15, 2^15), each product in (−2^30, 2^30), their difference in `i32`.
#[inline(always)]
fn area_sign(a: &CachedVertex, b: &CachedVertex, c: &CachedVertex) -> i32 {
    area_sign_with::<SLOW_MUL64>(a, b, c)
}

/// [`area_sign`], with the 32-bit path on screen (`SPLIT`) or without.
#[inline(always)]
fn area_sign_with<const SPLIT: bool>(a: &CachedVertex, b: &CachedVertex, c: &CachedVertex) -> i32 {
    let (ax, ay) = (a.screen.x, a.screen.y);
    let (bx, by, cx, cy) = (b.screen.x, b.screen.y, c.screen.x, c.screen.y);
    let d1x = bx.wrapping_sub(ax);
    let d1y = cy.wrapping_sub(ay);
    let d2x = cx.wrapping_sub(ax);
    let d2y = by.wrapping_sub(ay);
    if SPLIT && ((ax | ay | bx | by | cx | cy) as u32) < 1 << 15 {
        return d1x * d1y - d2x * d2y;
    }
    sign_of(i64::from(d1x) * i64::from(d1y) - i64::from(d2x) * i64::from(d2y))
}

/// The mark, in `attrs[0]`, of a vertex of a Gouraud cache that no triangle kept by culling
/// uses (see [`Renderer::process`]); lit colours are never negative.
const UNKEPT: i32 = -1;

/// The corners `idx` of a triangle, if all are in `cache`.
#[inline(always)]
fn corners(cache: &[CachedVertex], idx: [usize; 3]) -> Option<[&CachedVertex; 3]> {
    match (cache.get(idx[0]), cache.get(idx[1]), cache.get(idx[2])) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    }
}

/// The four-bit decisions of [`CachedVertex::decided`].
struct Decided;

impl Decided {
    /// Not decided: the draw loop classifies the triangle.
    const NONE: u16 = 0;
    const CULLED: u16 = 1;
    const REJECTED: u16 = 2;
    /// Drawn without clipping, front-facing.
    const FRONT: u16 = 3;
    /// Drawn without clipping, back-facing.
    const BACK: u16 = 4;
    const CLIP: u16 = 5;
    /// Four culled triangles.
    const ALL_CULLED: u16 = 0x1111;
}

/// Classifies every triangle, records the decisions in the cache ([`CachedVertex::decided`])
/// and clears the [`UNKEPT`] mark of the vertices of every triangle kept (drawn whole or
/// clipped). Out of line: inside the vertex stage, under the lighting's registers, each
/// triangle spilled and reloaded its corners. `NARROW`: the rule's `narrow`, fixed for the
/// loop (a configuration of small images links only the `true` one).
#[inline(never)]
fn mark_kept<const NARROW: bool>(
    facing: &FacingRule,
    triangles: &[[u16; 3]],
    cache: &mut [CachedVertex],
) {
    // Four triangles to a step, their decisions gathered in one word at constant shifts.
    let mut fours = triangles.chunks_exact(4);
    let mut q = 0;
    for four in &mut fours {
        let mut decided = 0;
        for (s, tri) in four.iter().enumerate() {
            decided |= mark_one::<NARROW>(cache, tri, facing) << (4 * s);
        }
        if let Some(v) = cache.get_mut(q) {
            v.decided = decided;
        }
        q += 1;
    }
    let mut decided = 0;
    for (s, tri) in fours.remainder().iter().enumerate() {
        decided |= mark_one::<NARROW>(cache, tri, facing) << (4 * s);
    }
    if let Some(v) = cache.get_mut(q) {
        v.decided = decided;
    }
}

/// [`mark_kept`]'s step for one triangle: its decision, its corners marked if it is kept.
#[inline(always)]
fn mark_one<const NARROW: bool>(
    cache: &mut [CachedVertex],
    tri: &[u16; 3],
    facing: &FacingRule,
) -> u16 {
    let d = decide_tri::<NARROW>(cache, tri, facing);
    if d >= Decided::FRONT {
        for &i in tri {
            if let Some(v) = cache.get_mut(usize::from(i)) {
                v.attrs[0] = 0;
            }
        }
    }
    d
}

/// The decision of mesh triangle `tri` ([`Decided::NONE`] if a corner is not in `cache`). Out
/// of line on ARMv6-M: with its seven low registers free the corners' coordinates and
/// outcodes stay in them, where inside the marking loop they were spilled (about 30
/// instructions a triangle less, with the call); the corners' addresses die with it, where
/// kept for the marking they took registers from the area. Inline elsewhere.
#[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
#[cfg_attr(
    not(all(target_arch = "arm", not(target_has_atomic = "32"))),
    inline(always)
)]
fn decide_tri<const NARROW: bool>(
    cache: &[CachedVertex],
    tri: &[u16; 3],
    facing: &FacingRule,
) -> u16 {
    let [i, j, k] = tri.map(usize::from);
    let (Some(a), Some(b), Some(c)) = (cache.get(i), cache.get(j), cache.get(k)) else {
        return Decided::NONE;
    };
    let rule = FacingRule {
        narrow: NARROW,
        ..*facing
    };
    decide_inline(rule, a, b, c)
}

impl<'l, const L: usize, const K: usize> Renderer<'l, L, K, Dynamic> {
    /// A renderer for a `width × height` image with the most subpixel bits (up to 4) that the
    /// size allows (4 up to 2048 pixels a side, 3 up to 4096, 2 up to 8192, 1 up to 16384),
    /// identity matrices, Gouraud shading, back-face culling, depth test on, face normals for
    /// flat shading, every choice open at run time ([`Dynamic`]). `Err` for a zero size or a
    /// side beyond 16384 (see [`RenderError::Viewport`]).
    pub fn new(lighting: &'l Lighting<L, K>, width: u16, height: u16) -> Result<Self, RenderError> {
        Self::with_config(lighting, width, height, Dynamic::default())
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
                Interpolation::Perspective { log2_step: 4 },
                PhongEval::Exact,
            ),
        };
        Ok(())
    }
}

impl<'l, const L: usize, const K: usize, C: Config> Renderer<'l, L, K, C> {
    /// A renderer with the configuration `config` (see [`Renderer::new`] for the other
    /// settings, the subpixel bits among them; a configuration of small images,
    /// [`config::Small`], takes at most the bits for which the image fits it).
    /// `Err(RenderError::Lighting)` if the configuration links only the directional
    /// lighting path and `lighting` needs another.
    pub fn with_config(
        lighting: &'l Lighting<L, K>,
        width: u16,
        height: u16,
        config: C,
    ) -> Result<Self, RenderError> {
        if config.directional_only() && !lighting.is_directional() {
            return Err(RenderError::Lighting);
        }
        let mut r = Renderer {
            lighting,
            modelview: Mat4::IDENTITY,
            normals: NormalMatrix::IDENTITY,
            projection: Mat4::IDENTITY,
            viewport: Viewport::new(1, 1, 4),
            config,
            cull: Cull::Back,
            front_face: FrontFace::Ccw,
            flat_normal: FlatNormal::Face,
        };
        // The most bits, from 4 down, for which the larger side fits (a configuration of
        // small images: fits the narrow guard band); where none does (a side beyond 16384)
        // or the size is 0, set_viewport refuses it.
        let side = u32::from(width.max(height));
        let large = config.large_images();
        let fits = |b: u32| side << b <= 1 << 15 && (large || fits_narrow(width, height, b));
        let bits = (1..=4).rev().find(|&b| fits(b)).unwrap_or(4);
        r.set_viewport(width, height, bits)?;
        Ok(r)
    }

    /// The configuration.
    pub fn config(&self) -> &C {
        &self.config
    }

    /// The normal of flat shading: the configuration's if it fixes one, else the field's.
    #[inline(always)]
    fn flat_normal(&self) -> FlatNormal {
        self.config.flat_normal().unwrap_or(self.flat_normal)
    }

    /// The lighting at a point through the path the configuration links. Flat shading's one
    /// call per triangle takes the directional path inline: a firmware's lighting prepared at
    /// build time (a `static`) then folds into it, and an out-of-line copy keeps every
    /// light-count and specular case (flat probe −80 B).
    #[inline(always)]
    fn shade_point(&self, p: V3, n: V3) -> [u32; 3] {
        if self.config.directional_only() {
            self.lighting.shade_specular(n)
        } else {
            self.lighting.shade_unit(p, n)
        }
    }

    /// Sets the image size and the subpixel precision (1..=8 bits; `size · 2^bits ≤ 2¹⁵`,
    /// and below 2¹³ for a configuration of small images, [`config::Small`]).
    pub fn set_viewport(
        &mut self,
        width: u16,
        height: u16,
        subpixel_bits: u32,
    ) -> Result<(), RenderError> {
        let ok = (1..=8).contains(&subpixel_bits)
            && width > 0
            && height > 0
            && (u32::from(width.max(height)) << subpixel_bits) <= 1 << 15
            && (self.config.large_images() || fits_narrow(width, height, subpixel_bits));
        if !ok {
            return Err(RenderError::Viewport);
        }
        self.viewport = Viewport::new(width, height, subpixel_bits);
        Ok(())
    }

    /// Sets the model-view matrix (and derives the normal matrix from it).
    pub fn set_modelview(&mut self, m: Mat4) {
        self.modelview = m;
        // A configuration fixed to flat shading with face normals never reads a vertex normal
        // (see `Renderer::vertex`): it links no normal matrix (the flat probe 420 bytes less).
        // Only the configuration's own answers decide: a run-time mode may change later.
        let face_only = self.config.shading() == Shading::Flat
            && self.config.flat_normal() == Some(FlatNormal::Face);
        if !face_only {
            self.normals = m.normal_matrix();
        }
    }

    /// The model-view matrix.
    pub fn modelview(&self) -> &Mat4 {
        &self.modelview
    }

    /// The lighting in use.
    pub fn lighting(&self) -> &'l Lighting<L, K> {
        self.lighting
    }

    fn raster_cfg(&self) -> RasterOf<'_, C> {
        RasterOf {
            sub_bits: self.viewport.sub_bits,
            config: &self.config,
        }
    }

    /// Eye position (16.16) and clip coordinates of a model-space point.
    fn eye_clip(&self, p: Vec3) -> (V3, [i64; 4]) {
        let eye = self.modelview.eye_point(p.bits());
        (eye, clip_of(&self.projection, eye))
    }

    /// The vertex stage for one vertex with a given colour (used when lighting is off).
    #[cfg_attr(not(feature = "gl"), allow(dead_code))]
    pub(crate) fn vertex_colored(&self, p: Vec3, n: Vec3, color: crate::math::Rgb) -> CachedVertex {
        let plan = VertexPlan::GENERAL;
        if !self.config.unlit() {
            return self.vertex(p, n, plan);
        }
        let mut v = self.vertex(p, Vec3::ZERO, plan);
        let c = color.q15().map(|c| c as i32);
        v.attrs = [c[0], c[1], c[2], c[0], c[1], c[2]];
        v
    }

    /// The eye-space position (16.16) of a model-space point, through the shape `plan` found.
    #[inline(always)]
    fn eye_of(&self, p: V3, plan: VertexPlan) -> V3 {
        if plan.translation {
            // e = p·2^16 + t·2^16 exactly: round16 of it is p + t, saturated.
            let t = &self.modelview.m;
            V3::new(
                p.x.saturating_add(t[0][3]),
                p.y.saturating_add(t[1][3]),
                p.z.saturating_add(t[2][3]),
            )
        } else {
            self.modelview.eye_point(p)
        }
    }

    /// The outcode and screen position of an eye-space point.
    #[inline(always)]
    fn screen_of(&self, eye: V3, plan: VertexPlan) -> (u8, ScreenVertex<0>) {
        let clip = |eye| {
            if plan.perspective {
                self.projection.perspective_clip(eye)
            } else {
                clip_of(&self.projection, eye)
            }
        };
        if SLOW_MUL64 {
            // Where 64-bit products are calls, points within the plan's bound take 32-bit clip
            // coordinates (the same values), and every point whose clip coordinates fit `i32`
            // the 32-bit tests: one copy of the projection per caller. Beyond the bound (no
            // point of a sane scene under a perspective projection) the general product
            // gives the same values as `perspective_clip`, and is linked anyway.
            let c = match self.projection.perspective_clip32(eye, plan.clip32) {
                Some(c) => c,
                None => {
                    let c = clip_of(&self.projection, eye);
                    match c.map(crate::math::to_i32) {
                        [Some(x), Some(y), Some(z), Some(w)] => [x, y, z, w],
                        _ => return self.viewport.code_and_screen_slow(&c),
                    }
                }
            };
            return self.viewport.code_and_screen32(c);
        }
        self.viewport.code_and_screen(&clip(eye))
    }

    /// The cached attributes of a vertex at `eye` with the eye-space unit normal `n`.
    #[inline(always)]
    fn attrs_of(&self, eye: V3, n: V3) -> [i32; 6] {
        match self.config.shading() {
            _ if self.config.unlit() => [0; 6],
            Shading::Gouraud => {
                // Front, then (two-sided) back: one loop, so that the inlined lighting is
                // linked once, not a second time or as a call to a second routine.
                let mut c = [0; 6];
                let sides = if self.lighting.two_sided() { 2 } else { 1 };
                for side in 0..sides {
                    let n = if side == 0 { n } else { n.neg() };
                    let f = if self.config.directional_only() {
                        self.lighting.shade_directional(n)
                    } else {
                        self.lighting.shade_unit_inline(eye, n)
                    };
                    c[3 * side..3 * side + 3].copy_from_slice(&f.map(|c| c as i32));
                }
                if sides == 1 {
                    c.copy_within(0..3, 3);
                }
                c
            }
            _ => [eye.x, eye.y, eye.z, n.x, n.y, n.z],
        }
    }

    /// The vertex stage for one vertex.
    #[inline(always)]
    fn vertex(&self, p: Vec3, n: Vec3, plan: VertexPlan) -> CachedVertex {
        let eye = self.eye_of(p.bits(), plan);
        let (code, screen) = self.screen_of(eye, plan);
        let flat_face =
            self.config.shading() == Shading::Flat && self.flat_normal() == FlatNormal::Face;
        if self.config.unlit() || flat_face {
            // Face normals come from the eye positions: a flat renderer that uses them links
            // no per-vertex normal (nor its normalization), and the cache holds zeros there.
            let attrs = match self.config.unlit() {
                true => [0; 6],
                false => [eye.x, eye.y, eye.z, 0, 0, 0],
            };
            return CachedVertex {
                screen,
                code,
                decided: Decided::NONE,
                attrs,
            };
        }
        let n = self.normals.apply(n.bits());
        CachedVertex {
            screen,
            code,
            decided: Decided::NONE,
            attrs: self.attrs_of(eye, n),
        }
    }

    /// Runs the vertex stage over `mesh` into `cache` (transform, normals, per-vertex lighting
    /// for Gouraud shading). With Gouraud lighting and culling on, only the vertices of
    /// triangles that [`Renderer::draw_processed`] draws with this state are lit (the others'
    /// colours are left at zero), and the cache holds each triangle's culling decision, which
    /// `draw_processed` reads instead of culling again: draw the cache with the same culling
    /// and winding.
    pub fn process(&self, mesh: &Mesh, cache: &mut [CachedVertex]) -> Result<(), RenderError> {
        let n = mesh.positions().len();
        let Some(cache) = cache.get_mut(..n) else {
            return Err(RenderError::CacheTooSmall {
                needed: n,
                given: cache.len(),
            });
        };
        let plan = VertexPlan::new(&self.modelview, &self.projection);
        if self.config.unlit() || self.config.shading() != Shading::Gouraud {
            for ((c, &p), &nr) in cache.iter_mut().zip(mesh.positions()).zip(mesh.normals()) {
                *c = self.vertex(p, nr, plan);
            }
            return Ok(());
        }
        // Positions first; then every triangle is classified (its decision recorded in
        // `CachedVertex::decided`), the vertices of those that culling keeps are marked
        // (attrs[0] = 0, the others hold UNKEPT), and only those are lit. A triangle is kept
        // exactly as `draw_processed` would classify it, so every colour it reads is the one
        // the single pass computes; the others are left at zero, and their triangles are
        // never drawn.
        // Without culling every vertex is lit (marked at once); Gouraud takes these passes
        // whatever the culling, so that a configuration links its lighting once.
        let culling = self.cull != Cull::None;
        let mark = if culling { UNKEPT } else { 0 };
        self.positions_into(mesh.positions(), cache, plan, mark);
        if culling {
            let rule = self.facing_rule();
            if rule.narrow {
                mark_kept::<true>(&rule, mesh.triangles(), cache);
            } else {
                mark_kept::<false>(&rule, mesh.triangles(), cache);
            }
        }
        // A directional configuration's lighting never reads the position (nor links it).
        let uses_eye = !self.config.directional_only() && self.lighting.needs_position();
        for ((c, &p), &nr) in cache.iter_mut().zip(mesh.positions()).zip(mesh.normals()) {
            if c.attrs[0] == UNKEPT {
                // Zero colours: a triangle drawn without a decision (beyond four a vertex,
                // or with another culling) reads no negative colour.
                c.attrs[0] = 0;
                continue;
            }
            let eye = if uses_eye {
                self.eye_of(p.bits(), plan)
            } else {
                V3::ZERO
            };
            c.attrs = self.attrs_of(eye, self.normals.apply(nr.bits()));
        }
        Ok(())
    }

    /// The vertex stage's positions pass: screen position and outcode of each vertex, its
    /// attributes zero but `attrs[0] = mark`. Out of line: inside `process`, under the
    /// lighting's registers, the projection spilled and reloaded its values.
    #[inline(never)]
    fn positions_into(
        &self,
        positions: &[Vec3],
        cache: &mut [CachedVertex],
        plan: VertexPlan,
        mark: i32,
    ) {
        for (c, &p) in cache.iter_mut().zip(positions) {
            let (code, screen) = self.screen_of(self.eye_of(p.bits(), plan), plan);
            *c = CachedVertex {
                screen,
                code,
                decided: Decided::NONE,
                attrs: [mark, 0, 0, 0, 0, 0],
            };
        }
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
        // One draw loop for every pixel format where the configuration shares it (see
        // `Config::shares_formats`), else one per format, as fixed configurations have it.
        let mut out = shading::Direct { target, depth };
        if self.config.shares_formats() {
            self.draw_processed_to::<dyn shading::Out<C, L, K>>(mesh, cache, &mut out)
        } else {
            self.draw_processed_to(mesh, cache, &mut out)
        }
    }

    /// [`Renderer::draw_processed`] into `out`.
    fn draw_processed_to<O: shading::Out<C, L, K> + ?Sized>(
        &self,
        mesh: &Mesh,
        cache: &[CachedVertex],
        out: &mut O,
    ) -> Result<DrawStats, RenderError> {
        let n = mesh.positions().len();
        let Some(cache) = cache.get(..n) else {
            return Err(RenderError::CacheTooSmall {
                needed: n,
                given: cache.len(),
            });
        };
        let mut stats = DrawStats::default();
        let facing = self.facing_rule();
        let p = mesh.positions();
        // The culled half of a closed mesh costs these few lines and is counted at the end;
        // everything else is out of this loop. Where `process` decided the triangles (a lit
        // Gouraud cache with culling, `CachedVertex::decided`), its decisions are read, four
        // triangles to a load: four culled ones cost a comparison. The other modes keep the
        // plain loop (a configuration fixed to one of them links only that one).
        let (mut invalid, mut front) = (0u32, 0u32);
        let mut counts = (&mut stats, &mut front, &mut invalid);
        if !self.config.unlit() && self.config.shading() == Shading::Gouraud {
            let mut decisions = cache.iter().map(|v| v.decided);
            for four in mesh.triangles().chunks(4) {
                let mut decided = decisions.next().unwrap_or(Decided::NONE);
                if decided == Decided::ALL_CULLED {
                    continue;
                }
                for tri in four {
                    let d = decided & 15;
                    decided >>= 4;
                    if d == Decided::CULLED {
                        continue;
                    }
                    if d == Decided::REJECTED {
                        counts.0.rejected += 1;
                        continue;
                    }
                    let idx = tri.map(usize::from);
                    let Some(v) = corners(cache, idx) else {
                        *counts.2 += 1;
                        continue;
                    };
                    let kept = match d {
                        Decided::FRONT => Kept::Front(false),
                        Decided::BACK => Kept::Front(true),
                        Decided::CLIP => Kept::Clip,
                        _ => self.classify_corners(&facing, v),
                    };
                    self.draw_kept(kept, v, idx, p, out, &mut counts);
                }
            }
        } else {
            for tri in mesh.triangles() {
                let idx = tri.map(usize::from);
                let Some(v) = corners(cache, idx) else {
                    *counts.2 += 1;
                    continue;
                };
                let kept = self.classify_corners(&facing, v);
                self.draw_kept(kept, v, idx, p, out, &mut counts);
            }
        }
        // Each counted triangle was rejected, drawn whole, clipped or else culled.
        let counted = (mesh.triangles().len() as u32).wrapping_sub(invalid);
        stats.triangles = counted;
        stats.rasterized += front;
        stats.culled += counted - stats.rejected - front - stats.clipped;
        Ok(stats)
    }

    /// What the draw loop does with a classified triangle of corners `v` (mesh vertices
    /// `idx`, positions `p`), counted into `counts` (statistics, triangles drawn whole,
    /// invalid ones).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn draw_kept<O: shading::Out<C, L, K> + ?Sized>(
        &self,
        kept: Kept,
        v: [&CachedVertex; 3],
        idx: [usize; 3],
        p: &[Vec3],
        out: &mut O,
        counts: &mut (&mut DrawStats, &mut u32, &mut u32),
    ) {
        let [a, b, c] = v;
        match kept {
            Kept::Culled => {}
            Kept::Rejected => counts.0.rejected += 1,
            Kept::Front(back) => {
                *counts.1 += 1;
                let q = self.draw_front(v, [&a.attrs, &b.attrs, &c.attrs], back, out);
                counts.0.quadratic += u32::from(q);
            }
            Kept::Clip => {
                let [i, j, k] = idx;
                let (Some(pa), Some(pb), Some(pc)) = (p.get(i), p.get(j), p.get(k)) else {
                    *counts.2 += 1;
                    return;
                };
                let source = [&a.attrs, &b.attrs, &c.attrs];
                self.draw_needs_clip(v, [pa, pb, pc], source, out, counts.0);
            }
        }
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
        let out = &mut shading::Direct { target, depth };
        match self.classify_corners(&self.facing_rule(), v) {
            Kept::Rejected => stats.rejected += 1,
            Kept::Culled => stats.culled += 1,
            Kept::Front(back) => {
                stats.rasterized += 1;
                let q = self.draw_front(v, source, back, out);
                stats.quadratic += u32::from(q);
            }
            Kept::Clip => self.draw_needs_clip(v, pos, source, out, stats),
        }
    }

    /// Draws a triangle that needs no clipping; whether quadratic Phong drew it. Out of line:
    /// the copies it makes would otherwise take registers from the draw loop.
    #[inline(never)]
    fn draw_front<O: shading::Out<C, L, K> + ?Sized>(
        &self,
        v: [&CachedVertex; 3],
        source: [&[i32; 6]; 3],
        back: bool,
        out: &mut O,
    ) -> bool {
        // Gouraud (lit, or unlit and not flat) straight from the cache: copied first into
        // `draw_one`'s arrays, each drawn triangle took about 150 instructions more (M0).
        let gouraud = if self.config.unlit() {
            self.config.shading() != Shading::Flat
        } else {
            self.config.shading() == Shading::Gouraud
        };
        if gouraud {
            let flip = back && self.lighting.two_sided() && !self.config.unlit();
            let g = shading::gouraud_cached(v, flip, out.scale());
            let cfg = self.raster_cfg();
            out.gouraud(&cfg, [&g[0], &g[1], &g[2]]);
            return false;
        }
        if self.config.shading() == Shading::Flat && !self.config.unlit() {
            // Flat shading reads the screen corners in place: copied, they took 72 bytes of
            // the flat probes on the M0.
            let sh = self.flat_shade_in(source, back, out.scale());
            out.flat(&self.raster_cfg(), v.map(|c| &c.screen), &sh);
            return false;
        }
        let s = v.map(|c| c.screen);
        // Vertex by vertex: copied whole, the 72 bytes went through a `memcpy` call.
        let mut attrs = [[0; 6]; 3];
        for (a, c) in attrs.iter_mut().zip(v) {
            *a = c.attrs;
        }
        self.draw_one(&s, &attrs, source, back, out)
    }

    /// Clips a triangle that crosses a clipping plane and draws the pieces (out of line: the
    /// clipper's frame would otherwise be set up for every triangle of the draw loop).
    #[inline(never)]
    fn draw_needs_clip<O: shading::Out<C, L, K> + ?Sized>(
        &self,
        v: [&CachedVertex; 3],
        pos: [&Vec3; 3],
        source: [&[i32; 6]; 3],
        out: &mut O,
        stats: &mut DrawStats,
    ) {
        let [a, b, c] = v;
        stats.clipped += 1;
        if !self.config.clipping() || !cfg!(feature = "clip") {
            stats.dropped += 1;
            return;
        }
        let clips = pos.map(|p| self.eye_clip(*p).1);
        let (drawn, culled, quadratic) = self.draw_clipped(
            clips,
            v.map(|c| c.attrs),
            source,
            a.code | b.code | c.code,
            out,
        );
        stats.rasterized += drawn;
        stats.culled += culled;
        stats.quadratic += quadratic;
    }

    /// [`FacingRule::classify`] of the corners `v`, for this configuration.
    #[inline(always)]
    fn classify_corners(&self, facing: &FacingRule, v: [&CachedVertex; 3]) -> Kept {
        if self.config.large_images() {
            facing.classify::<false>(v[0], v[1], v[2])
        } else {
            facing.classify::<true>(v[0], v[1], v[2])
        }
    }

    /// What culling does with each winding, decided once per draw.
    pub(super) fn facing_rule(&self) -> FacingRule {
        // y-down screen: a negative area is counter-clockwise with y up.
        let front_neg = self.front_face == FrontFace::Ccw;
        let (keep_neg, keep_pos) = match self.cull {
            Cull::None => (true, true),
            Cull::Back => (front_neg, !front_neg),
            Cull::Front => (!front_neg, front_neg),
        };
        let drawn = |keep: bool, back: bool| match (keep, back) {
            (false, _) => Decided::CULLED,
            (true, false) => Decided::FRONT,
            (true, true) => Decided::BACK,
        };
        FacingRule {
            neg: drawn(keep_neg, !front_neg),
            pos: drawn(keep_pos, front_neg),
            // A configuration of small images has only the narrow band (`set_viewport`): the
            // 64-bit area is not linked there.
            narrow: !self.config.large_images() || self.viewport.narrow,
        }
    }

    /// Back-facing flag for a screen area, or `None` if culled or degenerate.
    fn facing(&self, area: i64) -> Option<bool> {
        self.facing_rule().facing(sign_of(area))
    }

    /// Clips a triangle (clip coordinates and cached attributes) and draws the pieces. Only
    /// the six attributes that shading reads are interpolated.
    #[allow(clippy::too_many_arguments)]
    fn draw_clipped<O: shading::Out<C, L, K> + ?Sized>(
        &self,
        clips: [[i64; 4]; 3],
        attrs: [[i32; 6]; 3],
        source: [&[i32; 6]; 3],
        codes: u8,
        out: &mut O,
    ) -> (u32, u32, u32) {
        let mut quadratic = 0;
        // Flat shading reads `source`, not the pieces' attributes: none are interpolated.
        let read = self.config.shading() != Shading::Flat;
        // Each piece through `draw_front`, as a triangle that needs no clipping: the same
        // shading, linked once (inlined here, Gouraud's preparation was a second copy).
        let (drawn, culled) = self.clip_pieces(clips, attrs, read, codes, |t, back| {
            let c = t.map(|v| CachedVertex {
                screen: ScreenVertex::<0> {
                    x: v.x,
                    y: v.y,
                    z: v.z,
                    w: v.w,
                    attrs: [],
                },
                code: 0,
                decided: Decided::NONE,
                attrs: v.attrs,
            });
            let v = [&c[0], &c[1], &c[2]];
            quadratic += u32::from(self.draw_front(v, source, back, out));
        });
        (drawn, culled, quadratic)
    }

    /// Clips a triangle (clip coordinates and `N` attributes per corner) by the planes in
    /// `codes`, projects the polygon, culls it by its signed area on screen (as OpenGL does)
    /// and hands `piece` each triangle of its fan with the back-facing flag: the one copy of
    /// this logic, which the draw path and [`Renderer::capture`] share. Returns the pieces
    /// drawn and whether the polygon was culled (0 or 1); a polygon any of whose corners
    /// cannot be projected is dropped whole. `read`: the pieces' attributes are read (else
    /// left at 0).
    fn clip_pieces<const N: usize>(
        &self,
        clips: [[i64; 4]; 3],
        attrs: [[i32; N]; 3],
        read: bool,
        codes: u8,
        mut piece: impl FnMut(&[ScreenVertex<N>; 3], bool),
    ) -> (u32, u32) {
        let tri: [ClipVertex<N>; 3] = core::array::from_fn(|k| ClipVertex {
            clip: clips[k],
            attrs: attrs[k],
        });
        let linear = self.config.interpolation() == Interpolation::Linear;
        let (vp, planes) = (&self.viewport, codes & CLIP_PLANES);
        // Facing from the clipped polygon on screen (as OpenGL does): its signed area, over
        // its pieces (see `clip_convex`), found by a first pass; the second draws them. One
        // visitor for both passes, so that its projection and fan are linked once.
        let (area, pieces, ok) = (Cell::new(0i64), Cell::new(0u32), Cell::new(true));
        let (back, drawn) = (Cell::new(None), Cell::new(0));
        let mut visit = |poly: &[ClipVertex<N>]| {
            let mut s = [ScreenVertex::<N>::default(); MAX_POLY];
            for (s, v) in s.iter_mut().zip(poly) {
                match vp.project(v) {
                    Some(p) => *s = p,
                    None => ok.set(false),
                }
            }
            if poly.len() < 3 || !ok.get() {
                return;
            }
            for i in 1..poly.len() - 1 {
                let t = [s[0], s[i], s[i + 1]];
                match back.get() {
                    None => area.set(
                        area.get() + area2((t[0].x, t[0].y), (t[1].x, t[1].y), (t[2].x, t[2].y)),
                    ),
                    Some(b) => {
                        piece(&t, b);
                        drawn.set(drawn.get() + 1);
                    }
                }
            }
            pieces.set(pieces.get() + 1);
        };
        clip_convex(vp, tri, planes, linear, read, &mut visit);
        if !ok.get() || pieces.get() == 0 {
            return (0, 0);
        }
        let Some(b) = self.facing(area.get()) else {
            return (0, 1);
        };
        back.set(Some(b));
        clip_convex(vp, tri, planes, linear, read, &mut visit);
        (drawn.get(), 0)
    }

    /// Reports every triangle of `mesh` as the rasterizer would receive it, after culling,
    /// clipping and projection (the colour work is skipped). For tests and host tools. It
    /// takes the draw path's own steps: the vertex stage's positions ([`Renderer::process`]'s
    /// transform, projection and outcodes), the draw loop's classification, and for
    /// triangles that cross a clipping plane the draw path's clipper (`clip_pieces`), with
    /// each piece's barycentric weights of the source triangle as its attributes.
    pub fn capture(&self, mesh: &Mesh, mut f: impl FnMut(&CapturedTriangle)) {
        let corner = |x: i32, y: i32, z: i32, w: i32, weights: [i32; 3]| CapturedCorner {
            x,
            y,
            z,
            w,
            weights,
        };
        let plan = VertexPlan::new(&self.modelview, &self.projection);
        let facing = self.facing_rule();
        let clipping = self.config.clipping() && cfg!(feature = "clip");
        let p = mesh.positions();
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let idx = tri.map(usize::from);
            let (Some(&pa), Some(&pb), Some(&pc)) = (p.get(idx[0]), p.get(idx[1]), p.get(idx[2]))
            else {
                continue;
            };
            let v = [pa, pb, pc].map(|q| {
                let (code, screen) = self.screen_of(self.eye_of(q.bits(), plan), plan);
                CachedVertex {
                    screen,
                    code,
                    decided: Decided::NONE,
                    attrs: [0; 6],
                }
            });
            let unit = |k: usize| core::array::from_fn(|j| if j == k { 1 << 16 } else { 0 });
            match self.classify_corners(&facing, [&v[0], &v[1], &v[2]]) {
                Kept::Rejected | Kept::Culled => {}
                Kept::Front(back) => f(&CapturedTriangle {
                    source: t,
                    corners: core::array::from_fn(|k| {
                        let s = &v[k].screen;
                        corner(s.x, s.y, s.z, s.w, unit(k))
                    }),
                    back_facing: back,
                }),
                Kept::Clip if clipping => {
                    let clips = [pa, pb, pc].map(|q| self.eye_clip(q).1);
                    let codes = v[0].code | v[1].code | v[2].code;
                    let weights: [[i32; 3]; 3] = core::array::from_fn(unit);
                    self.clip_pieces(clips, weights, true, codes, |s, back| {
                        f(&CapturedTriangle {
                            source: t,
                            corners: s.map(|c| corner(c.x, c.y, c.z, c.w, c.attrs)),
                            back_facing: back,
                        })
                    });
                }
                Kept::Clip => {}
            }
        }
    }
}
