//! The fixed-point lighting against the f64 reference over seeded random scenes.
//!
//! Scenes draw every light type, attenuation on and off, clamped and unclamped, spots with
//! points near and past the cutoff, both specular forms, local and infinite viewers, one- and
//! two-sided lighting, shininess and spot exponents 0..=128, one to eight lights, and colours
//! from dim to saturating. A share of the points is aimed at the specular peak and at the spot
//! boundary, where errors would be largest. Requirement: every 8-bit channel within one
//! level of the reference.

mod common;

use common::{compare, rgb, v3, Rng};
use microshade::light::{
    Attenuation, Facing, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use microshade::math::Unit;

const SCENES: usize = 16_000;
const POINTS_PER_SCENE: usize = 8;

fn exponent(rng: &mut Rng) -> u8 {
    const SPECIAL: [u8; 8] = [0, 1, 2, 3, 16, 17, 127, 128];
    if rng.chance(0.2) {
        SPECIAL[rng.below(SPECIAL.len() as u64) as usize]
    } else {
        rng.below(129) as u8
    }
}

fn colour(rng: &mut Rng, scale: f64) -> [f64; 3] {
    [rng.f() * scale, rng.f() * scale, rng.f() * scale]
}

fn random_model(rng: &mut Rng) -> LightModel {
    let mut m = if rng.chance(0.5) {
        LightModel::classical()
    } else {
        LightModel::opengl()
    };
    if rng.chance(0.3) {
        m.specular = if rng.chance(0.5) {
            Specular::Reflection
        } else {
            Specular::HalfVector
        };
        m.clamp_attenuation = rng.chance(0.5);
        m.spot_on_directional = rng.chance(0.5);
    }
    m.viewer = if rng.chance(0.5) {
        Viewer::Local
    } else {
        Viewer::Infinite
    };
    m.two_sided = rng.chance(0.5);
    m.global_ambient = rgb(colour(rng, 0.3));
    m
}

fn random_material(rng: &mut Rng) -> Material {
    Material {
        emission: rgb(if rng.chance(0.2) {
            colour(rng, 0.3)
        } else {
            [0.0; 3]
        }),
        ambient: rgb(colour(rng, 1.0)),
        diffuse: rgb(colour(rng, 1.0)),
        specular: rgb(colour(rng, 1.0)),
        shininess: exponent(rng),
    }
}

fn random_light(rng: &mut Rng) -> Light {
    let kind = rng.below(8);
    let pos = [
        rng.range(-8.0, 8.0),
        rng.range(-8.0, 8.0),
        rng.range(-12.0, 4.0),
    ];
    let mut l = if kind < 3 {
        Light::directional(v3(rng.unit()))
    } else {
        Light::point(v3(pos))
    };
    // Dim lights keep sums below saturation; bright ones saturate.
    let s = if rng.chance(0.5) {
        rng.range(0.0, 0.4)
    } else {
        rng.f()
    };
    l.ambient = rgb(if rng.chance(0.3) {
        colour(rng, 0.3)
    } else {
        [0.0; 3]
    });
    l.diffuse = rgb(colour(rng, s));
    let ss = s.max(rng.f());
    l.specular = rgb(colour(rng, ss));
    if !rng.chance(0.4) {
        let k = |rng: &mut Rng, hi: f64| {
            if rng.chance(0.2) {
                0.0
            } else {
                rng.range(0.0, hi)
            }
        };
        let kc = k(rng, 2.0);
        let kl = k(rng, 1.0);
        let kq = if rng.chance(0.05) {
            rng.range(100.0, 60000.0)
        } else {
            k(rng, 0.5)
        };
        l.attenuation = Attenuation::from_f32(kc as f32, kl as f32, kq as f32).unwrap();
    }
    // Spots: mostly on positional lights, some on directional ones (OpenGL applies those).
    if kind >= 5 || kind == 2 {
        let cos_cutoff = match rng.below(10) {
            0 => 0.0,
            1 => 1.0,
            // Narrow cones (0.3°–5°), where one Q15 step of the cosine is a wide angle.
            2 | 3 => rng.range(0.3f64, 5.0).to_radians().cos(),
            _ => rng.f(),
        };
        l.spot = Some(Spot {
            direction: v3(rng.unit()),
            exponent: exponent(rng),
            cos_cutoff: Unit::from_num(cos_cutoff),
        });
    }
    l
}

/// A point and normal for the scene, sometimes aimed at a highlight or a spot boundary.
fn random_point(
    rng: &mut Rng,
    model: &LightModel,
    lights: &[Light],
) -> ([f64; 3], [f64; 3], Facing) {
    let mut p = [
        rng.range(-4.0, 4.0),
        rng.range(-4.0, 4.0),
        rng.range(-10.0, -0.5),
    ];
    let light = &lights[rng.below(lights.len() as u64) as usize];
    // Aim at the spot's cutoff cone: put the point on a ray at the cutoff angle ± a little.
    if let (LightPosition::Positional(q), Some(spot)) = (light.position, light.spot) {
        if rng.chance(0.3) {
            let q = common::f(q);
            let axis = common::f(spot.direction);
            let al = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            let axis = [axis[0] / al, axis[1] / al, axis[2] / al];
            let cc: f64 = spot.cos_cutoff.to_num::<f64>().min(1.0);
            // Within a tenth of the cutoff angle of a narrow cone, 0.01 rad of a wide one.
            let w = (cc.acos() * 0.1).min(0.01);
            let ang = cc.acos() + rng.range(-w, w);
            // A unit vector perpendicular to the axis.
            let r = rng.unit();
            let d = r[0] * axis[0] + r[1] * axis[1] + r[2] * axis[2];
            let mut perp = [r[0] - d * axis[0], r[1] - d * axis[1], r[2] - d * axis[2]];
            let pl = (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]).sqrt();
            if pl > 1e-3 {
                perp = [perp[0] / pl, perp[1] / pl, perp[2] / pl];
                let dist = rng.range(0.5, 6.0);
                for i in 0..3 {
                    p[i] = q[i] + dist * (ang.cos() * axis[i] + ang.sin() * perp[i]);
                }
            }
        }
    }
    let len = 10f64.powf(rng.range(-2.0, 2.0));
    let mut n = rng.unit();
    // Aim at the highlight: N near the bisector of L and V (R = V for the reflection form).
    if rng.chance(0.35) {
        let l = match light.position {
            LightPosition::Directional(d) => common::f(d),
            LightPosition::Positional(q) => {
                let q = common::f(q);
                [q[0] - p[0], q[1] - p[1], q[2] - p[2]]
            }
        };
        let v = if model.viewer == Viewer::Local {
            [-p[0], -p[1], -p[2]]
        } else {
            [0.0, 0.0, 1.0]
        };
        let nl = |a: [f64; 3]| {
            let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt().max(1e-12);
            [a[0] / l, a[1] / l, a[2] / l]
        };
        let (l, v) = (nl(l), nl(v));
        let h = nl([l[0] + v[0], l[1] + v[1], l[2] + v[2]]);
        let jitter = rng.range(0.0, 0.25);
        let r = rng.unit();
        n = nl([
            h[0] + jitter * r[0],
            h[1] + jitter * r[1],
            h[2] + jitter * r[2],
        ]);
    }
    let facing = if rng.chance(0.5) {
        Facing::Front
    } else {
        Facing::Back
    };
    if rng.chance(0.01) {
        return (p, [0.0; 3], facing);
    }
    (p, [n[0] * len, n[1] * len, n[2] * len], facing)
}

/// The largest attenuation factor among the lights at `p` (1 for directional lights).
fn amplification(model: &LightModel, lights: &[Light], p: microshade::math::Vec3) -> f64 {
    let p = common::f(p);
    lights
        .iter()
        .map(|l| match l.position {
            LightPosition::Directional(_) => 1.0,
            LightPosition::Positional(q) => {
                let q = common::f(q);
                let d =
                    ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
                let a = l.attenuation;
                let den = a.constant.to_num::<f64>()
                    + a.linear.to_num::<f64>() * d
                    + a.quadratic.to_num::<f64>() * d * d;
                let att = 1.0 / den.max(1.0 / 64.0);
                if model.clamp_attenuation {
                    att.min(1.0)
                } else {
                    att
                }
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn within_one_level_of_the_reference_everywhere() {
    // MICROSHADE_SEED and MICROSHADE_SCENES widen the search beyond the fixed CI suite.
    let seed = std::env::var("MICROSHADE_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x6d69_6372_6f73_6861);
    let scenes = std::env::var("MICROSHADE_SCENES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(SCENES);
    let mut rng = Rng(seed);
    let mut hist = [0u64; 4];
    let mut hist_unbiased = [0u64; 4];
    let mut total_err = 0u64;
    let mut channels = 0u64;
    let mut exact_channels = 0u64;
    let mut worst: Option<String> = None;
    let mut worst_err = 0;
    // Points lit by an attenuation factor above 1 (unclamped): fixed-point errors are
    // amplified there, so they are counted apart as well.
    let mut amplified = [0u64; 4];
    for _ in 0..scenes {
        let model = random_model(&mut rng);
        let material = random_material(&mut rng);
        let count = 1 + rng.below(8) as usize;
        let lights: Vec<Light> = (0..count).map(|_| random_light(&mut rng)).collect();
        for _ in 0..POINTS_PER_SCENE {
            let (p, n, facing) = random_point(&mut rng, &model, &lights);
            let c = compare(&model, &lights, &material, v3(p), v3(n), facing);
            let amp = amplification(&model, &lights, v3(p));
            if amp > 1.0 {
                amplified[(c.err as usize).min(3)] += 1;
            }
            hist[(c.err as usize).min(3)] += 1;
            hist_unbiased[(c.err_unbiased as usize).min(3)] += 1;
            for i in 0..3 {
                let e = c.fixed[i].abs_diff(c.matched[i]);
                total_err += u64::from(e);
                exact_channels += u64::from(e == 0);
                channels += 1;
            }
            if c.err > worst_err {
                worst_err = c.err;
                worst = Some(format!(
                    "err {} fixed {:?} ref {:?}\n model {model:?}\n material {material:?}\n lights {lights:?}\n p {p:?} n {n:?} {facing:?}",
                    c.err, c.fixed, c.exact
                ));
            }
        }
    }
    let cases = (scenes * POINTS_PER_SCENE) as f64;
    println!(
        "lighting accuracy: {} points ({} channels): max error {} level(s); \
         points exact {:.2}%, within 1 {:.2}%; channels exact {:.2}%, mean error {:.4} level; \
         {} points needed a boundary margin ({} of those off by more than 1 unbiased)",
        cases,
        channels,
        worst_err,
        100.0 * hist[0] as f64 / cases,
        100.0 * (hist[0] + hist[1]) as f64 / cases,
        100.0 * exact_channels as f64 / channels as f64,
        total_err as f64 / channels as f64,
        hist_unbiased[2] + hist_unbiased[3] - hist[2] - hist[3],
        hist_unbiased[2] + hist_unbiased[3],
    );
    println!(
        "  of which {} lit with attenuation factors in (1, 64]: errors 0/1/2/3+ levels: {:?}",
        amplified.iter().sum::<u64>(),
        amplified
    );
    assert!(worst_err <= 1, "worst case:\n{}", worst.unwrap_or_default());
    // The README's figures with their margins: a conversion that truncates instead of
    // rounding keeps the max at 1 but halves the exact share and takes the mean to ½ level.
    let exact_share = exact_channels as f64 / channels as f64;
    let mean = total_err as f64 / channels as f64;
    let points_exact = hist[0] as f64 / cases;
    assert!(
        exact_share >= 0.99,
        "channels exact {exact_share:.4} (README: 99.5 %, margin 0.5 %)"
    );
    assert!(
        points_exact >= 0.975,
        "points exact {points_exact:.4} (README: 98.6 %, margin 1 %)"
    );
    assert!(
        mean <= 0.01,
        "mean error {mean:.4} (README: 0.005, margin 0.005)"
    );
    // The suite must actually reach saturation, highlights and spots: guard the generator.
    assert!(hist[0] > 0 && hist[1] > 0);
}
