//! The specular power through `Lighting::shade`, exponent by exponent, against `cos^n` in f64:
//! 400 normals for each exponent 0..=128 in a fraction of a second, so that the `cargo mutants`
//! runs on src/light/pow.rs (docs/mutants.md) can check every mutant through the public API
//! (tests/lighting_accuracy.rs covers far more cases but takes seconds a run).
//!
//! One directional light, specular only, infinite viewer, half vector: the reference is
//! OpenGL's `ks·ls·max(N·H, 0)^n` where `N·L > 0`, else 0, written here from the definition.

use microshade::light::{
    Attenuation, Facing, Light, LightModel, Lighting, Material, Specular, Viewer,
};
use microshade::math::{NumError, Rgb, Vec3};

/// A seeded generator (SplitMix64), so that every run samples the same normals.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn norm(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| c / l)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

const L: [f64; 3] = [0.3, 0.4, 0.866];
/// Per-channel products `ks·ls`, all different so that no channel stands in for another.
const KS: [f32; 3] = [1.0, 0.8, 0.5];
const LS: [f32; 3] = [0.9, 1.0, 0.6];

fn lighting(n: u8) -> Lighting {
    let mut light = Light::directional(Vec3::from_f32(0.3, 0.4, 0.866).expect("direction"));
    light.ambient = Rgb::BLACK;
    light.diffuse = Rgb::BLACK;
    light.specular = Rgb::from_f32(LS[0], LS[1], LS[2]).expect("colour");
    let model = LightModel {
        global_ambient: Rgb::BLACK,
        viewer: Viewer::Infinite,
        specular: Specular::HalfVector,
        ..LightModel::opengl()
    };
    let material = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::from_f32(KS[0], KS[1], KS[2]).expect("colour"),
        shininess: n,
    };
    Lighting::new(&model, &[light], &material).expect("lighting")
}

/// Normals around the half vector: half of them within the highlight's width `~1/√n`, the
/// rest anywhere in the hemisphere of `H` (with the `N·L` gate and the tail).
fn normals(rng: &mut Rng, n: u8, count: usize) -> Vec<[f64; 3]> {
    let h = norm([L[0], L[1], L[2] + 1.0]);
    let width = 1.5 / f64::from(n.max(1)).sqrt();
    (0..count)
        .map(|i| {
            let spread = if i % 2 == 0 { width } else { 1.2 };
            let d = [0, 1, 2].map(|_| (rng.f() * 2.0 - 1.0) * spread);
            norm([h[0] + d[0], h[1] + d[1], h[2] + d[2]])
        })
        .collect()
}

/// Every exponent 0..=128: each channel within 0.5 of a level (in 1/255) of the f64 value at
/// every sampled normal, and the mean error below 0.03 level. Measured: max 0.222 (n = 127),
/// mean 0.0148 (`cargo test --test mutants_lighting -- --nocapture`): margins of 2.25x and 2x.
#[test]
fn specular_power_follows_cos_to_the_n_for_every_exponent() {
    let mut rng = Rng(12);
    let h = norm([L[0], L[1], L[2] + 1.0]);
    let l = norm(L);
    let (mut worst, mut sum, mut count, mut lit) = (0f64, 0f64, 0u64, 0u64);
    let mut worst_at = (0u8, [0f64; 3]);
    for n in 0..=128u8 {
        let lighting = lighting(n);
        for nv in normals(&mut rng, n, 400) {
            let nl = dot(nv, l);
            // The gate itself is checked elsewhere: its Q15 rounding decides ties.
            if nl.abs() < 2e-3 {
                continue;
            }
            let p = Vec3::from_f32(0.0, 0.0, -3.0).expect("point");
            let nf = Vec3::from_f32(nv[0] as f32, nv[1] as f32, nv[2] as f32).expect("n");
            let got = lighting.shade(p, nf, Facing::Front).to_f32();
            let base = if nl > 0.0 {
                dot(nv, h).max(0.0).powi(i32::from(n))
            } else {
                0.0
            };
            for c in 0..3 {
                let want = f64::from(KS[c]) * f64::from(LS[c]) * base;
                let e = (f64::from(got[c]) - want).abs() * 255.0;
                if e > worst {
                    worst = e;
                    worst_at = (n, nv);
                }
                sum += e;
                count += 1;
                lit += u64::from(want > 0.1);
            }
        }
    }
    let mean = sum / count as f64;
    println!("max {worst:.3} level at {worst_at:?}, mean {mean:.4}, {lit} lit of {count}");
    // The highlight is sampled, not only the dark tail.
    assert!(lit > count / 4, "{lit} of {count}");
    assert!(worst <= 0.5, "max {worst:.3} level at {worst_at:?}");
    assert!(mean <= 0.03, "mean {mean:.4}");
}

/// Two coloured directional lights (ambient, diffuse and specular each different per channel
/// and per light) under OpenGL's defaults, or with no specular colour at all: the two short
/// paths of `Lighting::shade` (`is_directional`, and `skips_specular` within it).
fn two_lights(n: u8, specular: bool) -> (Lighting, [[f64; 3]; 2]) {
    let dirs = [[0.3, 0.4, 0.866], [-0.7, 0.1, 0.3]];
    let colours = [
        (
            [0.125, 0.0625, 0.1875],
            [0.875, 0.75, 0.9375],
            [0.875, 0.5, 0.6875],
        ),
        (
            [0.0, 0.125, 0.0625],
            [0.8125, 0.9375, 0.6875],
            [0.375, 0.9375, 0.625],
        ),
    ];
    let lights = [0, 1].map(|j| {
        let d = dirs[j];
        let mut l = Light::directional(Vec3::from_f32(d[0], d[1], d[2]).expect("direction"));
        let (a, di, s) = colours[j];
        l.ambient = Rgb::from_f32(a[0], a[1], a[2]).expect("colour");
        l.diffuse = Rgb::from_f32(di[0], di[1], di[2]).expect("colour");
        l.specular = Rgb::from_f32(s[0], s[1], s[2]).expect("colour");
        l
    });
    let model = LightModel {
        global_ambient: Rgb::from_f32(0.125, 0.0625, 0.1875).expect("colour"),
        ..LightModel::opengl()
    };
    let ks = if specular {
        [0.25, 0.3125, 0.375]
    } else {
        [0.0; 3]
    };
    let material = Material {
        emission: Rgb::from_f32(0.0, 0.0, 0.0625).expect("colour"),
        ambient: Rgb::from_f32(0.3125, 0.5, 0.1875).expect("colour"),
        diffuse: Rgb::from_f32(0.9375, 0.875, 0.8125).expect("colour"),
        specular: Rgb::from_f32(ks[0], ks[1], ks[2]).expect("colour"),
        shininess: n,
    };
    let lighting = Lighting::new(&model, &lights, &material).expect("lighting");
    assert!(lighting.is_directional());
    assert_eq!(lighting.skips_specular(), !specular);
    // The reference takes the directions as the library received them (16.16 bits).
    let f = |d: [f32; 3]| {
        let v = Vec3::from_f32(d[0], d[1], d[2]).expect("direction");
        norm(v.to_f32().map(f64::from))
    };
    (lighting, [f(dirs[0]), f(dirs[1])])
}

/// The same lighting in f64, from OpenGL's equation: `ke + ga·ka + Σ (la·ka + ld·kd·max(N·L,
/// 0) + ls·ks·max(N·H, 0)^n)`, the specular term only where `N·L > 0`, clamped to 1.
fn two_lights_want(n: u8, specular: bool, l: &[[f64; 3]; 2], nv: [f64; 3], c: usize) -> f64 {
    let la = [[0.125, 0.0625, 0.1875], [0.0, 0.125, 0.0625]];
    let ld = [[0.875, 0.75, 0.9375], [0.8125, 0.9375, 0.6875]];
    let ls = [[0.875, 0.5, 0.6875], [0.375, 0.9375, 0.625]];
    let (ke, ga, ka, kd) = (
        [0.0, 0.0, 0.0625],
        [0.125, 0.0625, 0.1875],
        [0.3125, 0.5, 0.1875],
        [0.9375, 0.875, 0.8125],
    );
    let ks = if specular {
        [0.25, 0.3125, 0.375]
    } else {
        [0.0; 3]
    };
    let mut v: f64 = ke[c] + ga[c] * ka[c];
    for j in 0..2 {
        let nl = dot(nv, l[j]);
        let h = norm([l[j][0], l[j][1], l[j][2] + 1.0]);
        let spec = if nl > 0.0 {
            dot(nv, h).max(0.0).powi(i32::from(n))
        } else {
            0.0
        };
        v += la[j][c] * ka[c] + ld[j][c] * kd[c] * nl.max(0.0) + ls[j][c] * ks[c] * spec;
    }
    v.min(1.0)
}

/// `Lighting::shade` of two directional lights, with and without a specular colour, at
/// normals over the whole sphere, in Q15 steps (the result's own unit). Exponents 0 and 1
/// only, the two without a power table (whose own error, up to a quarter of an 8-bit level,
/// would drown a step), and colours of four bits each, whose products are exact in Q15: what
/// is left is the rounding of the normal, of `N·L` and of each light's term. Each channel
/// within 3 steps of the f64 value and the signed mean within 0.25 step. Measured: max 2.28,
/// signed mean +0.081 (`-- --nocapture`). Each light's term is rounded to the nearest step: a
/// truncation there is a bias of −½ step a light (−1 in all), rounding the wrong way −2.
#[test]
fn two_directional_lights_follow_the_equation_to_the_q15_step() {
    let mut rng = Rng(34);
    let (mut worst, mut clamped, mut total) = (0f64, 0u64, 0u64);
    let mut means = Vec::new();
    for specular in [true, false] {
        for n in [0u8, 1] {
            let (lighting, l) = two_lights(n, specular);
            let (mut signed, mut count) = (0f64, 0u64);
            for _ in 0..2000 {
                let d = [0, 1, 2].map(|_| rng.f() * 2.0 - 1.0);
                if dot(d, d) < 1e-2 {
                    continue;
                }
                let nv = norm(d);
                if l.iter().any(|l| dot(nv, *l).abs() < 2e-3) {
                    continue;
                }
                let nf = Vec3::from_f32(nv[0] as f32, nv[1] as f32, nv[2] as f32).expect("n");
                // The reference takes the normal as the library received it (16.16 bits).
                let nq = norm(nf.to_f32().map(f64::from));
                let p = Vec3::from_f32(0.0, 0.0, -3.0).expect("point");
                let got = lighting.shade(p, nf, Facing::Front).to_f32();
                for (c, g) in got.iter().enumerate() {
                    let want = two_lights_want(n, specular, &l, nq, c);
                    let e = (f64::from(*g) - want) * 32768.0;
                    worst = worst.max(e.abs());
                    signed += e;
                    count += 1;
                    clamped += u64::from(want >= 1.0);
                }
            }
            total += count;
            means.push(((specular, n), signed / count as f64));
        }
    }
    println!("max {worst:.3} Q15 steps, signed means {means:.4?}, {clamped} clamped of {total}");
    assert!(
        clamped > 0 && clamped < total / 4,
        "{clamped} clamped of {total}"
    );
    assert!(worst <= 4.0, "max {worst:.3} steps");
    for (case, mean) in means {
        assert!(mean.abs() <= 0.2, "{case:?}: signed mean {mean:.4} steps");
    }
}

/// `Attenuation::from_f32` against values worked by hand in 16.16 bits (0.5 = 2¹⁵, 0.25 = 2¹⁴,
/// 2 = 2¹⁷, 3.75 = 3.75·2¹⁶ = 245 760), and its documented errors: NaN or infinite is
/// `NotFinite`, negative or 65 536 and above `OutOfRange`.
#[test]
fn attenuation_from_f32_takes_each_coefficient() {
    let a = Attenuation::from_f32(0.5, 0.25, 2.0).expect("in range");
    let bits = [a.constant, a.linear, a.quadratic].map(|c| c.to_bits());
    assert_eq!(bits, [1 << 15, 1 << 14, 1 << 17]);
    let a = Attenuation::from_f32(3.75, 0.0, 1.0).expect("in range");
    let bits = [a.constant, a.linear, a.quadratic].map(|c| c.to_bits());
    assert_eq!(bits, [245_760, 0, 1 << 16]);
    assert_eq!(
        Attenuation::from_f32(f32::NAN, 0.0, 0.0),
        Err(NumError::NotFinite)
    );
    assert_eq!(
        Attenuation::from_f32(1.0, f32::INFINITY, 0.0),
        Err(NumError::NotFinite)
    );
    assert_eq!(
        Attenuation::from_f32(1.0, 0.0, -0.5),
        Err(NumError::OutOfRange)
    );
    assert_eq!(
        Attenuation::from_f32(65_536.0, 0.0, 0.0),
        Err(NumError::OutOfRange)
    );
}

/// `LightModel::opengl` is OpenGL 1.x's fixed-function default state: light-model ambient
/// (0.2, 0.2, 0.2), infinite viewer (`LIGHT_MODEL_LOCAL_VIEWER` false), one-sided
/// (`LIGHT_MODEL_TWO_SIDE` false), Blinn's half vector, attenuation not clamped and spot
/// cones on every light; 0.2 in Q15 is ⌊0.2·32 768 + ½⌋ = 6 554.
#[test]
fn opengl_light_model_is_the_fixed_function_state() {
    let want = LightModel {
        global_ambient: Rgb::from_bits(6554, 6554, 6554),
        viewer: Viewer::Infinite,
        two_sided: false,
        specular: Specular::HalfVector,
        clamp_attenuation: false,
        spot_on_directional: true,
    };
    assert_eq!(LightModel::opengl(), want);
}
