//! Procedural meshes written into caller-provided buffers.
//!
//! Every generator comes with a `*_size` function telling how many vertices and triangles it
//! writes. The generator checks its parameters, then the buffers (each may be longer than
//! needed), writes the mesh into the front of `positions`, `normals` and `triangles`, and
//! returns the counts used, so that `Mesh::new(&positions[..s.vertices],
//! &normals[..s.vertices], &triangles[..s.triangles])` (see [`Mesh::new`](super::Mesh::new))
//! accepts the result. Nothing is written when an `Err` is returned.
//!
//! All shapes are closed and centred on the origin, with triangles counter-clockwise seen from
//! outside (right-handed: `(b − a) × (c − a)` points outwards) and unit vertex normals.
//! Sizes are limited so that positions stay within ±16384 (the range the lighting works in) and
//! vertex indices fit `u16` (at most 65536 vertices). Coordinates are rounded to the 2⁻¹⁶ grid
//! of [`Scalar`](crate::math::Scalar), so very small shapes lose their shape.
//!
//! This is set-up work, done once, so it uses `f32`; angles come from
//! [`crate::transform::sin_cos`].

use crate::math::Vec3;
use crate::transform::{sin_cos, SqrtApprox};
use core::f32::consts::PI;

/// Counts a shape needs: the lengths its `positions`/`normals` and `triangles` buffers must
/// have at least, and the counts a successful generator returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeSize {
    /// Vertices (entries of `positions` and of `normals`).
    pub vertices: usize,
    /// Triangles (entries of `triangles`).
    pub triangles: usize,
}

/// Why a shape could not be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeError {
    /// A buffer is shorter than `needed` (`positions` or `normals` shorter than
    /// `needed.vertices`, or `triangles` shorter than `needed.triangles`).
    BufferTooSmall {
        /// What the shape needs.
        needed: ShapeSize,
    },
    /// Parameters out of range: fewer than 3 segments (or sides, or 2 rings), more vertices
    /// than `u16` indices can reach (> 65536), too many subdivisions, or a size (radius,
    /// height, half-edge) not finite or not in (0, 16384] (see each generator for its exact
    /// limits).
    BadParameters,
}

/// Largest coordinate a shape may reach (the lighting clamps beyond it).
const MAX_EXTENT: f32 = 16384.0;

/// `true` for a finite `v` in (0, `max`] (NaN fails every comparison).
fn in_range(v: f32, max: f32) -> bool {
    v > 0.0 && v <= max
}

/// The counts as a [`ShapeSize`], or `BadParameters` beyond 65536 vertices (or beyond `usize`).
fn size(vertices: u64, triangles: u64) -> Result<ShapeSize, ShapeError> {
    if vertices > 65536 {
        return Err(ShapeError::BadParameters);
    }
    match (usize::try_from(vertices), usize::try_from(triangles)) {
        (Ok(vertices), Ok(triangles)) => Ok(ShapeSize {
            vertices,
            triangles,
        }),
        _ => Err(ShapeError::BadParameters),
    }
}

/// `BufferTooSmall` unless all three buffers can hold `needed`.
fn check_buffers(
    needed: ShapeSize,
    positions: &[Vec3],
    normals: &[Vec3],
    triangles: &[[u16; 3]],
) -> Result<(), ShapeError> {
    if positions.len() < needed.vertices
        || normals.len() < needed.vertices
        || triangles.len() < needed.triangles
    {
        return Err(ShapeError::BufferTooSmall { needed });
    }
    Ok(())
}

/// An `f32` point as a [`Vec3`]; the callers' parameter checks keep every component in range,
/// so the zero fallback (instead of a panic) is never taken.
fn v3(p: [f32; 3]) -> Vec3 {
    Vec3::from_f32(p[0], p[1], p[2]).unwrap_or(Vec3::ZERO)
}

fn scale(p: [f32; 3], s: f32) -> [f32; 3] {
    [p[0] * s, p[1] * s, p[2] * s]
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `p` scaled to unit length (zero stays zero).
fn unit(p: [f32; 3]) -> [f32; 3] {
    let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt_approx();
    if l > 0.0 {
        scale(p, 1.0 / l)
    } else {
        p
    }
}

/// `sin` and `cos` of the angle `2π·k/n`.
fn turn(k: u32, n: u32) -> (f32, f32) {
    sin_cos(2.0 * PI * k as f32 / n as f32)
}

// ---------------------------------------------------------------------------------------------
// UV sphere

/// The counts of [`uv_sphere`]: `segments·(rings − 1) + 2` vertices and
/// `2·segments·(rings − 1)` triangles.
///
/// `BadParameters` for `segments < 3`, `rings < 2` or more than 65536 vertices.
pub fn uv_sphere_size(segments: u16, rings: u16) -> Result<ShapeSize, ShapeError> {
    if segments < 3 || rings < 2 {
        return Err(ShapeError::BadParameters);
    }
    let quads = segments as u64 * (rings as u64 - 1);
    size(quads + 2, 2 * quads)
}

/// A UV sphere of `radius` centred on the origin with its poles on the y axis: the mesh of
/// the benchmark scene S1 (`bench-fw/ref/S1.md`) for `(1.0, 32, 16)`, vertex for vertex and
/// triangle for triangle, so that a renderer built on it measures S1 and nothing else.
///
/// Vertices ([`uv_sphere_size`]: `segments·(rings − 1) + 2`): the north pole
/// `(0, radius, 0)` (vertex 0), then `rings − 1` rings of `segments` vertices (ring `i` in
/// `1..rings` at polar angle `θ = π·i/rings`, its vertex `j` at azimuth `φ = 2π·j/segments`,
/// at `radius·(sin θ cos φ, cos θ, −sin θ sin φ)`, index `1 + (i − 1)·segments + j`), then the
/// south pole (last vertex). The normal is the unit position.
///
/// Triangles (`2·segments·(rings − 1)`), with `v(i, j)` the vertex above and `j + 1` taken
/// modulo `segments`: the top cap `(N, v(1, j), v(1, j + 1))` for each `j`; then for each band
/// `i` in `1..rings − 1` and each `j` the quad `a = v(i, j)`, `b = v(i + 1, j)`,
/// `c = v(i + 1, j + 1)`, `d = v(i, j + 1)` as `(a, b, c)`, `(a, c, d)`; then the bottom cap
/// `(v(rings − 1, j), S, v(rings − 1, j + 1))`. `(32, 16)` gives 482 vertices and
/// 960 triangles. Positions are within one 2⁻¹⁶ step of the `f64` values rounded to the grid
/// (`tests/shapes.rs` checks S1 against the definition's generator).
///
/// `BadParameters` for `segments < 3`, `rings < 2`, more than 65536 vertices, or `radius` not
/// finite or not in (0, 16384]; `BufferTooSmall` if a buffer is too short.
pub fn uv_sphere(
    radius: f32,
    segments: u16,
    rings: u16,
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    triangles: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    let needed = uv_sphere_size(segments, rings)?;
    if !in_range(radius, MAX_EXTENT) {
        return Err(ShapeError::BadParameters);
    }
    check_buffers(needed, positions, normals, triangles)?;
    let (segs, rings) = (segments as u32, rings as u32);
    let south = needed.vertices - 1;

    let mut put = |k: usize, n: [f32; 3]| {
        positions[k] = v3(scale(n, radius));
        normals[k] = v3(n);
    };
    put(0, [0.0, 1.0, 0.0]);
    for i in 1..rings {
        let (st, ct) = sin_cos(PI * i as f32 / rings as f32);
        for j in 0..segs {
            let (sp, cp) = turn(j, segs);
            put((1 + (i - 1) * segs + j) as usize, [st * cp, ct, -(st * sp)]);
        }
    }
    put(south, [0.0, -1.0, 0.0]);

    // Vertex j of ring i (1-based), wrapping around.
    let ring = |i: u32, j: u32| (1 + (i - 1) * segs + j % segs) as u16;
    let mut t = 0;
    let mut tri = |a: u16, b: u16, c: u16| {
        triangles[t] = [a, b, c];
        t += 1;
    };
    for j in 0..segs {
        tri(0, ring(1, j), ring(1, j + 1));
    }
    for i in 1..rings - 1 {
        for j in 0..segs {
            let (a, b) = (ring(i, j), ring(i + 1, j));
            let (c, d) = (ring(i + 1, j + 1), ring(i, j + 1));
            tri(a, b, c);
            tri(a, c, d);
        }
    }
    for j in 0..segs {
        tri(ring(rings - 1, j), south as u16, ring(rings - 1, j + 1));
    }
    Ok(needed)
}

// ---------------------------------------------------------------------------------------------
// Icosphere

/// The golden ratio.
const PHI: f32 = 1.618_034;

/// The icosahedron's vertices (not yet unit length).
const ICO_VERTICES: [[f32; 3]; 12] = [
    [-1.0, PHI, 0.0],
    [1.0, PHI, 0.0],
    [-1.0, -PHI, 0.0],
    [1.0, -PHI, 0.0],
    [0.0, -1.0, PHI],
    [0.0, 1.0, PHI],
    [0.0, -1.0, -PHI],
    [0.0, 1.0, -PHI],
    [PHI, 0.0, -1.0],
    [PHI, 0.0, 1.0],
    [-PHI, 0.0, -1.0],
    [-PHI, 0.0, 1.0],
];

/// The icosahedron's faces, counter-clockwise seen from outside.
const ICO_FACES: [[u8; 3]; 20] = [
    [0, 11, 5],
    [0, 5, 1],
    [0, 1, 7],
    [0, 7, 10],
    [0, 10, 11],
    [1, 5, 9],
    [5, 11, 4],
    [11, 10, 2],
    [10, 7, 6],
    [7, 1, 8],
    [3, 9, 4],
    [3, 4, 2],
    [3, 2, 6],
    [3, 6, 8],
    [3, 8, 9],
    [4, 9, 5],
    [2, 4, 11],
    [6, 2, 10],
    [8, 6, 7],
    [9, 8, 1],
];

/// Largest accepted number of subdivisions (10242 vertices, 20480 triangles).
const MAX_SUBDIVISIONS: u8 = 5;

/// The counts of [`icosphere`]: `10·4^s + 2` vertices and `20·4^s` triangles for
/// `s = subdivisions` (12/20 for the plain icosahedron, 642/1280 for 3, 10242/20480 for 5).
///
/// `BadParameters` for more than 5 subdivisions.
pub fn icosphere_size(subdivisions: u8) -> Result<ShapeSize, ShapeError> {
    if subdivisions > MAX_SUBDIVISIONS {
        return Err(ShapeError::BadParameters);
    }
    let faces = 1u64 << (2 * subdivisions as u32);
    size(10 * faces + 2, 20 * faces)
}

/// The point of an icosahedron face with corners `c` (unit vectors) at barycentric weights
/// `w` (summing to the power of two `n`) after `log2 n` rounds of midpoint subdivision, each
/// pushing the new vertices onto the unit sphere.
fn ico_point(c: &[[f32; 3]; 3], w: [u32; 3], n: u32) -> [f32; 3] {
    for (&wk, &ck) in w.iter().zip(c) {
        if wk >= n {
            return ck;
        }
    }
    if w.iter().all(|x| x % 2 == 0) {
        // Already a vertex of the coarser level.
        return ico_point(c, [w[0] / 2, w[1] / 2, w[2] / 2], n / 2);
    }
    // Two weights are odd: the point is the midpoint of the coarser edge between the two
    // neighbours along their direction.
    let (a, b) = match (w[0] % 2, w[1] % 2) {
        (1, 1) => (0, 1),
        (1, _) => (0, 2),
        _ => (1, 2),
    };
    let (mut p, mut q) = (w, w);
    p[a] = p[a].saturating_sub(1);
    p[b] += 1;
    q[a] += 1;
    q[b] = q[b].saturating_sub(1);
    let half = |v: [u32; 3]| [v[0] / 2, v[1] / 2, v[2] / 2];
    unit(add(
        ico_point(c, half(p), n / 2),
        ico_point(c, half(q), n / 2),
    ))
}

/// An icosphere of `radius` centred on the origin: the icosahedron subdivided `subdivisions`
/// times (each triangle into four, the new edge-midpoint vertices pushed onto the sphere), for
/// spheres whose triangles are all nearly the same size.
///
/// Vertices ([`icosphere_size`]: `10·4^s + 2`) are shared, without duplicates: the 12
/// icosahedron corners first, then the `2^s − 1` inner vertices of each of the 30 icosahedron
/// edges, then the inner vertices of each of the 20 faces (a deterministic index scheme, so
/// no search and no allocation). The normal is the unit position. Triangles: `20·4^s`.
///
/// `BadParameters` for more than 5 subdivisions or `radius` not finite or not in
/// (0, 16384]; `BufferTooSmall` if a buffer is too short.
pub fn icosphere(
    radius: f32,
    subdivisions: u8,
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    triangles: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    let needed = icosphere_size(subdivisions)?;
    if !in_range(radius, MAX_EXTENT) {
        return Err(ShapeError::BadParameters);
    }
    check_buffers(needed, positions, normals, triangles)?;
    let n = 1u32 << subdivisions;

    // Number the 30 edges; `edge[p][q]` (symmetric) is the edge between corners p and q.
    let mut edge = [[u8::MAX; 12]; 12];
    let mut edges = 0u8;
    for f in &ICO_FACES {
        for k in 0..3 {
            let (p, q) = (f[k] as usize, f[(k + 1) % 3] as usize);
            if edge[p][q] == u8::MAX {
                edge[p][q] = edges;
                edge[q][p] = edges;
                edges += 1;
            }
        }
    }
    let corner_unit = |i: u8| unit(ICO_VERTICES[i as usize]);
    let edge_base = 12;
    let face_base = edge_base + 30 * (n - 1);
    let inner = (n - 1) * n.saturating_sub(2) / 2;
    // The vertex `t` steps from corner p towards corner q (0 < t < n). Edge vertices are
    // numbered from the lower-numbered corner.
    let on_edge = |p: u8, q: u8, t: u32| {
        let e = edge[p as usize][q as usize] as u32;
        let s = if p < q { t } else { n - t };
        edge_base + e * (n - 1) + s - 1
    };

    let mut t = 0;
    for (f, face) in ICO_FACES.iter().enumerate() {
        let [a, b, c] = *face;
        let corners = [corner_unit(a), corner_unit(b), corner_unit(c)];
        // Grid point (u, v): weights (n − u − v, u, v) on the corners (a, b, c).
        let index = |u: u32, v: u32| -> u32 {
            let w = n - u - v;
            if u == n {
                b as u32
            } else if v == n {
                c as u32
            } else if w == n {
                a as u32
            } else if v == 0 {
                on_edge(a, b, u)
            } else if u == 0 {
                on_edge(a, c, v)
            } else if w == 0 {
                on_edge(b, c, v)
            } else {
                // Inner points row by row: row v (1..n−1) holds u = 1..n−1−v.
                let before = (v - 1) * (n - 1) - (v - 1) * v / 2;
                face_base + f as u32 * inner + before + u - 1
            }
        };
        for v in 0..=n {
            for u in 0..=n - v {
                let k = index(u, v) as usize;
                let p = ico_point(&corners, [n - u - v, u, v], n);
                positions[k] = v3(scale(p, radius));
                normals[k] = v3(p);
            }
        }
        for v in 0..n {
            for u in 0..n - v {
                triangles[t] = [index(u, v), index(u + 1, v), index(u, v + 1)].map(|i| i as u16);
                t += 1;
                if u + v + 1 < n {
                    triangles[t] =
                        [index(u + 1, v), index(u + 1, v + 1), index(u, v + 1)].map(|i| i as u16);
                    t += 1;
                }
            }
        }
    }
    Ok(needed)
}

// ---------------------------------------------------------------------------------------------
// Torus

/// The counts of [`torus`]: `segments·sides` vertices and `2·segments·sides` triangles
/// (seamless: the vertices are shared across both wrap-arounds).
///
/// `BadParameters` for `segments < 3`, `sides < 3` or more than 65536 vertices.
pub fn torus_size(segments: u16, sides: u16) -> Result<ShapeSize, ShapeError> {
    if segments < 3 || sides < 3 {
        return Err(ShapeError::BadParameters);
    }
    let quads = segments as u64 * sides as u64;
    size(quads, 2 * quads)
}

/// A torus around the y axis, for a non-convex test object with saddle regions: the tube's
/// centre circle has radius `major` in the xz plane, the tube radius `minor`; analytic unit
/// normals.
///
/// Vertices ([`torus_size`]: `segments·sides`): vertex `(i, j)`, at index `i·sides + j`, is at
/// angle `u = 2π·i/segments` around y and `v = 2π·j/sides` around the tube:
/// `((major + minor·cos v)·cos u, minor·sin v, (major + minor·cos v)·sin u)`, with normal
/// `(cos v·cos u, sin v, cos v·sin u)`. Triangles: two per quad, `2·segments·sides`. This is
/// the layout of the host reference's `torus`.
///
/// `BadParameters` for `segments < 3`, `sides < 3`, more than 65536 vertices, or sizes other
/// than `0 < minor < major` with `major + minor ≤ 16384` (NaN and infinities included);
/// `BufferTooSmall` if a buffer is too short.
pub fn torus(
    major: f32,
    minor: f32,
    segments: u16,
    sides: u16,
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    triangles: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    let needed = torus_size(segments, sides)?;
    if !(in_range(minor, MAX_EXTENT) && minor < major && major + minor <= MAX_EXTENT) {
        return Err(ShapeError::BadParameters);
    }
    check_buffers(needed, positions, normals, triangles)?;
    let (segs, sides) = (segments as u32, sides as u32);
    for i in 0..segs {
        let (su, cu) = turn(i, segs);
        for j in 0..sides {
            let (sv, cv) = turn(j, sides);
            let r = major + minor * cv;
            let k = (i * sides + j) as usize;
            positions[k] = v3([r * cu, minor * sv, r * su]);
            normals[k] = v3([cv * cu, sv, cv * su]);
        }
    }
    let idx = |i: u32, j: u32| ((i % segs) * sides + j % sides) as u16;
    let mut t = 0;
    for i in 0..segs {
        for j in 0..sides {
            let (a, b) = (idx(i, j), idx(i, j + 1));
            let (c, d) = (idx(i + 1, j + 1), idx(i + 1, j));
            // (b − a) runs around the tube, (d − a) around y; their cross product points out.
            triangles[t] = [a, b, c];
            triangles[t + 1] = [a, c, d];
            t += 2;
        }
    }
    Ok(needed)
}

// ---------------------------------------------------------------------------------------------
// Cube

/// The counts of [`cube`]: 24 vertices (4 per face) and 12 triangles.
pub const fn cube_size() -> ShapeSize {
    ShapeSize {
        vertices: 24,
        triangles: 12,
    }
}

/// The cube `[−half, half]³`, for a flat-shaded object with sharp edges: 4 vertices per face
/// (24 in all), each carrying its face's normal, and 2 triangles per face (12 in all).
///
/// Faces in the order +x, −x, +y, −y, +z, −z, vertices `4·f .. 4·f + 4` for face `f`,
/// triangles `[4f, 4f + 1, 4f + 2]` and `[4f, 4f + 2, 4f + 3]`: the layout of the host
/// reference's `cube`.
///
/// `BadParameters` for `half` not finite or not in (0, 16384]; `BufferTooSmall` if a buffer
/// is too short.
pub fn cube(
    half: f32,
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    triangles: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    let needed = cube_size();
    if !in_range(half, MAX_EXTENT) {
        return Err(ShapeError::BadParameters);
    }
    check_buffers(needed, positions, normals, triangles)?;
    // (normal, t1, t2) with t1 × t2 = normal.
    const FACES: [[[f32; 3]; 3]; 6] = [
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
    ];
    for (f, [n, t1, t2]) in FACES.iter().enumerate() {
        let base = 4 * f;
        for (k, (a, b)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .enumerate()
        {
            let p = add(*n, add(scale(*t1, *a), scale(*t2, *b)));
            positions[base + k] = v3(scale(p, half));
            normals[base + k] = v3(*n);
        }
        let b = base as u16;
        triangles[2 * f] = [b, b + 1, b + 2];
        triangles[2 * f + 1] = [b, b + 2, b + 3];
    }
    Ok(needed)
}

// ---------------------------------------------------------------------------------------------
// Cylinder

/// The counts of [`cylinder`]: `2·segments + 2` vertices and `4·segments` triangles.
///
/// `BadParameters` for `segments < 3` or more than 65536 vertices (`segments > 32767`).
pub fn cylinder_size(segments: u16) -> Result<ShapeSize, ShapeError> {
    if segments < 3 {
        return Err(ShapeError::BadParameters);
    }
    let s = segments as u64;
    size(2 * s + 2, 4 * s)
}

/// A closed cylinder around the y axis, `y` in `[−height/2, height/2]`, whose normals are
/// smoothed across its rims: a deliberately "smooth everywhere" input on which a crease angle
/// (see [`crease_normals`](super::normals::crease_normals)) must restore the sharp rims.
///
/// Vertices ([`cylinder_size`]: `2·segments + 2`): the top rim ring (indices `0..segments`,
/// vertex `j` at `(radius·cos φ, height/2, radius·sin φ)` with `φ = 2π·j/segments`), the bottom
/// rim ring (`segments..2·segments`, same angles at `−height/2`), the top cap centre
/// (`2·segments`) and the bottom cap centre (`2·segments + 1`). Each rim is one shared ring,
/// used by both the side and the cap. Triangles (`4·segments`): two per side quad, then a fan
/// per cap.
///
/// Normals are the normalized sum of the unit normals of the adjacent triangles, weighted by
/// each triangle's angle at the vertex, with no crease (the angle weighting makes the sum
/// independent of how the side quads are split). At a rim vertex the two side quads contribute
/// π/2 each and the cap `π − 2π/segments`: `normalize(π·cos(π/segments)·r̂ ± (π −
/// 2π/segments)·ŷ)` with `r̂` the radial direction; a cap centre gets `±ŷ`.
///
/// `BadParameters` for `segments < 3`, more than 65536 vertices, `radius` not finite or not
/// in (0, 16384], or `height` not finite or not in (0, 32768]; `BufferTooSmall` if a buffer
/// is too short.
pub fn cylinder(
    radius: f32,
    height: f32,
    segments: u16,
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    triangles: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    let needed = cylinder_size(segments)?;
    if !in_range(radius, MAX_EXTENT) || !in_range(height, 2.0 * MAX_EXTENT) {
        return Err(ShapeError::BadParameters);
    }
    check_buffers(needed, positions, normals, triangles)?;
    let s = segments as u32;
    let y = height / 2.0;
    // Angle weights: each side quad meets a rim vertex at a right angle; the cap fan's two
    // triangles there have base angles (π − 2π/s)/2 each.
    let (_, half_step) = sin_cos(PI / s as f32);
    let radial = PI * half_step;
    let axial = PI - 2.0 * PI / s as f32;
    for j in 0..s {
        let (sp, cp) = turn(j, s);
        for (ring, sign) in [(0, 1.0), (1, -1.0)] {
            let k = (ring * s + j) as usize;
            positions[k] = v3([radius * cp, sign * y, radius * sp]);
            normals[k] = v3(unit([radial * cp, sign * axial, radial * sp]));
        }
    }
    let (top, bottom) = (2 * s, 2 * s + 1);
    positions[top as usize] = v3([0.0, y, 0.0]);
    normals[top as usize] = v3([0.0, 1.0, 0.0]);
    positions[bottom as usize] = v3([0.0, -y, 0.0]);
    normals[bottom as usize] = v3([0.0, -1.0, 0.0]);

    let rim = |ring: u32, j: u32| (ring * s + j % s) as u16;
    let mut t = 0;
    for j in 0..s {
        let (a, b) = (rim(0, j), rim(0, j + 1));
        let (c, d) = (rim(1, j), rim(1, j + 1));
        triangles[t] = [a, b, d];
        triangles[t + 1] = [a, d, c];
        t += 2;
    }
    for j in 0..s {
        triangles[t] = [top as u16, rim(0, j + 1), rim(0, j)];
        triangles[t + 1] = [bottom as u16, rim(1, j), rim(1, j + 1)];
        t += 2;
    }
    Ok(needed)
}

#[cfg(test)]
mod tests;
