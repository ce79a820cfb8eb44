//! Procedural shapes: counts, validity, orientation, closedness, accuracy and error handling.

use microshade::geometry::{shapes::*, Mesh};
use microshade::math::Vec3;
use std::collections::{HashMap, HashSet};

type P = [f64; 3];

/// A generated shape, converted to f64 for checking.
struct Shape {
    positions: Vec<P>,
    normals: Vec<P>,
    triangles: Vec<[usize; 3]>,
    /// The positions as raw 16.16 bits (exact, hashable).
    raw_positions: Vec<[i32; 3]>,
}

/// Runs a generator on buffers of exactly `size`, checks that it reports `size`, that
/// `Mesh::new` accepts the output, and converts it.
fn generate(
    size: ShapeSize,
    f: impl FnOnce(&mut [Vec3], &mut [Vec3], &mut [[u16; 3]]) -> Result<ShapeSize, ShapeError>,
) -> Shape {
    let mut pos = vec![Vec3::ZERO; size.vertices];
    let mut nor = vec![Vec3::ZERO; size.vertices];
    let mut tri = vec![[0u16; 3]; size.triangles];
    let got = f(&mut pos, &mut nor, &mut tri).expect("generator failed");
    assert_eq!(got, size, "returned counts differ from the _size function");
    Mesh::new(&pos, &nor, &tri).expect("Mesh::new rejected the shape");
    let conv = |v: &Vec3| v.to_f32().map(f64::from);
    Shape {
        positions: pos.iter().map(conv).collect(),
        normals: nor.iter().map(conv).collect(),
        triangles: tri.iter().map(|t| t.map(|i| i as usize)).collect(),
        raw_positions: pos
            .iter()
            .map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
            .collect(),
    }
}

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: P, b: P) -> P {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn length(a: P) -> f64 {
    dot(a, a).sqrt()
}

fn normalize(a: P) -> P {
    let l = length(a);
    [a[0] / l, a[1] / l, a[2] / l]
}

fn face_normal(s: &Shape, t: [usize; 3]) -> P {
    let [a, b, c] = t.map(|i| s.positions[i]);
    cross(sub(b, a), sub(c, a))
}

fn centroid(s: &Shape, t: [usize; 3]) -> P {
    let [a, b, c] = t.map(|i| s.positions[i]);
    [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0)
}

/// Every triangle of a convex shape centred on the origin faces away from the origin.
fn assert_convex_outward(s: &Shape) {
    for (i, &t) in s.triangles.iter().enumerate() {
        let d = dot(face_normal(s, t), centroid(s, t));
        assert!(
            d > 0.0,
            "triangle {i} {t:?} is not counter-clockwise from outside"
        );
    }
}

/// Closed and consistently oriented: every directed edge (between vertex keys) occurs exactly
/// once and its reverse exactly once, so every undirected edge is shared by exactly two
/// triangles. No triangle has a repeated vertex.
fn assert_closed<K: std::hash::Hash + Eq + Copy + std::fmt::Debug>(
    s: &Shape,
    key: impl Fn(usize) -> K,
) {
    let mut directed: HashMap<(K, K), usize> = HashMap::new();
    for t in &s.triangles {
        for e in 0..3 {
            let (a, b) = (key(t[e]), key(t[(e + 1) % 3]));
            assert_ne!(a, b, "degenerate edge in {t:?}");
            *directed.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "directed edge {a:?}->{b:?} used {n} times");
        assert_eq!(directed.get(&(b, a)), Some(&1), "edge {a:?}-{b:?} is open");
    }
    // So each undirected edge is in exactly two triangles.
    assert_eq!(directed.len(), 3 * s.triangles.len());
}

fn assert_unit_normals(s: &Shape) {
    for (i, n) in s.normals.iter().enumerate() {
        let l = length(*n);
        assert!((l - 1.0).abs() < 1e-3, "normal {i} {n:?} has length {l}");
    }
}

/// Positions on the sphere of `radius` within 2e-4·radius, normals the unit positions.
fn assert_on_sphere(s: &Shape, radius: f64) {
    for (i, (p, n)) in s.positions.iter().zip(&s.normals).enumerate() {
        let r = length(*p);
        assert!(
            (r - radius).abs() <= 2e-4 * radius,
            "vertex {i} {p:?} at distance {r}, not {radius}"
        );
        let u = normalize(*p);
        assert!(
            length(sub(u, *n)) < 1e-3,
            "normal {i} {n:?} is not the unit position {u:?}"
        );
    }
}

/// Sentinel-filled buffers of the given lengths.
fn buffers(v: usize, nv: usize, t: usize) -> (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>) {
    let s = Vec3::from_bits(7, 7, 7);
    (vec![s; v], vec![s; nv], vec![[9, 9, 9]; t])
}

/// With each buffer in turn one element short, the generator reports `BufferTooSmall` with the
/// right `needed` and writes nothing; buffers longer than needed work and are only written at
/// the front.
fn check_buffer_sizes(
    needed: ShapeSize,
    f: impl Fn(&mut [Vec3], &mut [Vec3], &mut [[u16; 3]]) -> Result<ShapeSize, ShapeError>,
) {
    let (v, t) = (needed.vertices, needed.triangles);
    for (pv, nv, tt) in [(v - 1, v, t), (v, v - 1, t), (v, v, t - 1), (0, 0, 0)] {
        let (mut p, mut n, mut tr) = buffers(pv, nv, tt);
        let (p0, n0, t0) = (p.clone(), n.clone(), tr.clone());
        assert_eq!(
            f(&mut p, &mut n, &mut tr),
            Err(ShapeError::BufferTooSmall { needed }),
            "buffers ({pv}, {nv}, {tt}) for {needed:?}"
        );
        assert!(p == p0 && n == n0 && tr == t0, "written despite an error");
    }
    let (mut p, mut n, mut tr) = buffers(v + 3, v + 5, t + 4);
    assert_eq!(f(&mut p, &mut n, &mut tr), Ok(needed));
    let s = Vec3::from_bits(7, 7, 7);
    assert!(p[v..].iter().chain(&n[v..]).all(|&x| x == s));
    assert!(tr[t..].iter().all(|&x| x == [9, 9, 9]));
    Mesh::new(&p[..v], &n[..v], &tr[..t]).unwrap();
}

/// Calls `f` with generous buffers and expects `BadParameters`.
fn assert_bad(
    what: &str,
    f: impl FnOnce(&mut [Vec3], &mut [Vec3], &mut [[u16; 3]]) -> Result<ShapeSize, ShapeError>,
) {
    let (mut p, mut n, mut t) = buffers(2000, 2000, 4000);
    assert_eq!(
        f(&mut p, &mut n, &mut t),
        Err(ShapeError::BadParameters),
        "{what}"
    );
}

const BAD_SIZES: [f32; 8] = [
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    16384.5,
    1e30,
];

// ---------------------------------------------------------------------------------------------
// UV sphere

#[test]
fn uv_sphere_counts_match_formula() {
    for (s, r) in [(3u16, 2u16), (3, 3), (4, 2), (7, 5), (32, 16), (100, 50)] {
        let (su, ru) = (s as usize, r as usize);
        let size = uv_sphere_size(s, r).unwrap();
        assert_eq!(
            size,
            ShapeSize {
                vertices: su * (ru - 1) + 2,
                triangles: 2 * su * (ru - 1)
            }
        );
        let m = generate(size, |p, n, t| uv_sphere(1.0, s, r, p, n, t));
        assert_eq!(m.positions.len(), size.vertices);
    }
}

/// S1's mesh as its definition's generator writes it (`bench-fw/ref/s1_mesh.py`, float64):
/// positions, normals and 0-based triangles.
fn s1_definition() -> (Vec<P>, Vec<P>, Vec<[usize; 3]>) {
    let obj = include_str!("../bench-fw/ref/S1_sphere.obj");
    let (mut v, mut vn, mut f) = (Vec::new(), Vec::new(), Vec::new());
    for line in obj.lines() {
        let mut w = line.split_whitespace();
        let kind = w.next();
        let rest: Vec<&str> = w.collect();
        let xyz = || -> P { [0, 1, 2].map(|k| rest[k].parse::<f64>().expect("number")) };
        match kind {
            Some("v") => v.push(xyz()),
            Some("vn") => vn.push(xyz()),
            Some("f") => f.push([0, 1, 2].map(|k| {
                let (i, n) = rest[k].split_once("//").expect("v//vn");
                assert_eq!(i, n, "normal index = vertex index");
                i.parse::<usize>().expect("index") - 1
            })),
            _ => {}
        }
    }
    (v, vn, f)
}

/// The 16.16 grid point nearest to `x` (ties to even, as `fixed`'s `from_num` rounds).
fn to_grid(x: f64) -> i32 {
    (x * 65536.0).round_ties_even() as i32
}

#[test]
fn uv_sphere_is_the_s1_mesh() {
    assert_eq!(
        uv_sphere_size(32, 16),
        Ok(ShapeSize {
            vertices: 482,
            triangles: 960
        })
    );
    let m = generate(uv_sphere_size(32, 16).unwrap(), |p, n, t| {
        uv_sphere(1.0, 32, 16, p, n, t)
    });
    let (v, vn, f) = s1_definition();
    assert_eq!((v.len(), vn.len(), f.len()), (482, 482, 960));
    // Triangle by triangle: the same indices in the same order.
    for (i, (a, b)) in f.iter().zip(&m.triangles).enumerate() {
        assert_eq!(a, b, "triangle {i}");
    }
    // Vertex by vertex: within one grid step of the float64 definition, normals too.
    let mut exact = 0;
    for (i, (d, got)) in v.iter().zip(&m.raw_positions).enumerate() {
        let want = d.map(to_grid);
        for k in 0..3 {
            assert!(
                (want[k] - got[k]).abs() <= 1,
                "vertex {i}: {got:?} against {want:?} ({d:?})"
            );
        }
        exact += usize::from(want == *got);
    }
    for (i, (d, got)) in vn.iter().zip(&m.normals).enumerate() {
        for k in 0..3 {
            assert!(
                (to_grid(d[k]) - to_grid(got[k])).abs() <= 1,
                "normal {i}: {got:?} against {d:?}"
            );
        }
    }
    // The comparison is not vacuous: most vertices land on the same grid point (all 482 of
    // them when this was written).
    assert!(exact > 400, "{exact} of 482 vertices exact");
    assert_eq!(m.raw_positions[0], [0, 65536, 0]);
    assert_eq!(m.raw_positions[481], [0, -65536, 0]);
}

#[test]
fn uv_sphere_scales_the_unit_sphere() {
    // Other radii are the unit sphere scaled, in the same layout.
    let unit = generate(uv_sphere_size(24, 12).unwrap(), |p, n, t| {
        uv_sphere(1.0, 24, 12, p, n, t)
    });
    let big = generate(uv_sphere_size(24, 12).unwrap(), |p, n, t| {
        uv_sphere(250.0, 24, 12, p, n, t)
    });
    assert_eq!(unit.triangles, big.triangles);
    assert_eq!(unit.normals, big.normals);
    for (a, b) in unit.positions.iter().zip(&big.positions) {
        assert!(
            length(sub(scale_p(*a, 250.0), *b)) < 250.0 * 2e-5,
            "{a:?} vs {b:?}"
        );
    }
}

fn scale_p(a: P, s: f64) -> P {
    a.map(|c| c * s)
}

#[test]
fn uv_sphere_closed_outward_on_surface() {
    for &(radius, s, r) in &[
        (1.0f32, 32u16, 16u16),
        (1.0, 3, 2),
        (1.0, 5, 3),
        (250.0, 24, 12),
        (16384.0, 40, 20),
        (0.05, 16, 8),
    ] {
        let m = generate(uv_sphere_size(s, r).unwrap(), |p, n, t| {
            uv_sphere(radius, s, r, p, n, t)
        });
        assert_convex_outward(&m);
        assert_closed(&m, |i| i);
        assert_unit_normals(&m);
        assert_on_sphere(&m, radius as f64);
    }
}

#[test]
fn uv_sphere_buffer_too_small() {
    for (s, r) in [(32, 16), (3, 2)] {
        let needed = uv_sphere_size(s, r).unwrap();
        check_buffer_sizes(needed, |p, n, t| uv_sphere(1.0, s, r, p, n, t));
    }
}

#[test]
fn uv_sphere_bad_parameters() {
    for (s, r) in [(2, 16), (0, 16), (32, 1), (32, 0), (0, 0)] {
        assert_eq!(uv_sphere_size(s, r), Err(ShapeError::BadParameters));
        assert_bad("segments/rings", |p, n, t| uv_sphere(1.0, s, r, p, n, t));
    }
    for radius in BAD_SIZES {
        assert_bad("radius", |p, n, t| uv_sphere(radius, 32, 16, p, n, t));
    }
    // 256·257 + 2 = 65794 vertices: too many for u16 indices; no overflow at the extremes.
    assert_eq!(uv_sphere_size(256, 258), Err(ShapeError::BadParameters));
    assert_eq!(uv_sphere_size(65535, 65535), Err(ShapeError::BadParameters));
    assert_bad("too many vertices", |p, n, t| {
        uv_sphere(1.0, 256, 258, p, n, t)
    });
    // Exactly 65536 vertices is fine.
    let size = uv_sphere_size(65534, 2).unwrap();
    assert_eq!(size.vertices, 65536);
    let m = generate(size, |p, n, t| uv_sphere(1.0, 65534, 2, p, n, t));
    // The last triangle (bottom cap) reaches the south pole, vertex 65535.
    assert_eq!(m.triangles.last().unwrap()[1], 65535);
}

// ---------------------------------------------------------------------------------------------
// Icosphere

#[test]
fn icosphere_counts_match_formula() {
    for s in 0..=5u8 {
        let f = 4usize.pow(s as u32);
        let size = icosphere_size(s).unwrap();
        assert_eq!(
            size,
            ShapeSize {
                vertices: 10 * f + 2,
                triangles: 20 * f
            }
        );
        // Equivalently 12 corners + 30·(4^s − 1)/3 new vertices; Euler: V − E + F = 2.
        assert_eq!(size.vertices, 12 + 30 * (f - 1) / 3);
        assert_eq!(size.vertices + size.triangles - 3 * size.triangles / 2, 2);
    }
    assert_eq!(icosphere_size(0).unwrap().vertices, 12);
    assert_eq!(icosphere_size(5).unwrap().vertices, 10242);
}

#[test]
fn icosphere_closed_outward_shared_vertices() {
    for s in 0..=5u8 {
        for radius in [1.0f32, 3.5, 1000.0] {
            let m = generate(icosphere_size(s).unwrap(), |p, n, t| {
                icosphere(radius, s, p, n, t)
            });
            assert_convex_outward(&m);
            assert_closed(&m, |i| i);
            assert_unit_normals(&m);
            assert_on_sphere(&m, radius as f64);
            let distinct: HashSet<[i32; 3]> = m.raw_positions.iter().copied().collect();
            assert_eq!(
                distinct.len(),
                m.positions.len(),
                "duplicate positions at s = {s}"
            );
            // Every vertex is used and has the valence 5 (12 corners) or 6.
            let mut valence = vec![0usize; m.positions.len()];
            for t in &m.triangles {
                for &i in t {
                    valence[i] += 1;
                }
            }
            assert_eq!(valence.iter().filter(|&&v| v == 5).count(), 12);
            assert!(valence.iter().all(|&v| v == 5 || v == 6));
        }
    }
}

#[test]
fn icosphere_refines_previous_level() {
    // Midpoint subdivision keeps the previous level's vertices (bit for bit) and makes the
    // triangles more uniform than a UV sphere's.
    for s in 1..=5u8 {
        let coarse = generate(icosphere_size(s - 1).unwrap(), |p, n, t| {
            icosphere(2.0, s - 1, p, n, t)
        });
        let fine = generate(icosphere_size(s).unwrap(), |p, n, t| {
            icosphere(2.0, s, p, n, t)
        });
        let set: HashSet<[i32; 3]> = fine.raw_positions.iter().copied().collect();
        assert!(coarse.raw_positions.iter().all(|p| set.contains(p)));
        let edges: Vec<f64> = fine
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |e| (t[e], t[(e + 1) % 3])))
            .map(|(a, b)| length(sub(fine.positions[a], fine.positions[b])))
            .collect();
        let (lo, hi) = edges
            .iter()
            .fold((f64::MAX, 0f64), |(l, h), &e| (l.min(e), h.max(e)));
        assert!(hi / lo < 1.5, "edge lengths {lo}..{hi} at s = {s}");
    }
}

#[test]
fn icosphere_buffer_too_small() {
    for s in [0, 2, 5] {
        let needed = icosphere_size(s).unwrap();
        check_buffer_sizes(needed, |p, n, t| icosphere(1.0, s, p, n, t));
    }
}

#[test]
fn icosphere_bad_parameters() {
    for s in [6u8, 7, 255] {
        assert_eq!(icosphere_size(s), Err(ShapeError::BadParameters));
        assert_bad("subdivisions", |p, n, t| icosphere(1.0, s, p, n, t));
    }
    for radius in BAD_SIZES {
        assert_bad("radius", |p, n, t| icosphere(radius, 2, p, n, t));
    }
}

// ---------------------------------------------------------------------------------------------
// Torus

/// The torus's outward direction at `p`: from the nearest point of the tube's centre circle.
fn torus_out(p: P, major: f64) -> P {
    let ring = normalize([p[0], 0.0, p[2]]);
    sub(p, [ring[0] * major, 0.0, ring[2] * major])
}

#[test]
fn torus_counts_match_formula() {
    for (s, d) in [(3u16, 3u16), (4, 7), (48, 24), (24, 12)] {
        let (su, du) = (s as usize, d as usize);
        let size = torus_size(s, d).unwrap();
        assert_eq!(
            size,
            ShapeSize {
                vertices: su * du,
                triangles: 2 * su * du
            }
        );
        let m = generate(size, |p, n, t| torus(1.0, 0.4, s, d, p, n, t));
        assert_closed(&m, |i| i);
    }
}

#[test]
fn torus_closed_outward_on_surface() {
    for &(major, minor, s, d) in &[
        (0.7f32, 0.3f32, 48u16, 24u16),
        (1.0, 0.4, 24, 12),
        (1.0, 0.5, 8, 4),
        (1.0, 0.3, 6, 3),
        (100.0, 10.0, 64, 16),
        (10000.0, 6384.0, 40, 20),
    ] {
        let (ma, mi) = (major as f64, minor as f64);
        let m = generate(torus_size(s, d).unwrap(), |p, n, t| {
            torus(major, minor, s, d, p, n, t)
        });
        assert_closed(&m, |i| i);
        assert_unit_normals(&m);
        for (i, &t) in m.triangles.iter().enumerate() {
            let out = torus_out(centroid(&m, t), ma);
            assert!(
                dot(face_normal(&m, t), out) > 0.0,
                "triangle {i} {t:?} of torus({major}, {minor}, {s}, {d}) is not counter-clockwise from outside"
            );
        }
        for (p, n) in m.positions.iter().zip(&m.normals) {
            let out = torus_out(*p, ma);
            assert!((length(out) - mi).abs() <= 2e-4 * mi.max(1.0), "{p:?}");
            assert!(
                length(sub(normalize(out), *n)) < 1e-3,
                "normal {n:?} at {p:?}"
            );
        }
    }
}

#[test]
fn torus_matches_reference_layout() {
    let r = microshade_ref::mesh::torus(0.7, 0.3, 48, 24);
    let m = generate(torus_size(48, 24).unwrap(), |p, n, t| {
        torus(0.7, 0.3, 48, 24, p, n, t)
    });
    assert_eq!(r.triangles, m.triangles);
    for (a, b) in r.positions.iter().zip(&m.positions) {
        assert!(length(sub(*a, *b)) < 2e-5, "{a:?} vs {b:?}");
    }
    for (a, b) in r.normals.iter().zip(&m.normals) {
        assert!(length(sub(*a, *b)) < 2e-5, "{a:?} vs {b:?}");
    }
}

#[test]
fn torus_buffer_too_small() {
    for (s, d) in [(48, 24), (3, 3)] {
        let needed = torus_size(s, d).unwrap();
        check_buffer_sizes(needed, |p, n, t| torus(0.7, 0.3, s, d, p, n, t));
    }
}

#[test]
fn torus_bad_parameters() {
    for (s, d) in [(2, 24), (48, 2), (0, 0), (1, 100)] {
        assert_eq!(torus_size(s, d), Err(ShapeError::BadParameters));
        assert_bad("segments/sides", |p, n, t| torus(0.7, 0.3, s, d, p, n, t));
    }
    for r in BAD_SIZES {
        assert_bad("major", |p, n, t| torus(r, 0.3, 8, 8, p, n, t));
        assert_bad("minor", |p, n, t| torus(0.7, r, 8, 8, p, n, t));
    }
    // A tube at least as thick as the ring radius, or reaching beyond 16384.
    assert_bad("minor = major", |p, n, t| torus(0.5, 0.5, 8, 8, p, n, t));
    assert_bad("minor > major", |p, n, t| torus(0.5, 0.7, 8, 8, p, n, t));
    assert_bad("too wide", |p, n, t| torus(16000.0, 1000.0, 8, 8, p, n, t));
    // 256·257 vertices is too many; 256·256 = 65536 is the most.
    assert_eq!(torus_size(256, 257), Err(ShapeError::BadParameters));
    assert_eq!(
        torus_size(u16::MAX, u16::MAX),
        Err(ShapeError::BadParameters)
    );
    assert_bad("too many vertices", |p, n, t| {
        torus(0.7, 0.3, 256, 257, p, n, t)
    });
    let size = torus_size(256, 256).unwrap();
    assert_eq!(size.vertices, 65536);
    let m = generate(size, |p, n, t| torus(0.7, 0.3, 256, 256, p, n, t));
    assert_closed(&m, |i| i);
}

// ---------------------------------------------------------------------------------------------
// Cube

#[test]
fn cube_counts_and_faces() {
    assert_eq!(
        cube_size(),
        ShapeSize {
            vertices: 24,
            triangles: 12
        }
    );
    for half in [1.0f32, 0.25, 3.0, 16384.0] {
        let h = half as f64;
        let m = generate(cube_size(), |p, n, t| cube(half, p, n, t));
        assert_convex_outward(&m);
        assert_unit_normals(&m);
        // Closed once vertices at the same position are welded (they are exactly equal).
        let raw = m.raw_positions.clone();
        assert_closed(&m, |i| raw[i]);
        let corners: HashSet<[i32; 3]> = raw.iter().copied().collect();
        assert_eq!(corners.len(), 8);
        for p in &m.positions {
            assert!(p.iter().all(|&c| c == h || c == -h), "{p:?}");
        }
        // Each triangle's vertices carry its own face normal (sharp edges), an axis.
        for &t in &m.triangles {
            let f = normalize(face_normal(&m, t));
            for i in t {
                assert_eq!(m.normals[i], f);
                assert_eq!(m.normals[i].iter().filter(|c| c.abs() == 1.0).count(), 1);
                // The vertex lies on that face's plane.
                assert!((dot(m.positions[i], f) - h).abs() < 1e-9);
            }
        }
    }
    let r = microshade_ref::mesh::cube();
    let m = generate(cube_size(), |p, n, t| cube(1.0, p, n, t));
    assert_eq!(
        (r.positions, r.normals, r.triangles),
        (m.positions, m.normals, m.triangles)
    );
}

#[test]
fn cube_buffer_too_small() {
    check_buffer_sizes(cube_size(), |p, n, t| cube(1.0, p, n, t));
}

#[test]
fn cube_bad_parameters() {
    for half in BAD_SIZES {
        assert_bad("half", |p, n, t| cube(half, p, n, t));
    }
}

// ---------------------------------------------------------------------------------------------
// Cylinder

/// The normalized, corner-angle-weighted sum of the unit normals of the triangles around each
/// vertex, computed independently in f64.
fn angle_weighted_normals(m: &Shape) -> Vec<P> {
    let mut sums = vec![[0.0; 3]; m.positions.len()];
    for &t in &m.triangles {
        let n = normalize(face_normal(m, t));
        for k in 0..3 {
            let p = m.positions[t[k]];
            let u = normalize(sub(m.positions[t[(k + 1) % 3]], p));
            let v = normalize(sub(m.positions[t[(k + 2) % 3]], p));
            let angle = dot(u, v).clamp(-1.0, 1.0).acos();
            for c in 0..3 {
                sums[t[k]][c] += angle * n[c];
            }
        }
    }
    sums.into_iter().map(normalize).collect()
}

#[test]
fn cylinder_counts_match_formula() {
    for s in [3u16, 4, 7, 32, 1000] {
        let su = s as usize;
        let size = cylinder_size(s).unwrap();
        assert_eq!(
            size,
            ShapeSize {
                vertices: 2 * su + 2,
                triangles: 4 * su
            }
        );
        generate(size, |p, n, t| cylinder(1.0, 2.0, s, p, n, t));
    }
}

#[test]
fn cylinder_closed_outward_smooth_normals() {
    for &(radius, height, s) in &[
        (1.0f32, 2.0f32, 32u16),
        (1.0, 2.0, 3),
        (0.5, 3.0, 12),
        (200.0, 50.0, 64),
        (16384.0, 32768.0, 24),
    ] {
        let (r, h) = (radius as f64, height as f64 / 2.0);
        let m = generate(cylinder_size(s).unwrap(), |p, n, t| {
            cylinder(radius, height, s, p, n, t)
        });
        assert_convex_outward(&m);
        assert_closed(&m, |i| i);
        assert_unit_normals(&m);
        let su = s as usize;
        for (i, p) in m.positions.iter().enumerate() {
            let rho = (p[0] * p[0] + p[2] * p[2]).sqrt();
            if i < 2 * su {
                // A rim vertex: on the side and on a cap, the top ring first.
                assert!((rho - r).abs() <= 2e-4 * r, "vertex {i} {p:?}");
                assert_eq!(p[1], if i < su { h } else { -h });
            } else {
                assert_eq!(rho, 0.0);
                assert_eq!(p[1], if i == 2 * su { h } else { -h });
            }
        }
        // Smooth everywhere: each normal is the angle-weighted average of all its faces, so
        // rim normals lean halfway between the side and the cap; no crease.
        let expect = angle_weighted_normals(&m);
        for (i, (n, e)) in m.normals.iter().zip(&expect).enumerate() {
            assert!(
                length(sub(*n, *e)) < 1e-3,
                "normal {i} {n:?}, expected {e:?}"
            );
        }
        for (i, n) in m.normals.iter().enumerate().take(2 * su) {
            let radial = (n[0] * n[0] + n[2] * n[2]).sqrt();
            assert!(
                radial > 0.3 && n[1].abs() > 0.3,
                "normal {i} {n:?} is creased"
            );
            assert_eq!(n[1] > 0.0, i < su);
        }
        assert_eq!(m.normals[2 * su], [0.0, 1.0, 0.0]);
        assert_eq!(m.normals[2 * su + 1], [0.0, -1.0, 0.0]);
    }
}

#[test]
fn cylinder_buffer_too_small() {
    for s in [32, 3] {
        let needed = cylinder_size(s).unwrap();
        check_buffer_sizes(needed, |p, n, t| cylinder(1.0, 2.0, s, p, n, t));
    }
}

#[test]
fn cylinder_bad_parameters() {
    for s in [0u16, 1, 2] {
        assert_eq!(cylinder_size(s), Err(ShapeError::BadParameters));
        assert_bad("segments", |p, n, t| cylinder(1.0, 2.0, s, p, n, t));
    }
    for v in BAD_SIZES {
        assert_bad("radius", |p, n, t| cylinder(v, 2.0, 16, p, n, t));
        if !(v > 0.0 && v <= 32768.0) {
            assert_bad("height", |p, n, t| cylinder(1.0, v, 16, p, n, t));
        }
    }
    assert_bad("height", |p, n, t| cylinder(1.0, 32769.0, 16, p, n, t));
    // 2·32768 + 2 vertices is too many; 32767 segments give exactly 65536.
    assert_eq!(cylinder_size(32768), Err(ShapeError::BadParameters));
    assert_eq!(cylinder_size(u16::MAX), Err(ShapeError::BadParameters));
    assert_bad("too many vertices", |p, n, t| {
        cylinder(1.0, 2.0, 32768, p, n, t)
    });
    let size = cylinder_size(32767).unwrap();
    assert_eq!(size.vertices, 65536);
    let m = generate(size, |p, n, t| cylinder(1.0, 2.0, 32767, p, n, t));
    assert_closed(&m, |i| i);
}

// ---------------------------------------------------------------------------------------------
// No panics

#[test]
fn no_panic_on_arbitrary_parameters() {
    // A small deterministic generator over awkward values and buffer lengths.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let floats = [
        f32::NAN,
        f32::INFINITY,
        -1.0,
        0.0,
        f32::MIN_POSITIVE,
        1e-6,
        0.5,
        1.0,
        7.0,
        16384.0,
        16385.0,
        32768.0,
        f32::MAX,
    ];
    let counts = [
        0u16,
        1,
        2,
        3,
        4,
        5,
        17,
        255,
        256,
        257,
        32767,
        32768,
        u16::MAX,
    ];
    let (mut p, mut n, mut t) = buffers(700, 700, 1400);
    for _ in 0..3000 {
        let f = |k: u64| floats[(k % floats.len() as u64) as usize];
        let c = |k: u64| counts[(k % counts.len() as u64) as usize];
        let (a, b, i, j) = (f(next()), f(next()), c(next()), c(next()));
        let lens = [
            (next() % 701) as usize,
            (next() % 701) as usize,
            (next() % 1401) as usize,
        ];
        let (pp, nn, tt) = (&mut p[..lens[0]], &mut n[..lens[1]], &mut t[..lens[2]]);
        type Gen<'a> = Box<
            dyn Fn(&mut [Vec3], &mut [Vec3], &mut [[u16; 3]]) -> Result<ShapeSize, ShapeError> + 'a,
        >;
        let gens: [Gen; 5] = [
            Box::new(|p, n, t| uv_sphere(a, i, j, p, n, t)),
            Box::new(|p, n, t| icosphere(a, (i % 9) as u8, p, n, t)),
            Box::new(|p, n, t| torus(a, b, i, j, p, n, t)),
            Box::new(|p, n, t| cube(a, p, n, t)),
            Box::new(|p, n, t| cylinder(a, b, i, p, n, t)),
        ];
        for g in &gens {
            if let Ok(s) = g(pp, nn, tt) {
                assert!(s.vertices <= lens[0].min(lens[1]) && s.triangles <= lens[2]);
                Mesh::new(&pp[..s.vertices], &nn[..s.vertices], &tt[..s.triangles]).unwrap();
            }
        }
    }
}
