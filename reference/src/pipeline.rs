//! The f64 geometry stage: from a scene's inputs (model-view and projection matrices, the
//! viewport, mesh positions and normals, culling and front face) to the snapped screen
//! triangles that [`crate::raster::render`] consumes.
//!
//! Written from `docs/raster-model.md` and OpenGL's clipping rules, not from the library:
//! transform in f64, clip the triangle against the view volume's near and far planes
//! (`−w ≤ z ≤ w`, Sutherland–Hodgman in clip space, attributes interpolated linearly there as
//! GL does), project, snap every vertex of the clipped polygon to the subpixel grid
//! (`round(x·S)`), decide facing and culling from the snapped polygon's signed area, and split
//! it into a fan. Clipping against the side planes is left out: it changes no pixel centre
//! inside the window, since the window's pixel centres all lie within the side planes.
//!
//! Besides the snapped polygon each [`Polygon`] keeps its unsnapped window corners, so that a
//! comparison can tell a pixel whose centre lies within a stated distance of the ideal edge
//! (where two correct snappings may disagree) from one that no snapping explains.

use crate::raster::{signed_area, ClippedCorners, RefTriangle, RefVertex};
use crate::transform::{mul_vec, normal_matrix, Mat4};
use crate::{normalize, sub, Vec3};

/// Which faces are discarded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Draw both.
    None,
    /// Discard back faces.
    Back,
    /// Discard front faces.
    Front,
}

/// Which winding, seen in window coordinates with y up, is the front.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrontFace {
    /// Counter-clockwise (OpenGL's default).
    Ccw,
    /// Clockwise.
    Cw,
}

/// Everything of a scene but its mesh and lighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Model-view matrix.
    pub modelview: Mat4,
    /// Projection matrix.
    pub projection: Mat4,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// Subpixel bits `b` (`S = 2^b`).
    pub subpixel_bits: u32,
    /// Culling.
    pub cull: Cull,
    /// Front-face winding.
    pub front_face: FrontFace,
}

/// One vertex of a clipped polygon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position.
    pub clip: [f64; 4],
    /// Eye-space position.
    pub eye: Vec3,
    /// Eye-space normal (interpolated, not renormalized).
    pub normal: Vec3,
    /// Weights of the mesh triangle's three corners (a corner has a unit weight).
    pub weights: [f64; 3],
}

/// A mesh triangle after clipping, projection and snapping.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Index of the mesh triangle.
    pub source: usize,
    /// Unsnapped window corners in subpixels (`x·S`, `y·S`, y down).
    pub ideal: Vec<[f64; 2]>,
    /// Snapped corners in subpixels.
    pub snapped: Vec<(i64, i64)>,
    /// Per corner, its weights of the mesh triangle's three corners (a corner of the mesh
    /// triangle has a unit weight; a corner made by clipping, the mix at the crossing).
    pub weights: Vec<[f64; 3]>,
    /// Whether a snapped corner's `x·S` or `y·S` lay within `1e-9` of a rounding tie.
    pub tie: bool,
    /// Whether it is back-facing.
    pub back_facing: bool,
    /// Whether culling (or a zero snapped area) discards it: it covers nothing, but its
    /// ideal edges still bound where a snapping that kept it may draw.
    pub culled: bool,
    /// The fan `0, i, i+1` of the snapped polygon, each piece for the raster reference.
    pub triangles: Vec<RefTriangle>,
}

/// The homogeneous distance to the near plane (`z + w ≥ 0` inside) or the far plane
/// (`w − z ≥ 0`).
fn plane_distance(v: &ClipVertex, far: bool) -> f64 {
    if far {
        v.clip[3] - v.clip[2]
    } else {
        v.clip[2] + v.clip[3]
    }
}

fn lerp(a: &ClipVertex, b: &ClipVertex, t: f64) -> ClipVertex {
    let l = |x: f64, y: f64| x + t * (y - x);
    ClipVertex {
        clip: core::array::from_fn(|i| l(a.clip[i], b.clip[i])),
        eye: core::array::from_fn(|i| l(a.eye[i], b.eye[i])),
        normal: core::array::from_fn(|i| l(a.normal[i], b.normal[i])),
        weights: core::array::from_fn(|i| l(a.weights[i], b.weights[i])),
    }
}

/// Sutherland–Hodgman against one plane: keeps the part with distance `≥ 0`.
fn clip_plane(poly: &[ClipVertex], far: bool) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (i, a) in poly.iter().enumerate() {
        let b = &poly[(i + 1) % poly.len()];
        let (da, db) = (plane_distance(a, far), plane_distance(b, far));
        if da >= 0.0 {
            out.push(*a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(lerp(a, b, da / (da - db)));
        }
    }
    out
}

/// Clips a clip-space triangle to `−w ≤ z ≤ w`; empty if nothing is left.
pub fn clip_near_far(tri: [ClipVertex; 3]) -> Vec<ClipVertex> {
    let near = clip_plane(&tri, false);
    if near.len() < 3 {
        return Vec::new();
    }
    let both = clip_plane(&near, true);
    if both.len() < 3 {
        return Vec::new();
    }
    both
}

/// `floor(v + 1/2)`, and whether `v` was within `1e-9` of a tie.
fn snap(v: f64) -> (i64, bool) {
    let r = (v + 0.5).floor();
    (r as i64, ((v - v.floor()) - 0.5).abs() < 1e-9)
}

/// Twice the signed area of a snapped polygon, y down (the document's `A` for a triangle).
pub fn polygon_area(p: &[(i64, i64)]) -> i128 {
    let mut a = 0i128;
    for i in 1..p.len().saturating_sub(1) {
        a += i128::from(signed_area(&[p[0], p[i], p[i + 1]]));
    }
    a
}

/// Whether a polygon of signed area `a` (y down) faces back: counter-clockwise with y up is
/// `a < 0` with y down.
fn back_facing(a: i128, front: FrontFace) -> bool {
    match front {
        FrontFace::Ccw => a > 0,
        FrontFace::Cw => a < 0,
    }
}

/// The triangles of a mesh (`positions`, `normals` per vertex, `triangles` of indices) under
/// `view`, in mesh order: clipped, projected, snapped, and marked culled where culling or a
/// zero snapped area discards them. Triangles wholly outside the near/far slab or with a
/// clipped corner at `w ≤ 0` are left out.
pub fn polygons(
    view: &View,
    positions: &[Vec3],
    normals: &[Vec3],
    triangles: &[[usize; 3]],
) -> Vec<Polygon> {
    let s = f64::from(1u32 << view.subpixel_bits);
    let nm = normal_matrix(&view.modelview);
    let vertex = |i: usize| {
        let p = positions[i];
        let e = mul_vec(&view.modelview, [p[0], p[1], p[2], 1.0]);
        let eye = [e[0], e[1], e[2]];
        let n = normals.get(i).copied().unwrap_or([0.0; 3]);
        let normal = normalize(core::array::from_fn(|r| {
            nm[r][0] * n[0] + nm[r][1] * n[1] + nm[r][2] * n[2]
        }));
        ClipVertex {
            clip: mul_vec(&view.projection, e),
            eye,
            normal,
            weights: [0.0; 3],
        }
    };
    let (w, h) = (view.width as f64, view.height as f64);
    let mut out = Vec::new();
    for (source, t) in triangles.iter().enumerate() {
        let mut corners = t.map(vertex);
        for (k, c) in corners.iter_mut().enumerate() {
            c.weights[k] = 1.0;
        }
        let poly = clip_near_far(corners);
        if poly.len() < 3 || poly.iter().any(|v| v.clip[3] <= 0.0) {
            continue;
        }
        let mut ideal = Vec::with_capacity(poly.len());
        let mut snapped = Vec::with_capacity(poly.len());
        let mut tie = false;
        let mut verts = Vec::with_capacity(poly.len());
        let mut weights = Vec::with_capacity(poly.len());
        for v in &poly {
            let [x, y, z, cw] = v.clip;
            let wx = (x / cw + 1.0) * w / 2.0 * s;
            let wy = (1.0 - y / cw) * h / 2.0 * s;
            let ((sx, tx), (sy, ty)) = (snap(wx), snap(wy));
            tie |= tx || ty;
            ideal.push([wx, wy]);
            weights.push(v.weights);
            snapped.push((sx, sy));
            verts.push(RefVertex {
                sx,
                sy,
                z: (z / cw + 1.0) / 2.0,
                inv_w: 1.0 / cw,
                eye: v.eye,
                normal: v.normal,
            });
        }
        let (back, culled) = facing(view, &snapped);
        // Flat shading: the face normal of the eye-space triangle at the provoking (last)
        // vertex, as the scenes configure the library (`FlatNormal::Face`).
        let (e0, e1, e2) = (corners[0].eye, corners[1].eye, corners[2].eye);
        let (d1, d2) = (sub(e1, e0), sub(e2, e0));
        let face = normalize([
            d1[1] * d2[2] - d1[2] * d2[1],
            d1[2] * d2[0] - d1[0] * d2[2],
            d1[0] * d2[1] - d1[1] * d2[0],
        ]);
        let triangles = (1..verts.len() - 1)
            .map(|i| RefTriangle {
                v: [verts[0], verts[i], verts[i + 1]],
                flat: (e2, face),
                back_facing: back,
                gouraud: Some(ClippedCorners {
                    corners: corners.map(|c| (c.eye, c.normal)),
                    weights: [weights[0], weights[i], weights[i + 1]],
                }),
            })
            .collect();
        out.push(Polygon {
            source,
            ideal,
            snapped,
            weights,
            tie,
            back_facing: back,
            culled,
            triangles,
        });
    }
    out
}

impl Polygon {
    /// Corner `i` as the fan's triangles carry it (its snapped position, depth, `1/w`, eye
    /// position and normal).
    pub fn corner(&self, i: usize) -> Option<&RefVertex> {
        match i {
            0 => self.triangles.first().map(|t| &t.v[0]),
            _ => self
                .triangles
                .get(i - 1)
                .map(|t| &t.v[1])
                .or_else(|| self.triangles.get(i - 2).map(|t| &t.v[2])),
        }
    }
}

/// Facing of a snapped polygon and whether culling (or a zero area) discards it.
fn facing(view: &View, snapped: &[(i64, i64)]) -> (bool, bool) {
    let area = polygon_area(snapped);
    let back = back_facing(area, view.front_face);
    let culled = area == 0
        || match view.cull {
            Cull::None => false,
            Cull::Back => back,
            Cull::Front => !back,
        };
    (back, culled)
}

/// `p` with some corners snapped to other grid points: `snap(i)` gives corner `i`'s new
/// snapped position, or `None` to keep it. Facing, culling and the fan's vertices follow from
/// the new corners as [`polygons`] derives them.
///
/// For a comparison with a pipeline whose fixed-point transform may round a corner that lies
/// within a fraction of a subpixel of a rounding tie the other way: the caller decides which
/// snappings are legitimate (within half a subpixel of [`Polygon::ideal`] and the pipeline's
/// stated precision).
pub fn resnap(
    view: &View,
    p: &Polygon,
    mut snap: impl FnMut(usize) -> Option<(i64, i64)>,
) -> Polygon {
    let mut q = p.clone();
    for (i, c) in q.snapped.iter_mut().enumerate() {
        if let Some(s) = snap(i) {
            *c = s;
        }
    }
    let (back, culled) = facing(view, &q.snapped);
    q.back_facing = back;
    q.culled = culled;
    for (i, t) in q.triangles.iter_mut().enumerate() {
        // The fan `0, i + 1, i + 2`.
        for (v, k) in t.v.iter_mut().zip([0, i + 1, i + 2]) {
            (v.sx, v.sy) = q.snapped[k];
        }
        t.back_facing = back;
    }
    q
}

/// Distance from `p` to the segment `a b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    (qx * qx + qy * qy).sqrt()
}

/// Coverage of `polys` per pixel of the view's image (how many of those not culled cover each
/// pixel, row-major), and per pixel the distance in subpixels from its centre to the nearest
/// ideal (unsnapped) edge of any polygon, culled ones included, for the pixels within `reach` of some polygon's bounding box (infinity
/// elsewhere): where two snappings, each moving a corner by less than that distance, may
/// disagree.
pub fn coverage(view: &View, polys: &[Polygon], reach: f64) -> (Vec<u32>, Vec<f64>) {
    let s = 1i64 << view.subpixel_bits;
    let (w, h) = (view.width, view.height);
    let mut counts = vec![0u32; w * h];
    let mut dist = vec![f64::INFINITY; w * h];
    // Pixels whose centre `S·p + S/2` can lie in `lo..=hi` (subpixels), within the image.
    let pixel_range = |lo: f64, hi: f64, n: usize| {
        let first = (lo / s as f64 - 0.5).floor().max(0.0) as i64;
        let last = (hi / s as f64 - 0.5).ceil().min(n as f64 - 1.0) as i64;
        first..=last
    };
    for p in polys {
        let min = |k: usize| p.ideal.iter().map(|c| c[k]).fold(f64::INFINITY, f64::min);
        let max = |k: usize| {
            p.ideal
                .iter()
                .map(|c| c[k])
                .fold(f64::NEG_INFINITY, f64::max)
        };
        // The snapped corners lie within a subpixel of the ideal ones.
        let xr = pixel_range(min(0) - reach - 1.0, max(0) + reach + 1.0, w);
        for py in pixel_range(min(1) - reach - 1.0, max(1) + reach + 1.0, h) {
            for px in xr.clone() {
                let i = py as usize * w + px as usize;
                for t in p.triangles.iter().filter(|_| !p.culled) {
                    let v = t.v.map(|v| (v.sx, v.sy));
                    if crate::raster::covers(&v, px, py, s) {
                        counts[i] += 1;
                    }
                }
                let c = [(px * s + s / 2) as f64, (py * s + s / 2) as f64];
                let n = p.ideal.len();
                for k in 0..n {
                    let d = segment_distance(c, p.ideal[k], p.ideal[(k + 1) % n]);
                    dist[i] = dist[i].min(d);
                }
            }
        }
    }
    (counts, dist)
}

/// Per pixel of the view's image, the indices (into `polys`) of the polygons with an ideal
/// edge within `band` subpixels of its centre: the polygons whose coverage of that pixel two
/// correct snappings may decide differently.
pub fn near_edges(view: &View, polys: &[Polygon], band: f64) -> Vec<Vec<usize>> {
    let s = f64::from(1u32 << view.subpixel_bits);
    let (w, h) = (view.width, view.height);
    let mut out = vec![Vec::new(); w * h];
    let pixel_range = |lo: f64, hi: f64, n: usize| {
        let first = (lo / s - 0.5).floor().max(0.0) as i64;
        let last = (hi / s - 0.5).ceil().min(n as f64 - 1.0) as i64;
        first..=last
    };
    for (k, p) in polys.iter().enumerate() {
        let n = p.ideal.len();
        for e in 0..n {
            let (a, b) = (p.ideal[e], p.ideal[(e + 1) % n]);
            let xr = pixel_range(a[0].min(b[0]) - band, a[0].max(b[0]) + band, w);
            for py in pixel_range(a[1].min(b[1]) - band, a[1].max(b[1]) + band, h) {
                for px in xr.clone() {
                    let c = [px as f64 * s + s / 2.0, py as f64 * s + s / 2.0];
                    let i = py as usize * w + px as usize;
                    if segment_distance(c, a, b) <= band && out[i].last() != Some(&k) {
                        out[i].push(k);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
