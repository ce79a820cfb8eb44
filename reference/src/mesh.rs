//! Host-side triangle meshes for test scenes: procedural shapes and a minimal OBJ reader.
//!
//! Triangles are counter-clockwise seen from outside (their face normal `(b−a)×(c−a)` points
//! outwards). Normals are per vertex.

use crate::{add, normalize, sub, Vec3};
use std::f64::consts::PI;

/// An indexed triangle mesh.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (one per position; unit length, or zero where undefined).
    pub normals: Vec<Vec3>,
    /// Triangles as indices into `positions`, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
}

/// `a × b`.
fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A UV sphere of radius 1 with its poles on the y axis.
///
/// Vertices: the north pole `(0, 1, 0)`, then `rings − 1` rings of `segments` vertices (ring
/// `i` at polar angle `π·i/rings`, vertex `j` at azimuth `2π·j/segments`), then the south pole.
/// Triangles: the top cap fan, two triangles per quad of each band, the bottom cap fan. The
/// normal is the position. For `(32, 16)`: 482 vertices, 960 triangles.
///
/// Requires `segments >= 3` and `rings >= 2`.
pub fn uv_sphere(segments: usize, rings: usize) -> Mesh {
    assert!(
        segments >= 3 && rings >= 2,
        "uv_sphere needs segments >= 3, rings >= 2"
    );
    let mut positions = vec![[0.0, 1.0, 0.0]];
    for i in 1..rings {
        let theta = PI * i as f64 / rings as f64;
        let (r, y) = (theta.sin(), theta.cos());
        for j in 0..segments {
            let phi = 2.0 * PI * j as f64 / segments as f64;
            positions.push([r * phi.cos(), y, r * phi.sin()]);
        }
    }
    positions.push([0.0, -1.0, 0.0]);
    let south = positions.len() - 1;
    // Index of vertex j of ring i (1-based ring).
    let ring = |i: usize, j: usize| 1 + (i - 1) * segments + j % segments;

    let mut triangles = Vec::new();
    for j in 0..segments {
        triangles.push([0, ring(1, j + 1), ring(1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    for j in 0..segments {
        triangles.push([south, ring(rings - 1, j), ring(rings - 1, j + 1)]);
    }
    Mesh {
        normals: positions.clone(),
        positions,
        triangles,
    }
}

/// A torus around the y axis: tube centre circle of radius `major` in the xz plane, tube
/// radius `minor`; `segments` steps around y, `sides` steps around the tube. Normals are the
/// analytic unit normals. Vertex `(i, j)` is at index `i·sides + j`.
///
/// Requires `segments >= 3`, `sides >= 3`.
pub fn torus(major: f64, minor: f64, segments: usize, sides: usize) -> Mesh {
    assert!(
        segments >= 3 && sides >= 3,
        "torus needs segments, sides >= 3"
    );
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for i in 0..segments {
        let u = 2.0 * PI * i as f64 / segments as f64;
        let (su, cu) = u.sin_cos();
        for j in 0..sides {
            let v = 2.0 * PI * j as f64 / sides as f64;
            let (sv, cv) = v.sin_cos();
            let r = major + minor * cv;
            positions.push([r * cu, minor * sv, r * su]);
            normals.push([cv * cu, sv, cv * su]);
        }
    }
    let idx = |i: usize, j: usize| (i % segments) * sides + j % sides;
    let mut triangles = Vec::new();
    for i in 0..segments {
        for j in 0..sides {
            let a = idx(i, j);
            let b = idx(i, j + 1);
            let c = idx(i + 1, j + 1);
            let d = idx(i + 1, j);
            // (b − a) runs around the tube, (d − a) around y; tube × y points outwards.
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Mesh {
        positions,
        normals,
        triangles,
    }
}

/// The cube `[−1, 1]³`: 24 vertices (4 per face, carrying the face normal), 12 triangles,
/// counter-clockwise seen from outside.
pub fn cube() -> Mesh {
    // (normal, t1, t2) with t1 × t2 = normal.
    let faces: [(Vec3, Vec3, Vec3); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    let mut mesh = Mesh::default();
    for (n, t1, t2) in faces {
        let base = mesh.positions.len();
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let mut p = n;
            for k in 0..3 {
                p[k] += a * t1[k] + b * t2[k];
            }
            mesh.positions.push(p);
            mesh.normals.push(n);
        }
        mesh.triangles.push([base, base + 1, base + 2]);
        mesh.triangles.push([base, base + 2, base + 3]);
    }
    mesh
}

/// Resolve one OBJ face index token (`a`, `a/b`, `a//c`, `a/b/c`; 1-based or negative
/// relative to the vertices read so far).
fn face_index(token: &str, count: usize, line: usize) -> Result<usize, String> {
    let first = token.split('/').next().unwrap_or("");
    let i: i64 = first
        .parse()
        .map_err(|_| format!("line {line}: bad face index '{token}'"))?;
    let resolved = if i > 0 {
        i - 1
    } else if i < 0 {
        count as i64 + i
    } else {
        return Err(format!("line {line}: face index 0"));
    };
    if resolved < 0 || resolved >= count as i64 {
        return Err(format!(
            "line {line}: face index {i} out of range ({count} vertices)"
        ));
    }
    Ok(resolved as usize)
}

/// Parse Wavefront OBJ text: `v x y z` (a 4th coordinate is ignored) and `f a b c ...`
/// (1-based, also `a/b/c` forms and negative indices; polygons are fan-triangulated). Other
/// lines are ignored.
///
/// The normals are the normalized sum of the area-weighted face normals (`(b−a)×(c−a)`) of
/// the triangles around each vertex, so they are smooth everywhere; a vertex whose sum is zero
/// (e.g. unused) gets the zero normal.
pub fn parse_obj(text: &str) -> Result<Mesh, String> {
    let mut mesh = Mesh::default();
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let content = raw.split('#').next().unwrap_or("");
        let mut tokens = content.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut p = [0.0; 3];
                for c in p.iter_mut() {
                    let t = tokens
                        .next()
                        .ok_or_else(|| format!("line {line}: vertex needs 3 coordinates"))?;
                    *c = t
                        .parse()
                        .map_err(|_| format!("line {line}: bad coordinate '{t}'"))?;
                }
                mesh.positions.push(p);
            }
            Some("f") => {
                let idx = tokens
                    .map(|t| face_index(t, mesh.positions.len(), line))
                    .collect::<Result<Vec<usize>, String>>()?;
                if idx.len() < 3 {
                    return Err(format!("line {line}: face needs at least 3 vertices"));
                }
                for k in 1..idx.len() - 1 {
                    mesh.triangles.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    let mut sums = vec![[0.0; 3]; mesh.positions.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i]);
        let face = cross(sub(b, a), sub(c, a));
        for &i in t {
            sums[i] = add(sums[i], face);
        }
    }
    mesh.normals = sums.into_iter().map(normalize).collect();
    Ok(mesh)
}

/// Read and [`parse_obj`] a file.
pub fn load_obj(path: &std::path::Path) -> Result<Mesh, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_obj(&text).map_err(|e| format!("{}: {e}", path.display()))
}

impl Mesh {
    /// Centre the bounding box at the origin and scale uniformly so that the largest
    /// half-extent is 1. Normals are unchanged (a uniform scale keeps their directions).
    /// An empty mesh is left alone; a single point is only moved to the origin.
    pub fn normalize_to_unit(&mut self) {
        if self.positions.is_empty() {
            return;
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let centre = [0, 1, 2].map(|k| (lo[k] + hi[k]) / 2.0);
        let half = (0..3).map(|k| (hi[k] - lo[k]) / 2.0).fold(0.0, f64::max);
        let s = if half > 0.0 { 1.0 / half } else { 1.0 };
        for p in &mut self.positions {
            for k in 0..3 {
                p[k] = (p[k] - centre[k]) * s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{dot, length};
    use std::collections::HashMap;

    fn face_normal(m: &Mesh, t: [usize; 3]) -> Vec3 {
        let [a, b, c] = t.map(|i| m.positions[i]);
        cross(sub(b, a), sub(c, a))
    }

    fn centroid(m: &Mesh, t: [usize; 3]) -> Vec3 {
        let [a, b, c] = t.map(|i| m.positions[i]);
        [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0)
    }

    /// Every directed edge (by key) used exactly once and its reverse exactly once: closed
    /// (each undirected edge in exactly two triangles) and consistently oriented.
    fn assert_closed<K: std::hash::Hash + Eq + Copy + std::fmt::Debug>(
        m: &Mesh,
        key: impl Fn(usize) -> K,
    ) {
        let mut directed: HashMap<(K, K), usize> = HashMap::new();
        for t in &m.triangles {
            for e in 0..3 {
                let (a, b) = (key(t[e]), key(t[(e + 1) % 3]));
                assert_ne!(a, b, "degenerate edge");
                *directed.entry((a, b)).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "directed edge {a:?}->{b:?} used {n} times");
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "edge {a:?}-{b:?} not shared"
            );
        }
    }

    #[test]
    fn sphere_counts_orientation_and_normals() {
        let m = uv_sphere(32, 16);
        assert_eq!(m.positions.len(), 482);
        assert_eq!(m.normals.len(), 482);
        assert_eq!(m.triangles.len(), 960);
        assert_eq!(m.positions[0], [0.0, 1.0, 0.0]);
        assert_eq!(m.positions[481], [0.0, -1.0, 0.0]);
        for t in &m.triangles {
            let n = face_normal(&m, *t);
            assert!(
                dot(n, centroid(&m, *t)) > 0.0,
                "triangle {t:?} not CCW outside"
            );
        }
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((length(*p) - 1.0).abs() < 1e-12);
            assert_eq!(p, n);
        }
        assert_closed(&m, |i| i);
        // Small case: (3, 2) is a triangular bipyramid: 5 vertices, 6 triangles.
        let s = uv_sphere(3, 2);
        assert_eq!((s.positions.len(), s.triangles.len()), (5, 6));
        assert_closed(&s, |i| i);
    }

    #[test]
    fn torus_closed_and_outward() {
        let (major, minor) = (1.0, 0.4);
        let m = torus(major, minor, 24, 12);
        assert_eq!(m.positions.len(), 24 * 12);
        assert_eq!(m.triangles.len(), 2 * 24 * 12);
        assert_closed(&m, |i| i);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((length(*n) - 1.0).abs() < 1e-12);
            // The point is on the tube: its distance from the centre circle is `minor`, and
            // the normal points from the circle to the point.
            let ring = normalize([p[0], 0.0, p[2]]);
            let on_circle = [ring[0] * major, 0.0, ring[2] * major];
            let d = sub(*p, on_circle);
            assert!((length(d) - minor).abs() < 1e-12);
            let nd = normalize(d);
            for k in 0..3 {
                assert!((nd[k] - n[k]).abs() < 1e-12);
            }
        }
        for t in &m.triangles {
            let avg = t.iter().fold([0.0; 3], |s, &i| add(s, m.normals[i]));
            assert!(dot(face_normal(&m, *t), avg) > 0.0, "triangle {t:?} inward");
        }
    }

    #[test]
    fn cube_faces_closed_outward() {
        let m = cube();
        assert_eq!(m.positions.len(), 24);
        assert_eq!(m.triangles.len(), 12);
        for p in &m.positions {
            assert!(p.iter().all(|&x| x == 1.0 || x == -1.0));
        }
        for t in &m.triangles {
            let f = face_normal(&m, *t);
            assert!(dot(f, centroid(&m, *t)) > 0.0);
            // Each vertex carries the face normal: (b−a)×(c−a) has length 2·area = 4 here.
            for &i in t {
                let n = m.normals[i];
                assert_eq!(length(n), 1.0);
                for k in 0..3 {
                    assert_eq!(f[k], 4.0 * n[k]);
                }
            }
        }
        // Closed once the 24 vertices are welded to the 8 corner positions.
        let key = |i: usize| m.positions[i].map(|x| x as i64);
        assert_closed(&m, key);
    }

    #[test]
    fn parse_obj_quad_and_ignored_lines() {
        let text = "# a unit quad in z = 0, CCW from +z\n\
                    o quad\n\
                    v 0 0 0\n\
                    v 1 0 0\n\
                    v 1 1 0 1.0\n\
                    v 0 1 0\n\
                    vt 0 0\n\
                    vn 0 0 1\n\
                    s off\n\
                    \n\
                    f 1 2 3 4\n";
        let m = parse_obj(text).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.positions[2], [1.0, 1.0, 0.0]);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        for n in &m.normals {
            assert_eq!(*n, [0.0, 0.0, 1.0]);
        }
    }

    #[test]
    fn parse_obj_slashes_negative_and_area_weighting() {
        // Triangle A (0,0,0),(2,0,0),(0,2,0): (b−a)×(c−a) = (0,0,4).
        // Triangle B (0,0,0),(0,1,0),(0,0,1): (0,1,0)×(0,0,1) = (1,0,0).
        // The shared origin gets normalize((1,0,4)) = (1,0,4)/√17; the others the unit face
        // normal of their one triangle; vertex 6 is unused ⇒ zero normal.
        let text = "v 0 0 0\n\
                    v 2 0 0\n\
                    v 0 2 0\n\
                    f 1/1/1 2/2/2 3/3/3\n\
                    v 0 1 0\n\
                    v 0 0 1\n\
                    f -5//1 -2//1 -1//1\n\
                    v 9 9 9\n";
        let m = parse_obj(text).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 3, 4]]);
        let r = 17f64.sqrt();
        let want = [
            [1.0 / r, 0.0, 4.0 / r],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
        ];
        for (got, want) in m.normals.iter().zip(want) {
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() < 1e-15, "{got:?} vs {want:?}");
            }
        }
        // A pentagon is fan-triangulated: 1 2 3 4 5 ⇒ (1,2,3), (1,3,4), (1,4,5).
        let p = parse_obj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n").unwrap();
        assert_eq!(p.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }

    #[test]
    fn parse_obj_errors() {
        let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        for bad in ["f 1 2 0", "f 1 2 4", "f -4 1 2", "f 1 2", "f 1 x 3"] {
            assert!(parse_obj(&format!("{v}{bad}\n")).is_err(), "{bad}");
        }
        assert!(parse_obj("v 0 0\n").is_err());
        assert!(parse_obj("v 0 a 0\n").is_err());
    }

    fn asset(name: &str) -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join("assets")
            .join(name)
    }

    fn check_loaded(m: &Mesh, vertices: usize, triangles: usize) {
        assert_eq!(m.positions.len(), vertices);
        assert_eq!(m.normals.len(), vertices);
        assert_eq!(m.triangles.len(), triangles);
        for t in &m.triangles {
            assert!(t.iter().all(|&i| i < vertices));
        }
        for n in &m.normals {
            let l = length(*n);
            assert!(l == 0.0 || (l - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn load_teapot_and_bunny() {
        let mut teapot = load_obj(&asset("teapot.obj")).unwrap();
        check_loaded(&teapot, 792, 992);
        let mut bunny = load_obj(&asset("bunny.obj")).unwrap();
        check_loaded(&bunny, 1839, 3674);
        for m in [&mut teapot, &mut bunny] {
            m.normalize_to_unit();
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for p in &m.positions {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            let mut max_half: f64 = 0.0;
            for k in 0..3 {
                assert!((lo[k] + hi[k]).abs() < 1e-12, "not centred");
                max_half = max_half.max((hi[k] - lo[k]) / 2.0);
            }
            assert!((max_half - 1.0).abs() < 1e-12);
        }
        assert!(load_obj(&asset("does-not-exist.obj")).is_err());
    }

    #[test]
    fn normalize_to_unit_by_hand() {
        // Box x 1..5, y 2..4, z −1..1: centre (3,3,0), half-extents (2,1,1) ⇒ scale 1/2.
        let mut m = Mesh {
            positions: vec![[1.0, 2.0, -1.0], [5.0, 4.0, 1.0], [3.0, 3.0, 0.5]],
            normals: vec![[0.0, 0.0, 1.0]; 3],
            triangles: vec![[0, 1, 2]],
        };
        m.normalize_to_unit();
        assert_eq!(
            m.positions,
            vec![[-1.0, -0.5, -0.5], [1.0, 0.5, 0.5], [0.0, 0.0, 0.25]]
        );
        assert_eq!(m.normals, vec![[0.0, 0.0, 1.0]; 3]);
    }
}
