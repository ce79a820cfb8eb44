//! `microshade-ref`: the independent f64 reference implementation of the microshade lighting
//! model defined in `docs/lighting-model.md`.
//!
//! This crate is the *yardstick* for the accuracy tests of the fixed-point `microshade`
//! library. It is written independently of that library, directly from the normative document,
//! in plain `f64` arithmetic, favouring obvious correctness over speed. Every step of
//! [`shade`] corresponds one-to-one to a step of the document.
//!
//! All vectors are in eye space (eye at the origin, looking down −z).
//!
//! The model has exactly two discontinuous tests (the spot cutoff `cs ≥ cc` and the specular
//! gate `N·L > 0`). [`shade`] takes a `bias` that shifts both tests, so that a caller can
//! evaluate the reference with a small positive and a small negative bias and accept a result
//! from a finite-precision implementation that matches either side of a boundary.

//!
//! Besides the lighting model, the crate holds the reference for the rest of the pipeline:
//! [`pipeline`] (transform, near/far clipping, projection, snapping and culling from a scene's
//! inputs), [`raster`] (the renderer of `docs/raster-model.md`), [`transform`] (OpenGL-style f64
//! matrices and the window transform) and [`mesh`] (test-scene meshes and an OBJ reader).

#![deny(missing_docs)]

pub mod mesh;
pub mod pipeline;
pub mod raster;
pub mod transform;

/// A 3-component vector (eye space).
pub type Vec3 = [f64; 3];

/// An RGB colour, nominally each channel in [0, 1].
pub type Rgb = [f64; 3];

/// Surface material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Emission `ke`.
    pub emission: Rgb,
    /// Ambient reflectance `ka`.
    pub ambient: Rgb,
    /// Diffuse reflectance `kd`.
    pub diffuse: Rgb,
    /// Specular reflectance `ks`.
    pub specular: Rgb,
    /// Shininess (specular exponent) `n`; the model uses integers 0..=128.
    pub shininess: f64,
}

impl Default for Material {
    /// OpenGL defaults: emission 0, ambient 0.2, diffuse 0.8, specular 0, shininess 0.
    fn default() -> Self {
        Material {
            emission: [0.0; 3],
            ambient: [0.2; 3],
            diffuse: [0.8; 3],
            specular: [0.0; 3],
            shininess: 0.0,
        }
    }
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightPosition {
    /// A directional light: the vector `D` points **towards** the light (any length).
    Directional(Vec3),
    /// A positional (point) light at eye-space point `Q`.
    Positional(Vec3),
}

/// Spot parameters of a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Spot direction `S` (any length), pointing from the light into the scene.
    pub direction: Vec3,
    /// Spot exponent `e`; the model uses integers 0..=128.
    pub exponent: f64,
    /// Cosine of the cutoff angle `cc`, in [0, 1] (cutoff 90° is 0, cutoff 0° is 1).
    pub cos_cutoff: f64,
}

/// One light source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Directional or positional.
    pub position: LightPosition,
    /// Ambient colour `la`.
    pub ambient: Rgb,
    /// Diffuse colour `ld`.
    pub diffuse: Rgb,
    /// Specular colour `ls`.
    pub specular: Rgb,
    /// Constant attenuation coefficient `kc`.
    pub constant: f64,
    /// Linear attenuation coefficient `kl`.
    pub linear: f64,
    /// Quadratic attenuation coefficient `kq`.
    pub quadratic: f64,
    /// Optional spot.
    pub spot: Option<Spot>,
}

impl Default for Light {
    /// OpenGL light 0 defaults: directional towards +z, ambient 0, diffuse 1, specular 1,
    /// `kc = 1`, `kl = 0`, `kq = 0`, no spot.
    fn default() -> Self {
        Light {
            position: LightPosition::Directional([0.0, 0.0, 1.0]),
            ambient: [0.0; 3],
            diffuse: [1.0; 3],
            specular: [1.0; 3],
            constant: 1.0,
            linear: 0.0,
            quadratic: 0.0,
            spot: None,
        }
    }
}

/// Form of the specular cosine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Specular {
    /// Classical Phong: `R = 2N(N·L) − L`, `c = R·V`.
    Reflection,
    /// Blinn: `H = normalize(L + V)`, `c = N·H`.
    HalfVector,
}

/// Light-model settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    /// Global ambient colour `ga`.
    pub global_ambient: Rgb,
    /// Local viewer (`V = normalize(−P)`) instead of infinite viewer (`V = (0, 0, 1)`).
    pub local_viewer: bool,
    /// Two-sided lighting: back-facing points use `−N`.
    pub two_sided: bool,
    /// Specular form.
    pub specular: Specular,
    /// Clamp the attenuation factor to at most 1 (classical) or not (OpenGL).
    pub clamp_attenuation: bool,
    /// Apply spots to directional lights too (OpenGL) or only to positional ones (classical).
    pub spot_on_directional: bool,
}

impl Model {
    /// The classical preset: reflection form, clamped attenuation, spots only on positional
    /// lights; global ambient 0.2, infinite viewer, one-sided.
    pub fn classical() -> Self {
        Model {
            global_ambient: [0.2; 3],
            local_viewer: false,
            two_sided: false,
            specular: Specular::Reflection,
            clamp_attenuation: true,
            spot_on_directional: false,
        }
    }

    /// The OpenGL 1.x (Mesa) preset: half-vector form, unclamped attenuation, spots also on
    /// directional lights; global ambient 0.2, infinite viewer, one-sided.
    pub fn opengl() -> Self {
        Model {
            global_ambient: [0.2; 3],
            local_viewer: false,
            two_sided: false,
            specular: Specular::HalfVector,
            clamp_attenuation: false,
            spot_on_directional: true,
        }
    }
}

/// `a + b`.
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a − b`.
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `s · a`.
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `−a`.
pub fn neg(a: Vec3) -> Vec3 {
    [-a[0], -a[1], -a[2]]
}

/// Dot product.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean length.
pub fn length(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `v / |v|`, with `normalize(0) = 0`.
pub fn normalize(v: Vec3) -> Vec3 {
    let len = length(v);
    if len == 0.0 {
        [0.0; 3]
    } else {
        scale(v, 1.0 / len)
    }
}

/// `base^exp` with `pow(0, 0) = 1` made explicit (any base with exponent 0 gives 1).
fn pow(base: f64, exp: f64) -> f64 {
    if exp == 0.0 {
        1.0
    } else {
        base.powf(exp)
    }
}

/// The lit colour at one point, each channel clamped to \[0, 1\].
///
/// `p` is the eye-space point, `n` the normal (any length, zero allowed), `back_facing` the
/// facing flag used by two-sided lighting.
///
/// `bias` (radians) shifts the model's only two discontinuous tests by an angle: the spot test
/// becomes `angle(−L, axis) ≤ cutoff − bias` and the specular gate `angle(N, L) < 90° − bias`
/// (`N·L > sin(bias)`). bias = 0.0 is the exact model; callers evaluate with ±small bias to
/// accept either side of a boundary within precision. An angle, not a cosine: near a narrow
/// cutoff one cosine step is a wide angle, and a cosine margin would hide a cone that wide.
pub fn shade(
    model: &Model,
    lights: &[Light],
    material: &Material,
    p: Vec3,
    n: Vec3,
    back_facing: bool,
    bias: f64,
) -> Rgb {
    // 1. Normal.
    let mut n = normalize(n);
    if model.two_sided && back_facing {
        n = neg(n);
    }

    // 2. Viewer.
    let v = if model.local_viewer {
        normalize(neg(p))
    } else {
        [0.0, 0.0, 1.0]
    };

    // 4 (first part). Emission and global ambient.
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        *o = material.emission[c] + model.global_ambient[c] * material.ambient[c];
    }

    // 3. Each light.
    for light in lights {
        let (l, att, is_directional) = match light.position {
            LightPosition::Directional(d) => (normalize(d), 1.0, true),
            LightPosition::Positional(q) => {
                let to_light = sub(q, p);
                let d = length(to_light);
                let den =
                    (light.constant + light.linear * d + light.quadratic * d * d).max(1.0 / 64.0);
                let mut att = 1.0 / den;
                if model.clamp_attenuation {
                    att = att.min(1.0);
                }
                (normalize(to_light), att, false)
            }
        };

        let sp = match light.spot {
            Some(spot) if !is_directional || model.spot_on_directional => {
                let cs = dot(neg(l), normalize(spot.direction));
                let inside = if bias == 0.0 {
                    cs >= spot.cos_cutoff
                } else {
                    cs.clamp(-1.0, 1.0).acos() <= spot.cos_cutoff.clamp(-1.0, 1.0).acos() - bias
                };
                if inside {
                    pow(cs.max(0.0), spot.exponent)
                } else {
                    0.0
                }
            }
            _ => 1.0,
        };

        let n_dot_l = dot(n, l);
        let dif = n_dot_l.max(0.0);

        let c = match model.specular {
            Specular::Reflection => {
                let r = sub(scale(n, 2.0 * n_dot_l), l);
                dot(r, v)
            }
            Specular::HalfVector => {
                let h = normalize(add(l, v));
                dot(n, h)
            }
        };

        let spec = if n_dot_l > bias.sin() {
            pow(c.max(0.0), material.shininess)
        } else {
            0.0
        };

        for (ch, o) in out.iter_mut().enumerate() {
            *o += att
                * sp
                * (light.ambient[ch] * material.ambient[ch]
                    + light.diffuse[ch] * material.diffuse[ch] * dif
                    + light.specular[ch] * material.specular[ch] * spec);
        }
    }

    // 4 (second part). Clamp each channel.
    for o in out.iter_mut() {
        *o = o.clamp(0.0, 1.0);
    }
    out
}

/// `floor(c*255 + 0.5)` per channel, after clamping to \[0, 1\].
pub fn to_u8(c: Rgb) -> [u8; 3] {
    let mut out = [0u8; 3];
    for (o, &x) in out.iter_mut().zip(c.iter()) {
        // A NaN channel stays NaN through `clamp`; the saturating `as u8` cast maps it to 0.
        let x = x.clamp(0.0, 1.0);
        *o = (x * 255.0 + 0.5).floor() as u8;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-12;
    const SQRT2: f64 = std::f64::consts::SQRT_2;

    fn assert_rgb(got: Rgb, want: Rgb) {
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() < EPS,
                "channel {c}: got {got:?}, want {want:?}"
            );
        }
    }

    /// A model preset with zero global ambient, so the lights alone are visible.
    fn dark(mut m: Model) -> Model {
        m.global_ambient = [0.0; 3];
        m
    }

    fn mat(ka: f64, kd: f64, ks: f64, n: f64) -> Material {
        Material {
            emission: [0.0; 3],
            ambient: [ka; 3],
            diffuse: [kd; 3],
            specular: [ks; 3],
            shininess: n,
        }
    }

    fn light(position: LightPosition, la: f64, ld: f64, ls: f64) -> Light {
        Light {
            position,
            ambient: [la; 3],
            diffuse: [ld; 3],
            specular: [ls; 3],
            ..Light::default()
        }
    }

    fn dir(d: Vec3) -> LightPosition {
        LightPosition::Directional(d)
    }

    fn pos(q: Vec3) -> LightPosition {
        LightPosition::Positional(q)
    }

    const O: Vec3 = [0.0, 0.0, 0.0];
    const Z: Vec3 = [0.0, 0.0, 1.0];

    #[test]
    fn normalize_zero_is_zero() {
        assert_eq!(normalize([0.0; 3]), [0.0; 3]);
        // (3,0,4) has length 5.
        assert_rgb(normalize([3.0, 0.0, 4.0]), [0.6, 0.0, 0.8]);
    }

    #[test]
    fn defaults_and_presets() {
        let l = Light::default();
        assert_eq!(l.position, LightPosition::Directional([0.0, 0.0, 1.0]));
        assert_eq!(
            (l.ambient, l.diffuse, l.specular),
            ([0.0; 3], [1.0; 3], [1.0; 3])
        );
        assert_eq!(
            (l.constant, l.linear, l.quadratic, l.spot),
            (1.0, 0.0, 0.0, None)
        );
        let m = Material::default();
        assert_eq!(
            (m.emission, m.ambient, m.diffuse, m.specular, m.shininess),
            ([0.0; 3], [0.2; 3], [0.8; 3], [0.0; 3], 0.0)
        );
        let c = Model::classical();
        assert_eq!(c.specular, Specular::Reflection);
        assert!(c.clamp_attenuation && !c.spot_on_directional);
        let g = Model::opengl();
        assert_eq!(g.specular, Specular::HalfVector);
        assert!(!g.clamp_attenuation && g.spot_on_directional);
        for m in [c, g] {
            assert_eq!(m.global_ambient, [0.2; 3]);
            assert!(!m.local_viewer && !m.two_sided);
        }
    }

    #[test]
    fn default_scene() {
        // Default light along +z, default material, N = +z:
        // I = ke + ga·ka + (la·ka + ld·kd·1 + ls·ks·spec) = 0 + 0.2·0.2 + (0 + 0.8 + 0) = 0.84.
        // 0.84·255 = 214.2, +0.5 → floor 214.
        for m in [Model::classical(), Model::opengl()] {
            let i = shade(
                &m,
                &[Light::default()],
                &Material::default(),
                [0.0, 0.0, -5.0],
                Z,
                false,
                0.0,
            );
            assert_rgb(i, [0.84; 3]);
            assert_eq!(to_u8(i), [214; 3]);
        }
    }

    #[test]
    fn diffuse_light_along_normal_is_full() {
        // L = N ⇒ dif = 1, kd = ld = 1 ⇒ 1. Unnormalized N and D must not matter.
        let i = shade(
            &dark(Model::classical()),
            &[light(dir([0.0, 0.0, 7.0]), 0.0, 1.0, 0.0)],
            &mat(0.0, 1.0, 0.0, 0.0),
            O,
            [0.0, 0.0, 3.0],
            false,
            0.0,
        );
        assert_rgb(i, [1.0; 3]);
    }

    #[test]
    fn diffuse_at_60_degrees_is_half() {
        // D = (√3, 0, 1) normalizes to (√3/2, 0, 1/2): cos 60° = 1/2 with N = +z.
        let i = shade(
            &dark(Model::opengl()),
            &[light(dir([3f64.sqrt(), 0.0, 1.0]), 0.0, 1.0, 0.0)],
            &mat(0.0, 1.0, 0.0, 0.0),
            O,
            Z,
            false,
            0.0,
        );
        assert_rgb(i, [0.5; 3]);
    }

    #[test]
    fn light_behind_surface_gives_no_diffuse_and_no_highlight() {
        // L = −z, N = +z: N·L = −1 ⇒ dif = 0 and the gate N·L > 0 fails, so even with
        // shininess 0 (which would otherwise give spec = 1) nothing is added.
        for m in [Model::classical(), Model::opengl()] {
            let i = shade(
                &dark(m),
                &[light(dir([0.0, 0.0, -1.0]), 0.0, 1.0, 1.0)],
                &mat(0.0, 1.0, 1.0, 0.0),
                O,
                Z,
                false,
                0.0,
            );
            assert_rgb(i, [0.0; 3]);
        }
    }

    #[test]
    fn multiple_lights_sum() {
        // Two lights along N, each ld = 0.25, kd = 1 ⇒ 0.25 + 0.25 = 0.5.
        let l = light(dir(Z), 0.0, 0.25, 0.0);
        let i = shade(
            &dark(Model::classical()),
            &[l, l],
            &mat(0.0, 1.0, 0.0, 0.0),
            O,
            Z,
            false,
            0.0,
        );
        assert_rgb(i, [0.5; 3]);
    }

    #[test]
    fn specular_l_n_v_aligned_is_full_in_both_forms() {
        // L = N = V = +z. Phong: R = 2N·1 − L = +z, c = 1. Blinn: H = normalize(2z) = z, c = 1.
        // spec = 1^10 = 1, ks = ls = 1, kd = 0 ⇒ 1.
        for m in [Model::classical(), Model::opengl()] {
            let i = shade(
                &dark(m),
                &[light(dir(Z), 0.0, 0.0, 1.0)],
                &mat(0.0, 0.0, 1.0, 10.0),
                O,
                Z,
                false,
                0.0,
            );
            assert_rgb(i, [1.0; 3]);
        }
    }

    #[test]
    fn specular_l_perpendicular_to_v_with_n_halfway() {
        // V = +z, L = +x, N = (1,0,1)/√2, N·L = 1/√2.
        // Phong: R = 2N/√2 − L = (1,0,1) − (1,0,0) = (0,0,1), c = R·V = 1.
        // Blinn: H = normalize((1,0,1)) = N, c = N·N = 1.
        // spec = 1^20 = 1 ⇒ 1 (kd = 0).
        for m in [Model::classical(), Model::opengl()] {
            let i = shade(
                &dark(m),
                &[light(dir([1.0, 0.0, 0.0]), 0.0, 0.0, 1.0)],
                &mat(0.0, 0.0, 1.0, 20.0),
                O,
                [1.0, 0.0, 1.0],
                false,
                0.0,
            );
            assert_rgb(i, [1.0; 3]);
        }
    }

    #[test]
    fn phong_and_blinn_differ_at_60_degrees() {
        // N = V = +z, L = (√3/2, 0, 1/2) (60° from N).
        // Phong: R = 2N(1/2) − L = (−√3/2, 0, 1/2), c = 1/2, spec = (1/2)^2 = 1/4.
        // Blinn: L + V = (√3/2, 0, 3/2), |·| = √(3/4 + 9/4) = √3, H = (1/2, 0, √3/2),
        //        c = √3/2 (cos 30°), spec = 3/4.
        let lights = [light(dir([3f64.sqrt(), 0.0, 1.0]), 0.0, 0.0, 1.0)];
        let m = mat(0.0, 0.0, 1.0, 2.0);
        let phong = shade(&dark(Model::classical()), &lights, &m, O, Z, false, 0.0);
        let blinn = shade(&dark(Model::opengl()), &lights, &m, O, Z, false, 0.0);
        assert_rgb(phong, [0.25; 3]);
        assert_rgb(blinn, [0.75; 3]);
    }

    #[test]
    fn shininess_zero_gives_full_specular_where_light_reaches_front() {
        // N = +x, V = +z, L = (1,0,1)/√2: N·L = 1/√2 > 0.
        // Phong: R = 2N/√2 − L = (√2,0,0) − (1/√2,0,1/√2) = (1/√2, 0, −1/√2), c = −1/√2 < 0.
        // shininess 0: spec = pow(max(c,0), 0) = pow(0, 0) = 1 ⇒ 1.
        // shininess 1: spec = max(c,0) = 0 ⇒ 0.
        let lights = [light(dir([1.0, 0.0, 1.0]), 0.0, 0.0, 1.0)];
        let n = [1.0, 0.0, 0.0];
        let m = dark(Model::classical());
        assert_rgb(
            shade(&m, &lights, &mat(0.0, 0.0, 1.0, 0.0), O, n, false, 0.0),
            [1.0; 3],
        );
        assert_rgb(
            shade(&m, &lights, &mat(0.0, 0.0, 1.0, 1.0), O, n, false, 0.0),
            [0.0; 3],
        );
        // Blinn with L 60° from N = V: c = √3/2 < 1 but spec = (√3/2)^0 = 1.
        let lights = [light(dir([3f64.sqrt(), 0.0, 1.0]), 0.0, 0.0, 1.0)];
        let i = shade(
            &dark(Model::opengl()),
            &lights,
            &mat(0.0, 0.0, 1.0, 0.0),
            O,
            Z,
            false,
            0.0,
        );
        assert_rgb(i, [1.0; 3]);
    }

    #[test]
    fn attenuation_linear_at_distance_3_is_quarter() {
        // Q = (0,0,3), P = 0 ⇒ d = 3, L = +z. kc = 1, kl = 1 ⇒ den = 4, att = 1/4 (≤ 1, so
        // clamping is irrelevant). dif = 1, ld = kd = 1 ⇒ 1/4.
        let l = Light {
            linear: 1.0,
            ..light(pos([0.0, 0.0, 3.0]), 0.0, 1.0, 0.0)
        };
        for m in [Model::classical(), Model::opengl()] {
            let i = shade(&dark(m), &[l], &mat(0.0, 1.0, 0.0, 0.0), O, Z, false, 0.0);
            assert_rgb(i, [0.25; 3]);
        }
    }

    #[test]
    fn attenuation_quadratic() {
        // P = (1,0,0), Q = (1,0,2) ⇒ d = 2, L = +z. den = 0.5 + 0.25·2 + 0.125·4 = 1.5,
        // att = 2/3 unclamped. kd = 0.75, dif = 1 ⇒ 0.5.
        let l = Light {
            constant: 0.5,
            linear: 0.25,
            quadratic: 0.125,
            ..light(pos([1.0, 0.0, 2.0]), 0.0, 1.0, 0.0)
        };
        let i = shade(
            &dark(Model::opengl()),
            &[l],
            &mat(0.0, 0.75, 0.0, 0.0),
            [1.0, 0.0, 0.0],
            Z,
            false,
            0.0,
        );
        assert_rgb(i, [0.5; 3]);
    }

    #[test]
    fn attenuation_clamped_vs_unclamped() {
        // kc = 0, kl = 1, d = 0.5 ⇒ den = 0.5, att = 2 (unclamped) or 1 (clamped).
        // dif = 1, ld = 1, kd = 0.25 ⇒ 0.5 vs 0.25.
        let l = Light {
            constant: 0.0,
            linear: 1.0,
            ..light(pos([0.0, 0.0, 0.5]), 0.0, 1.0, 0.0)
        };
        let m = mat(0.0, 0.25, 0.0, 0.0);
        assert_rgb(
            shade(&dark(Model::opengl()), &[l], &m, O, Z, false, 0.0),
            [0.5; 3],
        );
        assert_rgb(
            shade(&dark(Model::classical()), &[l], &m, O, Z, false, 0.0),
            [0.25; 3],
        );
    }

    #[test]
    fn attenuation_denominator_floor() {
        // kc = kl = kq = 0 ⇒ den = max(0, 1/64) = 1/64, att = 64 unclamped (1 clamped).
        // Q = (0,0,2), dif = 1, ld = 1, kd = 1/128 ⇒ 64/128 = 0.5 unclamped, 1/128 clamped.
        let l = Light {
            constant: 0.0,
            ..light(pos([0.0, 0.0, 2.0]), 0.0, 1.0, 0.0)
        };
        let m = mat(0.0, 1.0 / 128.0, 0.0, 0.0);
        assert_rgb(
            shade(&dark(Model::opengl()), &[l], &m, O, Z, false, 0.0),
            [0.5; 3],
        );
        assert_rgb(
            shade(&dark(Model::classical()), &[l], &m, O, Z, false, 0.0),
            [1.0 / 128.0; 3],
        );
    }

    #[test]
    fn point_exactly_at_light() {
        // P = Q ⇒ d = 0, L = normalize(0) = 0. kc = 0 ⇒ den = 1/64, att = 64 (unclamped).
        // dif = 0; N·L = 0 fails the gate ⇒ spec = 0 even with shininess 0.
        // Only ambient remains: 64 · la · ka = 64 · (1/256) · 1 = 0.25.
        let q = [1.0, 2.0, -3.0];
        let l = Light {
            constant: 0.0,
            ..light(pos(q), 1.0 / 256.0, 1.0, 1.0)
        };
        let i = shade(
            &dark(Model::opengl()),
            &[l],
            &mat(1.0, 1.0, 1.0, 0.0),
            q,
            Z,
            false,
            0.0,
        );
        assert_rgb(i, [0.25; 3]);
    }

    #[test]
    fn spot_inside_and_outside_cutoff() {
        // P = (1,0,0), Q = (0,0,1): Q − P = (−1,0,1), d = √2, L = (−1,0,1)/√2.
        // S = (0,0,−3) → (0,0,−1); −L = (1,0,−1)/√2 ⇒ cs = 1/√2 ≈ 0.7071.
        // kc = 1, kl = kq = 0 ⇒ att = 1. Ambient-only contribution la·ka = 1 (kd = ks = 0).
        // e = 2: inside (cc = 0.5) sp = (1/√2)^2 = 1/2; outside (cc = 0.8) sp = 0.
        let spot = |cc| Spot {
            direction: [0.0, 0.0, -3.0],
            exponent: 2.0,
            cos_cutoff: cc,
        };
        let p = [1.0, 0.0, 0.0];
        let m = mat(1.0, 0.0, 0.0, 0.0);
        for model in [Model::classical(), Model::opengl()] {
            let inside = Light {
                spot: Some(spot(0.5)),
                ..light(pos([0.0, 0.0, 1.0]), 1.0, 1.0, 1.0)
            };
            let outside = Light {
                spot: Some(spot(0.8)),
                ..inside
            };
            assert_rgb(
                shade(&dark(model), &[inside], &m, p, Z, false, 0.0),
                [0.5; 3],
            );
            assert_rgb(
                shade(&dark(model), &[outside], &m, p, Z, false, 0.0),
                [0.0; 3],
            );
        }
        // Sanity of the hand value: cs really is 1/√2.
        assert!(
            (dot(neg(normalize([-1.0, 0.0, 1.0])), [0.0, 0.0, -1.0]) - 1.0 / SQRT2).abs() < EPS
        );
    }

    #[test]
    fn spot_on_directional_lights_only_in_opengl() {
        // Directional D = +z ⇒ L = +z; spot S = +z ⇒ cs = (−L)·S = −1 < cc = 0 ⇒ sp = 0
        // when spots apply. Diffuse along N would otherwise give 1.
        let l = Light {
            spot: Some(Spot {
                direction: Z,
                exponent: 0.0,
                cos_cutoff: 0.0,
            }),
            ..light(dir(Z), 0.0, 1.0, 0.0)
        };
        let m = mat(0.0, 1.0, 0.0, 0.0);
        assert_rgb(
            shade(&dark(Model::classical()), &[l], &m, O, Z, false, 0.0),
            [1.0; 3],
        );
        assert_rgb(
            shade(&dark(Model::opengl()), &[l], &m, O, Z, false, 0.0),
            [0.0; 3],
        );
    }

    #[test]
    fn bias_flips_exact_spot_boundary() {
        // Q = (0,0,2), P = 0 ⇒ L = +z exactly; S = (0,0,−2) → (0,0,−1) exactly ⇒ cs = 1 exactly.
        // cc = 1: cs ≥ cc holds exactly (sp = 1^e = 1), fails with bias +1e-9, holds with −1e-9.
        // Contribution: att = 1, dif = 1, kd = ld = 1 ⇒ 1 when lit.
        let l = Light {
            spot: Some(Spot {
                direction: [0.0, 0.0, -2.0],
                exponent: 5.0,
                cos_cutoff: 1.0,
            }),
            ..light(pos([0.0, 0.0, 2.0]), 0.0, 1.0, 0.0)
        };
        let m = mat(0.0, 1.0, 0.0, 0.0);
        let model = dark(Model::classical());
        assert_rgb(shade(&model, &[l], &m, O, Z, false, 0.0), [1.0; 3]);
        assert_rgb(shade(&model, &[l], &m, O, Z, false, 1e-9), [0.0; 3]);
        assert_rgb(shade(&model, &[l], &m, O, Z, false, -1e-9), [1.0; 3]);
    }

    #[test]
    fn bias_flips_exact_specular_gate() {
        // L = +x, N = +z ⇒ N·L = 0 exactly: dif = 0; the gate 0 > 0 fails ⇒ spec = 0.
        // With bias −1e-9 the gate 0 > −1e-9 holds; shininess 0 ⇒ spec = 1 (both forms).
        // With bias +1e-9 it fails again.
        let lights = [light(dir([1.0, 0.0, 0.0]), 0.0, 1.0, 1.0)];
        let m = mat(0.0, 1.0, 1.0, 0.0);
        for model in [Model::classical(), Model::opengl()] {
            let model = dark(model);
            assert_rgb(shade(&model, &lights, &m, O, Z, false, 0.0), [0.0; 3]);
            assert_rgb(shade(&model, &lights, &m, O, Z, false, -1e-9), [1.0; 3]);
            assert_rgb(shade(&model, &lights, &m, O, Z, false, 1e-9), [0.0; 3]);
        }
    }

    #[test]
    fn zero_normal_leaves_only_ambient_terms() {
        // N = 0 ⇒ dif = 0 and N·L = 0 (gate fails, spec = 0 even with shininess 0).
        // I = ke + ga·ka + att·sp·la·ka with ke = (1/8,0,0), ga = 1/4, ka = 1/2,
        // positional Q = (0,0,1), P = 0, kc = kl = 1 ⇒ att = 1/2; la = (1/4, 1/2, 0):
        //   r = 1/8 + 1/8 + 1/2·1/4·1/2 = 0.3125
        //   g = 0   + 1/8 + 1/2·1/2·1/2 = 0.25
        //   b = 0   + 1/8 + 0           = 0.125
        let mut model = Model::classical();
        model.global_ambient = [0.25; 3];
        let l = Light {
            ambient: [0.25, 0.5, 0.0],
            linear: 1.0,
            ..light(pos(Z), 0.0, 1.0, 1.0)
        };
        let m = Material {
            emission: [0.125, 0.0, 0.0],
            ..mat(0.5, 1.0, 1.0, 0.0)
        };
        for model in [
            model,
            Model {
                specular: Specular::HalfVector,
                ..model
            },
        ] {
            let i = shade(&model, &[l], &m, O, [0.0; 3], false, 0.0);
            assert_rgb(i, [0.3125, 0.25, 0.125]);
        }
    }

    #[test]
    fn two_sided_flips_normal_only_when_back_facing() {
        // N = +z, light from −z. Flipped N = −z ⇒ dif = 1; unflipped ⇒ dif = 0.
        let lights = [light(dir([0.0, 0.0, -1.0]), 0.0, 1.0, 0.0)];
        let m = mat(0.0, 1.0, 0.0, 0.0);
        let one = dark(Model::classical());
        let two = Model {
            two_sided: true,
            ..one
        };
        assert_rgb(shade(&two, &lights, &m, O, Z, true, 0.0), [1.0; 3]);
        assert_rgb(shade(&two, &lights, &m, O, Z, false, 0.0), [0.0; 3]);
        assert_rgb(shade(&one, &lights, &m, O, Z, true, 0.0), [0.0; 3]);
    }

    #[test]
    fn local_viewer_at_eye() {
        // P = 0 with local viewer ⇒ V = normalize(0) = 0. L = N = +z, ks = ls = 1, kd = 0.
        // Phong: c = R·0 = 0 ⇒ spec = 0^5 = 0 (and 0^0 = 1 with shininess 0).
        // Blinn: H = normalize(L + 0) = L ⇒ c = 1 ⇒ spec = 1.
        // Infinite viewer Phong: c = 1 ⇒ 1.
        let lights = [light(dir(Z), 0.0, 0.0, 1.0)];
        let m5 = mat(0.0, 0.0, 1.0, 5.0);
        let m0 = mat(0.0, 0.0, 1.0, 0.0);
        let phong = dark(Model::classical());
        let local_phong = Model {
            local_viewer: true,
            ..phong
        };
        let local_blinn = Model {
            local_viewer: true,
            ..dark(Model::opengl())
        };
        assert_rgb(
            shade(&local_phong, &lights, &m5, O, Z, false, 0.0),
            [0.0; 3],
        );
        assert_rgb(
            shade(&local_phong, &lights, &m0, O, Z, false, 0.0),
            [1.0; 3],
        );
        assert_rgb(
            shade(&local_blinn, &lights, &m5, O, Z, false, 0.0),
            [1.0; 3],
        );
        assert_rgb(shade(&phong, &lights, &m5, O, Z, false, 0.0), [1.0; 3]);
    }

    #[test]
    fn local_viewer_off_axis() {
        // P = (−1,0,−1) ⇒ V = normalize((1,0,1)) = (1,0,1)/√2 (45° from +z). L = N = +z.
        // Phong: R = N, c = 1/√2, spec = c² = 1/2. (Infinite viewer would give 1.)
        // Blinn: H bisects L and V ⇒ 22.5° from N, spec = cos²22.5° = (1 + cos45°)/2
        //        = (1 + 1/√2)/2.
        let lights = [light(dir(Z), 0.0, 0.0, 1.0)];
        let m = mat(0.0, 0.0, 1.0, 2.0);
        let p = [-1.0, 0.0, -1.0];
        let phong = Model {
            local_viewer: true,
            ..dark(Model::classical())
        };
        let blinn = Model {
            local_viewer: true,
            ..dark(Model::opengl())
        };
        assert_rgb(shade(&phong, &lights, &m, p, Z, false, 0.0), [0.5; 3]);
        assert_rgb(
            shade(&blinn, &lights, &m, p, Z, false, 0.0),
            [(1.0 + 1.0 / SQRT2) / 2.0; 3],
        );
    }

    #[test]
    fn output_clamped_to_one() {
        // ke = 1 plus ga·ka = 0.2·0.2 plus a full diffuse light ⇒ 2.04 before clamping ⇒ 1.
        let m = Material {
            emission: [1.0; 3],
            ..Material::default()
        };
        let i = shade(&Model::opengl(), &[Light::default()], &m, O, Z, false, 0.0);
        assert_eq!(i, [1.0; 3]);
        assert_eq!(to_u8(i), [255; 3]);
    }

    #[test]
    fn to_u8_rounding() {
        // floor(c·255 + 0.5): 0.5/255 is the 0|1 boundary, 254.5/255 the 254|255 boundary.
        let lo = 0.5 / 255.0;
        let hi = 254.5 / 255.0;
        assert_eq!(to_u8([lo - 1e-9, lo + 1e-9, 0.0]), [0, 1, 0]);
        assert_eq!(to_u8([hi - 1e-9, hi + 1e-9, 1.0]), [254, 255, 255]);
        // 0.5·255 = 127.5 exactly ⇒ floor(128.0) = 128 (halves round up).
        assert_eq!(to_u8([0.5, 1.0 / 255.0, 2.0 / 255.0]), [128, 1, 2]);
        // Clamping before conversion.
        assert_eq!(to_u8([-0.5, 1.5, f64::NAN]), [0, 255, 0]);
    }
}
