//! The mesh pipeline over its whole domain: any mesh `Mesh::new` accepts, any matrices, any
//! lighting, any renderer state, drawn into small targets (whole and banded). In this debug
//! profile an overflow anywhere panics; a write outside the target is counted.

mod domain_support;
mod support;

use domain_support::Rng;
use microshade::geometry::Mesh;
use microshade::light::{Lighting, Material};
use microshade::math::Vec3;
use microshade::pipeline::{
    CachedVertex, Cull, FlatNormal, FrontFace, Interpolation, PhongEval, RenderError, Renderer,
    Shading,
};
use microshade::target::DepthBuffer;
use microshade::transform::Mat4;
use support::{captured, white_lighting, Counting};

use embedded_graphics_core::pixelcolor::Rgb565;

const M: i32 = i32::MAX;

/// Issue 10's most frequent failure: a valid mesh whose eye positions come near ±32767 (here
/// through a scale by 32767), through a projection whose rows have entries near ±32767, so that
/// each row's three products of about 2⁶² overflow `i64` (`clip_of`). The screen positions are
/// checked against the exact clip coordinates, computed here in `i128` and projected in f64.
#[test]
fn large_eye_positions_through_a_large_projection() {
    let lighting = white_lighting();
    let (w, h) = (512u16, 512u16);
    let mut r = Renderer::new(&lighting, w, h).expect("renderer");
    r.cull = Cull::None;
    r.depth_test = false;
    let s = Vec3::from_f32(32767.0, 32767.0, 32767.0).expect("scale");
    r.set_modelview(Mat4::scale(s));
    // x = (e.x/2 + e.z/4)/d, y = (e.x − e.y + e.z)/(2d), z = 0, w = d for d = e.x + e.y + e.z
    // (in units of M/2^16): not of the perspective shape, so the general product.
    r.projection = Mat4 {
        m: [
            [M / 2, 0, M / 4, 0],
            [M / 2, -M / 2, M / 2, 0],
            [0, 0, 0, 0],
            [M, M, M, 0],
        ],
    };
    let p = |x: f32, y: f32, z: f32| Vec3::from_f32(x, y, z).expect("in range");
    let positions = [p(1.0, 1.0, 1.0), p(0.5, 1.0, 1.0), p(1.0, 0.5, 1.0)];
    let normals = [p(0.0, 0.0, 1.0); 3];
    let mesh = Mesh::new(&positions, &normals, &[[0, 1, 2]]).expect("mesh");
    let tris = captured(&r, &mesh);
    assert_eq!(tris.len(), 1, "{tris:?}");
    for (k, c) in tris[0].corners.iter().enumerate() {
        let e = r.modelview().transform_point(positions[k]);
        let e = [e.x, e.y, e.z].map(|c| i128::from(c.to_bits()));
        let clip = r
            .projection
            .m
            .map(|row| (0..3).map(|i| i128::from(row[i]) * e[i]).sum::<i128>() >> 16);
        // The w row alone: three products of about 2^62 each.
        assert!(clip[3] > i128::from(i64::MAX) >> 16, "{clip:?}");
        let (x, y, wc) = (clip[0] as f64, clip[1] as f64, clip[3] as f64);
        let sx = (x / wc + 1.0) / 2.0 * f64::from(w) * 16.0;
        let sy = (1.0 - y / wc) / 2.0 * f64::from(h) * 16.0;
        assert!(
            (f64::from(c.x) - sx).abs() <= 1.0 && (f64::from(c.y) - sy).abs() <= 1.0,
            "corner {k}: {c:?} against ({sx}, {sy})"
        );
    }
    // And drawn: the triangle covers pixels, nothing outside.
    let mut target = Counting::<Rgb565>::new(w, 0..h);
    let mut zs = vec![DepthBuffer::FAR; usize::from(w) * usize::from(h)];
    let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
    let mut cache = [CachedVertex::default(); 3];
    let stats = r
        .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    assert_eq!(stats.rasterized, 1, "{stats:?}");
    // About 110 pixels by the corners above.
    assert!(target.total() > 60, "{} pixels", target.total());
    target.assert_nothing_outside("large projection");
}

/// The same mesh with every vertex beyond the right plane (x = 2w): rejected, where the
/// wrapped sums put it anywhere.
#[test]
fn large_eye_positions_beyond_a_plane_are_rejected() {
    let lighting = white_lighting();
    let mut r = Renderer::new(&lighting, 32, 32).expect("renderer");
    r.cull = Cull::None;
    let s = Vec3::from_f32(32767.0, 32767.0, 32767.0).expect("scale");
    r.set_modelview(Mat4::scale(s));
    r.projection = Mat4 {
        m: [[M, M, M, 0], [0; 4], [0; 4], [M / 2, M / 2, M / 2, 0]],
    };
    let p = |x: f32, y: f32, z: f32| Vec3::from_f32(x, y, z).expect("in range");
    let positions = [p(1.0, 1.0, 1.0), p(0.5, 1.0, 1.0), p(1.0, 0.5, 1.0)];
    let mesh = Mesh::new(&positions, &positions, &[[0, 1, 2]]).expect("mesh");
    let mut target = Counting::<Rgb565>::new(32, 0..32);
    let mut zs = vec![DepthBuffer::FAR; 32 * 32];
    let mut depth = DepthBuffer::new(&mut zs, 32, 0..32).expect("depth");
    let mut cache = [CachedVertex::default(); 3];
    let stats = r
        .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    assert_eq!((stats.rejected, target.total()), (1, 0), "{stats:?}");
}

/// `Renderer::new` takes every size up to 16384 with the most subpixel bits (up to 4) that
/// fit, the same as `set_viewport` with those bits; 0 and beyond 16384 are `Err`.
#[test]
fn renderer_sizes_choose_subpixel_bits() {
    let lighting = white_lighting();
    let p = |x: f32, y: f32| Vec3::from_f32(x, y, 0.0).expect("in range");
    let positions = [p(-0.7, -0.6), p(0.8, -0.3), p(0.1, 0.9)];
    let mesh = Mesh::new(&positions, &positions, &[[0, 1, 2]]).expect("mesh");
    for (w, h, bits) in [
        (1u16, 1u16, 4u32),
        (2048, 7, 4),
        (2049, 7, 3),
        (7, 4096, 3),
        (4097, 4097, 2),
        (8192, 3, 2),
        (8193, 3, 1),
        (16384, 16384, 1),
    ] {
        let mut r = Renderer::new(&lighting, w, h).unwrap_or_else(|e| panic!("{w}×{h}: {e:?}"));
        r.cull = Cull::None;
        let got = captured(&r, &mesh);
        r.set_viewport(w, h, bits).expect("bits fit");
        assert_eq!(got, captured(&r, &mesh), "{w}×{h} with {bits} bits");
        assert_eq!(got.len(), 1);
        if bits < 4 {
            // The most that fit: one more does not.
            assert_eq!(r.set_viewport(w, h, bits + 1), Err(RenderError::Viewport));
        }
    }
    for (w, h) in [
        (0u16, 5u16),
        (5, 0),
        (16385, 1),
        (1, 16385),
        (u16::MAX, u16::MAX),
    ] {
        assert_eq!(
            Renderer::new(&lighting, w, h).err(),
            Some(RenderError::Viewport),
            "{w}×{h}"
        );
    }
}

/// A random valid mesh: positions and normals over ±16384 (ends included, zero normals
/// too), indices any distinct triple.
fn mesh_data(rng: &mut Rng) -> (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>) {
    let n = 3 + rng.below(10) as usize;
    // Clusters of nearby points too, so that some triangles are small and on screen.
    let base = rng.mesh_vec3();
    let positions: Vec<Vec3> = (0..n)
        .map(|_| {
            if rng.chance(1, 2) {
                rng.mesh_vec3()
            } else {
                let d = |rng: &mut Rng, c: i32| {
                    let off = (rng.below(1 << 18) as i32) - (1 << 17);
                    c.saturating_add(off).clamp(-(16384 << 16), 16384 << 16)
                };
                Vec3::from_bits(
                    d(rng, base.x.to_bits()),
                    d(rng, base.y.to_bits()),
                    d(rng, base.z.to_bits()),
                )
            }
        })
        .collect();
    let normals: Vec<Vec3> = (0..n).map(|_| rng.mesh_vec3()).collect();
    let triangles = (0..1 + rng.below(12))
        .map(|_| loop {
            let t = [0; 3].map(|_| rng.below(n as u64) as u16);
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                break t;
            }
        })
        .collect();
    (positions, normals, triangles)
}

/// A matrix: any, or (often) one that puts the scene in view.
fn view_matrix(rng: &mut Rng, projection: bool) -> Mat4 {
    if rng.chance(1, 3) {
        return rng.mat4();
    }
    let f = |rng: &mut Rng, lo: f32, hi: f32| {
        lo + (hi - lo) * (rng.below(1 << 20) as f32 / (1u32 << 20) as f32)
    };
    if projection {
        match rng.below(3) {
            0 => Mat4::perspective(
                f(rng, 10.0, 150.0),
                f(rng, 0.3, 3.0),
                f(rng, 0.01, 2.0),
                f(rng, 3.0, 40000.0),
            ),
            1 => Mat4::ortho(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0),
            _ => {
                let s = f(rng, 1e-4, 2.0);
                Mat4::ortho(-s, s, -s, s, -30000.0, 30000.0)
            }
        }
    } else {
        let s = 1.0 / 16384.0 * f(rng, 0.1, 3.0);
        let scale = Vec3::from_f32(s, s, s).expect("scale");
        Mat4::translate(Vec3::from_f32(0.0, 0.0, -f(rng, 0.0, 4.0)).expect("t"))
            .mul(&Mat4::rotate(
                f(rng, -360.0, 360.0),
                [f(rng, -1.0, 1.0), f(rng, -1.0, 1.0), f(rng, -1.0, 1.0)],
            ))
            .mul(&Mat4::scale(scale))
    }
}

/// Any renderer state.
fn configure(r: &mut Renderer<'_>, rng: &mut Rng) {
    r.shading = rng.pick(&[Shading::Flat, Shading::Gouraud, Shading::Phong]);
    r.cull = rng.pick(&[Cull::None, Cull::Back, Cull::Front]);
    r.front_face = rng.pick(&[FrontFace::Ccw, FrontFace::Cw]);
    r.depth_test = rng.chance(1, 2);
    r.flat_normal = rng.pick(&[FlatNormal::Face, FlatNormal::Provoking]);
    r.interpolation = if rng.chance(1, 2) {
        Interpolation::Linear
    } else {
        Interpolation::Perspective {
            log2_step: rng.next() as u8 % 12,
        }
    };
    r.phong = if rng.chance(1, 2) {
        PhongEval::Exact
    } else {
        PhongEval::Quadratic {
            tolerance: rng.next() as u8,
        }
    };
}

/// Any mesh, any matrices, any lighting, any state; whole targets and bands; two frames in a
/// row must be identical. No panic, nothing outside the target, the counts add up.
#[test]
fn any_mesh_any_state_draws_without_panic_or_stray_writes() {
    let mut rng = Rng::new(10);
    let mut drawn = 0u64;
    let mut totals = [0u64; 5];
    for case in 0..100_000 {
        let lights: Vec<_> = (0..rng.below(4)).map(|_| rng.light()).collect();
        let material: Material = rng.material();
        let model = rng.model();
        let lighting: Result<Lighting, _> = Lighting::new(&model, &lights, &material);
        let Ok(lighting) = lighting else {
            panic!("lighting of {} lights refused", lights.len());
        };
        let (w, h) = (1 + rng.below(40) as u16, 1 + rng.below(30) as u16);
        let mut r = Renderer::new(&lighting, w, h).expect("small size");
        configure(&mut r, &mut rng);
        if rng.chance(1, 8) {
            let bits = 1 + rng.below(8) as u32;
            let _ = r.set_viewport(w, h, bits);
        }
        r.set_modelview(view_matrix(&mut rng, false));
        r.projection = view_matrix(&mut rng, true);
        let (pos, nor, tri) = mesh_data(&mut rng);
        let mesh = Mesh::new(&pos, &nor, &tri).expect("generated mesh is valid");
        let rows = if rng.chance(1, 3) {
            let a = rng.below(u64::from(h)) as u16;
            a..(a + 1 + rng.below(u64::from(h - a)) as u16)
        } else {
            0..h
        };
        // Now and then a target or depth buffer narrower or wider than the image.
        let (tw, dw) = if rng.chance(1, 6) {
            (1 + rng.below(48) as u16, 1 + rng.below(48) as u16)
        } else {
            (w, w)
        };
        let mut frames = Vec::new();
        for _ in 0..2 {
            let mut target = Counting::<Rgb565>::new(tw, rows.clone());
            let mut zs = vec![DepthBuffer::FAR; usize::from(dw) * rows.len()];
            let mut depth = DepthBuffer::new(&mut zs, dw, rows.clone()).expect("depth");
            depth.clear();
            let mut cache = vec![CachedVertex::default(); pos.len()];
            let stats = r
                .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
                .expect("cache is large enough");
            target.assert_nothing_outside(&format!("case {case}"));
            assert_eq!(stats.triangles as usize, tri.len());
            assert!(
                stats.rejected + stats.culled <= stats.triangles,
                "{stats:?}"
            );
            totals[0] += u64::from(stats.rasterized);
            totals[1] += u64::from(stats.clipped);
            totals[2] += u64::from(stats.rejected);
            totals[3] += u64::from(stats.culled);
            totals[4] += u64::from(stats.quadratic);
            frames.push(target.counts);
        }
        assert_eq!(frames[0], frames[1], "case {case}: frames differ");
        drawn += frames[0].iter().map(|&c| u64::from(c)).sum::<u64>();
        let _ = captured(&r, &mesh);
    }
    eprintln!("rasterized, clipped, rejected, culled, quadratic: {totals:?}; {drawn} pixels");
    // The generator reaches every stage: the rasterizer, the clipper, rejection, culling and
    // quadratic Phong, not only the early exits.
    // Quadratic Phong's per-triangle bound sends fewer triangles its way than the four-point
    // check did (measured 360 here): 300 still shows the path is reached.
    assert!(
        totals[..4].iter().all(|&t| t > 500) && totals[4] > 300,
        "{totals:?}"
    );
    assert!(drawn > 100_000, "{drawn} pixels drawn in all");
}
