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
        Weighting::Area => 0.5 * d_len(d_cross(d_sub(p(t, 1), p(t, 0)), d_sub(p(t, 2), p(t, 0)))),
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

fn run(pos: &[D3], tris: &[[u16; 3]], crease: f32, w: Weighting) -> Result<Split, NormalsError> {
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
