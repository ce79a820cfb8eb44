//! Vertex normals as the normalized sum of the adjacent faces' unit normals, with a crease
//! angle, computed into caller-provided buffers.
//!
//! At every corner of every triangle only the neighbouring faces within the crease angle of
//! that triangle are summed, so a sharp edge keeps a distinct normal on each side while a
//! smooth one is shared. Vertices at the same position are welded first (open patches, like
//! the Utah teapot's, then share normals across their seams), and a vertex is split into as
//! many output vertices as it has distinct corner normals.
//!
//! This is set-up work, done once per mesh (or offline by the host tools), so it uses `f32`.
//! Sizes: [`normals_size`] tells how long the scratch and output buffers must be.

use crate::math::{Scalar, Vec3};
use crate::transform::{sin_cos, SqrtApprox};

/// How each face's unit normal is weighted in a vertex's sum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// Every face counts once (the plain normalized sum).
    Unit,
    /// By the face's area.
    Area,
    /// By the face's angle at the vertex (independent of how a surface is triangulated).
    Angle,
}

/// Buffer sizes for [`crease_normals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NormalsSize {
    /// Entries of the scratch buffer (`u32`).
    pub scratch: usize,
    /// Largest possible number of output vertices (every corner its own vertex), capped at
    /// 65536.
    pub vertices: usize,
    /// Output triangles (as many as input triangles).
    pub triangles: usize,
}

/// Why normals could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalsError {
    /// A buffer is too short.
    BufferTooSmall {
        /// What the input needs.
        needed: NormalsSize,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
    },
    /// The split mesh would need more than 65536 vertices.
    TooManyVertices,
    /// More than 65536 input vertices or 2²⁸ triangles.
    TooLarge,
}

/// What [`crease_normals`] wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NormalsOutput {
    /// Output vertices (positions and normals written).
    pub vertices: usize,
    /// Output triangles.
    pub triangles: usize,
}

/// The buffer sizes for a mesh of `vertices` positions and `triangles` triangles.
///
/// Saturating: for inputs so large that a size would exceed `usize::MAX` (no buffer can be that
/// long), that size is `usize::MAX`, never a wrapped, too-small one; [`crease_normals`] refuses
/// such inputs anyway ([`NormalsError::TooLarge`]).
pub const fn normals_size(vertices: usize, triangles: usize) -> NormalsSize {
    let corners = triangles.saturating_mul(3);
    NormalsSize {
        // weld(n) + order(n) + offsets(n+1) + incidence(3m) + corner output(3m) + faces(4m)
        // + corner angles(3m).
        scratch: vertices
            .saturating_mul(3)
            .saturating_add(1)
            .saturating_add(triangles.saturating_mul(13)),
        vertices: if corners < 65536 { corners } else { 65536 },
        triangles,
    }
}

fn f(v: Vec3) -> [f32; 3] {
    [v.x.to_num(), v.y.to_num(), v.z.to_num()]
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn len(a: [f32; 3]) -> f32 {
    dot(a, a).sqrt_approx()
}

/// `atan2(y, x)` for `y ≥ 0`, in [0, π], error below 1e-5 rad (an odd polynomial after
/// reduction to [0, 1]).
fn atan2_pos(y: f32, x: f32) -> f32 {
    use core::f32::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (if x < 0.0 { -x } else { x }, y);
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let (t, swap) = if ay > ax {
        (ax / ay, true)
    } else {
        (ay / ax, false)
    };
    // atan on [0, 1]: reduce further with atan(t) = π/4 + atan((t − 1)/(t + 1)) for t > 0.4142.
    let (u, off) = if t > 0.414_213_56 {
        ((t - 1.0) / (t + 1.0), core::f32::consts::FRAC_PI_4)
    } else {
        (t, 0.0)
    };
    let u2 = u * u;
    let a = off
        + u * (1.0
            - u2 * (1.0 / 3.0
                - u2 * (1.0 / 5.0 - u2 * (1.0 / 7.0 - u2 * (1.0 / 9.0 - u2 / 11.0)))));
    let a = if swap { FRAC_PI_2 - a } else { a };
    if x < 0.0 {
        PI - a
    } else {
        a
    }
}

fn to_vec3(v: [f32; 3]) -> Vec3 {
    let c = |x: f32| Scalar::saturating_from_num(if x.is_finite() { x } else { 0.0 });
    Vec3::new(c(v[0]), c(v[1]), c(v[2]))
}

/// Computes vertex normals with a crease angle of `crease_degrees` (faces meeting at a larger
/// angle keep separate normals; 180 smooths everything, 0 gives face normals).
///
/// Writes the split mesh into `out_positions`, `out_normals` and `out_triangles` (triangle `t`
/// of the output is triangle `t` of the input) and returns the counts. Positions are welded
/// when exactly equal. A degenerate (zero-area) face adds nothing to any sum; a corner whose
/// sum is zero (it touches only degenerate faces) gets a zero normal, which the lighting
/// treats as "no direction" (ambient and emission only). A triangle with two corners at one
/// position (distinct input vertices, welded) can come out using one output vertex twice,
/// which [`Mesh::new`](crate::geometry::Mesh::new) refuses (`DegenerateFace`); every other
/// output is a mesh it accepts when the input positions are within its range.
#[allow(clippy::too_many_arguments)]
pub fn crease_normals(
    positions: &[Vec3],
    triangles: &[[u16; 3]],
    crease_degrees: f32,
    weighting: Weighting,
    scratch: &mut [u32],
    out_positions: &mut [Vec3],
    out_normals: &mut [Vec3],
    out_triangles: &mut [[u16; 3]],
) -> Result<NormalsOutput, NormalsError> {
    let (n, m) = (positions.len(), triangles.len());
    if n > 65536 || m >= 1 << 28 {
        return Err(NormalsError::TooLarge);
    }
    let size = normals_size(n, m);
    if scratch.len() < size.scratch || out_triangles.len() < m {
        return Err(NormalsError::BufferTooSmall { needed: size });
    }
    for (t, tri) in triangles.iter().enumerate() {
        if tri.iter().any(|&i| usize::from(i) >= n) {
            return Err(NormalsError::IndexOutOfRange { triangle: t });
        }
    }
    let cos_crease = {
        let d = if crease_degrees.is_nan() {
            0.0
        } else {
            crease_degrees.clamp(0.0, 180.0)
        };
        sin_cos(d * (core::f32::consts::PI / 180.0)).1
    };

    let (weld, rest) = scratch.split_at_mut(n);
    let (order, rest) = rest.split_at_mut(n);
    let (offsets, rest) = rest.split_at_mut(n + 1);
    let (incidence, rest) = rest.split_at_mut(3 * m);
    let (corner_out, rest) = rest.split_at_mut(3 * m);
    // Per face: unit normal (3 f32 bits), area (1), and per corner angle (stored in order).
    let (faces, rest) = rest.split_at_mut(4 * m);
    let (angles, _) = rest.split_at_mut(3 * m);

    // 1. Weld equal positions: sort indices by position, map each to its group's first.
    for (i, o) in order.iter_mut().enumerate() {
        *o = i as u32;
    }
    let key = |i: u32| {
        let p = positions[i as usize];
        (p.x.to_bits(), p.y.to_bits(), p.z.to_bits())
    };
    order.sort_unstable_by_key(|&i| (key(i), i));
    let mut g = 0;
    while g < n {
        let rep = order[g];
        let mut h = g;
        while h < n && key(order[h]) == key(rep) {
            weld[order[h] as usize] = rep;
            h += 1;
        }
        g = h;
    }

    // 2. Face normals, areas and corner angles.
    for (t, tri) in triangles.iter().enumerate() {
        let p = tri.map(|i| f(positions[usize::from(i)]));
        let c = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let l = len(c);
        let unit = if l > 0.0 && l.is_finite() {
            [c[0] / l, c[1] / l, c[2] / l]
        } else {
            [0.0; 3]
        };
        for k in 0..3 {
            faces[4 * t + k] = unit[k].to_bits();
        }
        faces[4 * t + 3] = (if l.is_finite() { l * 0.5 } else { 0.0 }).to_bits();
        for k in 0..3 {
            let (a, b) = (sub(p[(k + 1) % 3], p[k]), sub(p[(k + 2) % 3], p[k]));
            angles[3 * t + k] = atan2_pos(len(cross(a, b)), dot(a, b)).to_bits();
        }
    }
    let face = |t: usize| [0, 1, 2].map(|k| f32::from_bits(faces[4 * t + k]));

    // 3. Incidence lists per welded vertex (counting sort).
    offsets.fill(0);
    for tri in triangles {
        for &i in tri {
            offsets[weld[usize::from(i)] as usize + 1] += 1;
        }
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    // `order` is no longer needed: reuse it as the per-vertex fill cursor.
    for (v, o) in order.iter_mut().enumerate() {
        *o = offsets[v];
    }
    for (t, tri) in triangles.iter().enumerate() {
        for (k, &i) in tri.iter().enumerate() {
            let w = weld[usize::from(i)] as usize;
            if let Some(s) = incidence.get_mut(order[w] as usize) {
                *s = (3 * t + k) as u32;
            }
            order[w] += 1;
        }
    }

    // 4. Corner normals, splitting vertices by distinct normals.
    corner_out.fill(u32::MAX);
    let corner_normal = |c: usize| -> [f32; 3] {
        let (t, k) = (c / 3, c % 3);
        let w = weld[usize::from(triangles[t][k])] as usize;
        let nt = face(t);
        let mut sum = [0f32; 3];
        let mut all = [0f32; 3];
        for &ic in &incidence[offsets[w] as usize..offsets[w + 1] as usize] {
            let (t2, k2) = (ic as usize / 3, ic as usize % 3);
            let n2 = face(t2);
            let wgt = match weighting {
                Weighting::Unit => 1.0,
                Weighting::Area => f32::from_bits(faces[4 * t2 + 3]),
                Weighting::Angle => f32::from_bits(angles[3 * t2 + k2]),
            };
            for i in 0..3 {
                all[i] += wgt * n2[i];
            }
            if dot(nt, n2) >= cos_crease - 1e-6 {
                for i in 0..3 {
                    sum[i] += wgt * n2[i];
                }
            }
        }
        let s = if len(sum) > 0.0 { sum } else { all };
        let l = len(s);
        if l > 0.0 && l.is_finite() {
            [s[0] / l, s[1] / l, s[2] / l]
        } else {
            [0.0; 3]
        }
    };
    let mut count = 0usize;
    for c in 0..3 * m {
        if corner_out[c] != u32::MAX {
            continue;
        }
        let (t, k) = (c / 3, c % 3);
        let w = weld[usize::from(triangles[t][k])] as usize;
        let nc = to_vec3(corner_normal(c));
        if count >= 65536 {
            return Err(NormalsError::TooManyVertices);
        }
        let (Some(op), Some(on)) = (out_positions.get_mut(count), out_normals.get_mut(count))
        else {
            return Err(NormalsError::BufferTooSmall { needed: size });
        };
        *op = positions[w];
        *on = nc;
        corner_out[c] = count as u32;
        // Every other corner of the same welded vertex with the same normal shares it.
        for &ic in &incidence[offsets[w] as usize..offsets[w + 1] as usize] {
            let ic = ic as usize;
            if corner_out[ic] == u32::MAX && to_vec3(corner_normal(ic)) == nc {
                corner_out[ic] = count as u32;
            }
        }
        count += 1;
    }
    for (t, out) in out_triangles.iter_mut().enumerate().take(m) {
        *out = [0, 1, 2].map(|k| corner_out[3 * t + k] as u16);
    }
    Ok(NormalsOutput {
        vertices: count,
        triangles: m,
    })
}

#[cfg(test)]
mod tests;
