//! Pixel formats a user defines: the `Pixel` trait's default `from_rgb565` and the Gouraud
//! span's packed path for 5-bit red and blue, which no built-in format reaches (RGB565
//! overrides `from_rgb565`; RGB888 and Gray8 have 8-bit channels and do not pack). Written
//! for the `cargo mutants` survivors listed in docs/mutants.md.
//!
//! The anchors are independent of the library: the RGB565 field layout (red in bits 15–11,
//! green 10–5, blue 4–0, higher bits ignored) as literals, and for rendering the f64
//! `round(c·scale)` of an emission colour, or of the RGB888 image's channels.

mod support;

use embedded_graphics::pixelcolor::{Rgb565, Rgb888, RgbColor};
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::Rgb;
use microshade::pipeline::{CachedVertex, Cull, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};
use microshade_ref::mesh::uv_sphere;
use support::{depth_storage, sphere_camera, v3, Owned};

const W: u16 = 64;
const H: u16 = 64;

/// The levels a format received, with `R`, `G`, `B` levels minus one per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Levels<const R: u32, const G: u32, const B: u32>([u32; 3]);

/// Never produced by `from_levels` (levels stay within the scale): marks uncovered pixels.
const UNSET: [u32; 3] = [u32::MAX; 3];

impl<const R: u32, const G: u32, const B: u32> Pixel for Levels<R, G, B> {
    const SCALE: [u32; 3] = [R, G, B];
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        Levels([r, g, b])
    }
}

impl<const R: u32, const G: u32, const B: u32> Levels<R, G, B> {
    fn unset() -> Self {
        Levels(UNSET)
    }
}

/// RGB565 levels through the trait's default `from_rgb565`.
type L565 = Levels<31, 63, 31>;
/// 5 bits a channel: the packed Gouraud path's generic branch.
type L555 = Levels<31, 31, 31>;
/// 4 bits a channel: the packed path with 12 fractional bits in each half.
type L444 = Levels<15, 15, 15>;
/// Packed red and blue, but not RGB565 in one field each: the word-assembling branch for
/// RGB565 would take an 8-bit green's low 6 bits, or a 4-bit red's or blue's top 5.
type L5_8_5 = Levels<31, 255, 31>;
type L4_6_5 = Levels<15, 63, 31>;
type L5_6_4 = Levels<31, 63, 15>;

#[test]
fn default_from_rgb565_takes_the_three_fields_and_ignores_high_bits() {
    let cases: [(u32, [u32; 3]); 6] = [
        (0xF800, [31, 0, 0]),
        (0x07E0, [0, 63, 0]),
        (0x001F, [0, 0, 31]),
        ((21 << 11) | (51 << 5) | 13, [21, 51, 13]),
        // Every higher bit set: the fields alone count.
        (0xFFFF_0000 | ((21 << 11) | (51 << 5) | 13), [21, 51, 13]),
        (0xFFFF_0000, [0, 0, 0]),
    ];
    for (bits, want) in cases {
        assert_eq!(L565::from_rgb565(bits, 3, 5).0, want, "{bits:#010x}");
    }
}

const MODES: [(Shading, PhongEval); 4] = [
    (Shading::Flat, PhongEval::Exact),
    (Shading::Gouraud, PhongEval::Exact),
    (Shading::Phong, PhongEval::Exact),
    (Shading::Phong, PhongEval::Quadratic { tolerance: u8::MAX }),
];

fn renderer(lighting: &Lighting, (shading, phong): (Shading, PhongEval)) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, W, H).expect("renderer");
    sphere_camera(&mut r, 25.0);
    r.shading = shading;
    r.phong = phong;
    r.cull = Cull::Back;
    r.depth_test = true;
    r
}

fn render<P: Pixel>(r: &Renderer<'_>, owned: &Owned, background: P) -> Vec<P> {
    let mesh = owned.mesh();
    let mut pixels = vec![background; usize::from(W) * usize::from(H)];
    let mut zs = depth_storage(W, H);
    let mut fb = Framebuffer::new(&mut pixels, W, H).expect("framebuffer");
    let mut depth = DepthBuffer::new(&mut zs, W, 0..H).expect("depth");
    depth.clear();
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth)
        .expect("draw");
    pixels
}

fn sphere() -> Owned {
    Owned::from_ref(&uv_sphere(10, 6))
}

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

/// Red, green and blue differ at every pixel and vary across each triangle.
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

/// Emission alone: every covered pixel of every mode is `round(e·scale)` per channel, in each
/// user format (fractions chosen away from ½ level at every scale).
#[test]
fn emission_reaches_each_channel_of_user_formats() {
    let e = [0.87f32, 0.53, 0.13];
    let want = |s: [u32; 3]| -> [u32; 3] {
        core::array::from_fn(|i| (f64::from(e[i]) * f64::from(s[i])).round() as u32)
    };
    let lighting = emission_lighting(e);
    let owned = sphere();
    for mode in MODES {
        let r = renderer(&lighting, mode);
        fn check<P: Pixel + Into<[u32; 3]>>(img: &[P], want: [u32; 3], what: &str) {
            let got: Vec<[u32; 3]> = img.iter().map(|p| (*p).into()).collect();
            let covered: Vec<&[u32; 3]> = got.iter().filter(|c| **c != UNSET).collect();
            assert!(covered.len() > 1000, "{what}: {} pixels", covered.len());
            assert!(
                covered.iter().all(|c| **c == want),
                "{what}: {:?}",
                covered[0]
            );
        }
        let name = |f: &str| format!("{mode:?} {f}");
        check(
            &render(&r, &owned, L565::unset()),
            want(L565::SCALE),
            &name("565"),
        );
        check(
            &render(&r, &owned, L555::unset()),
            want(L555::SCALE),
            &name("555"),
        );
        check(
            &render(&r, &owned, L444::unset()),
            want(L444::SCALE),
            &name("444"),
        );
        check(
            &render(&r, &owned, L5_8_5::unset()),
            want(L5_8_5::SCALE),
            &name("5-8-5"),
        );
        check(
            &render(&r, &owned, L4_6_5::unset()),
            want(L4_6_5::SCALE),
            &name("4-6-5"),
        );
        check(
            &render(&r, &owned, L5_6_4::unset()),
            want(L5_6_4::SCALE),
            &name("5-6-4"),
        );
    }
}

impl<const R: u32, const G: u32, const B: u32> From<Levels<R, G, B>> for [u32; 3] {
    fn from(p: Levels<R, G, B>) -> [u32; 3] {
        p.0
    }
}

/// Coloured lights, every mode: each user format within one step of `round(c·scale/255)` of
/// the RGB888 image's channels, with the same coverage; the 565 levels through the default
/// `from_rgb565` equal embedded-graphics' `Rgb565` of the same frame (the format's own
/// definition of the same fields).
#[test]
fn user_formats_follow_rgb888_channel_by_channel() {
    let lighting = coloured_lighting();
    let owned = sphere();
    for mode in MODES {
        let r = renderer(&lighting, mode);
        let full = render(&r, &owned, Rgb888::BLACK);
        let covered: Vec<bool> = render(&r, &owned, L555::unset())
            .iter()
            .map(|p| p.0 != UNSET)
            .collect();
        assert!(covered.iter().filter(|c| **c).count() > 1000, "{mode:?}");
        fn worst<P: Pixel + Into<[u32; 3]>>(full: &[Rgb888], img: &[P], cov: &[bool]) -> u32 {
            let mut worst = 0;
            for ((c, p), &k) in full.iter().zip(img).zip(cov) {
                let got: [u32; 3] = (*p).into();
                if !k {
                    assert_eq!(got, UNSET, "coverage differs");
                    continue;
                }
                let c = [c.r(), c.g(), c.b()];
                for i in 0..3 {
                    let s = f64::from(P::SCALE[i]);
                    let want = (f64::from(c[i]) * s / 255.0).round() as u32;
                    worst = worst.max(want.abs_diff(got[i]));
                }
            }
            worst
        }
        let i565 = render(&r, &owned, L565::unset());
        let w = [
            worst(&full, &i565, &covered),
            worst(&full, &render(&r, &owned, L555::unset()), &covered),
            worst(&full, &render(&r, &owned, L444::unset()), &covered),
            worst(&full, &render(&r, &owned, L5_8_5::unset()), &covered),
            worst(&full, &render(&r, &owned, L4_6_5::unset()), &covered),
            worst(&full, &render(&r, &owned, L5_6_4::unset()), &covered),
        ];
        assert!(
            w.iter().all(|w| *w <= 1),
            "{mode:?}: 565/555/444/585/465/564 {w:?} off"
        );
        let eg = render(&r, &owned, Rgb565::BLACK);
        for ((l, p), &k) in i565.iter().zip(&eg).zip(&covered) {
            if k {
                let p = [u32::from(p.r()), u32::from(p.g()), u32::from(p.b())];
                assert_eq!(l.0, p, "{mode:?}");
            }
        }
    }
}
