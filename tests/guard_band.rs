//! The narrow guard band of images below 2¹³ subpixels a side, on which a configuration of
//! small images (`config::Small`, the default of `Fixed`) relies: such a configuration links
//! no 64-bit triangle set-up, and draws nothing of a triangle with a corner beyond the 32-bit
//! one's ±2¹³ subpixels. Where the band keeps every corner inside (as it must), it draws
//! exactly what the run-time configuration (which links the 64-bit set-up and would draw such
//! a triangle) and `Large` draw: on scenes clipped at the band, near the plane and beyond,
//! and on any mesh through any matrices, without a write outside the target.

mod domain_support;
mod support;

use embedded_graphics_core::pixelcolor::Rgb565;
use microshade::geometry::Mesh;
use microshade::light::Lighting;
use microshade::math::Vec3;
use microshade::pipeline::config::{
    AnyLights, Clipped, Config, DepthLess, Dynamic, Fixed, Gouraud, Large, Linear, Perspective,
    Phong, Small,
};
use microshade::pipeline::{CachedVertex, Cull, DrawStats, RenderError, Renderer};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use support::{lit_lighting, Counting};

type GouraudSmall = Fixed<Gouraud, Linear, DepthLess, AnyLights, Clipped, Small>;
type GouraudLarge = Fixed<Gouraud, Linear, DepthLess, AnyLights, Clipped, Large>;
type PhongSmall = Fixed<Phong, Linear, DepthLess, AnyLights, Clipped, Small>;
type PerspectiveSmall = Fixed<Gouraud, Perspective<0>, DepthLess, AnyLights, Clipped, Small>;

/// A frame through `config` at `w × h` and `bits` subpixel bits: colours, depths, statistics.
fn frame<C: Config>(
    lighting: &Lighting,
    config: C,
    (w, h, bits): (u16, u16, u32),
    mesh: &Mesh,
    view: (Mat4, Mat4),
) -> (Vec<Rgb565>, Vec<u16>, DrawStats) {
    let mut r = Renderer::with_config(lighting, w, h, config).expect("renderer");
    r.set_viewport(w, h, bits).expect("bits fit");
    r.set_modelview(view.0);
    r.projection = view.1;
    r.cull = Cull::None;
    let n = usize::from(w) * usize::from(h);
    let (mut px, mut zb) = (vec![Rgb565::default(); n], vec![0u16; n]);
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let stats = {
        let mut fb = Framebuffer::new(&mut px, w, h).expect("framebuffer");
        let mut depth = DepthBuffer::new(&mut zb, w, 0..h).expect("depth");
        depth.clear();
        r.draw_mesh(mesh, &mut cache, &mut fb, &mut depth)
            .expect("draw")
    };
    (px, zb, stats)
}

/// The run-time configuration with `c`'s choices.
fn dynamic_of<C: Config>(c: &C) -> Dynamic {
    let mut d = Dynamic::default();
    d.shading = c.shading();
    d.interpolation = c.interpolation();
    d.depth_test = c.depth_test();
    d.phong = c.phong();
    d
}

/// `c` against `Dynamic` with its choices; the pixels covered and the triangles clipped.
fn same<C: Config>(
    lighting: &Lighting,
    c: C,
    size: (u16, u16, u32),
    mesh: &Mesh,
    view: (Mat4, Mat4),
    what: &str,
) -> (usize, u32) {
    let got = frame(lighting, c, size, mesh, view);
    let want = frame(lighting, dynamic_of(&c), size, mesh, view);
    assert!(
        got.0 == want.0,
        "{what}: colours differ from the run-time path"
    );
    assert!(
        got.1 == want.1,
        "{what}: depths differ from the run-time path"
    );
    assert_eq!(got.2, want.2, "{what}: statistics differ");
    let covered = got.1.iter().filter(|&&z| z != DepthBuffer::FAR).count();
    (covered, got.2.clipped)
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("in range")
}

/// Large triangles in front of a perspective camera, many reaching several image widths
/// beyond the screen (clipped at the band), some crossing the near plane, with varied normals.
fn big_triangles(seed: u64, n: usize) -> (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>) {
    let mut rng = domain_support::Rng::new(seed);
    let mut f = |lo: f32, hi: f32| lo + (hi - lo) * (rng.below(1 << 20) as f32 / 1048576.0);
    let (mut p, mut nr, mut t) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let z = f(-12.0, -0.6);
        let reach = [0.5f32, 2.0, 8.0, 60.0][i % 4] * -z;
        let (cx, cy) = (f(-reach, reach), f(-reach, reach));
        for _ in 0..3 {
            p.push(v(
                cx + f(-reach, reach),
                cy + f(-reach, reach),
                z + f(-2.0, 2.0),
            ));
            nr.push(v(f(-1.0, 1.0), f(-1.0, 1.0), 1.0));
        }
        let b = 3 * i as u16;
        t.push([b, b + 1, b + 2]);
    }
    (p, nr, t)
}

/// Sizes that take the narrow band, from 1 to 3 image widths beyond each side.
const SIZES: [(u16, u16, u32); 6] = [
    (64, 64, 4),
    (240, 240, 4),
    (320, 240, 4),
    (480, 272, 4),
    (511, 40, 4),
    (600, 80, 3),
];

#[test]
fn small_images_draw_what_the_wide_set_up_draws() {
    let lighting = lit_lighting();
    let (mut covered, mut clipped) = (0, 0);
    for (k, &size) in SIZES.iter().enumerate() {
        let (pos, nor, tri) = big_triangles(k as u64 + 1, 60);
        let mesh = Mesh::new(&pos, &nor, &tri).expect("mesh");
        let aspect = f32::from(size.0) / f32::from(size.1);
        let view = (Mat4::IDENTITY, Mat4::perspective(60.0, aspect, 0.5, 40.0));
        let what = format!("{size:?}");
        let (c, n) = same(&lighting, GouraudSmall::NEW, size, &mesh, view, &what);
        covered += c;
        clipped += n;
        same(&lighting, PhongSmall::NEW, size, &mesh, view, &what);
        same(&lighting, PerspectiveSmall::NEW, size, &mesh, view, &what);
        same(&lighting, GouraudLarge::NEW, size, &mesh, view, &what);
    }
    // Most of the frames are drawn, and many triangles went through the clipper.
    assert!(covered > 200_000, "{covered} pixels");
    assert!(clipped > 100, "{clipped} triangles clipped");
}

/// Triangles with corners on the band's edges, a little inside them (drawn without clipping,
/// each corner at most 2 subpixels inside the domain's end) and a little beyond (clipped),
/// through an orthographic projection and a perspective one: the same frames as the run-time
/// path, and no write outside the target.
#[test]
fn corners_on_the_edges_of_the_band() {
    let lighting = lit_lighting();
    for size in SIZES {
        let (w, h, bits) = size;
        // The band's half-width in NDC (see `Viewport::new`).
        let g = ((1i64 << 14) - 4) / (i64::from(w.max(h)) << bits) - 1;
        let g = g as f32;
        let mut pos = Vec::new();
        for beyond in [-0.01f32, 0.0, 0.01] {
            let (ex, ey) = (g + beyond, g + beyond);
            for (a, b, c) in [
                ((-ex, -ey), (ex, -ey), (ex, ey)),
                ((-ex, ey), (-ex, -ey), (0.0, 0.0)),
                ((ex, ey), (-ex, ey), (ex * 0.5, 0.2)),
                ((ex, -0.3), (0.1, 0.2), (-0.2, ey)),
            ] {
                for (x, y) in [a, b, c] {
                    // Eye (x, y) in NDC units at the depth where the perspective below maps
                    // one unit to one half-width.
                    pos.push(v(x, y, -1.0 - 0.1 * beyond));
                }
            }
        }
        let nor: Vec<Vec3> = (0..pos.len())
            .map(|i| v(0.2 * (i % 5) as f32, 0.1 * (i % 7) as f32, 1.0))
            .collect();
        let tri: Vec<[u16; 3]> = (0..pos.len() as u16 / 3)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect();
        let mesh = Mesh::new(&pos, &nor, &tri).expect("mesh");
        let ortho = Mat4::ortho(-1.0, 1.0, -1.0, 1.0, 0.0, 3.0);
        // fovy 90°, aspect 1: x_ndc = x / −z.
        let persp = Mat4::perspective(90.0, 1.0, 0.5, 3.0);
        for (name, proj) in [("orthographic", ortho), ("perspective", persp)] {
            let what = format!("{size:?}, {name}");
            let (covered, clipped) = same(
                &lighting,
                GouraudSmall::NEW,
                size,
                &mesh,
                (Mat4::IDENTITY, proj),
                &what,
            );
            assert!(
                covered > usize::from(w) * usize::from(h) / 2,
                "{what}: {covered}"
            );
            assert!(clipped > 0, "{what}: nothing clipped");
            let mut target = Counting::<Rgb565>::new(w, 0..h);
            let mut r = Renderer::with_config(&lighting, w, h, GouraudSmall::NEW).expect("r");
            r.set_viewport(w, h, bits).expect("bits");
            r.projection = proj;
            r.cull = Cull::None;
            let mut zs = vec![DepthBuffer::FAR; usize::from(w) * usize::from(h)];
            let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
            let mut cache = vec![CachedVertex::default(); pos.len()];
            let stats = r
                .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
                .expect("draw");
            target.assert_nothing_outside(&what);
            // Those inside the band or on its edges are drawn whole.
            assert!(stats.rasterized > stats.clipped, "{what}: {stats:?}");
        }
    }
}

/// A configuration of small images takes the most subpixel bits (up to 4) for which the image
/// fits the narrow band (the same triangles as with those bits set), `set_viewport` takes
/// exactly the bits that fit, and images too large for one bit are refused; `Large` takes
/// what the run-time configuration takes.
#[test]
fn small_configurations_take_the_bits_that_fit() {
    let lighting = lit_lighting();
    let p = [v(-0.7, -0.6, 0.0), v(0.8, -0.3, 0.0), v(0.1, 0.9, 0.0)];
    let mesh = Mesh::new(&p, &p, &[[0, 1, 2]]).expect("mesh");
    let captured = |r: &Renderer<'_, 8, 128, GouraudSmall>| {
        let mut t = Vec::new();
        r.capture(&mesh, |c| t.push(*c));
        t
    };
    for (side, bits) in [
        (1u16, Some(4u32)),
        (240, Some(4)),
        (511, Some(4)),
        (512, Some(3)),
        (1023, Some(3)),
        (1024, Some(2)),
        (2047, Some(2)),
        (2048, Some(1)),
        (4095, Some(1)),
        (4096, None),
        (16384, None),
    ] {
        for (w, h) in [(side, 1), (1, side), (side, side)] {
            let small = Renderer::with_config(&lighting, w, h, GouraudSmall::NEW);
            let large = Renderer::with_config(&lighting, w, h, GouraudLarge::NEW);
            assert!(Renderer::new(&lighting, w, h).is_ok(), "{w}×{h}");
            let mut l = large.unwrap_or_else(|e| panic!("{w}×{h}: {e:?}"));
            for b in 1..=8 {
                let (fits, fits_large) = (
                    u32::from(side) << b <= 8190,
                    u32::from(side) << b <= 1 << 15,
                );
                assert_eq!(
                    l.set_viewport(w, h, b).is_ok(),
                    fits_large,
                    "{w}×{h} at {b}"
                );
                if let Ok(mut r) = Renderer::with_config(&lighting, w, h, GouraudSmall::NEW) {
                    assert_eq!(r.set_viewport(w, h, b).is_ok(), fits, "{w}×{h} at {b}");
                }
            }
            let Some(bits) = bits else {
                assert_eq!(small.err(), Some(RenderError::Viewport), "{w}×{h}");
                continue;
            };
            let mut r = small.unwrap_or_else(|e| panic!("{w}×{h}: {e:?}"));
            r.cull = Cull::None;
            let got = captured(&r);
            r.set_viewport(w, h, bits).expect("fits");
            assert_eq!(got, captured(&r), "{w}×{h} at {bits} bits");
            assert_eq!(got.len(), 1);
        }
    }
}

/// Any mesh `Mesh::new` accepts through any matrices, at sizes up to 600 pixels (the most bits
/// a small configuration takes, or fewer): nothing outside the target, and the same writes
/// as the run-time configuration (which would draw a triangle whose corners left the domain).
#[test]
fn any_mesh_through_a_small_configuration() {
    let mut rng = domain_support::Rng::new(0x5a11);
    let (mut written, mut clipped) = (0u64, 0u32);
    for case in 0..3000 {
        let lights: Vec<_> = (0..rng.below(3)).map(|_| rng.light()).collect();
        let (material, model) = (rng.material(), rng.model());
        let lighting: Lighting = Lighting::new(&model, &lights, &material).expect("lighting");
        let (w, h) = (1 + rng.below(600) as u16, 1 + rng.below(24) as u16);
        let side = u32::from(w.max(h));
        let top = (1..=4u32).rev().find(|b| side << b <= 8190).expect("fits");
        let bits = 1 + rng.below(u64::from(top)) as u32;
        let n = 3 + rng.below(8) as usize;
        let pos: Vec<Vec3> = (0..n).map(|_| rng.mesh_vec3()).collect();
        let nor: Vec<Vec3> = (0..n).map(|_| rng.mesh_vec3()).collect();
        let tri: Vec<[u16; 3]> = (0..1 + rng.below(8))
            .map(|_| [0; 3].map(|_| rng.below(n as u64) as u16))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect();
        let Ok(mesh) = Mesh::new(&pos, &nor, &tri) else {
            continue;
        };
        let (mv, proj) = if rng.chance(1, 2) {
            (rng.mat4(), rng.mat4())
        } else {
            let s = 1.0 / 16384.0 * (1 + rng.below(40)) as f32;
            (
                Mat4::translate(v(0.0, 0.0, -(rng.below(8) as f32) * 0.5))
                    .mul(&Mat4::scale(v(s, s, s))),
                Mat4::perspective(
                    60.0,
                    f32::from(w) / f32::from(h),
                    0.01 + rng.below(100) as f32 / 50.0,
                    30.0,
                ),
            )
        };
        let counts = |dynamic: bool| {
            let mut target = Counting::<Rgb565>::new(w, 0..h);
            let mut zs = vec![DepthBuffer::FAR; usize::from(w) * usize::from(h)];
            let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
            let mut cache = vec![CachedVertex::default(); n];
            let stats = if dynamic {
                let mut r = Renderer::new(&lighting, w, h).expect("renderer");
                r.set_viewport(w, h, bits).expect("bits");
                (r.cull, r.projection) = (Cull::None, proj);
                r.set_modelview(mv);
                r.draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
            } else {
                let mut r =
                    Renderer::with_config(&lighting, w, h, GouraudSmall::NEW).expect("renderer");
                r.set_viewport(w, h, bits).expect("bits");
                (r.cull, r.projection) = (Cull::None, proj);
                r.set_modelview(mv);
                r.draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
            }
            .expect("draw");
            target.assert_nothing_outside(&format!("case {case}"));
            (target.counts, stats)
        };
        let (fixed, stats) = counts(false);
        let (dynamic, dstats) = counts(true);
        assert_eq!(stats, dstats, "case {case}");
        assert!(
            fixed == dynamic,
            "case {case}: writes differ from the run-time path"
        );
        written += fixed.iter().map(|&c| u64::from(c)).sum::<u64>();
        clipped += stats.clipped;
    }
    assert!(
        written > 100_000 && clipped > 300,
        "{written} writes, {clipped} clipped"
    );
}

/// Without a clipper (`NoClip`), a small configuration draws a triangle whose corners lie
/// inside the band exactly as the clipping one does, and nothing of one with a corner beyond
/// it (the documented behaviour: the band is one image width beyond each side at 240 pixels,
/// the screen itself at 480), which the clipping configuration draws.
#[test]
fn no_clip_draws_only_what_lies_inside_the_band() {
    use microshade::pipeline::config::NoClip;
    type GouraudNoClip = Fixed<Gouraud, Linear, DepthLess, AnyLights, NoClip, Small>;
    let lighting = lit_lighting();
    let ortho = Mat4::ortho(-1.0, 1.0, -1.0, 1.0, 0.0, 3.0);
    for (size, g) in [((240u16, 240u16, 4u32), 3.0f32), ((480, 272, 4), 1.0)] {
        let (w, h, bits) = size;
        assert_eq!(
            ((1i64 << 14) - 4) / (i64::from(w.max(h)) << bits) - 1,
            g as i64,
            "the band's half-width in NDC (as in `Viewport::new`)"
        );
        for (reach, inside) in [(g - 0.05, true), (g + 0.5, false)] {
            let pos = [v(-0.5, -0.5, -1.0), v(reach, -0.2, -1.0), v(0.2, 0.6, -1.0)];
            let nor = [v(0.0, 0.0, 1.0), v(0.3, 0.1, 1.0), v(-0.2, 0.4, 1.0)];
            let mesh = Mesh::new(&pos, &nor, &[[0, 1, 2]]).expect("mesh");
            let view = (Mat4::IDENTITY, ortho);
            let what = format!("{size:?}, corner at x = {reach} NDC");
            let (unclipped, _, stats) = frame(&lighting, GouraudNoClip::NEW, size, &mesh, view);
            let (clipped, _, _) = frame(&lighting, GouraudSmall::NEW, size, &mesh, view);
            let lit = |px: &[Rgb565]| px.iter().filter(|&&c| c != Rgb565::default()).count();
            assert!(lit(&clipped) > 1000, "{what}: {} lit", lit(&clipped));
            if inside {
                assert!(
                    unclipped == clipped,
                    "{what}: differs from the clipped path"
                );
            } else {
                assert_eq!(lit(&unclipped), 0, "{what}: drawn without a clipper");
                assert_eq!(
                    (stats.rasterized, stats.dropped),
                    (0, 1),
                    "{what}: {stats:?}"
                );
            }
        }
    }
}
