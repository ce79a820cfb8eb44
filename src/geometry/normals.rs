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
mod tests {
    //! `crease_normals` against a brute-force f64 reference written from its documentation:
    //! every corner sums, over every corner at the same position, the face normals within the
    //! crease angle of its own face (all of them if that sum is zero), weighted by 1, the
    //! face's area or its angle at that corner (`acos`), and corners share an output vertex
    //! exactly when they share a position and a normal.
    extern crate std;
    use super::*;
    use std::vec;
    use std::vec::Vec;

    type D3 = [f64; 3];
    /// Output positions, normals and triangles.
    type Split = (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>);

    fn d_sub(a: D3, b: D3) -> D3 {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn d_cross(a: D3, b: D3) -> D3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn d_dot(a: D3, b: D3) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn d_len(a: D3) -> f64 {
        d_dot(a, a).sqrt()
    }
    fn d_unit(a: D3) -> D3 {
        let l = d_len(a);
        if l > 0.0 {
            a.map(|c| c / l)
        } else {
            [0.0; 3]
        }
    }

    fn v3(p: D3) -> Vec3 {
        Vec3::new(
            Scalar::from_num(p[0]),
            Scalar::from_num(p[1]),
            Scalar::from_num(p[2]),
        )
    }

    /// The reference normal of every corner (`3t + k`).
    fn reference(pos: &[D3], tris: &[[u16; 3]], crease: f64, w: Weighting) -> Vec<D3> {
        let p = |t: usize, k: usize| pos[usize::from(tris[t][k])];
        let normal = |t: usize| d_unit(d_cross(d_sub(p(t, 1), p(t, 0)), d_sub(p(t, 2), p(t, 0))));
        let weight = |t: usize, k: usize| match w {
            Weighting::Unit => 1.0,
            Weighting::Area => {
                0.5 * d_len(d_cross(d_sub(p(t, 1), p(t, 0)), d_sub(p(t, 2), p(t, 0))))
            }
            Weighting::Angle => {
                let (a, b) = (
                    d_sub(p(t, (k + 1) % 3), p(t, k)),
                    d_sub(p(t, (k + 2) % 3), p(t, k)),
                );
                let l = d_len(a) * d_len(b);
                if l > 0.0 {
                    (d_dot(a, b) / l).clamp(-1.0, 1.0).acos()
                } else {
                    0.0
                }
            }
        };
        let mut out = Vec::new();
        for c in 0..3 * tris.len() {
            let (t, k) = (c / 3, c % 3);
            let nt = normal(t);
            let (mut sum, mut all) = ([0.0; 3], [0.0; 3]);
            for c2 in 0..3 * tris.len() {
                let (t2, k2) = (c2 / 3, c2 % 3);
                if p(t2, k2) != p(t, k) {
                    continue;
                }
                let n2 = normal(t2);
                let wg = weight(t2, k2);
                let mut within = false;
                if d_len(nt) > 0.0 && d_len(n2) > 0.0 {
                    let angle = d_dot(nt, n2).clamp(-1.0, 1.0).acos().to_degrees();
                    // The reference decides only away from the crease: a test mesh whose faces
                    // meet within 0.1° of it (other than coplanar faces) is a bad test mesh.
                    assert!(
                        angle < 1e-4 || (angle - crease).abs() > 0.1,
                        "{angle} at {crease}"
                    );
                    within = angle < 1e-4 || angle < crease;
                }
                for i in 0..3 {
                    all[i] += wg * n2[i];
                    if within {
                        sum[i] += wg * n2[i];
                    }
                }
            }
            out.push(d_unit(if d_len(sum) > 0.0 { sum } else { all }));
        }
        out
    }

    /// A skewed octahedron (one corner of it twice, to be welded), a zero-area sliver on one
    /// of its edges, a face with one vertex twice, and a flat quad apart from it.
    const POS: [D3; 12] = [
        [0.0, 0.0, 1.5],
        [1.0, 0.0, 0.0],
        [0.0, 1.25, 0.25],
        [-1.0, 0.0, 0.0],
        [0.0, -0.75, -0.25],
        [0.125, 0.25, -1.0],
        [1.0, 0.0, 0.0],
        [0.5, 0.0, 0.75],
        [2.0, 2.0, 2.0],
        [3.0, 2.0, 2.0],
        [2.0, 3.0, 2.0],
        [3.0, 3.0, 2.0],
    ];
    const TRIS: [[u16; 3]; 12] = [
        [0, 1, 2],
        [0, 2, 3],
        [0, 3, 4],
        [0, 4, 6],
        [5, 2, 1],
        [5, 3, 2],
        [5, 4, 3],
        [5, 1, 4],
        [0, 1, 7],
        [2, 2, 3],
        [8, 9, 11],
        [8, 11, 10],
    ];

    fn run(
        pos: &[D3],
        tris: &[[u16; 3]],
        crease: f32,
        w: Weighting,
    ) -> Result<Split, NormalsError> {
        let size = normals_size(pos.len(), tris.len());
        let p: Vec<Vec3> = pos.iter().map(|&q| v3(q)).collect();
        let mut scratch = vec![0u32; size.scratch];
        let (mut op, mut on) = (
            vec![Vec3::ZERO; size.vertices],
            vec![Vec3::ZERO; size.vertices],
        );
        let mut ot = vec![[0u16; 3]; tris.len()];
        let o = crease_normals(&p, tris, crease, w, &mut scratch, &mut op, &mut on, &mut ot)?;
        assert_eq!(o.triangles, tris.len());
        op.truncate(o.vertices);
        on.truncate(o.vertices);
        Ok((op, on, ot))
    }

    fn check(crease_arg: f32, crease: f64, w: Weighting) {
        let want = reference(&POS, &TRIS, crease, w);
        let (op, on, ot) = run(&POS, &TRIS, crease_arg, w).unwrap();
        for c in 0..3 * TRIS.len() {
            let (t, k) = (c / 3, c % 3);
            let v = usize::from(ot[t][k]);
            assert_eq!(op[v], v3(POS[usize::from(TRIS[t][k])]), "corner {c}");
            let got = [on[v].x, on[v].y, on[v].z].map(|s| s.to_num::<f64>());
            for i in 0..3 {
                let e = (got[i] - want[c][i]).abs();
                assert!(
                    e < 1e-4,
                    "{w:?} {crease}° corner {c}: {got:?} against {:?}",
                    want[c]
                );
            }
            // Shared exactly when position and normal are.
            for c2 in 0..c {
                let (t2, k2) = (c2 / 3, c2 % 3);
                let same_pos = POS[usize::from(TRIS[t][k])] == POS[usize::from(TRIS[t2][k2])];
                let d = d_len(d_sub(want[c], want[c2]));
                assert!(!(1e-9..=1e-3).contains(&d), "ambiguous test mesh");
                let shared = ot[t][k] == ot[t2][k2];
                assert_eq!(
                    shared,
                    same_pos && d < 1e-9,
                    "{w:?} {crease}° corners {c2}, {c}"
                );
            }
        }
        // Every output vertex is used.
        let mut used = vec![false; op.len()];
        for i in ot.iter().flatten() {
            used[usize::from(*i)] = true;
        }
        assert!(used.iter().all(|&u| u));
    }

    #[test]
    fn normals_follow_the_f64_reference() {
        for w in [Weighting::Unit, Weighting::Area, Weighting::Angle] {
            for crease in [0.0, 20.0, 75.0, 120.0, 180.0] {
                check(crease as f32, crease, w);
            }
            // Out of range and NaN: clamped, NaN as 0.
            check(-5.0, 0.0, w);
            check(f32::NAN, 0.0, w);
            check(400.0, 180.0, w);
        }
    }

    #[test]
    fn inputs_and_buffers_are_checked() {
        let size = normals_size(POS.len(), TRIS.len());
        let p: Vec<Vec3> = POS.iter().map(|&q| v3(q)).collect();
        let mut scratch = vec![0u32; size.scratch];
        let mut op = vec![Vec3::ZERO; size.vertices];
        let mut on = vec![Vec3::ZERO; size.vertices];
        let mut ot = vec![[0u16; 3]; TRIS.len()];
        let small = Err(NormalsError::BufferTooSmall { needed: size });
        let u = Weighting::Unit;
        let s = size.scratch;
        let r = crease_normals(
            &p,
            &TRIS,
            0.0,
            u,
            &mut scratch[..s - 1],
            &mut op,
            &mut on,
            &mut ot,
        );
        assert_eq!(r, small);
        let r = crease_normals(
            &p,
            &TRIS,
            0.0,
            u,
            &mut scratch,
            &mut op,
            &mut on,
            &mut ot[..11],
        );
        assert_eq!(r, small);
        // Face normals: the octahedron's 8 faces, 3 vertices each, 5 more for the sliver and
        // the doubled-vertex face, 4 for the quad: 33 vertices out (the reference's classes).
        let (vo, _, _) = run(&POS, &TRIS, 0.0, u).unwrap();
        assert_eq!(vo.len(), 33);
        let r = crease_normals(
            &p,
            &TRIS,
            0.0,
            u,
            &mut scratch,
            &mut op[..32],
            &mut on,
            &mut ot,
        );
        assert_eq!(r, small);
        let r = crease_normals(
            &p,
            &TRIS,
            0.0,
            u,
            &mut scratch,
            &mut op,
            &mut on[..32],
            &mut ot,
        );
        assert_eq!(r, small);
        let r = crease_normals(
            &p,
            &TRIS,
            0.0,
            u,
            &mut scratch,
            &mut op[..33],
            &mut on[..33],
            &mut ot,
        );
        assert_eq!(r.map(|o| o.vertices), Ok(33));
        let mut bad = TRIS;
        bad[7][2] = 12;
        let r = crease_normals(&p, &bad, 0.0, u, &mut scratch, &mut op, &mut on, &mut ot);
        assert_eq!(r, Err(NormalsError::IndexOutOfRange { triangle: 7 }));
        bad[7][2] = 11;
        assert!(crease_normals(&p, &bad, 0.0, u, &mut scratch, &mut op, &mut on, &mut ot).is_ok());
    }

    /// 21 845 separate triangles (65 535 positions, as many vertices out) and one more on two
    /// of their corners and a 65 536th position, at another angle: 65 538 vertices out.
    #[test]
    fn vertex_limits_are_kept() {
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        for t in 0..21845u32 {
            let (x, y) = (f64::from(t % 181), f64::from(t / 181));
            pos.extend([[x, y, 0.0], [x + 0.5, y, 0.0], [x, y + 0.5, 0.25]]);
            tris.push([0, 1, 2].map(|k| (3 * t + k) as u16));
        }
        pos.push([0.25, 0.25, 5.0]);
        tris.push([0, 1, 65535]);
        let size = normals_size(pos.len(), tris.len());
        assert_eq!(size.vertices, 65536);
        assert_eq!(
            run(&pos, &tris, 0.0, Weighting::Unit).err(),
            Some(NormalsError::TooManyVertices)
        );
        // Without the extra triangle: exactly 65 535 out.
        let (vo, _, _) = run(&pos, &tris[..21845], 0.0, Weighting::Unit).unwrap();
        assert_eq!(vo.len(), 65535);
        pos.push([0.0; 3]);
        assert_eq!(
            run(&pos, &tris, 0.0, Weighting::Unit).err(),
            Some(NormalsError::TooLarge)
        );
    }

    #[test]
    fn sizes_by_hand() {
        let s = normals_size(10, 4);
        assert_eq!(
            s,
            NormalsSize {
                scratch: 30 + 1 + 52,
                vertices: 12,
                triangles: 4
            }
        );
        assert_eq!(normals_size(0, 0).scratch, 1);
        assert_eq!(normals_size(1, 21845).vertices, 65535);
        assert_eq!(normals_size(1, 21846).vertices, 65536);
        let s = normals_size(usize::MAX, 1);
        assert_eq!((s.scratch, s.vertices), (usize::MAX, 3));
        let s = normals_size(0, usize::MAX / 4);
        assert_eq!(
            (s.scratch, s.vertices, s.triangles),
            (usize::MAX, 65536, usize::MAX / 4)
        );
        assert_eq!(normals_size(0, usize::MAX / 13 + 1).scratch, usize::MAX);
    }

    #[test]
    fn atan2_pos_is_within_its_bound() {
        let mut worst = 0f64;
        for i in 0..=2000 {
            let a = core::f64::consts::PI * f64::from(i) / 2000.0;
            for r in [1e-3, 0.7, 1.0, 123.0] {
                let (y, x) = ((r * a.sin()).max(0.0) as f32, (r * a.cos()) as f32);
                let e = (f64::from(atan2_pos(y, x)) - f64::from(y).atan2(f64::from(x))).abs();
                worst = worst.max(e);
            }
        }
        assert!(worst < 1e-5, "{worst}");
        assert_eq!(atan2_pos(0.0, 0.0), 0.0);
        assert_eq!(atan2_pos(0.0, -2.0), core::f32::consts::PI);
        assert_eq!(atan2_pos(3.0, 0.0), core::f32::consts::FRAC_PI_2);
    }

    #[test]
    fn f32_helpers_by_hand() {
        assert_eq!(sub([5.0, 7.0, 9.0], [1.0, 2.0, 4.0]), [4.0, 5.0, 5.0]);
        assert_eq!(cross([1.0, 2.0, 3.0], [4.0, 5.0, 7.0]), [-1.0, 5.0, -3.0]);
        assert_eq!(dot([1.0, 2.0, 3.0], [4.0, -5.0, 7.0]), 15.0);
        assert!((len([3.0, 4.0, 12.0]) - 13.0).abs() < 1e-5);
        let s = |v: Vec3| [v.x, v.y, v.z].map(|c| c.to_num::<f64>());
        assert_eq!(
            s(to_vec3([0.5, -2.25, 1e9])),
            [0.5, -2.25, 32767.0 + 65535.0 / 65536.0]
        );
        assert_eq!(
            s(to_vec3([f32::NAN, f32::INFINITY, -1e9])),
            [0.0, 0.0, -32768.0]
        );
        assert_eq!(f(v3([1.5, -0.25, 3.0])), [1.5, -0.25, 3.0]);
    }
}
