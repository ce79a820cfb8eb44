//! Named edge cases of the lighting model, each checked against a value derived by hand in
//! the comment and against the f64 reference.

mod common;

use common::{compare, rgb, v3};
use microshade::light::{
    Attenuation, Facing, Light, LightError, LightModel, Lighting, Material, Spot, Viewer,
};
use microshade::math::{NumError, Rgb, Unit, Vec3};

/// A material with only the given diffuse and specular reflectances (ambient 0.2 grey).
fn material(kd: f64, ks: f64, shininess: u8) -> Material {
    Material {
        diffuse: rgb([kd; 3]),
        specular: rgb([ks; 3]),
        shininess,
        ..Material::DEFAULT
    }
}

/// Shades one point and checks it against the reference; returns the 8-bit result.
fn shade(model: &LightModel, lights: &[Light], m: &Material, p: [f64; 3], n: [f64; 3]) -> [u8; 3] {
    let c = compare(model, lights, m, v3(p), v3(n), Facing::Front);
    assert!(c.err <= 1, "fixed {:?} vs reference {:?}", c.fixed, c.exact);
    c.fixed
}

const EYE_P: [f64; 3] = [0.0, 0.0, -5.0];
/// ga·ka = 0.2 · 0.2 = 0.04 → 0.04·255 = 10.2 → 10.
const BASE: u8 = 10;

#[test]
fn n_dot_l_exactly_zero_gives_no_diffuse_and_no_highlight() {
    // L ⟂ N: dif = 0, and the gate N·L > 0 fails, so even shininess 0 adds nothing.
    let l = [Light::directional(v3([1.0, 0.0, 0.0]))];
    for model in [LightModel::classical(), LightModel::opengl()] {
        let got = shade(&model, &l, &material(1.0, 1.0, 0), EYE_P, [0.0, 0.0, 1.0]);
        assert_eq!(got, [BASE; 3]);
    }
}

#[test]
fn light_parallel_to_normal_gives_full_diffuse() {
    // dif = 1: 0.04 + 0.5 = 0.54 → 137.7 → 138.
    let l = [Light::directional(v3([0.0, 0.0, 3.0]))];
    let got = shade(
        &LightModel::classical(),
        &l,
        &material(0.5, 0.0, 1),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [138; 3]);
    // Antiparallel: nothing but the base.
    let got = shade(
        &LightModel::classical(),
        &l,
        &material(0.5, 0.0, 1),
        EYE_P,
        [0.0, 0.0, -1.0],
    );
    assert_eq!(got, [BASE; 3]);
}

#[test]
fn viewer_on_the_mirror_direction_gets_the_full_highlight() {
    // N bisects L and V = (0,0,1): R = V and H = N, so c = 1 and spec = 1 for any shininess:
    // 0.04 + ks = 0.04 + 0.5 = 0.54 → 138.
    let lz = [1.0, 0.0, 1.0];
    let n = [1.0, 0.0, 1.0 + 2f64.sqrt()]; // bisector of normalize(lz) and (0, 0, 1)
    let l = [Light::directional(v3(lz))];
    for model in [LightModel::classical(), LightModel::opengl()] {
        for shininess in [1, 16, 17, 64, 128] {
            let got = shade(&model, &l, &material(0.0, 0.5, shininess), EYE_P, n);
            assert!(
                got.iter().all(|&c| c.abs_diff(138) <= 1),
                "{got:?} at n = {shininess}"
            );
        }
    }
    // Axis-aligned, the fixed point hits the peak exactly.
    let l = [Light::directional(v3([0.0, 0.0, 1.0]))];
    let got = shade(
        &LightModel::classical(),
        &l,
        &material(0.0, 0.5, 128),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [138; 3]);
}

#[test]
fn normal_length_does_not_matter_and_zero_normal_gives_only_ambient() {
    let l = [Light::directional(v3([0.3, 0.4, 1.0]))];
    let m = material(0.7, 0.4, 20);
    let model = LightModel::opengl();
    let unit = shade(&model, &l, &m, EYE_P, [0.2, 0.1, 0.9]);
    for s in [0.001, 0.05, 7.0, 3000.0] {
        assert_eq!(
            shade(&model, &l, &m, EYE_P, [0.2 * s, 0.1 * s, 0.9 * s]),
            unit,
            "scale {s}"
        );
    }
    // The smallest representable normal still has a direction.
    let tiny = Vec3::from_bits(0, 0, 1);
    let lighting: Lighting = Lighting::new(&model, &l, &m).unwrap();
    let t = lighting.shade(v3(EYE_P), tiny, Facing::Front).to_rgb888();
    assert_eq!(t, shade(&model, &l, &m, EYE_P, [0.0, 0.0, 1.0]));
    // Zero normal: ke + ga·ka only.
    assert_eq!(shade(&model, &l, &m, EYE_P, [0.0; 3]), [BASE; 3]);
}

#[test]
fn point_exactly_at_a_point_light() {
    // d = 0 and L = 0: no diffuse, no highlight; the light's ambient remains, unattenuated
    // with kc = 1: 0.04 + la·ka = 0.04 + 0.5·0.2 = 0.14 → 35.7 → 36.
    let q = [1.0, -2.0, -4.0];
    let mut light = Light::point(v3(q));
    light.ambient = rgb([0.5; 3]);
    let got = shade(
        &LightModel::classical(),
        &[light],
        &material(1.0, 1.0, 0),
        q,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [36; 3]);
    // kc = 0 unclamped: the denominator floor 1/64 gives att 64, so 0.04 + 64·0.1 saturates.
    light.attenuation = Attenuation::from_f32(0.0, 1.0, 0.0).unwrap();
    let got = shade(
        &LightModel::opengl(),
        &[light],
        &material(1.0, 1.0, 0),
        q,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [255; 3]);
}

#[test]
fn huge_quadratic_attenuation_darkens_to_the_base() {
    // kq = 65535 at d = 2: att = 1/(1 + 262140) ≈ 4·10⁻⁶, far below one level.
    let mut light = Light::point(v3([0.0, 0.0, -3.0]));
    light.attenuation = Attenuation::from_f32(1.0, 0.0, 65535.0).unwrap();
    let got = shade(
        &LightModel::opengl(),
        &[light],
        &material(1.0, 1.0, 5),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [BASE; 3]);
}

#[test]
fn linear_attenuation_at_known_distance() {
    // kl = 1 at d = 3 with kc = 1: att = 1/4; dif = 1, kd = 1: 0.04 + 0.25 = 0.29 → 74.
    let mut light = Light::point(v3([0.0, 0.0, -2.0]));
    light.attenuation = Attenuation::from_f32(1.0, 1.0, 0.0).unwrap();
    let got = shade(
        &LightModel::classical(),
        &[light],
        &material(1.0, 0.0, 1),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [74; 3]);
}

fn spot_light(cos_cutoff: f64) -> Light {
    // At the origin, pointing down −z.
    Light::spot(
        Vec3::ZERO,
        Spot {
            direction: v3([0.0, 0.0, -1.0]),
            exponent: 0,
            cos_cutoff: Unit::from_num(cos_cutoff),
        },
    )
}

#[test]
fn cutoff_zero_lights_only_the_axis() {
    // cc = 1: only points exactly on the axis are inside. dif = 1 (N towards the light):
    // 0.04 + 0.5 = 0.54 → 138.
    let l = [spot_light(1.0)];
    let m = material(0.5, 0.0, 1);
    let model = LightModel::classical();
    assert_eq!(
        shade(&model, &l, &m, [0.0, 0.0, -5.0], [0.0, 0.0, 1.0]),
        [138; 3]
    );
    // 0.2° off the axis: outside.
    let off = 5.0 * 0.2f64.to_radians().tan();
    assert_eq!(
        shade(&model, &l, &m, [off, 0.0, -5.0], [0.0, 0.0, 1.0]),
        [BASE; 3]
    );
}

#[test]
fn cutoff_ninety_lights_the_front_half_space() {
    // cc = 0: a point at 89° from the axis is lit, one at 91° is not. N = L there.
    let l = [spot_light(0.0)];
    let m = material(0.5, 0.0, 1);
    let model = LightModel::classical();
    for (deg, lit) in [(89.0f64, true), (91.0, false)] {
        let a = deg.to_radians();
        let p = [3.0 * a.sin(), 0.0, -3.0 * a.cos()];
        let got = shade(&model, &l, &m, p, [-p[0], -p[1], -p[2]]);
        assert_eq!(got, if lit { [138; 3] } else { [BASE; 3] }, "{deg}°");
    }
}

#[test]
fn spot_exponent_falloff() {
    // Exponent 2 at 60° from the axis: sp = cos²60° = 1/4; N = L, kd = 1:
    // 0.04 + 0.25 = 0.29 → 74.
    let mut l = spot_light(0.0);
    if let Some(s) = l.spot.as_mut() {
        s.exponent = 2;
    }
    let a = 60f64.to_radians();
    let p = [2.0 * a.sin(), 0.0, -2.0 * a.cos()];
    let got = shade(
        &LightModel::classical(),
        &[l],
        &material(1.0, 0.0, 1),
        p,
        [-p[0], 0.0, -p[2]],
    );
    assert_eq!(got, [74; 3]);
}

#[test]
fn eight_saturating_lights_clamp_at_white() {
    let l = [Light::directional(v3([0.1, 0.2, 1.0])); 8];
    let got = shade(
        &LightModel::opengl(),
        &l,
        &material(1.0, 1.0, 10),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [255; 3]);
    // Eight dim lights along N summing below one: 0.04 + 8 · 0.1 · 1 = 0.84 → 214.2 → 214.
    let mut dim = Light::directional(v3([0.0, 0.0, 1.0]));
    dim.diffuse = rgb([0.1; 3]);
    dim.specular = Rgb::BLACK;
    let got = shade(
        &LightModel::classical(),
        &[dim; 8],
        &material(1.0, 0.0, 1),
        EYE_P,
        [0.0, 0.0, 1.0],
    );
    assert_eq!(got, [214; 3]);
}

#[test]
fn two_sided_lighting_flips_back_faces_only() {
    let l = [Light::directional(v3([0.0, 0.0, 1.0]))];
    let m = material(0.5, 0.0, 1);
    let mut model = LightModel::classical();
    let n = v3([0.0, 0.0, -1.0]); // facing away from the light
    let back: Lighting = Lighting::new(&model, &l, &m).unwrap();
    assert_eq!(
        back.shade(v3(EYE_P), n, Facing::Back).to_rgb888(),
        [BASE; 3]
    );
    model.two_sided = true;
    let two: Lighting = Lighting::new(&model, &l, &m).unwrap();
    assert_eq!(two.shade(v3(EYE_P), n, Facing::Back).to_rgb888(), [138; 3]);
    assert_eq!(
        two.shade(v3(EYE_P), n, Facing::Front).to_rgb888(),
        [BASE; 3]
    );
}

#[test]
fn local_viewer_at_the_eye_point() {
    // P = 0 with a local viewer: V = 0, so c = 0 in both forms; shininess 1 → no highlight.
    let mut model = LightModel::opengl();
    model.viewer = Viewer::Local;
    let l = [Light::directional(v3([0.0, 0.0, 1.0]))];
    let got = shade(
        &model,
        &l,
        &material(0.5, 0.5, 1),
        [0.0; 3],
        [0.0, 0.0, 1.0],
    );
    // H = normalize(L + 0) = L = N gives c = 1 for the half vector: 0.04 + 0.5 + 0.5 → 255.
    assert_eq!(got, [255; 3]);
    model.specular = microshade::light::Specular::Reflection;
    let got = shade(
        &model,
        &l,
        &material(0.5, 0.5, 1),
        [0.0; 3],
        [0.0, 0.0, 1.0],
    );
    // R·V = R·0 = 0: 0.04 + 0.5 = 0.54 → 138.
    assert_eq!(got, [138; 3]);
}

#[test]
fn exponents_above_128_act_as_128() {
    let l = [Light::directional(v3([0.2, 0.1, 1.0]))];
    let n = [0.15, 0.05, 1.0];
    let a = shade(
        &LightModel::opengl(),
        &l,
        &material(0.3, 0.9, 128),
        EYE_P,
        n,
    );
    let lighting: Lighting =
        Lighting::new(&LightModel::opengl(), &l, &material(0.3, 0.9, 255)).unwrap();
    assert_eq!(
        lighting.shade(v3(EYE_P), v3(n), Facing::Front).to_rgb888(),
        a
    );
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let l = [Light::directional(v3([0.0, 0.0, 1.0])); 9];
    let r: Result<Lighting, _> = Lighting::new(&LightModel::opengl(), &l, &Material::DEFAULT);
    assert_eq!(
        r.err(),
        Some(LightError::TooManyLights { given: 9, max: 8 })
    );
    let r = Lighting::<2, 1>::prepare(&LightModel::opengl(), &l[..1], &Material::DEFAULT);
    assert_eq!(r.err(), Some(LightError::TableTooSmall));
    assert_eq!(Vec3::from_f32(f32::NAN, 0.0, 0.0), Err(NumError::NotFinite));
    assert_eq!(Vec3::from_f32(1e6, 0.0, 0.0), Err(NumError::OutOfRange));
    assert_eq!(Rgb::from_f32(0.0, f32::NAN, 0.0), Err(NumError::NotFinite));
    assert_eq!(
        Rgb::from_f32(2.0, -1.0, 0.5).unwrap().to_rgb888(),
        [255, 0, 128]
    );
    assert_eq!(
        Attenuation::from_f32(-1.0, 0.0, 0.0),
        Err(NumError::OutOfRange)
    );
    assert!(Spot::from_degrees(Vec3::ZERO, 1, f32::NAN).is_err());
}

#[test]
fn extreme_coordinates_are_clamped_without_panic() {
    let big = Vec3::from_bits(i32::MAX, i32::MIN, i32::MAX);
    let mut light = Light::point(Vec3::from_bits(i32::MIN, i32::MAX, i32::MIN));
    light.attenuation = Attenuation::from_f32(0.0, 0.0, 65535.0).unwrap();
    let mut model = LightModel::opengl();
    model.viewer = Viewer::Local;
    let lighting: Lighting = Lighting::new(&model, &[light], &material(1.0, 1.0, 128)).unwrap();
    // Far apart: attenuation makes the light negligible.
    assert_eq!(
        lighting.shade(big, big, Facing::Back).to_rgb888(),
        [BASE; 3]
    );
}
