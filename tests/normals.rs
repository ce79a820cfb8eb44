//! Crease-angle vertex normals against a plain f64 implementation of the same definition.

use microshade::geometry::normals::{crease_normals, normals_size, NormalsError, Weighting};
use microshade::geometry::Mesh;
use microshade::math::Vec3;

/// The plain definition, in f64: for each corner, the normalized (weighted) sum of the unit
/// normals of the faces around the same position whose normal is within the crease angle of
/// this face's normal.
fn reference(
    p: &[[f64; 3]],
    t: &[[usize; 3]],
    crease_deg: f64,
    w: Weighting,
) -> Vec<[[f64; 3]; 3]> {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let norm = |a: [f64; 3]| {
        let l = dot(a, a).sqrt();
        if l > 0.0 {
            [a[0] / l, a[1] / l, a[2] / l]
        } else {
            [0.0; 3]
        }
    };
    let faces: Vec<([f64; 3], f64)> = t
        .iter()
        .map(|f| {
            let c = cross(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]]));
            (norm(c), dot(c, c).sqrt() / 2.0)
        })
        .collect();
    let angle = |f: &[usize; 3], k: usize| {
        let (a, b) = (
            sub(p[f[(k + 1) % 3]], p[f[k]]),
            sub(p[f[(k + 2) % 3]], p[f[k]]),
        );
        dot(norm(a), norm(b)).clamp(-1.0, 1.0).acos()
    };
    let cosc = crease_deg.to_radians().cos();
    t.iter()
        .enumerate()
        .map(|(ti, f)| {
            [0, 1, 2].map(|k| {
                let pos = p[f[k]];
                let mut s = [0.0; 3];
                for (tj, g) in t.iter().enumerate() {
                    for (kj, &vj) in g.iter().enumerate() {
                        if p[vj] != pos || dot(faces[ti].0, faces[tj].0) < cosc - 1e-9 {
                            continue;
                        }
                        let wt = match w {
                            Weighting::Unit => 1.0,
                            Weighting::Area => faces[tj].1,
                            Weighting::Angle => angle(g, kj),
                        };
                        for (si, fi) in s.iter_mut().zip(faces[tj].0) {
                            *si += wt * fi;
                        }
                    }
                }
                norm(s)
            })
        })
        .collect()
}

struct Out {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u16; 3]>,
}

fn run(p: &[[f64; 3]], t: &[[usize; 3]], crease: f32, w: Weighting) -> Out {
    let pos: Vec<Vec3> = p
        .iter()
        .map(|v| Vec3::from_f32(v[0] as f32, v[1] as f32, v[2] as f32).unwrap())
        .collect();
    let tri: Vec<[u16; 3]> = t.iter().map(|f| f.map(|i| i as u16)).collect();
    let size = normals_size(pos.len(), tri.len());
    let mut scratch = vec![0u32; size.scratch];
    let mut op = vec![Vec3::ZERO; size.vertices];
    let mut on = vec![Vec3::ZERO; size.vertices];
    let mut ot = vec![[0u16; 3]; size.triangles];
    let r = crease_normals(
        &pos,
        &tri,
        crease,
        w,
        &mut scratch,
        &mut op,
        &mut on,
        &mut ot,
    )
    .unwrap();
    op.truncate(r.vertices);
    on.truncate(r.vertices);
    // The output must be a valid mesh.
    Mesh::new(&op, &on, &ot).unwrap();
    Out {
        positions: op,
        normals: on,
        triangles: ot,
    }
}

/// Runs both and returns the largest corner-normal difference and the output vertex count.
fn check(p: &[[f64; 3]], t: &[[usize; 3]], crease: f32, w: Weighting) -> (f64, Out) {
    // The input positions as the library sees them (16.16).
    let q: Vec<[f64; 3]> = p
        .iter()
        .map(|v| {
            let c = Vec3::from_f32(v[0] as f32, v[1] as f32, v[2] as f32).unwrap();
            [c.x.to_num(), c.y.to_num(), c.z.to_num()]
        })
        .collect();
    let want = reference(&q, t, f64::from(crease), w);
    let out = run(p, t, crease, w);
    let mut worst = 0f64;
    for (ti, f) in out.triangles.iter().enumerate() {
        for k in 0..3 {
            let o = usize::from(f[k]);
            let n = out.normals[o];
            let got = [n.x.to_num::<f64>(), n.y.to_num(), n.z.to_num()];
            for i in 0..3 {
                worst = worst.max((got[i] - want[ti][k][i]).abs());
            }
            // Output positions are the corners' positions.
            let op = out.positions[o];
            assert_eq!(
                [op.x.to_num::<f64>(), op.y.to_num(), op.z.to_num()],
                q[t[ti][k]]
            );
        }
    }
    (worst, out)
}

fn cube_shared() -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    // 8 corners shared by all faces, 12 triangles counter-clockwise from outside.
    let p: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            [
                if i & 1 != 0 { 1.0 } else { -1.0 },
                if i & 2 != 0 { 1.0 } else { -1.0 },
                if i & 4 != 0 { 1.0 } else { -1.0 },
            ]
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut t = Vec::new();
    for q in quads {
        t.push([q[0], q[1], q[2]]);
        t.push([q[0], q[2], q[3]]);
    }
    (p, t)
}

#[test]
fn cube_at_30_degrees_keeps_flat_faces() {
    let (p, t) = cube_shared();
    let (worst, out) = check(&p, &t, 30.0, Weighting::Unit);
    assert!(worst < 1e-4, "{worst}");
    // Every corner of a face carries the face normal: 4 vertices per face.
    assert_eq!(out.positions.len(), 24);
    for n in &out.normals {
        let c = [n.x.to_num::<f32>(), n.y.to_num(), n.z.to_num()];
        assert_eq!(c.iter().filter(|v| v.abs() > 0.999).count(), 1, "{c:?}");
    }
    // At 180° everything is smoothed: 8 vertices along the diagonals.
    let (worst, out) = check(&p, &t, 180.0, Weighting::Angle);
    assert!(worst < 1e-4);
    assert_eq!(out.positions.len(), 8);
}

#[test]
fn sphere_is_smooth() {
    let m = microshade_ref::mesh::uv_sphere(32, 16);
    for w in [Weighting::Unit, Weighting::Area, Weighting::Angle] {
        let (worst, out) = check(&m.positions, &m.triangles, 45.0, w);
        assert!(worst < 1e-4, "{w:?}: {worst}");
        assert_eq!(out.positions.len(), 482, "{w:?}: one normal per vertex");
        // Near the analytic normal (the position) away from the poles' fans.
        for (p, n) in out.positions.iter().zip(&out.normals) {
            let d = p.x.to_num::<f64>() * n.x.to_num::<f64>()
                + p.y.to_num::<f64>() * n.y.to_num::<f64>()
                + p.z.to_num::<f64>() * n.z.to_num::<f64>();
            assert!(d > 0.99, "{w:?}: {d}");
        }
    }
}

#[test]
fn cylinder_has_smooth_side_and_sharp_rims() {
    // Shared rim vertices between side and caps, plus cap centres.
    let seg = 24;
    let mut p = Vec::new();
    for y in [-1.0, 1.0] {
        for i in 0..seg {
            let a = i as f64 * std::f64::consts::TAU / seg as f64;
            p.push([a.cos(), y, -a.sin()]);
        }
    }
    p.push([0.0, -1.0, 0.0]);
    p.push([0.0, 1.0, 0.0]);
    let mut t = Vec::new();
    for i in 0..seg {
        let j = (i + 1) % seg;
        t.push([i, j, seg + j]);
        t.push([i, seg + j, seg + i]);
        t.push([2 * seg, j, i]);
        t.push([2 * seg + 1, seg + i, seg + j]);
    }
    let (worst, out) = check(&p, &t, 40.0, Weighting::Angle);
    assert!(worst < 1e-4, "{worst}");
    // Rim vertices split in two: one radial, one axial.
    assert_eq!(out.positions.len(), 4 * seg + 2);
    for (pos, n) in out.positions.iter().zip(&out.normals) {
        let ny = n.y.to_num::<f64>();
        let on_rim = pos.x.to_num::<f64>().hypot(pos.z.to_num()) > 0.5;
        assert!(
            ny.abs() > 0.9999 || (on_rim && ny.abs() < 1e-4),
            "normal {n:?} at {pos:?}"
        );
    }
}

#[test]
fn teapot_has_no_seams() {
    let m = microshade_ref::mesh::load_obj(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/teapot.obj"
    )))
    .unwrap();
    let (worst, out) = check(&m.positions, &m.triangles, 60.0, Weighting::Angle);
    assert!(worst < 1e-4, "{worst}");
    // Smoothing everything: one normal per distinct position, so no seam survives welding.
    let (_, all) = check(&m.positions, &m.triangles, 180.0, Weighting::Angle);
    let mut distinct: Vec<_> = all
        .positions
        .iter()
        .map(|p| (p.x.to_bits(), p.y.to_bits(), p.z.to_bits()))
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(all.positions.len(), distinct.len());
    assert!(
        all.positions.len() < m.positions.len(),
        "patch seams were welded"
    );
    let _ = out;
}

#[test]
fn bad_inputs_are_errors() {
    let p = [Vec3::ZERO; 3];
    let size = normals_size(3, 1);
    let mut scratch = vec![0u32; size.scratch];
    let mut op = vec![Vec3::ZERO; 3];
    let mut on = vec![Vec3::ZERO; 3];
    let mut ot = vec![[0u16; 3]; 1];
    let r = crease_normals(
        &p,
        &[[0, 1, 5]],
        30.0,
        Weighting::Unit,
        &mut scratch,
        &mut op,
        &mut on,
        &mut ot,
    );
    assert_eq!(r, Err(NormalsError::IndexOutOfRange { triangle: 0 }));
    let r = crease_normals(
        &p,
        &[[0, 1, 2]],
        30.0,
        Weighting::Unit,
        &mut scratch[..3],
        &mut op,
        &mut on,
        &mut ot,
    );
    assert_eq!(r, Err(NormalsError::BufferTooSmall { needed: size }));
    // A degenerate triangle: zero normals, no panic; NaN crease acts as 0.
    let r = crease_normals(
        &p,
        &[[0, 1, 2]],
        f32::NAN,
        Weighting::Area,
        &mut scratch,
        &mut op,
        &mut on,
        &mut ot,
    )
    .unwrap();
    assert_eq!(r.vertices, 1);
    assert_eq!(on[0], Vec3::ZERO);
}

#[test]
fn meshes_are_validated() {
    use microshade::geometry::MeshError;
    let p = [
        Vec3::ZERO,
        Vec3::from_f32(1.0, 0.0, 0.0).unwrap(),
        Vec3::from_f32(0.0, 1.0, 0.0).unwrap(),
    ];
    let n = [Vec3::ZERO; 3];
    assert!(Mesh::new(&p, &n, &[[0, 1, 2]]).is_ok());
    assert_eq!(
        Mesh::new(&p, &n, &[[0, 1, 3]]).err(),
        Some(MeshError::IndexOutOfRange {
            triangle: 0,
            index: 3
        })
    );
    assert_eq!(
        Mesh::new(&p, &n, &[[0, 1, 2], [1, 1, 2]]).err(),
        Some(MeshError::DegenerateFace { triangle: 1 })
    );
    assert_eq!(
        Mesh::new(&p, &n[..2], &[[0, 1, 2]]).err(),
        Some(MeshError::NormalCount {
            positions: 3,
            normals: 2
        })
    );
    let far = [
        Vec3::ZERO,
        Vec3::from_f32(20000.0, 0.0, 0.0).unwrap(),
        Vec3::ZERO,
    ];
    assert_eq!(
        Mesh::new(&far, &n, &[[0, 1, 2]]).err(),
        Some(MeshError::CoordinateOutOfRange { vertex: 1 })
    );
    // Collinear but distinct vertices are accepted (and draw nothing).
    let line = [
        Vec3::ZERO,
        Vec3::from_f32(1.0, 0.0, 0.0).unwrap(),
        Vec3::from_f32(2.0, 0.0, 0.0).unwrap(),
    ];
    assert!(Mesh::new(&line, &n, &[[0, 1, 2]]).is_ok());
    // Const construction, as flash-resident firmware data would do.
    const P: [Vec3; 3] = [
        Vec3::from_bits(0, 0, 0),
        Vec3::from_bits(65536, 0, 0),
        Vec3::from_bits(0, 65536, 0),
    ];
    const N3: [Vec3; 3] = [Vec3::from_bits(0, 0, 65536); 3];
    const T: [[u16; 3]; 1] = [[0, 1, 2]];
    const M: Result<Mesh<'static>, MeshError> = Mesh::new(&P, &N3, &T);
    assert!(M.is_ok());
}
