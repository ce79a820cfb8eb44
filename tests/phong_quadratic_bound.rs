//! Quadratic Phong's tolerance at every pixel: seeded random scenes (coarse spheres and tori,
//! close-ups, grazing views, shininess up to 128, one to four coloured directional lights,
//! both specular forms, one- and two-sided) drawn with quadratic Phong and with exact Phong,
//! compared pixel by pixel.
//!
//! A tolerance of `t` eighths of a level bounds the colour before rounding: the two images may
//! then differ by `ceil(t/8)` levels plus one for the two roundings. The one exception is the
//! documented discontinuity of the `N·L > 0` gate, where the specular term switches off: a
//! pixel whose `N·L` is within the fit's error of zero may take the other side of the jump.
//! Those pixels are found independently of both renderers' shading (an exact-Phong image of
//! each light alone, white diffuse only, reads `N·L` in levels) and counted apart.

mod common;

use common::{rgb, v3, Rng};
use embedded_graphics::pixelcolor::{Rgb888, RgbColor};
use microshade::geometry::shapes::{torus, torus_size, uv_sphere, uv_sphere_size};
use microshade::geometry::Mesh;
use microshade::light::{Light, LightModel, Lighting, Material, Specular};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, Cull, Interpolation, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

const SIZE: u16 = 112;
/// `N·L` in levels (of 255) below which a pixel counts as at the gate.
const GATE_BAND: u8 = 3;

struct Scene {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u16; 3]>,
    modelview: Mat4,
    projection: Mat4,
    model: LightModel,
    lights: Vec<Light>,
    material: Material,
    perspective: bool,
}

fn random_scene(rng: &mut Rng) -> Scene {
    let (mut positions, mut normals, mut triangles);
    let radius;
    if rng.chance(0.5) {
        let seg = 6 + rng.below(27) as u16;
        let rings = 4 + rng.below(13) as u16;
        let n = uv_sphere_size(seg, rings).expect("size");
        positions = vec![Vec3::ZERO; n.vertices];
        normals = vec![Vec3::ZERO; n.vertices];
        triangles = vec![[0u16; 3]; n.triangles];
        uv_sphere(
            1.0,
            seg,
            rings,
            &mut positions,
            &mut normals,
            &mut triangles,
        )
        .expect("sphere");
        radius = 1.0;
    } else {
        let seg = 6 + rng.below(27) as u16;
        let sides = 4 + rng.below(13) as u16;
        let minor = rng.range(0.25, 0.6) as f32;
        let n = torus_size(seg, sides).expect("size");
        positions = vec![Vec3::ZERO; n.vertices];
        normals = vec![Vec3::ZERO; n.vertices];
        triangles = vec![[0u16; 3]; n.triangles];
        torus(
            1.0,
            minor,
            seg,
            sides,
            &mut positions,
            &mut normals,
            &mut triangles,
        )
        .expect("torus");
        radius = 1.0 + f64::from(minor);
    }
    // Close-ups (the near plane cuts the object) to whole views; any orientation.
    let dist = if rng.chance(0.4) {
        rng.range(0.6, 1.3) * radius
    } else {
        rng.range(1.5, 5.0) * radius
    };
    let axis = rng.unit();
    let spin = Mat4::rotate(
        rng.range(0.0, 360.0) as f32,
        [axis[0] as f32, axis[1] as f32, axis[2] as f32],
    );
    // Off-centre close-ups look along the surface: grazing views.
    let (ox, oy) = if rng.chance(0.5) {
        (rng.range(-0.8, 0.8), rng.range(-0.8, 0.8))
    } else {
        (0.0, 0.0)
    };
    let modelview = Mat4::translate(v3([ox * radius, oy * radius, -dist])).mul(&spin);
    let projection = Mat4::perspective(rng.range(30.0, 75.0) as f32, 1.0, 0.1, 50.0);
    let mut model = if rng.chance(0.5) {
        LightModel::opengl()
    } else {
        LightModel::classical()
    };
    model.specular = if rng.chance(0.5) {
        Specular::HalfVector
    } else {
        Specular::Reflection
    };
    model.two_sided = rng.chance(0.5);
    model.global_ambient = rgb([
        rng.range(0.0, 0.2),
        rng.range(0.0, 0.2),
        rng.range(0.0, 0.2),
    ]);
    let lights = (0..1 + rng.below(4))
        .map(|_| {
            let mut l = Light::directional(v3(rng.unit()));
            l.diffuse = rgb([rng.f(), rng.f(), rng.f()]);
            l.specular = rgb([rng.f(), rng.f(), rng.f()]);
            l.ambient = rgb([
                rng.range(0.0, 0.1),
                rng.range(0.0, 0.1),
                rng.range(0.0, 0.1),
            ]);
            l
        })
        .collect();
    // Shininess weighted toward the narrow highlights the check must not miss.
    let shininess = if rng.chance(0.5) {
        64 + rng.below(65) as u8
    } else {
        1 + rng.below(128) as u8
    };
    let material = Material {
        diffuse: rgb([
            rng.range(0.0, 0.8),
            rng.range(0.0, 0.8),
            rng.range(0.0, 0.8),
        ]),
        ambient: rgb([rng.f(), rng.f(), rng.f()]),
        specular: rgb([
            rng.range(0.3, 1.0),
            rng.range(0.3, 1.0),
            rng.range(0.3, 1.0),
        ]),
        shininess,
        ..Material::DEFAULT
    };
    Scene {
        positions,
        normals,
        triangles,
        modelview,
        projection,
        model,
        lights,
        material,
        perspective: rng.chance(0.3),
    }
}

/// The image (RGB888) and the quadratic triangle count.
fn draw(s: &Scene, lighting: &Lighting, eval: PhongEval) -> (Vec<Rgb888>, u32) {
    let mesh = Mesh::new(&s.positions, &s.normals, &s.triangles).expect("mesh");
    let mut r = Renderer::new(lighting, SIZE, SIZE).expect("renderer");
    r.set_modelview(s.modelview);
    r.projection = s.projection;
    r.shading = Shading::Phong;
    r.cull = if s.model.two_sided {
        Cull::None
    } else {
        Cull::Back
    };
    r.phong = eval;
    if s.perspective {
        r.interpolation = Interpolation::Perspective { log2_step: 0 };
    }
    let n = usize::from(SIZE) * usize::from(SIZE);
    let mut px = vec![Rgb888::BLACK; n];
    let mut zs = vec![0u16; n];
    let mut cache = vec![CachedVertex::default(); s.positions.len()];
    let mut fb = Framebuffer::new(&mut px, SIZE, SIZE).expect("fb");
    let mut zb = DepthBuffer::new(&mut zs, SIZE, 0..SIZE).expect("zb");
    zb.clear();
    let stats = r
        .draw_mesh(&mesh, &mut cache, &mut fb, &mut zb)
        .expect("draw");
    (px, stats.quadratic)
}

fn diff(a: Rgb888, b: Rgb888) -> u8 {
    a.r()
        .abs_diff(b.r())
        .max(a.g().abs_diff(b.g()))
        .max(a.b().abs_diff(b.b()))
}

#[derive(Default, Debug)]
struct Tally {
    images: usize,
    quadratic: u64,
    pixels: u64,
    worst: u8,
    over: u64,
    gate: u64,
    gate_worst: u8,
}

/// Runs `count` scenes from `seed` at `tolerance` eighths of a level.
fn run(seed: u64, count: usize, tolerance: u8) -> Tally {
    let mut rng = Rng(seed);
    let mut t = Tally::default();
    let allowed = tolerance.div_ceil(8) + 1;
    while t.images < count {
        let s = random_scene(&mut rng);
        let lighting: Lighting = Lighting::new(&s.model, &s.lights, &s.material).expect("lighting");
        let (exact, _) = draw(&s, &lighting, PhongEval::Exact);
        let (quad, nq) = draw(&s, &lighting, PhongEval::Quadratic { tolerance });
        t.images += 1;
        t.quadratic += u64::from(nq);
        let bad: Vec<usize> = (0..exact.len())
            .filter(|&i| diff(exact[i], quad[i]) > allowed)
            .collect();
        t.pixels += exact.iter().filter(|p| **p != Rgb888::BLACK).count() as u64;
        if bad.is_empty() {
            continue;
        }
        // N·L per light at the offending pixels, from that light alone, white diffuse only.
        let plain = Material {
            ambient: Rgb::BLACK,
            diffuse: Rgb::WHITE,
            specular: Rgb::BLACK,
            ..Material::DEFAULT
        };
        let model = LightModel {
            global_ambient: Rgb::BLACK,
            ..s.model
        };
        let maps: Vec<Vec<Rgb888>> = s
            .lights
            .iter()
            .map(|l| {
                let one = [Light {
                    ambient: Rgb::BLACK,
                    diffuse: Rgb::WHITE,
                    ..*l
                }];
                let lit: Lighting = Lighting::new(&model, &one, &plain).expect("lighting");
                draw(&s, &lit, PhongEval::Exact).0
            })
            .collect();
        for i in bad {
            let d = diff(exact[i], quad[i]);
            if maps.iter().any(|m| m[i].r() <= GATE_BAND) {
                t.gate += 1;
                t.gate_worst = t.gate_worst.max(d);
            } else {
                t.over += 1;
                if d > t.worst {
                    println!(
                        "image {} pixel ({}, {}): exact {:?} quadratic {:?}",
                        t.images,
                        i % usize::from(SIZE),
                        i / usize::from(SIZE),
                        exact[i],
                        quad[i]
                    );
                }
                t.worst = t.worst.max(d);
            }
        }
    }
    t
}

/// The default tolerance, half a level: every pixel within one level of exact Phong.
#[test]
fn default_tolerance_holds_at_every_pixel() {
    let t = run(0x5eed_0001, 1000, 4);
    println!("{t:?}");
    assert!(
        t.quadratic > 30_000,
        "quadratic Phong drew only {}",
        t.quadratic
    );
    assert_eq!(
        t.over, 0,
        "{} pixels beyond the tolerance (worst {})",
        t.over, t.worst
    );
    // The gate's band is narrow: a few pixels an image at most.
    assert!(
        t.gate <= 3 * t.images as u64,
        "{} pixels at the gate",
        t.gate
    );
}

/// Tolerance 0 and two levels: the bound scales with the tolerance.
#[test]
fn other_tolerances_hold_at_every_pixel() {
    for tol in [0u8, 16] {
        let t = run(0x5eed_0002 + u64::from(tol), 300, tol);
        println!("tolerance {tol}: {t:?}");
        assert_eq!(
            t.over, 0,
            "tolerance {tol}: {} pixels (worst {})",
            t.over, t.worst
        );
    }
}

/// A wider search (5 000 more images, about a minute):
/// `cargo test --test phong_quadratic_bound -- --ignored --nocapture`.
#[test]
#[ignore]
fn default_tolerance_full_suite() {
    let t = run(0x5eed_1000, 5000, 4);
    println!("{t:?}");
    assert_eq!(
        t.over, 0,
        "{} pixels beyond the tolerance (worst {})",
        t.over, t.worst
    );
}
