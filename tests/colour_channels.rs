//! Coloured light and materials through every shading mode into every pixel format, and the
//! depth test's strictness on coplanar fragments.
//!
//! White light on grey material cannot tell the channels apart: a swap of red and blue in a
//! format, or of two luma weights, passes every grey test. Here every channel has its own
//! value. The anchor is independent of the library's conversions: with emission alone the
//! colour is the material's, known in f64; every other format is checked against the RGB888
//! image through its own f64 definition (RGB565 `round(c·31)`, `round(c·63)`; Rec. 601 luma;
//! the share of lit pixels of the 1-bit dither).

mod support;

use embedded_graphics::pixelcolor::{BinaryColor, Gray8, GrayColor, Rgb565, Rgb888, RgbColor};
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::Rgb;
use microshade::pipeline::{CachedVertex, Cull, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};
use microshade_ref::mesh::uv_sphere;
use support::{depth_storage, sphere_camera, v3, Owned};

const W: u16 = 64;
const H: u16 = 64;

/// The modes with their own level arithmetic: flat, Gouraud, exact and quadratic Phong.
const MODES: [(Shading, PhongEval); 4] = [
    (Shading::Flat, PhongEval::Exact),
    (Shading::Gouraud, PhongEval::Exact),
    (Shading::Phong, PhongEval::Exact),
    (Shading::Phong, PhongEval::Quadratic { tolerance: u8::MAX }),
];

fn sphere() -> Owned {
    // Coarse enough that quadratic Phong takes most triangles (it leaves those under 12 pixels).
    Owned::from_ref(&uv_sphere(10, 6))
}

fn renderer(lighting: &Lighting, (shading, phong): (Shading, PhongEval)) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, W, H).expect("renderer");
    sphere_camera(&mut r, 25.0);
    r.shading = shading;
    r.phong = phong;
    r.cull = Cull::Back;
    r.depth_test = true;
    r
}

/// Draws `owned` into `pixels` and `zs` (not cleared: a second call draws over the first).
fn draw_into<P: Pixel>(r: &Renderer<'_>, owned: &Owned, pixels: &mut [P], zs: &mut [u16]) -> u32 {
    let mesh = owned.mesh();
    let mut fb = Framebuffer::new(pixels, W, H).expect("framebuffer");
    let mut depth = DepthBuffer::new(zs, W, 0..H).expect("depth");
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth)
        .expect("draw")
        .quadratic
}

fn render<P: Pixel>(r: &Renderer<'_>, owned: &Owned, background: P) -> Vec<P> {
    let mut pixels = vec![background; usize::from(W) * usize::from(H)];
    let mut zs = depth_storage(W, H);
    DepthBuffer::new(&mut zs, W, 0..H).expect("depth").clear();
    draw_into(r, owned, &mut pixels, &mut zs);
    pixels
}

/// Emission only, one colour per channel far from the others.
fn emission_lighting(e: [f32; 3]) -> Lighting {
    let model = LightModel {
        global_ambient: Rgb::BLACK,
        ..LightModel::opengl()
    };
    let material = Material {
        emission: Rgb::from_f32(e[0], e[1], e[2]).expect("colour"),
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        ..Material::DEFAULT
    };
    Lighting::new(&model, &[], &material).expect("lighting")
}

/// Two coloured directional lights on a coloured material with a highlight: red, green and
/// blue differ at every pixel, and the quadratic path is taken.
fn coloured_lighting() -> Lighting {
    let mut a = Light::directional(v3(-0.4, 0.5, 0.77));
    a.diffuse = Rgb::from_f32(0.95, 0.45, 0.1).expect("colour");
    a.specular = Rgb::from_f32(0.2, 0.6, 1.0).expect("colour");
    a.ambient = Rgb::BLACK;
    let mut b = Light::directional(v3(0.6, -0.2, 0.5));
    b.diffuse = Rgb::from_f32(0.05, 0.3, 0.7).expect("colour");
    b.specular = Rgb::BLACK;
    b.ambient = Rgb::BLACK;
    let material = Material {
        emission: Rgb::from_f32(0.05, 0.0, 0.02).expect("colour"),
        diffuse: Rgb::from_f32(0.9, 0.6, 0.3).expect("colour"),
        specular: Rgb::from_f32(0.6, 0.4, 0.2).expect("colour"),
        shininess: 24,
        ..Material::DEFAULT
    };
    Lighting::new(&LightModel::opengl(), &[a, b], &material).expect("lighting")
}

fn rgb(p: Rgb888) -> [u8; 3] {
    [p.r(), p.g(), p.b()]
}

/// Every mode: emission alone gives `round(e·255)` in each channel of RGB888 at every
/// covered pixel, and `round(e·31)`, `round(e·63)` in RGB565.
#[test]
fn emission_reaches_each_channel_in_rgb888_and_rgb565() {
    // Fractions away from ½ level, so that a truncating conversion shows.
    let e = [0.87f32, 0.53, 0.13];
    let lighting = emission_lighting(e);
    let owned = sphere();
    let want8 = e.map(|c| (f64::from(c) * 255.0).round() as u8);
    let want565 = [
        (f64::from(e[0]) * 31.0).round() as u8,
        (f64::from(e[1]) * 63.0).round() as u8,
        (f64::from(e[2]) * 31.0).round() as u8,
    ];
    for mode in MODES {
        let r = renderer(&lighting, mode);
        let img = render(&r, &owned, Rgb888::BLACK);
        let covered: Vec<[u8; 3]> = img
            .iter()
            .filter(|p| **p != Rgb888::BLACK)
            .map(|p| rgb(*p))
            .collect();
        assert!(covered.len() > 1000, "{mode:?}: {} pixels", covered.len());
        assert!(
            covered.iter().all(|c| *c == want8),
            "{mode:?}: {:?}",
            covered[0]
        );
        let img = render(&r, &owned, Rgb565::BLACK);
        let got: Vec<[u8; 3]> = img
            .iter()
            .filter(|p| **p != Rgb565::BLACK)
            .map(|p| [p.r(), p.g(), p.b()])
            .collect();
        assert_eq!(got.len(), covered.len(), "{mode:?}: RGB565 coverage");
        assert!(got.iter().all(|c| *c == want565), "{mode:?}: {:?}", got[0]);
    }
}

/// Coloured lights, every mode: RGB565 within one step of the RGB888 image's `round(c·31)`,
/// `round(c·63)` per channel (the two round the same Q15 colour), and Gray8 within one level of
/// the Rec. 601 luma `0.299·R + 0.587·G + 0.114·B` of the RGB888 image.
#[test]
fn rgb565_and_gray8_follow_rgb888_channel_by_channel() {
    let lighting = coloured_lighting();
    let owned = sphere();
    for mode in MODES {
        let r = renderer(&lighting, mode);
        let full = render(&r, &owned, Rgb888::BLACK);
        let lo = render(&r, &owned, Rgb565::BLACK);
        let grey = render(&r, &owned, Gray8::BLACK);
        // The colours must tell the channels apart for the test to mean anything.
        let apart = full
            .iter()
            .filter(|p| p.r().abs_diff(p.b()) > 40 && p.g().abs_diff(p.b()) > 10)
            .count();
        assert!(
            apart > 500,
            "{mode:?}: only {apart} pixels with distinct channels"
        );
        let (mut worst565, mut worst_grey) = (0u8, 0u8);
        for ((c, l), g) in full.iter().zip(&lo).zip(&grey) {
            let s = |v: u8, m: f64| (f64::from(v) * m / 255.0).round() as u8;
            let want = [s(c.r(), 31.0), s(c.g(), 63.0), s(c.b(), 31.0)];
            let got = [l.r(), l.g(), l.b()];
            for i in 0..3 {
                worst565 = worst565.max(want[i].abs_diff(got[i]));
            }
            let luma =
                0.299 * f64::from(c.r()) + 0.587 * f64::from(c.g()) + 0.114 * f64::from(c.b());
            worst_grey = worst_grey.max((luma.round() as u8).abs_diff(g.luma()));
        }
        assert!(
            worst565 <= 1 && worst_grey <= 1,
            "{mode:?}: RGB565 {worst565} steps off, Gray8 {worst_grey} levels off"
        );
    }
}

/// The 1-bit dither of a flat coloured triangle: the share of lit pixels over whole 8 × 8
/// blocks is the colour's Rec. 601 luma within one threshold of 64.
#[test]
fn binary_dither_follows_the_luma_of_a_colour() {
    for e in [[0.9f32, 0.1, 0.1], [0.1, 0.1, 0.9], [0.1, 0.8, 0.1]] {
        let lighting = emission_lighting(e);
        // A screen-filling square of two triangles.
        let owned = Owned::triangles(&[
            [[-9.0, -9.0, -3.0], [9.0, -9.0, -3.0], [9.0, 9.0, -3.0]],
            [[-9.0, -9.0, -3.0], [9.0, 9.0, -3.0], [-9.0, 9.0, -3.0]],
        ]);
        let mut r = renderer(&lighting, (Shading::Flat, PhongEval::Exact));
        r.set_modelview(microshade::transform::Mat4::IDENTITY);
        r.cull = Cull::None;
        let img = render(&r, &owned, BinaryColor::Off);
        let on = img.iter().filter(|p| **p == BinaryColor::On).count();
        let share = on as f64 / img.len() as f64;
        let luma = 0.299 * f64::from(e[0]) + 0.587 * f64::from(e[1]) + 0.114 * f64::from(e[2]);
        assert!(
            (share - luma).abs() <= 1.0 / 64.0 + 1e-9,
            "{e:?}: {share:.4} lit, luma {luma:.4}"
        );
    }
}

/// Coplanar fragments: drawing the same mesh again with another colour, depth buffer kept,
/// changes no pixel in any mode (the depth test passes only strictly nearer fragments, so the
/// first surface drawn keeps a tie, as OpenGL's default `GL_LESS`).
#[test]
fn the_same_surface_drawn_twice_keeps_the_first() {
    let first = coloured_lighting();
    let second = emission_lighting([0.1, 0.9, 0.4]);
    let owned = sphere();
    // Every pair that redraws, so that one run shows which span loops let a tie through.
    let mut redrawn = Vec::new();
    for mode in MODES {
        let mut pixels = vec![Rgb888::BLACK; usize::from(W) * usize::from(H)];
        let mut zs = depth_storage(W, H);
        DepthBuffer::new(&mut zs, W, 0..H).expect("depth").clear();
        let quadratic = draw_into(&renderer(&first, mode), &owned, &mut pixels, &mut zs);
        if mode.1 != PhongEval::Exact {
            // 28 of about 50 front faces (the poles' are under 12 pixels).
            assert!(
                quadratic >= 20,
                "{mode:?}: quadratic path taken {quadratic} times"
            );
        }
        let before = pixels.clone();
        let covered = before.iter().filter(|p| **p != Rgb888::BLACK).count();
        assert!(covered > 1000, "{mode:?}");
        // The second pass in every mode, over the first pass of this mode.
        for second_mode in MODES {
            let mut px = before.clone();
            let mut z = zs.clone();
            draw_into(&renderer(&second, second_mode), &owned, &mut px, &mut z);
            let changed = px.iter().zip(&before).filter(|(a, b)| a != b).count();
            if changed != 0 || z != zs {
                redrawn.push(format!("{mode:?} then {second_mode:?}: {changed} pixels"));
            }
        }
        // And a nearer surface does win: the guard that the second pass is drawn at all.
        let mut px = before.clone();
        let mut z = zs.clone();
        let mut near = renderer(&second, mode);
        let mv = *near.modelview();
        near.set_modelview(microshade::transform::Mat4::translate(v3(0.0, 0.0, 0.05)).mul(&mv));
        draw_into(&near, &owned, &mut px, &mut z);
        let changed = px.iter().zip(&before).filter(|(a, b)| a != b).count();
        assert!(
            changed > covered / 2,
            "{mode:?}: nearer surface drew {changed}"
        );
    }
    assert!(redrawn.is_empty(), "ties redrawn: {redrawn:#?}");
}

/// Every grey level through the 1-bit dither: over one 8 × 8 block exactly the thresholds
/// `t` in `0..64` with `L > (t + ½)·255/64` are lit (counted in f64 here). The threshold is
/// never an integer, so the comparison's strictness is pinned: at level 253, 63 pixels.
#[test]
fn binary_dither_lights_the_right_count_at_every_level() {
    for level in 0..=255u32 {
        let mut lit = 0;
        for y in 0..8u16 {
            for x in 0..8u16 {
                lit += u32::from(
                    BinaryColor::from_levels(level, level, level, x, y) == BinaryColor::On,
                );
            }
        }
        let want = (0..64)
            .filter(|&t| f64::from(level) > (f64::from(t) + 0.5) * 255.0 / 64.0)
            .count() as u32;
        assert_eq!(lit, want, "level {level}");
    }
}
