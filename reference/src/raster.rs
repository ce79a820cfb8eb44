//! The f64 reference renderer of `docs/raster-model.md`.
//!
//! Coverage is decided exactly in integers (top-left rule), exactly as the document states;
//! barycentric weights, depth and colour are then computed in plain `f64`. Instead of a depth
//! buffer the renderer records *every* fragment of every pixel in draw order
//! ([`Image::fragments`]); [`Image::visible`] applies the document's depth test afterwards.
//! This lets a caller inspect ties and near-ties instead of seeing one winner only.

use crate::{shade, to_u8, Light, Material, Model, Rgb, Vec3};

/// One vertex of a screen-space triangle, as the reference renderer consumes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefVertex {
    /// Window x in subpixels (`round(x·S)`), growing to the right.
    pub sx: i64,
    /// Window y in subpixels (`round(y·S)`), growing **downwards** (row 0 at the top).
    pub sy: i64,
    /// Window depth `(z_ndc + 1)/2`, nominally in \[0, 1\].
    pub z: f64,
    /// `1/w_clip`, used by perspective-correct interpolation (expected to be positive).
    pub inv_w: f64,
    /// Eye-space position (for lighting).
    pub eye: Vec3,
    /// Eye-space normal (any length; [`shade`] normalizes it).
    pub normal: Vec3,
}

/// A screen-space triangle with everything the shading modes need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefTriangle {
    /// The three vertices, in the order the pipeline produced them.
    pub v: [RefVertex; 3],
    /// Eye position and normal for flat shading.
    pub flat: (Vec3, Vec3),
    /// Facing flag passed to [`shade`] (two-sided lighting).
    pub back_facing: bool,
    /// For a piece of a clipped triangle: where Gouraud shading lights it. `None` lights
    /// each vertex at its own eye position and normal.
    pub gouraud: Option<ClippedCorners>,
}

/// The lit corners of the mesh triangle a clipped piece comes from: Gouraud shading lights
/// the mesh triangle's corners and a vertex made by clipping takes the mix of their clamped
/// colours (as OpenGL interpolates colours when it clips), not the lighting at its own
/// interpolated position and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClippedCorners {
    /// Eye position and normal of each corner of the mesh triangle.
    pub corners: [(Vec3, Vec3); 3],
    /// Per vertex of the piece, its weights of those corners (summing to 1).
    pub weights: [[f64; 3]; 3],
}

/// Shading mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// One lighting evaluation per triangle, at [`RefTriangle::flat`].
    Flat,
    /// Lighting per vertex, clamped colours interpolated.
    Gouraud,
    /// Eye position and normal interpolated, lighting per pixel.
    Phong,
}

/// Render parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Image width `W` in pixels.
    pub width: usize,
    /// Image height `H` in pixels.
    pub height: usize,
    /// Subpixel steps per pixel `S` (e.g. 16).
    pub subpixel: i64,
    /// Shading mode.
    pub mode: Mode,
    /// Perspective-correct (`true`) or screen-space linear (`false`) attribute interpolation.
    /// Depth is always screen-space linear.
    pub perspective: bool,
}

/// One fragment: a covered pixel of one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// Index of the triangle in the slice passed to [`render`].
    pub tri: usize,
    /// Window depth `Σ λi·zi` at the pixel centre.
    pub z: f64,
    /// Colour, each channel clamped to \[0, 1\].
    pub color: Rgb,
}

/// The rendered image: all fragments of every pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Every fragment per pixel in draw order, row-major (`py * width + px`).
    pub fragments: Vec<Vec<Fragment>>,
}

impl Image {
    /// An image with no fragments.
    fn empty(width: usize, height: usize) -> Self {
        Image {
            width,
            height,
            fragments: vec![Vec::new(); width * height],
        }
    }

    /// All fragments of pixel `(px, py)` in draw order. Panics if the pixel is outside.
    pub fn pixel(&self, px: usize, py: usize) -> &[Fragment] {
        assert!(
            px < self.width && py < self.height,
            "pixel ({px}, {py}) outside {}x{}",
            self.width,
            self.height
        );
        &self.fragments[py * self.width + px]
    }

    /// The visible fragment: smallest z, the earliest on exact ties (strict less-than depth
    /// test). None if uncovered.
    ///
    /// As in the document, the depth buffer starts at the far value 1 and a fragment is
    /// written only if its depth is strictly less than the stored one, so a fragment with
    /// `z >= 1` (or NaN) is never visible.
    pub fn visible(&self, px: usize, py: usize) -> Option<&Fragment> {
        let mut stored = 1.0;
        let mut best = None;
        for f in self.pixel(px, py) {
            if f.z < stored {
                stored = f.z;
                best = Some(f);
            }
        }
        best
    }

    /// `to_u8` of the visible fragment's colour; None if no fragment is visible.
    pub fn rgb8(&self, px: usize, py: usize) -> Option<[u8; 3]> {
        self.visible(px, py).map(|f| to_u8(f.color))
    }

    /// How many fragments (of any depth) pixel `(px, py)` received.
    pub fn coverage_count(&self, px: usize, py: usize) -> usize {
        self.pixel(px, py).len()
    }
}

/// Edge function of edge `a → b` at point `p` (exact): `(bx−ax)(py−ay) − (by−ay)(px−ax)`.
fn edge(a: (i64, i64), b: (i64, i64), p: (i64, i64)) -> i128 {
    let (ax, ay) = (i128::from(a.0), i128::from(a.1));
    let (bx, by) = (i128::from(b.0), i128::from(b.1));
    let (px, py) = (i128::from(p.0), i128::from(p.1));
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

/// A *left* edge has `dy < 0`, a *top* edge `dy = 0, dx > 0`.
fn is_top_left(a: (i64, i64), b: (i64, i64)) -> bool {
    let dx = b.0 - a.0;
    let dy = b.1 - a.1;
    dy < 0 || (dy == 0 && dx > 0)
}

/// The document's inclusion test for one edge value.
fn inside(e: i128, a: (i64, i64), b: (i64, i64)) -> bool {
    e > 0 || (e == 0 && is_top_left(a, b))
}

/// Twice the signed area in i128 (never overflows for i64 inputs).
fn area2(v: &[(i64, i64); 3]) -> i128 {
    edge(v[0], v[1], v[2])
}

/// Twice the signed area A (y down) of the subpixel triangle:
/// `A = (x1 − x0)(y2 − y0) − (x2 − x0)(y1 − y0)`.
///
/// Panics if the value does not fit in an i64.
pub fn signed_area(v: &[(i64, i64); 3]) -> i64 {
    i64::try_from(area2(v)).expect("signed area overflows i64")
}

/// The vertex order used for coverage: `[0, 1, 2]` if `A > 0`, `[0, 2, 1]` if `A < 0`, None
/// if the triangle is degenerate.
fn coverage_order(v: &[(i64, i64); 3]) -> Option<[usize; 3]> {
    match area2(v) {
        0 => None,
        a if a < 0 => Some([0, 2, 1]),
        _ => Some([0, 1, 2]),
    }
}

/// The subpixel centre of pixel `(px, py)`: `(S·px + S/2, S·py + S/2)`.
fn centre(px: i64, py: i64, subpixel: i64) -> (i64, i64) {
    (subpixel * px + subpixel / 2, subpixel * py + subpixel / 2)
}

/// For a triangle already in coverage order (`A > 0`): the edge values `[E12, E20, E01]` at
/// `p` if `p` is covered.
fn covered_edges(w: &[(i64, i64); 3], p: (i64, i64)) -> Option<[i128; 3]> {
    let e01 = edge(w[0], w[1], p);
    let e12 = edge(w[1], w[2], p);
    let e20 = edge(w[2], w[0], p);
    if inside(e01, w[0], w[1]) && inside(e12, w[1], w[2]) && inside(e20, w[2], w[0]) {
        Some([e12, e20, e01])
    } else {
        None
    }
}

/// Exact integer coverage test of one pixel (top-left rule), as in the doc.
///
/// `v` are the subpixel vertex coordinates (any winding), `(px, py)` the pixel (its centre is
/// `(S·px + S/2, S·py + S/2)`), `subpixel` is `S`. A degenerate triangle (`A = 0`) covers
/// nothing.
pub fn covers(v: &[(i64, i64); 3], px: i64, py: i64, subpixel: i64) -> bool {
    match coverage_order(v) {
        None => false,
        Some(o) => {
            let w = [v[o[0]], v[o[1]], v[o[2]]];
            covered_edges(&w, centre(px, py, subpixel)).is_some()
        }
    }
}

/// `Σ wi·ai` for 3-vectors.
fn blend(w: [f64; 3], a: [Vec3; 3]) -> Vec3 {
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        *o = w[0] * a[0][c] + w[1] * a[1][c] + w[2] * a[2][c];
    }
    out
}

/// Clamp each channel to \[0, 1\].
fn clamp01(c: Rgb) -> Rgb {
    [
        c[0].clamp(0.0, 1.0),
        c[1].clamp(0.0, 1.0),
        c[2].clamp(0.0, 1.0),
    ]
}

/// The smallest integer `px` with `S·px + S/2 >= lo`.
fn first_centre_at_or_after(lo: i64, subpixel: i64) -> i64 {
    let d = lo - subpixel / 2;
    -((-d).div_euclid(subpixel))
}

/// The largest integer `px` with `S·px + S/2 <= hi`.
fn last_centre_at_or_before(hi: i64, subpixel: i64) -> i64 {
    (hi - subpixel / 2).div_euclid(subpixel)
}

/// The pixel index range `lo..=hi` clipped to `0..n`, or None if empty.
fn clip_range(lo: i64, hi: i64, n: usize) -> Option<(usize, usize)> {
    let n = i64::try_from(n).ok()?;
    let lo = lo.max(0);
    let hi = hi.min(n - 1);
    if n == 0 || lo > hi {
        None
    } else {
        Some((lo as usize, hi as usize))
    }
}

/// Render `tris` in order per `docs/raster-model.md`, recording every fragment.
///
/// For each triangle, each pixel of its bounding box (clipped to the image) whose centre is
/// covered gets a fragment with
/// - barycentrics `λ0 = E12/A, λ1 = E20/A, λ2 = E01/A` (vertices and their attributes in
///   coverage order, i.e. `v1`/`v2` swapped when `A < 0`),
/// - depth `Σ λi·zi` (always screen-space linear),
/// - the colour of [`Params::mode`]: flat (one [`shade`] per triangle at
///   [`RefTriangle::flat`]), Gouraud (clamped vertex colours interpolated) or Phong (eye
///   position and normal interpolated, [`shade`] per pixel), where interpolation weights are
///   `λi` or, with [`Params::perspective`], `λi·inv_wi / Σ λj·inv_wj`.
///
/// `shade` is always called with bias 0 and the triangle's `back_facing` flag.
/// `params.subpixel` must be positive.
pub fn render(
    params: &Params,
    model: &Model,
    lights: &[Light],
    material: &Material,
    tris: &[RefTriangle],
) -> Image {
    render_biased(params, model, lights, material, tris, 0.0)
}

/// [`render`] with [`shade`]'s `bias`: the spot cutoff and the specular gate shifted by
/// `bias`, so that a caller can accept either side of the two discontinuities.
pub fn render_biased(
    params: &Params,
    model: &Model,
    lights: &[Light],
    material: &Material,
    tris: &[RefTriangle],
    bias: f64,
) -> Image {
    assert!(params.subpixel > 0, "subpixel must be positive");
    let s = params.subpixel;
    let mut image = Image::empty(params.width, params.height);

    for (index, tri) in tris.iter().enumerate() {
        let pos = [
            (tri.v[0].sx, tri.v[0].sy),
            (tri.v[1].sx, tri.v[1].sy),
            (tri.v[2].sx, tri.v[2].sy),
        ];
        let Some(order) = coverage_order(&pos) else {
            continue;
        };
        // Vertices (positions and attributes together) in coverage order.
        let vs = [tri.v[order[0]], tri.v[order[1]], tri.v[order[2]]];
        let w = [pos[order[0]], pos[order[1]], pos[order[2]]];
        let a = area2(&w) as f64;

        let flat_color = match params.mode {
            Mode::Flat => shade(
                model,
                lights,
                material,
                tri.flat.0,
                tri.flat.1,
                tri.back_facing,
                bias,
            ),
            _ => [0.0; 3],
        };
        let lit = |(eye, normal): (Vec3, Vec3)| {
            clamp01(shade(
                model,
                lights,
                material,
                eye,
                normal,
                tri.back_facing,
                bias,
            ))
        };
        let vertex_colors = match (params.mode, tri.gouraud) {
            (Mode::Gouraud, None) => vs.map(|v| lit((v.eye, v.normal))),
            (Mode::Gouraud, Some(g)) => {
                let c = g.corners.map(lit);
                order.map(|i| blend(g.weights[i], c))
            }
            _ => [[0.0; 3]; 3],
        };

        let min_x = w.iter().map(|p| p.0).min().unwrap();
        let max_x = w.iter().map(|p| p.0).max().unwrap();
        let min_y = w.iter().map(|p| p.1).min().unwrap();
        let max_y = w.iter().map(|p| p.1).max().unwrap();
        let Some((x0, x1)) = clip_range(
            first_centre_at_or_after(min_x, s),
            last_centre_at_or_before(max_x, s),
            params.width,
        ) else {
            continue;
        };
        let Some((y0, y1)) = clip_range(
            first_centre_at_or_after(min_y, s),
            last_centre_at_or_before(max_y, s),
            params.height,
        ) else {
            continue;
        };

        for py in y0..=y1 {
            for px in x0..=x1 {
                let p = centre(px as i64, py as i64, s);
                let Some(e) = covered_edges(&w, p) else {
                    continue;
                };
                let lambda = [e[0] as f64 / a, e[1] as f64 / a, e[2] as f64 / a];
                let z = lambda[0] * vs[0].z + lambda[1] * vs[1].z + lambda[2] * vs[2].z;
                let weights = if params.perspective {
                    let q = [
                        lambda[0] * vs[0].inv_w,
                        lambda[1] * vs[1].inv_w,
                        lambda[2] * vs[2].inv_w,
                    ];
                    let sum = q[0] + q[1] + q[2];
                    [q[0] / sum, q[1] / sum, q[2] / sum]
                } else {
                    lambda
                };
                let color = match params.mode {
                    Mode::Flat => flat_color,
                    Mode::Gouraud => blend(weights, vertex_colors),
                    Mode::Phong => {
                        let eye = blend(weights, vs.map(|v| v.eye));
                        let normal = blend(weights, vs.map(|v| v.normal));
                        shade(model, lights, material, eye, normal, tri.back_facing, bias)
                    }
                };
                image.fragments[py * params.width + px].push(Fragment {
                    tri: index,
                    z,
                    color: clamp01(color),
                });
            }
        }
    }
    image
}

/// The fragment `tri` would give pixel `(px, py)` if it covered it: the barycentric weights
/// of the pixel centre extrapolated past the triangle's edges, then depth and colour as in
/// [`render_biased`]. Also returns the smallest weight (negative outside). None for a
/// degenerate triangle.
///
/// For comparisons at the edges where two snappings of the same triangle disagree on
/// coverage: the colour a snapping that covers the pixel would give it.
#[allow(clippy::too_many_arguments)]
pub fn extrapolate(
    params: &Params,
    model: &Model,
    lights: &[Light],
    material: &Material,
    tri: &RefTriangle,
    (px, py): (i64, i64),
    bias: f64,
) -> Option<(f64, Fragment)> {
    let pos = tri.v.map(|v| (v.sx, v.sy));
    let order = coverage_order(&pos)?;
    let w = order.map(|i| pos[i]);
    let vs = order.map(|i| tri.v[i]);
    let a = area2(&w) as f64;
    let p = centre(px, py, params.subpixel);
    let e = [
        edge(w[1], w[2], p),
        edge(w[2], w[0], p),
        edge(w[0], w[1], p),
    ];
    let lambda = e.map(|x| x as f64 / a);
    let z = (0..3).map(|i| lambda[i] * vs[i].z).sum();
    let weights = if params.perspective {
        let q: [f64; 3] = core::array::from_fn(|i| lambda[i] * vs[i].inv_w);
        let sum = q[0] + q[1] + q[2];
        q.map(|x| x / sum)
    } else {
        lambda
    };
    let lit = |(eye, normal): (Vec3, Vec3)| {
        clamp01(shade(
            model,
            lights,
            material,
            eye,
            normal,
            tri.back_facing,
            bias,
        ))
    };
    let color = match (params.mode, tri.gouraud) {
        (Mode::Flat, _) => lit(tri.flat),
        (Mode::Gouraud, None) => blend(weights, vs.map(|v| lit((v.eye, v.normal)))),
        (Mode::Gouraud, Some(g)) => {
            let c = g.corners.map(lit);
            blend(weights, order.map(|i| blend(g.weights[i], c)))
        }
        (Mode::Phong, _) => lit((
            blend(weights, vs.map(|v| v.eye)),
            blend(weights, vs.map(|v| v.normal)),
        )),
    };
    let min = lambda.iter().copied().fold(f64::INFINITY, f64::min);
    Some((
        min,
        Fragment {
            tri: usize::MAX,
            z,
            color: clamp01(color),
        },
    ))
}

/// Gouraud shading of pixel `(px, py)` of `tri` with each corner lit at its own choice among
/// `biases` ([`shade`]'s bias): per channel the smallest and the largest value any choice
/// gives. None if `tri` does not cover the pixel.
///
/// The discontinuities of the model (spot cutoff, `N·L > 0` gate) are evaluated at the
/// corners in Gouraud shading; a [`render_biased`] image shifts them alike at every corner,
/// so a triangle with one corner on each side of a cutoff matches none of its images. The
/// weights are non-negative inside the triangle, so each channel's extremes take each
/// corner's extremes.
#[allow(clippy::too_many_arguments)]
pub fn gouraud_range(
    params: &Params,
    model: &Model,
    lights: &[Light],
    material: &Material,
    tri: &RefTriangle,
    (px, py): (i64, i64),
    biases: &[f64],
) -> Option<(Rgb, Rgb)> {
    let pos = tri.v.map(|v| (v.sx, v.sy));
    let order = coverage_order(&pos)?;
    let w = order.map(|i| pos[i]);
    let vs = order.map(|i| tri.v[i]);
    let a = area2(&w) as f64;
    let e = covered_edges(&w, centre(px, py, params.subpixel))?;
    let lambda = e.map(|x| x as f64 / a);
    let weights = if params.perspective {
        let q: [f64; 3] = core::array::from_fn(|i| lambda[i] * vs[i].inv_w);
        let sum = q[0] + q[1] + q[2];
        q.map(|x| x / sum)
    } else {
        lambda
    };
    let corner_colours = |bias: f64| -> [Rgb; 3] {
        let lit = |(eye, normal): (Vec3, Vec3)| {
            clamp01(shade(
                model,
                lights,
                material,
                eye,
                normal,
                tri.back_facing,
                bias,
            ))
        };
        match tri.gouraud {
            None => vs.map(|v| lit((v.eye, v.normal))),
            Some(g) => {
                let c = g.corners.map(lit);
                order.map(|i| blend(g.weights[i], c))
            }
        }
    };
    let mut lo = [[f64::INFINITY; 3]; 3];
    let mut hi = [[f64::NEG_INFINITY; 3]; 3];
    for &b in biases {
        let c = corner_colours(b);
        for k in 0..3 {
            for ch in 0..3 {
                lo[k][ch] = lo[k][ch].min(c[k][ch]);
                hi[k][ch] = hi[k][ch].max(c[k][ch]);
            }
        }
    }
    if biases.is_empty() {
        return None;
    }
    Some((clamp01(blend(weights, lo)), clamp01(blend(weights, hi))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LightPosition, Specular};

    const S: i64 = 16;
    const EPS: f64 = 1e-12;

    /// Pixel centre coordinate of pixel index `i` (S = 16): `16·i + 8`.
    fn c(i: i64) -> i64 {
        S * i + S / 2
    }

    fn covered_set(v: &[(i64, i64); 3], w: i64, h: i64) -> Vec<(i64, i64)> {
        let mut out = Vec::new();
        for py in 0..h {
            for px in 0..w {
                if covers(v, px, py, S) {
                    out.push((px, py));
                }
            }
        }
        out
    }

    fn vert(sx: i64, sy: i64) -> RefVertex {
        RefVertex {
            sx,
            sy,
            z: 0.5,
            inv_w: 1.0,
            eye: [0.0, 0.0, -1.0],
            normal: [0.0, 0.0, 1.0],
        }
    }

    fn tri(v: [RefVertex; 3]) -> RefTriangle {
        RefTriangle {
            v,
            flat: ([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]),
            back_facing: false,
            gouraud: None,
        }
    }

    fn tri_at(p: [(i64, i64); 3]) -> RefTriangle {
        tri(p.map(|(x, y)| vert(x, y)))
    }

    fn params(w: usize, h: usize, mode: Mode, perspective: bool) -> Params {
        Params {
            width: w,
            height: h,
            subpixel: S,
            mode,
            perspective,
        }
    }

    /// A model/light/material where the colour is exactly the diffuse cosine `N·L` with
    /// `L = +z` (no ambient, no emission, no specular).
    fn diffuse_only() -> (Model, Vec<Light>, Material) {
        let model = Model {
            global_ambient: [0.0; 3],
            local_viewer: false,
            two_sided: false,
            specular: Specular::Reflection,
            clamp_attenuation: true,
            spot_on_directional: false,
        };
        let light = Light {
            position: LightPosition::Directional([0.0, 0.0, 1.0]),
            ambient: [0.0; 3],
            diffuse: [1.0; 3],
            specular: [0.0; 3],
            ..Light::default()
        };
        let material = Material {
            emission: [0.0; 3],
            ambient: [0.0; 3],
            diffuse: [1.0; 3],
            specular: [0.0; 3],
            shininess: 0.0,
        };
        (model, vec![light], material)
    }

    /// Emission-only material of colour `e` (lighting gives exactly `e` everywhere).
    fn emissive(e: Rgb) -> (Model, Vec<Light>, Material) {
        let (model, _, mut material) = diffuse_only();
        material.diffuse = [0.0; 3];
        material.emission = e;
        (model, vec![], material)
    }

    /// Exact point-in-polygon for a simple polygon (crossing number, integers):
    /// Some(true) strictly inside, Some(false) strictly outside, None on the boundary.
    fn point_in_polygon(poly: &[(i64, i64)], p: (i64, i64)) -> Option<bool> {
        let mut inside = false;
        for i in 0..poly.len() {
            let a = poly[i];
            let b = poly[(i + 1) % poly.len()];
            let cr = edge(a, b, p);
            if cr == 0
                && p.0 >= a.0.min(b.0)
                && p.0 <= a.0.max(b.0)
                && p.1 >= a.1.min(b.1)
                && p.1 <= a.1.max(b.1)
            {
                return None;
            }
            if (a.1 > p.1) != (b.1 > p.1) && (cr > 0) == (b.1 > a.1) {
                inside = !inside;
            }
        }
        Some(inside)
    }

    /// Render `tris` (emissive, so only coverage matters) and check that every pixel strictly
    /// inside `outline` is covered exactly once, every pixel strictly outside not at all, and
    /// boundary pixels at most once. Returns the number of covered pixels.
    fn assert_tiles(tris: &[[(i64, i64); 3]], outline: &[(i64, i64)], w: usize, h: usize) -> usize {
        let (model, lights, material) = emissive([1.0; 3]);
        let ts: Vec<RefTriangle> = tris.iter().map(|&p| tri_at(p)).collect();
        let img = render(
            &params(w, h, Mode::Flat, false),
            &model,
            &lights,
            &material,
            &ts,
        );
        let mut covered = 0;
        for py in 0..h {
            for px in 0..w {
                let n = img.coverage_count(px, py);
                covered += usize::from(n > 0);
                match point_in_polygon(outline, centre(px as i64, py as i64, S)) {
                    Some(true) => assert_eq!(n, 1, "gap/overlap inside at ({px}, {py})"),
                    Some(false) => assert_eq!(n, 0, "coverage outside at ({px}, {py})"),
                    None => assert!(n <= 1, "overlap on boundary at ({px}, {py})"),
                }
            }
        }
        covered
    }

    /// Tiny deterministic generator (LCG) for the jittered tests.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            self.0 >> 33
        }
        /// A fair coin flip.
        fn coin(&mut self) -> bool {
            self.next() & 1 == 1
        }
        /// Uniform integer in `-r..=r`.
        fn jitter(&mut self, r: i64) -> i64 {
            (self.next() % (2 * r as u64 + 1)) as i64 - r
        }
    }

    #[test]
    fn signed_area_sign_and_value() {
        // (0,0),(64,0),(0,64): A = 64·64 − 0·0 = 4096 (clockwise on a y-down screen).
        assert_eq!(signed_area(&[(0, 0), (64, 0), (0, 64)]), 4096);
        assert_eq!(signed_area(&[(0, 0), (0, 64), (64, 0)]), -4096);
        assert_eq!(signed_area(&[(3, 3), (10, 10), (-4, -4)]), 0);
    }

    #[test]
    fn right_triangle_coverage_by_hand() {
        // v0 = (0,0), v1 = (64,0), v2 = (0,64), S = 16, A = 4096 > 0 (no swap).
        // Centres (8+16px, 8+16py). Edge functions:
        //   E01 = 64·y            (v0→v1: dy = 0, dx > 0: top edge)
        //   E12 = 64·(64 − x − y) (v1→v2: dy > 0: neither top nor left)
        //   E20 = 64·x            (v2→v0: dy < 0: left edge)
        // E01, E20 > 0 at every centre with px, py ≥ 0. E12 = 64·16·(3 − px − py): positive for
        // px + py ≤ 2, zero for px + py = 3 (the four centres (8,56), (24,40), (40,24), (56,8)
        // lie exactly on the hypotenuse x + y = 64), negative beyond. The hypotenuse is a
        // right/bottom edge (dy > 0), so those four centres are NOT covered: the triangle
        // covers exactly the 6 pixels with px + py ≤ 2.
        let t = [(0, 0), (64, 0), (0, 64)];
        let mut want = Vec::new();
        for py in 0..8 {
            for px in 0..8 {
                if px + py <= 2 {
                    want.push((px, py));
                }
            }
        }
        assert_eq!(want.len(), 6);
        assert_eq!(covered_set(&t, 8, 8), want);
        // Same with the other winding (A < 0 ⇒ swapped back for coverage).
        assert_eq!(covered_set(&[(0, 0), (0, 64), (64, 0)], 8, 8), want);

        // The complementary triangle of the 4×4-pixel square, (64,0),(0,64),(64,64):
        // A = (0−64)(64−0) − (64−64)(64−0) = −4096 ⇒ coverage order (64,0),(64,64),(0,64).
        // Its hypotenuse (0,64)→(64,0) has dy < 0: a left edge, so the same four centres ARE
        // covered here: E = 64·(x + y − 64) = 64·16·(px + py − 3) ≥ 0. The other edges
        // x = 64 and y = 64 are beyond every centre of the square. It covers the 10 pixels
        // of the square with px + py ≥ 3; together the two cover the 16 pixels once each.
        let u = [(64, 0), (0, 64), (64, 64)];
        let mut want_u = Vec::new();
        for py in 0..4 {
            for px in 0..4 {
                if px + py >= 3 {
                    want_u.push((px, py));
                }
            }
        }
        assert_eq!(want_u.len(), 10);
        assert_eq!(covered_set(&u, 8, 8), want_u);
    }

    #[test]
    fn top_left_rule_ties() {
        // Each triangle has one edge through a pixel centre; the other two edges are strictly
        // positive there (values worked out in the comments). Both windings are checked.
        let both = |t: [(i64, i64); 3], px, py| {
            let a = covers(&t, px, py, S);
            let b = covers(&[t[0], t[2], t[1]], px, py, S);
            assert_eq!(a, b, "winding changed coverage");
            a
        };
        // Left edge: (8,0),(72,32),(8,64), A = 64·64 = 4096. Edge (8,64)→(8,0) has dy < 0.
        // Centre of (0,1) = (8,24) lies on it; E(v0→v1) = 64·24 − 32·0 = 1536 > 0,
        // E(v1→v2) = (−64)(−8) − 32·(−64) = 2560 > 0 ⇒ covered.
        assert!(both([(8, 0), (72, 32), (8, 64)], 0, 1));
        // Right edge: (56,0),(56,64),(−8,32), A = 0·32 − (−64)·64 = 4096. Edge (56,0)→(56,64)
        // has dy > 0. Centre of (3,1) = (56,24) lies on it; the other edges give
        // (−64)(24−64) = 2560 > 0 and 64·(24−32) + 32·64 = 1536 > 0 ⇒ not covered.
        let r = [(56, 0), (56, 64), (-8, 32)];
        assert!(!both(r, 3, 1));
        assert!(both(r, 2, 1)); // (40,24) strictly inside.
                                // Top edge: (0,8),(64,8),(32,72), A = 64·64 = 4096. Edge (0,8)→(64,8): dy = 0, dx > 0.
                                // Centre of (2,0) = (40,8) lies on it; other edges: −64·(40−64) = 1536 > 0 and
                                // (−32)(8−72) + 64·8 = 2560 > 0 ⇒ covered.
        assert!(both([(0, 8), (64, 8), (32, 72)], 2, 0));
        // Bottom edge: (32,−8),(64,56),(0,56), A = 32·64 + 32·64 = 4096. Edge (64,56)→(0,56):
        // dy = 0, dx < 0 (not top). Centre of (2,3) = (40,56) lies on it; other edges:
        // 32·64 − 64·8 = 1536 > 0 and 64·40 = 2560 > 0 ⇒ not covered.
        let b = [(32, -8), (64, 56), (0, 56)];
        assert!(!both(b, 2, 3));
        assert!(both(b, 2, 2)); // (40,40) strictly inside.
    }

    #[test]
    fn degenerate_covers_nothing() {
        // Collinear through pixel centres (8,8),(40,40),(72,72), and a single point.
        for t in [
            [(c(0), c(0)), (c(2), c(2)), (c(4), c(4))],
            [(c(1), c(1)); 3],
            [(0, 0), (64, 0), (160, 0)],
        ] {
            assert_eq!(signed_area(&t), 0);
            assert!(covered_set(&t, 8, 8).is_empty());
            let (model, lights, material) = emissive([1.0; 3]);
            let img = render(
                &params(8, 8, Mode::Flat, false),
                &model,
                &lights,
                &material,
                &[tri_at(t)],
            );
            assert!(img.fragments.iter().all(|f| f.is_empty()));
        }
    }

    #[test]
    fn render_coverage_matches_covers_with_clipping() {
        // The bounding-box loop must find exactly the pixels `covers` accepts, also for
        // triangles partly outside the image.
        let mut rng = Lcg(7);
        let (w, h) = (20usize, 14usize);
        for _ in 0..300 {
            let mut p = [(0, 0); 3];
            for q in p.iter_mut() {
                *q = (rng.jitter(200) + 160, rng.jitter(160) + 112);
            }
            let (model, lights, material) = emissive([1.0; 3]);
            let img = render(
                &params(w, h, Mode::Flat, false),
                &model,
                &lights,
                &material,
                &[tri_at(p)],
            );
            for py in 0..h {
                for px in 0..w {
                    let want = usize::from(covers(&p, px as i64, py as i64, S));
                    assert_eq!(img.coverage_count(px, py), want, "{p:?} at ({px}, {py})");
                }
            }
        }
    }

    #[test]
    fn quad_both_diagonals_watertight() {
        // Convex quad with corners on pixel centres; the 0–2 diagonal (8,8)→(168,168) passes
        // through the centres (8+16i, 8+16i).
        let q = [(c(0), c(0)), (c(12), c(1)), (c(10), c(10)), (c(1), c(8))];
        let n02 = assert_tiles(&[[q[0], q[1], q[2]], [q[0], q[3], q[2]]], &q, 16, 16);
        let n13 = assert_tiles(&[[q[1], q[2], q[3]], [q[3], q[0], q[1]]], &q, 16, 16);
        assert!(n02 > 50 && n13 > 50);
        // Off-grid corners too.
        let q = [(5, 3), (203, 21), (177, 166), (2, 139)];
        assert_tiles(&[[q[0], q[1], q[2]], [q[2], q[3], q[0]]], &q, 16, 16);
        assert_tiles(&[[q[1], q[2], q[3]], [q[1], q[0], q[3]]], &q, 16, 16);
    }

    #[test]
    fn fan_of_eight_watertight() {
        // Centre exactly on a pixel centre (shared by all 8 triangles), outer vertices at
        // non-axis-aligned angles 10° + 45°k; windings alternate.
        let centre_pt = (c(70), c(70));
        let outer: Vec<(i64, i64)> = (0..8)
            .map(|k| {
                let a = (10.0 + 45.0 * k as f64).to_radians();
                (
                    centre_pt.0 + (1000.3 * a.cos()).round() as i64,
                    centre_pt.1 + (1000.3 * a.sin()).round() as i64,
                )
            })
            .collect();
        let tris: Vec<[(i64, i64); 3]> = (0..8)
            .map(|k| {
                let (a, b) = (outer[k], outer[(k + 1) % 8]);
                if k % 2 == 0 {
                    [centre_pt, a, b]
                } else {
                    [centre_pt, b, a]
                }
            })
            .collect();
        let areas: Vec<i64> = tris.iter().map(signed_area).collect();
        assert!(areas.iter().any(|&a| a > 0) && areas.iter().any(|&a| a < 0));
        let n = assert_tiles(&tris, &outer, 140, 140);
        assert!(n > 10_000);
    }

    #[test]
    fn jittered_grid_watertight() {
        for seed in 0..20 {
            let mut rng = Lcg(seed);
            // 5×5 vertices, step 128 subpixels (8 px), jitter ±24 (keeps every cell convex).
            let mut g = [[(0i64, 0i64); 5]; 5];
            for (j, row) in g.iter_mut().enumerate() {
                for (i, p) in row.iter_mut().enumerate() {
                    *p = (
                        64 + 128 * i as i64 + rng.jitter(24),
                        64 + 128 * j as i64 + rng.jitter(24),
                    );
                }
            }
            let mut tris = Vec::new();
            for j in 0..4 {
                for i in 0..4 {
                    let (a, b, cc, d) = (g[j][i], g[j][i + 1], g[j + 1][i + 1], g[j + 1][i]);
                    let halves = if rng.coin() {
                        [[a, b, cc], [a, cc, d]]
                    } else {
                        [[a, b, d], [b, cc, d]]
                    };
                    for t in halves {
                        tris.push(if rng.coin() { t } else { [t[0], t[2], t[1]] });
                    }
                }
            }
            assert!(tris.iter().any(|t| signed_area(t) > 0));
            assert!(tris.iter().any(|t| signed_area(t) < 0));
            // The outline: top row, right column, bottom row reversed, left column reversed.
            let mut outline = Vec::new();
            outline.extend((0..5).map(|i| g[0][i]));
            outline.extend((1..5).map(|j| g[j][4]));
            outline.extend((0..4).rev().map(|i| g[4][i]));
            outline.extend((1..4).rev().map(|j| g[j][0]));
            let n = assert_tiles(&tris, &outline, 40, 40);
            assert!(n > 800, "covered {n}");
        }
    }

    /// The interpolation test triangle: v0 = (0,0), v1 = (160,0), v2 = (0,160) in subpixels.
    /// At pixel (2,3), centre (40,56): λ0 = 1 − 40/160 − 56/160 = 0.4, λ1 = 40/160 = 0.25,
    /// λ2 = 56/160 = 0.35. With normals −z, +z and (√3/2, 0, 1/2) and the diffuse-only light
    /// along +z, the vertex colours are 0, 1 and cos 60° = 0.5.
    fn interp_triangle(inv_w: [f64; 3]) -> RefTriangle {
        let h = 3f64.sqrt() / 2.0;
        let n = [[0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [h, 0.0, 0.5]];
        let p = [(0, 0), (160, 0), (0, 160)];
        let z = [0.2, 0.6, 1.0];
        let mut v = [vert(0, 0); 3];
        for i in 0..3 {
            v[i] = RefVertex {
                sx: p[i].0,
                sy: p[i].1,
                z: z[i],
                inv_w: inv_w[i],
                eye: [i as f64, 0.0, -2.0],
                normal: n[i],
            };
        }
        tri(v)
    }

    fn swapped(t: RefTriangle) -> RefTriangle {
        RefTriangle {
            v: [t.v[0], t.v[2], t.v[1]],
            ..t
        }
    }

    fn color_at(t: RefTriangle, mode: Mode, perspective: bool, px: usize, py: usize) -> Fragment {
        let (model, lights, material) = diffuse_only();
        let img = render(
            &params(10, 10, mode, perspective),
            &model,
            &lights,
            &material,
            &[t],
        );
        assert_eq!(img.coverage_count(px, py), 1);
        img.pixel(px, py)[0]
    }

    fn assert_close(got: f64, want: f64) {
        assert!((got - want).abs() < EPS, "got {got}, want {want}");
    }

    #[test]
    fn gouraud_interpolation_by_hand() {
        // 0.4·0 + 0.25·1 + 0.35·0.5 = 0.425; depth 0.4·0.2 + 0.25·0.6 + 0.35·1 = 0.58.
        let t = interp_triangle([1.0; 3]);
        for t in [t, swapped(t)] {
            let f = color_at(t, Mode::Gouraud, false, 2, 3);
            for ch in 0..3 {
                assert_close(f.color[ch], 0.425);
            }
            assert_close(f.z, 0.58);
        }
        // At pixel (0,0), centre (8,8): λ = (1 − 16/160, 8/160, 8/160) = (0.9, 0.05, 0.05)
        // ⇒ 0.05 + 0.025 = 0.075.
        let f = color_at(t, Mode::Gouraud, false, 0, 0);
        assert_close(f.color[0], 0.075);
    }

    #[test]
    fn gouraud_range_takes_each_corner_on_either_side_of_the_gate() {
        // Specular only, shininess 0: 1 where N·L passes the gate, else 0. Corners 0 and 1
        // have N ⊥ L (exactly on the gate: off at bias 0, on at a negative bias), corner 2
        // N = L (on).
        let (model, _, _) = diffuse_only();
        let lights = [Light {
            position: LightPosition::Directional([0.0, 0.0, 1.0]),
            ambient: [0.0; 3],
            diffuse: [0.0; 3],
            specular: [1.0; 3],
            ..Light::default()
        }];
        let material = Material {
            emission: [0.0; 3],
            ambient: [0.0; 3],
            diffuse: [0.0; 3],
            specular: [1.0; 3],
            shininess: 0.0,
        };
        let mut t = interp_triangle([1.0; 3]);
        for (v, n) in
            t.v.iter_mut()
                .zip([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        {
            v.normal = n;
        }
        let p = params(10, 10, Mode::Gouraud, false);
        // λ = (0.4, 0.25, 0.35) at pixel (2, 3): 0.35 with both gated corners off, 1 with both
        // on; one bias alone gives one of the two.
        for t in [t, swapped(t)] {
            let (lo, hi) = gouraud_range(
                &p,
                &model,
                &lights,
                &material,
                &t,
                (2, 3),
                &[0.0, 1e-3, -1e-3],
            )
            .expect("covered");
            for ch in 0..3 {
                assert_close(lo[ch], 0.35);
                assert_close(hi[ch], 1.0);
            }
            let (lo, hi) =
                gouraud_range(&p, &model, &lights, &material, &t, (2, 3), &[0.0]).expect("covered");
            assert_close(lo[0], 0.35);
            assert_close(hi[0], 0.35);
            // Not covered: none.
            assert!(gouraud_range(&p, &model, &lights, &material, &t, (9, 9), &[0.0]).is_none());
        }
    }

    #[test]
    fn phong_interpolates_normal_then_shades() {
        // N = 0.4·(0,0,−1) + 0.25·(0,0,1) + 0.35·(√3/2,0,1/2) = (0.35·√3/2, 0, 0.025);
        // the colour is N·L/|N| = 0.025 / √(0.35²·3/4 + 0.025²).
        let want = 0.025 / (0.35f64 * 0.35 * 0.75 + 0.025 * 0.025).sqrt();
        let t = interp_triangle([1.0; 3]);
        for t in [t, swapped(t)] {
            let f = color_at(t, Mode::Phong, false, 2, 3);
            assert_close(f.color[1], want);
        }
    }

    #[test]
    fn flat_is_one_colour() {
        // Flat point/normal (0,0,−1)/(0,0,1) with the diffuse-only light: exactly 1 everywhere,
        // regardless of the vertex normals.
        let (model, lights, material) = diffuse_only();
        let img = render(
            &params(10, 10, Mode::Flat, false),
            &model,
            &lights,
            &material,
            &[interp_triangle([1.0, 0.5, 0.25])],
        );
        let frags: Vec<&Fragment> = img.fragments.iter().flatten().collect();
        assert!(frags.len() > 30);
        assert!(frags.iter().all(|f| f.color == [1.0; 3]));
        assert_eq!(img.rgb8(2, 3), Some([255; 3]));
    }

    #[test]
    fn perspective_correct_vs_linear() {
        // inv_w = (1, 0.5, 0.25) at λ = (0.4, 0.25, 0.35): λ·inv_w = (0.4, 0.125, 0.0875),
        // sum 0.6125 ⇒ colour (0.125·1 + 0.0875·0.5)/0.6125 = 0.16875/0.6125; linear 0.425.
        // Depth stays screen-linear: 0.58 in both.
        let t = interp_triangle([1.0, 0.5, 0.25]);
        for t in [t, swapped(t)] {
            let p = color_at(t, Mode::Gouraud, true, 2, 3);
            let l = color_at(t, Mode::Gouraud, false, 2, 3);
            assert_close(p.color[2], 0.16875 / 0.6125);
            assert_close(l.color[2], 0.425);
            assert_close(p.z, 0.58);
            assert_close(l.z, 0.58);
        }
        // All inv_w equal ⇒ the weights λ·k/(k·Σλ) = λ: both agree (0.425) at every pixel.
        let t = interp_triangle([0.5; 3]);
        for mode in [Mode::Gouraud, Mode::Phong] {
            let (model, lights, material) = diffuse_only();
            let a = render(
                &params(10, 10, mode, true),
                &model,
                &lights,
                &material,
                &[t],
            );
            let b = render(
                &params(10, 10, mode, false),
                &model,
                &lights,
                &material,
                &[t],
            );
            for (fa, fb) in a
                .fragments
                .iter()
                .flatten()
                .zip(b.fragments.iter().flatten())
            {
                for ch in 0..3 {
                    assert!((fa.color[ch] - fb.color[ch]).abs() < 1e-12);
                }
            }
            if mode == Mode::Gouraud {
                assert_close(a.pixel(2, 3)[0].color[0], 0.425);
            }
        }
    }

    #[test]
    fn depth_test_nearer_wins_and_first_wins_ties() {
        // Two coincident triangles (same coverage) at constant depths 0.3 and 0.6.
        let shape = [(0, 0), (160, 0), (0, 160)];
        let with_z = |z: f64, normal: Vec3| {
            let mut t = tri_at(shape);
            for v in t.v.iter_mut() {
                v.z = z;
                v.normal = normal;
            }
            t.flat.1 = normal;
            t
        };
        // Colour from the diffuse-only light: normal +z ⇒ white, normal −z ⇒ black.
        let (dm, dl, dmat) = diffuse_only();
        let near = with_z(0.3, [0.0, 0.0, 1.0]);
        let far = with_z(0.6, [0.0, 0.0, -1.0]);
        for (order, near_index) in [([near, far], 0), ([far, near], 1)] {
            let img = render(&params(10, 10, Mode::Flat, false), &dm, &dl, &dmat, &order);
            assert_eq!(img.coverage_count(1, 1), 2);
            let v = img.visible(1, 1).unwrap();
            assert_eq!((v.tri, v.z), (near_index, 0.3));
            assert_eq!(img.rgb8(1, 1), Some([255; 3]));
        }
        // Exact tie ⇒ the first drawn wins.
        let a = with_z(0.5, [0.0, 0.0, -1.0]);
        let b = with_z(0.5, [0.0, 0.0, 1.0]);
        let img = render(&params(10, 10, Mode::Flat, false), &dm, &dl, &dmat, &[a, b]);
        assert_eq!(img.visible(1, 1).unwrap().tri, 0);
        assert_eq!(img.rgb8(1, 1), Some([0; 3]));
        // Depth 1 (the cleared far value) never passes the strict test; uncovered ⇒ None.
        let img = render(
            &params(10, 10, Mode::Flat, false),
            &dm,
            &dl,
            &dmat,
            &[with_z(1.0, [0.0, 0.0, 1.0])],
        );
        assert_eq!(img.coverage_count(1, 1), 1);
        assert!(img.visible(1, 1).is_none());
        assert!(img.visible(9, 9).is_none() && img.rgb8(9, 9).is_none());
    }
}
