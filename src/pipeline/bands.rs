//! Frames drawn in bands, each visible triangle culled and set up once per frame.
//!
//! [`Renderer::prepare_frame`] runs the vertex stage into a cache of [`FrameVertex`] values
//! (compact for Gouraud shading: [`GouraudVertex`], [`GouraudVertexNoDepth`]), culls every
//! triangle once and bins the visible ones by the band of their first row into a
//! caller-provided `&mut [u16]`. The [`Frame`] it returns is read-only: bands are drawn from
//! it by [`Renderer::draw_band`] through a [`BandWalker`], which holds the triangles that
//! continue into the next band in a caller-provided buffer of [`ActiveTriangle`]s. Each
//! walker draws its bands in increasing order; two walkers (two cores) may draw alternate bands
//! of one frame, each stepping the other's rows without drawing them.
//!
//! A band visits only the triangles that touch it: those binned to it, set up there, and those
//! still active from above, which resume where the previous band left them. A triangle drawn in
//! flat or Gouraud shading with screen-linear interpolation is set up once per frame. Phong
//! shading, perspective-correct interpolation and triangles that must be clipped fall back to
//! the whole-frame path in every band they touch (set-up per band, clipped to it).
//!
//! Within a band the triangles are drawn in mesh order, the order of
//! [`Renderer::draw_processed`], so that the bands put together are the whole frame bit for
//! bit, with the depth test or without.

use super::config::Config;
use super::shading::gouraud_vertices;
use super::{
    area2, sign_of, CachedVertex, DrawStats, FacingRule, Interpolation, RenderError, Renderer,
    Shading,
};
use crate::clip::{ScreenVertex, CLIP_PLANES};
use crate::geometry::Mesh;
use crate::math::{ARMV6M, SLOW_MUL64};
use crate::raster::{setup_walk, Flat, Gouraud, Walk};
use crate::target::{DepthBuffer, Target};
use crate::transform::VertexPlan;

/// Per-vertex data of a prepared [`Frame`], made from the vertex stage's [`CachedVertex`].
pub trait FrameVertex: Copy + Default {
    /// Whether this form holds what a renderer with `config` draws (`two_sided`: the
    /// lighting lights back faces with their own colours).
    fn holds<C: Config>(config: &C, two_sided: bool) -> bool;
    /// The compact form of a vertex.
    fn pack(v: &CachedVertex) -> Self;
    /// Its subpixel screen position, or `None` if the triangles using it must go through the
    /// whole-frame path (it needs clipping, or does not fit the form).
    #[inline(always)]
    fn corner(&self) -> Option<(i32, i32)> {
        self.held().then(|| self.xy())
    }
    /// Whether the form holds the vertex's screen position (see [`FrameVertex::corner`]).
    fn held(&self) -> bool;
    /// The subpixel screen position, meaningful only where [`FrameVertex::held`].
    fn xy(&self) -> (i32, i32);
    /// Back to the vertex stage's form (what the form does not hold is zero).
    fn unpack(&self) -> CachedVertex;
    /// Sets the vertex stage's attributes of the vertex (its colours, for Gouraud).
    fn set_attrs(&mut self, attrs: &[i32; 6]);
    /// Marks the vertex as used by no drawn triangle (yet), with a value no vertex stage
    /// gives; [`FrameVertex::set_attrs`] clears the mark.
    fn mark_unused(&mut self);
    /// Whether the vertex carries the mark of [`FrameVertex::mark_unused`].
    fn unused(&self) -> bool;
}

impl FrameVertex for CachedVertex {
    fn holds<C: Config>(_: &C, _: bool) -> bool {
        true
    }
    #[inline(always)]
    fn pack(v: &CachedVertex) -> Self {
        *v
    }
    #[inline(always)]
    fn held(&self) -> bool {
        self.code & CLIP_PLANES == 0
    }
    #[inline(always)]
    fn xy(&self) -> (i32, i32) {
        (self.screen.x, self.screen.y)
    }
    #[inline(always)]
    fn unpack(&self) -> CachedVertex {
        *self
    }
    #[inline(always)]
    fn set_attrs(&mut self, attrs: &[i32; 6]) {
        self.attrs = *attrs;
    }
    #[inline(always)]
    fn mark_unused(&mut self) {
        // Lit colours are Q15 levels, never negative.
        self.attrs[0] = UNUSED_ATTR;
    }
    #[inline(always)]
    fn unused(&self) -> bool {
        self.attrs[0] == UNUSED_ATTR
    }
}

/// The mark of an unused general vertex (a lit colour is never negative).
const UNUSED_ATTR: i32 = i32::MIN;
/// The mark of an unused compact vertex (a Q15 colour is at most 2¹⁵).
const UNUSED_C: u16 = u16::MAX;

/// A Gouraud vertex in 14 bytes: screen position (16 bits each), depth (22 bits) and the
/// front colour (Q15, 16 bits a channel), for one-sided lighting and screen-linear
/// interpolation. Exact colours take 3 × 16 bits (a Q15 channel has 32 769 values) and the
/// depth its 22, so 12 bytes would not hold them with the position: without the depth test,
/// [`GouraudVertexNoDepth`] does in 10.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GouraudVertex {
    x: i16,
    y: i16,
    z_lo: u16,
    /// Bits 0–5: depth bits 16–21; bit 15: not held (see [`FrameVertex::corner`]).
    z_hi: u16,
    c: [u16; 3],
}

/// [`GouraudVertex`] without the depth, for drawing without the depth test: 10 bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GouraudVertexNoDepth {
    /// `i16::MIN`: not held.
    x: i16,
    y: i16,
    c: [u16; 3],
}

impl GouraudVertex {
    /// All zero (for filling a static cache).
    pub const ZERO: GouraudVertex = GouraudVertex {
        x: 0,
        y: 0,
        z_lo: 0,
        z_hi: 0,
        c: [0; 3],
    };
}

impl GouraudVertexNoDepth {
    /// All zero (for filling a static cache).
    pub const ZERO: GouraudVertexNoDepth = GouraudVertexNoDepth {
        x: 0,
        y: 0,
        c: [0; 3],
    };
}

/// The position of a vertex in 16 bits a coordinate, if it needs no clipping and fits.
fn corner16(v: &CachedVertex) -> Option<(i16, i16)> {
    if v.code & CLIP_PLANES != 0 {
        return None;
    }
    let (x, y) = (
        i16::try_from(v.screen.x).ok()?,
        i16::try_from(v.screen.y).ok()?,
    );
    (x != i16::MIN).then_some((x, y))
}

/// The front colour in 16 bits a channel (Q15 colours lie in `0..=2¹⁵`).
fn colour16(attrs: &[i32; 6]) -> [u16; 3] {
    [0, 1, 2].map(|i| attrs[i].clamp(0, 1 << 15) as u16)
}

/// A vertex with `(x, y, z)` on screen and front colour `c`, lit one-sided.
fn gouraud_cached(x: i16, y: i16, z: i32, c: [u16; 3]) -> CachedVertex {
    let c = c.map(i32::from);
    CachedVertex {
        screen: ScreenVertex {
            x: i32::from(x),
            y: i32::from(y),
            z,
            w: 0,
            attrs: [],
        },
        code: 0,
        attrs: [c[0], c[1], c[2], c[0], c[1], c[2]],
        ..CachedVertex::default()
    }
}

/// Whether a compact Gouraud form holds `config`'s draws.
fn gouraud_holds<C: Config>(config: &C, two_sided: bool) -> bool {
    let gouraud = config.unlit() || config.shading() == Shading::Gouraud;
    gouraud && !two_sided && config.interpolation() == Interpolation::Linear
}

impl FrameVertex for GouraudVertex {
    fn holds<C: Config>(config: &C, two_sided: bool) -> bool {
        gouraud_holds(config, two_sided)
    }
    #[inline(always)]
    fn pack(v: &CachedVertex) -> Self {
        let z = v.screen.z;
        match corner16(v) {
            Some((x, y)) if (0..1 << 22).contains(&z) => GouraudVertex {
                x,
                y,
                z_lo: z as u16,
                z_hi: (z >> 16) as u16,
                c: colour16(&v.attrs),
            },
            _ => GouraudVertex {
                z_hi: 1 << 15,
                ..GouraudVertex::default()
            },
        }
    }
    #[inline(always)]
    fn held(&self) -> bool {
        self.z_hi & 1 << 15 == 0
    }
    #[inline(always)]
    fn xy(&self) -> (i32, i32) {
        (i32::from(self.x), i32::from(self.y))
    }
    #[inline(always)]
    fn unpack(&self) -> CachedVertex {
        let z = i32::from(self.z_hi & 63) << 16 | i32::from(self.z_lo);
        gouraud_cached(self.x, self.y, z, self.c)
    }
    #[inline(always)]
    fn set_attrs(&mut self, attrs: &[i32; 6]) {
        self.c = colour16(attrs);
    }
    #[inline(always)]
    fn mark_unused(&mut self) {
        self.c[0] = UNUSED_C;
    }
    #[inline(always)]
    fn unused(&self) -> bool {
        self.c[0] == UNUSED_C
    }
}

impl FrameVertex for GouraudVertexNoDepth {
    fn holds<C: Config>(config: &C, two_sided: bool) -> bool {
        gouraud_holds(config, two_sided) && !config.depth_test()
    }
    #[inline(always)]
    fn pack(v: &CachedVertex) -> Self {
        match corner16(v) {
            Some((x, y)) => GouraudVertexNoDepth {
                x,
                y,
                c: colour16(&v.attrs),
            },
            None => GouraudVertexNoDepth {
                x: i16::MIN,
                ..GouraudVertexNoDepth::default()
            },
        }
    }
    #[inline(always)]
    fn held(&self) -> bool {
        self.x != i16::MIN
    }
    #[inline(always)]
    fn xy(&self) -> (i32, i32) {
        (i32::from(self.x), i32::from(self.y))
    }
    #[inline(always)]
    fn unpack(&self) -> CachedVertex {
        gouraud_cached(self.x, self.y, 0, self.c)
    }
    #[inline(always)]
    fn set_attrs(&mut self, attrs: &[i32; 6]) {
        self.c = colour16(attrs);
    }
    #[inline(always)]
    fn mark_unused(&mut self) {
        self.c[0] = UNUSED_C;
    }
    #[inline(always)]
    fn unused(&self) -> bool {
        self.c[0] == UNUSED_C
    }
}

/// A frame after the vertex stage, culling and binning: what every band is drawn from.
/// Read-only, so it may be shared by `&` between the cores that draw its bands.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'f, V> {
    mesh: Mesh<'f>,
    verts: &'f [V],
    /// `bands + 1` offsets into `entries` (band `b`'s triangles are
    /// `entries[starts[b]..starts[b + 1]]`), then the entries: triangle indices in mesh order
    /// within each band, bit 15 set for a back face.
    bins: &'f [u16],
    bands: u16,
    band_rows: u16,
    height: u16,
    stats: DrawStats,
}

/// Bit 15 of a bin entry: the triangle is back-facing.
const BACK: u16 = 1 << 15;

impl<V> Frame<'_, V> {
    /// The number of bands.
    pub fn bands(&self) -> u16 {
        self.bands
    }

    /// Rows per band (the last band may have fewer).
    pub fn band_rows(&self) -> u16 {
        self.band_rows
    }

    /// The rows of band `band`.
    pub fn rows(&self, band: u16) -> core::ops::Range<u16> {
        let start = band.saturating_mul(self.band_rows).min(self.height);
        start..start.saturating_add(self.band_rows).min(self.height)
    }

    /// What culling did: triangles submitted, rejected, culled, and binned (`rasterized`,
    /// counting a triangle that must be clipped once, in `clipped`, as well).
    pub fn stats(&self) -> DrawStats {
        self.stats
    }

    /// The triangles binned to band `band` (their first row is in it).
    fn binned(&self, band: u16) -> &[u16] {
        let b = usize::from(band);
        let n = usize::from(self.bands) + 1;
        let (Some(&s), Some(&e)) = (self.bins.get(b), self.bins.get(b + 1)) else {
            return &[];
        };
        self.bins
            .get(n + usize::from(s)..n + usize::from(e))
            .unwrap_or(&[])
    }
}

/// [`area2`], in 32 bits where 64-bit products are library calls and every corner lies in
/// `[0, 2^15)` (as the whole frame's culling takes it): the differences lie in
/// `(−2^15, 2^15)`, each product in `(−2^30, 2^30)`, their difference in `i32` (measured on
/// the M0: two calls of 37 instructions a triangle, some 70 000 for S1's 960).
#[inline(always)]
fn area(a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> i64 {
    if SLOW_MUL64 && ((a.0 | a.1 | b.0 | b.1 | c.0 | c.1) as u32) < 1 << 15 {
        let (d1x, d1y) = (b.0 - a.0, c.1 - a.1);
        let (d2x, d2y) = (c.0 - a.0, b.1 - a.1);
        return i64::from(d1x * d1y - d2x * d2y);
    }
    area2(a, b, c)
}

/// The sign of [`area`] (see [`sign_of`]), out of line: inlined beside the narrow one in
/// `classify`, its 64-bit registers pushed the culling loop's corners onto the stack (M4F).
#[inline(never)]
fn area_sign_wide(a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> i32 {
    sign_of(area(a, b, c))
}

/// [`area`] where the viewport takes the narrow guard band, in 32 bits on every target (as the
/// whole frame's culling takes it, `area_sign_narrow`): `classify` reads only the corners of
/// vertices that need no clipping, and those lie within ±2^13 subpixels, so that each product
/// of differences lies in (−2^28, 2^28) and the area in `i32`. Wrapping operations: cache
/// entries that no projection made give some sign, never a panic.
#[inline(always)]
fn area_narrow(a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> i32 {
    let (d1x, d1y) = (b.0.wrapping_sub(a.0), c.1.wrapping_sub(a.1));
    let (d2x, d2y) = (c.0.wrapping_sub(a.0), b.1.wrapping_sub(a.1));
    d1x.wrapping_mul(d1y).wrapping_sub(d2x.wrapping_mul(d2y))
}

/// The band of a row, `row / rows`, by a multiplication where division is a library call
/// (ARMv6-M: some 90 instructions, twice per visible triangle).
#[derive(Clone, Copy)]
struct BandOf {
    rows: u16,
    /// `⌈2^18 / rows⌉`.
    recip: u32,
}

impl BandOf {
    fn new(rows: u16) -> BandOf {
        let d = u32::from(rows.max(1));
        BandOf {
            rows,
            recip: (1u32 << 18).div_ceil(d),
        }
    }

    /// The band of row `row` (0 for a row above the image).
    #[inline(always)]
    fn of(&self, row: i32) -> u16 {
        let (r, d) = (row.max(0) as u32, u32::from(self.rows.max(1)));
        if !ARMV6M || r >= 1 << 14 {
            return (r / d) as u16;
        }
        // `recip = (2^18 + e) / d` with `0 ≤ e < d`, so `r · recip / 2^18` exceeds `r / d` by
        // less than `r / 2^18 < 1/16` (and `r · recip < 2^32`): the estimate is the quotient
        // or one more.
        let q = (r * self.recip) >> 18;
        (if q * d > r { q - 1 } else { q }) as u16
    }
}

/// One triangle carried from band to band by a [`BandWalker`].
#[derive(Clone, Copy, Debug)]
pub struct ActiveTriangle {
    tri: u16,
    next: u16,
    kind: Kind,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Gouraud shading, set up once.
    Gouraud(Walk<3>),
    /// Flat shading, set up once, with its colour in levels.
    Flat(Walk<0>, [u8; 3]),
    /// Drawn by the whole-frame path in every band up to row `end` (`clip`: from the mesh,
    /// through clipping).
    Redo { end: u16, clip: bool },
}

impl ActiveTriangle {
    /// An unused entry, to fill a walker's buffer with.
    pub const EMPTY: ActiveTriangle = ActiveTriangle {
        tri: 0,
        next: NIL,
        kind: Kind::Redo {
            end: 0,
            clip: false,
        },
    };
}

/// No entry.
const NIL: u16 = u16::MAX;

/// The state of one core drawing bands of a [`Frame`]: the triangles that continue below the
/// band last drawn, in mesh order, in a caller-provided buffer (at most 65 535 entries). A
/// triangle is set up in place in a free entry, so the buffer holds those carried from the
/// band above and one more, the triangle being set up.
pub struct BandWalker<'s> {
    slots: &'s mut [ActiveTriangle],
    head: u16,
    free: u16,
    used: u16,
    peak: u16,
    next_band: u16,
}

impl<'s> BandWalker<'s> {
    /// A walker holding up to `slots.len()` triangles at a time (carried between bands, or
    /// being set up).
    pub fn new(slots: &'s mut [ActiveTriangle]) -> Self {
        let n = slots.len().min(usize::from(NIL));
        let slots = &mut slots[..n];
        let mut w = BandWalker {
            slots,
            head: NIL,
            free: NIL,
            used: 0,
            peak: 0,
            next_band: 0,
        };
        w.reset();
        w
    }

    /// Forgets every triangle: the next band is walked from the frame's first.
    pub fn reset(&mut self) {
        let n = self.slots.len();
        for (i, s) in self.slots.iter_mut().enumerate() {
            s.next = if i + 1 < n { (i + 1) as u16 } else { NIL };
        }
        self.free = if n > 0 { 0 } else { NIL };
        self.head = NIL;
        self.used = 0;
        self.next_band = 0;
    }

    /// The most triangles held at once since the walker was made (those carried and the one
    /// being set up): the buffer a frame needs.
    pub fn peak(&self) -> usize {
        usize::from(self.peak)
    }

    fn slot(&mut self, i: u16) -> Option<&mut ActiveTriangle> {
        self.slots.get_mut(usize::from(i))
    }

    fn next_of(&self, i: u16) -> u16 {
        self.slots.get(usize::from(i)).map_or(NIL, |s| s.next)
    }

    fn set_next(&mut self, i: u16, next: u16) {
        if i == NIL {
            self.head = next;
        } else if let Some(s) = self.slot(i) {
            s.next = next;
        }
    }
}

/// Rows per batch of spans handed to the span writers: a band of 8 rows takes at most 8 of a
/// triangle's. The batch is cleared per piece, so it is small: 16 rows took a `memclr` call
/// a piece on the M0 (48 instructions). It is the piece's, not the band pass's: in the pass
/// it lies under the set-up's frame, where the 16 KiB firmware's stack peaks (16 rows there
/// raised the microbit's peak stack from 3 752 bytes to 3 784; bands of 60 rows then took
/// 1.2–2 % fewer instructions).
const BATCH: usize = 8;

/// Where a band's pass draws: the target, the depth (`None`: the pass only steps) and the
/// rows drawn.
struct Out<'a, 'd, T> {
    target: &'a mut T,
    depth: &'a mut DepthBuffer<'d>,
    width: i32,
    draw: bool,
}

impl<const L: usize, const K: usize, C: Config> Renderer<'_, L, K, C> {
    /// Prepares `mesh` to be drawn in bands of `band_rows` rows: the vertex stage into
    /// `cache`, culling, and the binning of the visible triangles into `bins`, which needs
    /// one entry per visible triangle and two per band, plus one. `Err` if `cache` or `bins`
    /// is too short (saying how long they must be), if `V` does not hold this renderer's
    /// draws ([`FrameVertex::holds`]: [`RenderError::VertexForm`]), or if `band_rows` is 0 or
    /// the mesh has more than 32 767 triangles ([`RenderError::Band`]).
    pub fn prepare_frame<'f, V: FrameVertex>(
        &self,
        mesh: Mesh<'f>,
        band_rows: u16,
        cache: &'f mut [V],
        bins: &'f mut [u16],
    ) -> Result<Frame<'f, V>, RenderError> {
        if !V::holds(&self.config, self.lighting.two_sided()) {
            return Err(RenderError::VertexForm);
        }
        let height = self.viewport.height;
        if band_rows == 0 || mesh.triangles().len() >= usize::from(BACK) {
            return Err(RenderError::Band);
        }
        let bands = height.div_ceil(band_rows);
        let n = mesh.positions().len();
        let given = cache.len();
        let Some(cache) = cache.get_mut(..n) else {
            return Err(RenderError::CacheTooSmall { needed: n, given });
        };
        // With Gouraud lighting, positions first and only the vertices of binned triangles
        // lit (as `process` does for the whole frame): the others are never read.
        let light_later = !self.config.unlit() && self.config.shading() == Shading::Gouraud;
        self.pack_vertices(mesh, cache, light_later);

        // Culling, and a count per band.
        let nb = usize::from(bands) + 1;
        let given = bins.len();
        let (starts, entries) = bins.split_at_mut(nb.min(given));
        starts.fill(0);
        let mut stats = DrawStats::default();
        let mut count = 0usize;
        let band_rows = BandOf::new(band_rows);
        // Once a frame, not once a triangle.
        let rule = self.facing_rule();
        for (t, tri) in mesh.triangles().iter().enumerate() {
            stats.triangles += 1;
            let Some((band, back)) = self.classify(cache, *tri, band_rows, rule, &mut stats) else {
                continue;
            };
            if let Some(e) = entries.get_mut(count) {
                *e = t as u16 | if back { BACK } else { 0 };
            }
            if let Some(s) = starts.get_mut(usize::from(band)) {
                *s += 1;
            }
            count += 1;
        }
        let needed = count + 2 * nb - 1;
        if needed > given {
            return Err(RenderError::BinsTooSmall { needed, given });
        }
        if light_later {
            self.light_binned(mesh, cache, &entries[..count]);
        }
        let verts: &'f [V] = cache;
        // Counts to offsets (`starts[b]`: the first entry of band `b`).
        let mut sum = 0u16;
        for s in starts.iter_mut() {
            let c = *s;
            *s = sum;
            sum += c;
        }
        // An in-place distribution by band (each entry moved once), then each band in mesh
        // order; `next[b]`: where band `b`'s next entry goes.
        let (entries, next) = entries.split_at_mut(count);
        next.get_mut(..nb - 1)
            .unwrap_or(&mut [])
            .copy_from_slice(&starts[..nb - 1]);
        let band_of = |e: u16| {
            let tri = mesh.triangles()[usize::from(e & !BACK)];
            self.band_of(verts, tri, band_rows)
        };
        for b in 0..nb - 1 {
            let end = usize::from(starts[b + 1]);
            let mut i = usize::from(next[b]);
            while i < end {
                let e = entries[i];
                let k = usize::from(band_of(e));
                if k == b {
                    i += 1;
                } else {
                    let j = usize::from(next[k]);
                    entries[i] = entries[j];
                    entries[j] = e;
                    next[k] += 1;
                }
            }
            next[b] = end as u16;
            entries[usize::from(starts[b])..end].sort_unstable_by_key(|e| e & !BACK);
        }
        let bins: &'f [u16] = bins;
        Ok(Frame {
            mesh,
            verts,
            bins: &bins[..count + nb],
            bands,
            band_rows: band_rows.rows,
            height,
            stats,
        })
    }

    /// The vertex stage of a prepared frame, into `cache`.
    // Out of line: the vertex stage's stack (lighting included) is then not part of the frame
    // that draws the bands.
    #[inline(never)]
    fn pack_vertices<V: FrameVertex>(&self, mesh: Mesh<'_>, cache: &mut [V], positions: bool) {
        let plan = VertexPlan::new(&self.modelview, &self.projection);
        if positions {
            for (c, &p) in cache.iter_mut().zip(mesh.positions()) {
                let (code, screen) = self.screen_of(self.eye_of(p.bits(), plan), plan);
                let v = CachedVertex {
                    screen,
                    code,
                    attrs: [0; 6],
                    ..CachedVertex::default()
                };
                *c = V::pack(&v);
                c.mark_unused();
            }
            return;
        }
        for ((c, &p), &nr) in cache.iter_mut().zip(mesh.positions()).zip(mesh.normals()) {
            *c = V::pack(&self.vertex(p, nr, plan));
        }
    }

    /// Lights the vertices of the binned triangles `entries` (their marks cleared first), and
    /// gives the others zero colours, as the vertex stage of [`Renderer::process`] does.
    #[inline(never)]
    fn light_binned<V: FrameVertex>(&self, mesh: Mesh<'_>, cache: &mut [V], entries: &[u16]) {
        for &e in entries {
            let Some(tri) = mesh.triangles().get(usize::from(e & !BACK)) else {
                continue;
            };
            for &i in tri {
                if let Some(v) = cache.get_mut(usize::from(i)) {
                    v.set_attrs(&[0; 6]);
                }
            }
        }
        let plan = VertexPlan::new(&self.modelview, &self.projection);
        let uses_eye = self.lighting.needs_position();
        for ((c, &p), &nr) in cache.iter_mut().zip(mesh.positions()).zip(mesh.normals()) {
            if c.unused() {
                c.set_attrs(&[0; 6]);
                continue;
            }
            let eye = if uses_eye {
                self.eye_of(p.bits(), plan)
            } else {
                crate::math::V3::ZERO
            };
            c.set_attrs(&self.attrs_of(eye, self.normals.apply(nr.bits())));
        }
    }

    /// Culls one triangle of a prepared frame: its band and whether it is back-facing, or
    /// `None` if nothing of it is drawn (counted in `stats`).
    #[inline(always)]
    fn classify<V: FrameVertex>(
        &self,
        verts: &[V],
        tri: [u16; 3],
        band_rows: BandOf,
        rule: FacingRule,
        stats: &mut DrawStats,
    ) -> Option<(u16, bool)> {
        // The vertices first, then their corners: with one `Option<Option<_>>` a corner, the
        // loop kept three validity flags and their values on the stack (M4F).
        let vert = |i: u16| verts.get(usize::from(i));
        let (Some(a), Some(b), Some(c)) = (vert(tri[0]), vert(tri[1]), vert(tri[2])) else {
            return None;
        };
        // One test for the three (`&`, not `&&`): the positions are read either way.
        if !(a.held() & b.held() & c.held()) {
            // Clipped (or rejected) by the whole-frame path, in every band.
            stats.clipped += 1;
            stats.rasterized += 1;
            return Some((0, false));
        }
        let (a, b, c) = (a.xy(), b.xy(), c.xy());
        let sign = if rule.narrow {
            area_narrow(a, b, c)
        } else {
            area_sign_wide(a, b, c)
        };
        let Some(back) = rule.facing(sign) else {
            stats.culled += 1;
            return None;
        };
        let (lo, hi) = self.row_span(a, b, c);
        let sub = self.viewport.sub_bits;
        let right = i32::from(self.viewport.width) << sub;
        let off_x = a.0.max(b.0).max(c.0) < 0 || a.0.min(b.0).min(c.0) > right;
        if lo >= hi || off_x {
            stats.rejected += 1;
            return None;
        }
        stats.rasterized += 1;
        Some((band_rows.of(lo), back))
    }

    /// The band of a binned triangle (as [`Renderer::classify`] found it).
    #[inline(always)]
    fn band_of<V: FrameVertex>(&self, verts: &[V], tri: [u16; 3], band_rows: BandOf) -> u16 {
        let corner = |i: u16| verts.get(usize::from(i)).and_then(|v| v.corner());
        match (corner(tri[0]), corner(tri[1]), corner(tri[2])) {
            (Some(a), Some(b), Some(c)) => band_rows.of(self.row_span(a, b, c).0),
            _ => 0,
        }
    }

    /// The rows a triangle's pixel centres lie in, within the image.
    fn row_span(&self, a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> (i32, i32) {
        let sub = self.viewport.sub_bits;
        let half = 1i32 << (sub - 1);
        let rows = |y: i32| -((half - y) >> sub);
        let lo = rows(a.1.min(b.1).min(c.1)).max(0);
        let hi = rows(a.1.max(b.1).max(c.1)).min(i32::from(self.viewport.height));
        (lo, hi)
    }

    /// Draws band `band` of `frame` into `target` (and `depth`, which the depth test needs:
    /// `None` draws without a depth buffer), continuing the triangles `walker` carries from
    /// the bands above. Both must hold the band's rows ([`Frame::rows`]), and every band must
    /// be drawn with the same renderer state and pixel format. A walker draws bands in
    /// increasing order, stepping the rows of any it skips; a band above the last one drawn
    /// starts the walk again from the top. `Err(RenderError::ActiveFull)` if a triangle is to be
    /// set up while every entry of the walker holds one carried from above (the band is then
    /// incomplete).
    pub fn draw_band<V: FrameVertex, T: Target>(
        &self,
        frame: &Frame<'_, V>,
        walker: &mut BandWalker<'_>,
        band: u16,
        target: &mut T,
        depth: Option<&mut DepthBuffer>,
    ) -> Result<(), RenderError> {
        if band >= frame.bands {
            return Err(RenderError::Band);
        }
        let rows = frame.rows(band);
        let holds = |r: core::ops::Range<u16>| r.start <= rows.start && rows.end <= r.end;
        let mut none = DepthBuffer::empty(target.width(), rows.clone());
        let depth = match depth {
            Some(d) if holds(d.rows()) => d,
            None if !self.config.depth_test() => &mut none,
            _ => return Err(RenderError::Band),
        };
        if !holds(target.rows()) {
            return Err(RenderError::Band);
        }
        if band < walker.next_band {
            walker.reset();
        }
        let width = i32::from(target.width().min(self.viewport.width));
        let mut out = Out {
            target,
            depth,
            width,
            draw: false,
        };
        for b in walker.next_band..=band {
            out.draw = b == band;
            self.band_pass(frame, walker, b, &mut out)?;
        }
        walker.next_band = band + 1;
        Ok(())
    }

    /// One band: the active triangles and the band's own, merged in mesh order.
    // Out of line, once per band: the caller's values (the frame's preparation among them)
    // then take none of the stack below it.
    #[inline(never)]
    fn band_pass<V: FrameVertex, T: Target>(
        &self,
        frame: &Frame<'_, V>,
        w: &mut BandWalker<'_>,
        band: u16,
        out: &mut Out<'_, '_, T>,
    ) -> Result<(), RenderError> {
        let rows = frame.rows(band);
        let rows = (i32::from(rows.start), i32::from(rows.end));
        let mut new = frame.binned(band).iter().copied().peekable();
        let (mut prev, mut cur) = (NIL, w.head);
        loop {
            let cur_tri = w.slots.get(usize::from(cur)).map(|s| s.tri);
            let take_new = match (new.peek(), cur_tri) {
                (Some(&e), Some(t)) => e & !BACK < t,
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (None, None) => break,
            };
            if take_new {
                let Some(e) = new.next() else { break };
                // Set up in a free slot, in place: no triangle is moved, and the stack holds
                // none. So a walker needs a free slot for every triangle it sets up.
                let s = w.free;
                let Some(slot) = w.slots.get_mut(usize::from(s)) else {
                    return Err(RenderError::ActiveFull {
                        given: w.slots.len(),
                    });
                };
                let next_free = slot.next;
                w.peak = w.peak.max(w.used + 1);
                let carried =
                    self.start::<V, T>(frame, e, slot) && !self.resume(frame, slot, rows, out);
                if !carried {
                    // Done within the band (or nothing to draw): the slot stays free.
                    slot.next = next_free;
                    continue;
                }
                // It continues below the band: the slot joins the list, before `cur`.
                slot.next = cur;
                w.free = next_free;
                w.set_next(prev, s);
                prev = s;
                w.used += 1;
            } else {
                let next = w.next_of(cur);
                let Some(a) = w.slots.get_mut(usize::from(cur)) else {
                    break;
                };
                if self.resume(frame, a, rows, out) {
                    w.set_next(prev, next);
                    let free = w.free;
                    if let Some(s) = w.slot(cur) {
                        s.next = free;
                    }
                    w.free = cur;
                    w.used -= 1;
                } else {
                    prev = cur;
                }
                cur = next;
            }
        }
        Ok(())
    }

    /// Sets up a binned triangle (`e`: its bin entry) in place into `slot`, in the levels of
    /// `T`'s pixels; `false` if it covers no row (`slot` then holds nothing of use: the caller
    /// keeps it free).
    #[inline(never)]
    fn start<V: FrameVertex, T: Target>(
        &self,
        frame: &Frame<'_, V>,
        e: u16,
        slot: &mut ActiveTriangle,
    ) -> bool {
        let t = e & !BACK;
        let back = e & BACK != 0;
        let Some(tri) = frame.mesh.triangles().get(usize::from(t)) else {
            return false;
        };
        let v = tri.map(|i| frame.verts.get(usize::from(i)).map(|v| v.unpack()));
        let (Some(a), Some(b), Some(c)) = (v[0], v[1], v[2]) else {
            return false;
        };
        let mut active = |kind| {
            *slot = ActiveTriangle {
                tri: t,
                next: NIL,
                kind,
            };
            true
        };
        let held = tri.map(|i| {
            frame
                .verts
                .get(usize::from(i))
                .is_some_and(|v| v.corner().is_some())
        });
        if held.contains(&false) {
            return active(Kind::Redo {
                end: frame.height,
                clip: true,
            });
        }
        let xy = |v: &CachedVertex| (v.screen.x, v.screen.y);
        let end = self.row_span(xy(&a), xy(&b), xy(&c)).1 as u16;
        let linear = self.config.interpolation() == Interpolation::Linear;
        let shading = if self.config.unlit() && self.config.shading() != Shading::Flat {
            Shading::Gouraud
        } else {
            self.config.shading()
        };
        let cfg = self.raster_cfg();
        let rows = (0, i64::from(frame.height));
        let s = [a.screen, b.screen, c.screen];
        match shading {
            Shading::Flat if linear => {
                let sh = self.flat_levels::<T::Pixel>([&a.attrs, &b.attrs, &c.attrs], back);
                if !matches!(slot.kind, Kind::Flat(..)) {
                    slot.kind = Kind::Flat(Walk::default(), sh);
                }
                let Kind::Flat(walk, lv) = &mut slot.kind else {
                    return false;
                };
                *lv = sh;
                (slot.tri, slot.next) = (t, NIL);
                setup_walk(&cfg, [&s[0], &s[1], &s[2]], rows, walk)
            }
            Shading::Gouraud if linear => {
                let flip = back && self.lighting.two_sided() && !self.config.unlit();
                let v = gouraud_vertices::<T::Pixel>(&s, &[a.attrs, b.attrs, c.attrs], flip);
                if !matches!(slot.kind, Kind::Gouraud(_)) {
                    slot.kind = Kind::Gouraud(Walk::default());
                }
                let Kind::Gouraud(walk) = &mut slot.kind else {
                    return false;
                };
                (slot.tri, slot.next) = (t, NIL);
                setup_walk(&cfg, [&v[0], &v[1], &v[2]], rows, walk)
            }
            _ => active(Kind::Redo { end, clip: false }),
        }
    }

    /// A flat triangle's colour in levels.
    // Out of line: the lighting's stack is then not taken by the other set-ups.
    #[inline(never)]
    fn flat_levels<P: crate::target::Pixel>(&self, attrs: [&[i32; 6]; 3], back: bool) -> [u8; 3] {
        self.flat_shade::<P>(attrs, back)
            .0
            .map(|l| l.min(255) as u8)
    }

    /// Walks a triangle over the rows `rows` (drawing them if `out.draw`); whether it is done.
    fn resume<V: FrameVertex, T: Target>(
        &self,
        frame: &Frame<'_, V>,
        a: &mut ActiveTriangle,
        rows: (i32, i32),
        out: &mut Out<'_, '_, T>,
    ) -> bool {
        let cfg = self.raster_cfg();
        let from = if out.draw { rows.0 } else { rows.1 };
        let t = a.tri;
        // The corners, for a walk entering its lower half (asked for once per triangle).
        let corners = || {
            let tri = frame.mesh.triangles().get(usize::from(t))?;
            let c = |i: u16| frame.verts.get(usize::from(i))?.corner();
            Some([c(tri[0])?, c(tri[1])?, c(tri[2])?])
        };
        let mut batch = [0u32; BATCH];
        match &mut a.kind {
            Kind::Gouraud(walk) => walk.walk(
                &cfg,
                (from, rows.1),
                out.width,
                out.target,
                out.depth,
                &Gouraud,
                &corners,
                &mut batch,
            ),
            Kind::Flat(walk, lv) => {
                let sh = Flat(lv.map(u32::from));
                walk.walk(
                    &cfg,
                    (from, rows.1),
                    out.width,
                    out.target,
                    out.depth,
                    &sh,
                    &corners,
                    &mut batch,
                )
            }
            Kind::Redo { end, clip } => {
                if out.draw {
                    self.redo(frame, a.tri, *clip, out);
                }
                i32::from(*end) <= rows.1
            }
        }
    }

    /// Draws a triangle by the whole-frame path, clipped to the band (`clip`: its vertices
    /// again from the mesh, since the frame's form does not hold them).
    // Out of line: its clipping stage's stack is then taken only by the triangles that need
    // it, not by every band.
    #[inline(never)]
    fn redo<V: FrameVertex, T: Target>(
        &self,
        frame: &Frame<'_, V>,
        t: u16,
        clip: bool,
        out: &mut Out<'_, '_, T>,
    ) {
        let Some(tri) = frame.mesh.triangles().get(usize::from(t)) else {
            return;
        };
        let idx = tri.map(usize::from);
        let p = frame.mesh.positions();
        let n = frame.mesh.normals();
        let (Some(pos), Some(nor)) = (
            idx.iter()
                .map(|&i| p.get(i))
                .collect::<Option<heapless::Vec<_, 3>>>(),
            idx.iter()
                .map(|&i| n.get(i))
                .collect::<Option<heapless::Vec<_, 3>>>(),
        ) else {
            return;
        };
        let v: [CachedVertex; 3] = if clip {
            let plan = VertexPlan::new(&self.modelview, &self.projection);
            core::array::from_fn(|k| self.vertex(*pos[k], *nor[k], plan))
        } else {
            let mut v = [CachedVertex::default(); 3];
            for k in 0..3 {
                match frame.verts.get(idx[k]) {
                    Some(c) => v[k] = c.unpack(),
                    None => return,
                }
            }
            v
        };
        let mut stats = DrawStats::default();
        self.draw_cached(
            [&v[0], &v[1], &v[2]],
            [pos[0], pos[1], pos[2]],
            [&v[0].attrs, &v[1].attrs, &v[2].attrs],
            out.target,
            out.depth,
            &mut stats,
        );
    }
}
