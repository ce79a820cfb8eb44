//! `geometry::normals` over its whole domain: `normals_size` for every `usize`, and
//! `crease_normals` on any positions (the whole 16.16 range), any index triples (repeated and
//! out-of-range ones too), any crease angle and weighting.

mod domain_support;

use domain_support::Rng;
use microshade::geometry::normals::{crease_normals, normals_size, NormalsError, Weighting};
use microshade::geometry::{Mesh, MeshError};
use microshade::math::Vec3;

/// The sizes as exact integers: what the saturating ones must equal where they fit.
fn exact(n: usize, m: usize) -> (u128, u128) {
    let (n, m) = (n as u128, m as u128);
    (3 * n + 1 + 13 * m, (3 * m).min(65536))
}

/// `3·v + 1 + 13·t` wrapped in release (a too-small buffer size) and panicked in debug.
#[test]
fn sizes_saturate_instead_of_wrapping() {
    let big = [
        0,
        1,
        65536,
        1 << 28,
        usize::MAX / 13,
        usize::MAX / 13 + 1,
        usize::MAX / 3,
        usize::MAX / 3 + 1,
        usize::MAX - 1,
        usize::MAX,
    ];
    let mut rng = Rng::new(30);
    let mut vals: Vec<usize> = big.to_vec();
    vals.extend((0..200).map(|_| rng.next() as usize >> rng.below(64)));
    for &n in &vals {
        for &m in &vals {
            let s = normals_size(n, m);
            let (scratch, vertices) = exact(n, m);
            let want = scratch.min(usize::MAX as u128) as usize;
            assert_eq!(s.scratch, want, "{n} {m}");
            assert_eq!(s.vertices as u128, vertices, "{n} {m}");
            assert_eq!(s.triangles, m);
        }
    }
    // A const context computes the same.
    const S: usize = normals_size(usize::MAX, usize::MAX).scratch;
    assert_eq!(S, usize::MAX);
}

/// Any inputs: `Ok` with an output that `Mesh::new` accepts whenever the input positions are
/// within its range (but for the documented welded-corner case), or an `Err` naming the
/// problem. Never a panic.
#[test]
fn any_input_gives_a_mesh_or_an_error() {
    let mut rng = Rng::new(31);
    let mut ok = 0;
    for case in 0..40_000 {
        let n = rng.below(12) as usize;
        let positions: Vec<Vec3> = (0..n)
            .map(|_| match rng.below(4) {
                0 => rng.vec3(),
                1 => Vec3::from_bits(rng.bits() >> 20, rng.bits() >> 20, 0),
                _ => rng.mesh_vec3(),
            })
            .collect();
        // Some positions repeated exactly (welded, and triangles with two corners at one
        // point); mostly valid distinct triples, some repeated or out-of-range indices.
        let mut positions = positions;
        for _ in 0..rng.below(3) {
            if n > 1 {
                let (a, b) = (rng.below(n as u64) as usize, rng.below(n as u64) as usize);
                positions[a] = positions[b];
            }
        }
        let triangles: Vec<[u16; 3]> = (0..rng.below(16))
            .map(|_| {
                if n >= 3 && rng.chance(7, 8) {
                    loop {
                        let t = [0; 3].map(|_| rng.below(n as u64) as u16);
                        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                            break t;
                        }
                    }
                } else {
                    let bound = n as u64 + 1 + rng.below(2);
                    [0; 3].map(|_| rng.below(bound) as u16)
                }
            })
            .collect();
        let crease = rng.f32();
        let weighting = rng.pick(&[Weighting::Unit, Weighting::Area, Weighting::Angle]);
        let size = normals_size(n, triangles.len());
        let short = rng.chance(1, 8);
        let mut scratch = vec![0u32; size.scratch - usize::from(short && size.scratch > 0)];
        let mut op = vec![Vec3::ZERO; size.vertices];
        let mut on = vec![Vec3::ZERO; size.vertices];
        let mut ot = vec![[0u16; 3]; size.triangles];
        let r = crease_normals(
            &positions,
            &triangles,
            crease,
            weighting,
            &mut scratch,
            &mut op,
            &mut on,
            &mut ot,
        );
        let bad_index = triangles
            .iter()
            .any(|t| t.iter().any(|&i| usize::from(i) >= n));
        match r {
            Ok(out) => {
                assert!(!bad_index && !short, "case {case}: {r:?}");
                let in_range = positions.iter().all(|p| {
                    [p.x, p.y, p.z]
                        .iter()
                        .all(|c| c.to_bits().unsigned_abs() <= 16384 << 16)
                });
                // Repeated indices make degenerate faces, which Mesh::new refuses: the
                // output keeps the input's triangles. So do two corners at one position
                // (welded), as `crease_normals` documents.
                let distinct = triangles
                    .iter()
                    .all(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
                let welded = triangles.iter().any(|t| {
                    let p = t.map(|i| positions[usize::from(i)]);
                    p[0] == p[1] || p[1] == p[2] || p[0] == p[2]
                });
                if in_range && distinct {
                    let v = out.vertices;
                    match Mesh::new(&op[..v], &on[..v], &ot) {
                        Ok(_) => ok += 1,
                        Err(MeshError::DegenerateFace { .. }) if welded => {}
                        Err(e) => panic!("case {case}: {e:?}"),
                    }
                }
            }
            Err(NormalsError::BufferTooSmall { .. }) => assert!(short, "case {case}"),
            Err(NormalsError::IndexOutOfRange { .. }) => assert!(bad_index, "case {case}"),
            Err(e) => panic!("case {case}: {e:?}"),
        }
    }
    assert!(ok > 2_000, "{ok} meshes checked");
}
