//! The lighting model: materials, lights, the light model, and the per-point evaluation.
//!
//! The equation is the classical local model, defined exactly in `docs/lighting-model.md`:
//! `I = ke + ga·ka + Σ att·spot·(la·ka + ld·kd·max(N·L, 0) + ls·ks·spec)`. Describe a scene with
//! [`Material`], [`Light`] and [`LightModel`], then build a [`Lighting`] from them once (per
//! frame or per change): it holds everything that does not vary from point to point, so that
//! [`Lighting::shade`] is bare integer arithmetic.

mod directional_one;
mod pow;
mod prepare;
mod quadratic;
mod shade;

pub(crate) use directional_one::{DirectionalOne, SPEC_ANY, SPEC_CROSS};
pub use prepare::Lighting;
pub(crate) use quadratic::QuadShade;

use crate::math::{scalar_from_f32, Coeff, NumError, Rgb, Unit, Vec3};

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightPosition {
    /// At infinity, with parallel rays; the vector points **towards** the light (OpenGL's
    /// position with `w = 0`). A zero vector gives a light that reaches nothing but ambient.
    Directional(Vec3),
    /// At a point in eye space (OpenGL's position with `w = 1`).
    Positional(Vec3),
}

/// Distance attenuation `1/(constant + linear·d + quadratic·d²)` of a positional light.
///
/// The denominator is floored at 1/64, so the factor never exceeds 64 (and is defined for
/// all-zero coefficients). With [`LightModel::clamp_attenuation`] it is also clamped to 1.
/// Directional lights are never attenuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Attenuation {
    /// `kc`, OpenGL's default 1.
    pub constant: Coeff,
    /// `kl`, default 0.
    pub linear: Coeff,
    /// `kq`, default 0.
    pub quadratic: Coeff,
}

impl Attenuation {
    /// No attenuation: `1, 0, 0`.
    pub const NONE: Attenuation = Attenuation {
        constant: Coeff::ONE,
        linear: Coeff::ZERO,
        quadratic: Coeff::ZERO,
    };

    /// From `f32` coefficients; `Err` for NaN, negative values or values of 65536 and above.
    pub fn from_f32(constant: f32, linear: f32, quadratic: f32) -> Result<Self, NumError> {
        fn c(v: f32) -> Result<Coeff, NumError> {
            if !v.is_finite() {
                return Err(NumError::NotFinite);
            }
            Coeff::checked_from_num(v).ok_or(NumError::OutOfRange)
        }
        Ok(Attenuation {
            constant: c(constant)?,
            linear: c(linear)?,
            quadratic: c(quadratic)?,
        })
    }
}

impl Default for Attenuation {
    fn default() -> Self {
        Attenuation::NONE
    }
}

/// A spot cone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Spot {
    /// The axis of the cone, pointing away from the light (any length).
    pub direction: Vec3,
    /// Falloff exponent 0..=128 (larger values are treated as 128).
    pub exponent: u8,
    /// Cosine of the cutoff angle, in [0, 1]: 0 is a 90° half-angle, 1 a 0° one.
    pub cos_cutoff: Unit,
}

impl Spot {
    /// A spot with its cutoff half-angle in degrees, clamped to [0, 90].
    ///
    /// The stored cosine is the exact cosine of the given angle rounded to the nearest Q15
    /// value (error at most half a step, 1.5·10⁻⁵), so the cone is GL's to within that: it is
    /// computed once, in `f64` (a Taylor series), not per point. `Err` for a NaN angle.
    pub fn from_degrees(direction: Vec3, exponent: u8, cutoff: f32) -> Result<Self, NumError> {
        if cutoff.is_nan() {
            return Err(NumError::NotFinite);
        }
        let rad = f64::from(cutoff.clamp(0.0, 90.0)) * (core::f64::consts::PI / 180.0);
        let cos = cos_f64(rad).clamp(0.0, 1.0);
        Ok(Spot {
            direction,
            exponent,
            cos_cutoff: Unit::saturating_from_num(cos),
        })
    }
}

/// `cos x` for `x` in [0, π/2], to about 10⁻¹⁶ (`core` has no `cos`; set-up code only).
///
/// The Taylor series to `x²²/22!` (whose first omitted term is below 1.8·10⁻¹⁷ at π/2),
/// evaluated by Horner's rule in `x²`. micromath's `cos` errs by up to 0.002, 65 Q15 steps:
/// it put GL's cone edge 0.07° off at a 20° cutoff.
pub(crate) fn cos_f64(x: f64) -> f64 {
    let x2 = x * x;
    // 1/(2k)! for k = 11 down to 1, each term folded into the next: 1 − x²/2·(1 − x²/12·(…)).
    let mut acc = 1.0;
    let mut k = 11;
    while k > 0 {
        let d = (2 * k - 1) as f64 * (2 * k) as f64;
        acc = 1.0 - x2 / d * acc;
        k -= 1;
    }
    acc
}

/// A light source with separate ambient, diffuse and specular colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Light {
    /// Directional or positional.
    pub position: LightPosition,
    /// Ambient colour `la`.
    pub ambient: Rgb,
    /// Diffuse colour `ld`.
    pub diffuse: Rgb,
    /// Specular colour `ls`.
    pub specular: Rgb,
    /// Distance attenuation (positional lights only).
    pub attenuation: Attenuation,
    /// An optional spot cone.
    pub spot: Option<Spot>,
}

impl Light {
    /// A white directional light (OpenGL's light 0 defaults: ambient black, diffuse and
    /// specular white), shining from the direction `towards` points to.
    pub const fn directional(towards: Vec3) -> Self {
        Light {
            position: LightPosition::Directional(towards),
            ambient: Rgb::BLACK,
            diffuse: Rgb::WHITE,
            specular: Rgb::WHITE,
            attenuation: Attenuation::NONE,
            spot: None,
        }
    }

    /// A white point light at `at` (eye space), unattenuated until set otherwise.
    pub const fn point(at: Vec3) -> Self {
        let mut l = Light::directional(at);
        l.position = LightPosition::Positional(at);
        l
    }

    /// A white spot light at `at` (eye space).
    pub const fn spot(at: Vec3, spot: Spot) -> Self {
        let mut l = Light::point(at);
        l.spot = Some(spot);
        l
    }

    /// A directional light from `f32` components of its direction.
    pub fn directional_f32(x: f32, y: f32, z: f32) -> Result<Self, NumError> {
        Ok(Light::directional(Vec3::new(
            scalar_from_f32(x)?,
            scalar_from_f32(y)?,
            scalar_from_f32(z)?,
        )))
    }
}

/// A surface's reflectances.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Material {
    /// Emitted colour `ke`.
    pub emission: Rgb,
    /// Ambient reflectance `ka`.
    pub ambient: Rgb,
    /// Diffuse reflectance `kd`.
    pub diffuse: Rgb,
    /// Specular reflectance `ks`.
    pub specular: Rgb,
    /// Specular exponent 0..=128 (larger values are treated as 128). 0 gives the full
    /// specular colour wherever the light reaches the front of the surface, as in OpenGL.
    pub shininess: u8,
}

impl Material {
    /// OpenGL's default material: ambient 0.2, diffuse 0.8, no specular, no emission.
    pub const DEFAULT: Material = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::grey(Unit::from_bits(6554)),
        diffuse: Rgb::grey(Unit::from_bits(26214)),
        specular: Rgb::BLACK,
        shininess: 0,
    };
}

impl Default for Material {
    fn default() -> Self {
        Material::DEFAULT
    }
}

/// How the specular highlight's cosine is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Specular {
    /// The classical Phong model: `R·V` with `R = 2N(N·L) − L`.
    Reflection,
    /// Blinn's half vector, OpenGL's choice: `N·H` with `H = normalize(L + V)`.
    HalfVector,
}

/// Where the viewer is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Viewer {
    /// At infinity along +z: `V = (0, 0, 1)` everywhere (OpenGL's default, and cheaper).
    Infinite,
    /// At the eye: `V = normalize(−P)`.
    Local,
}

/// Which side a point is seen from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// The front face.
    Front,
    /// The back face: with two-sided lighting, the normal is reversed.
    Back,
}

/// Global lighting state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LightModel {
    /// Global ambient `ga`, multiplied by the material's ambient reflectance.
    pub global_ambient: Rgb,
    /// Local or infinite viewer.
    pub viewer: Viewer,
    /// Light back faces with the reversed normal.
    pub two_sided: bool,
    /// Reflection vector or half vector.
    pub specular: Specular,
    /// Clamp the attenuation factor to 1 (the classical formulation); OpenGL does not.
    pub clamp_attenuation: bool,
    /// Apply spot cones to directional lights too, as OpenGL does.
    pub spot_on_directional: bool,
}

impl LightModel {
    /// The classical local model: reflection vector, attenuation clamped to 1, spots only on
    /// positional lights; global ambient 0.2, infinite viewer, one-sided.
    pub const fn classical() -> Self {
        LightModel {
            global_ambient: Rgb::grey(Unit::from_bits(6554)),
            viewer: Viewer::Infinite,
            two_sided: false,
            specular: Specular::Reflection,
            clamp_attenuation: true,
            spot_on_directional: false,
        }
    }

    /// OpenGL 1.x fixed-function lighting: half vector, unclamped attenuation, spots on
    /// directional lights too; global ambient 0.2, infinite viewer, one-sided.
    pub const fn opengl() -> Self {
        LightModel {
            specular: Specular::HalfVector,
            clamp_attenuation: false,
            spot_on_directional: true,
            ..LightModel::classical()
        }
    }
}

impl Default for LightModel {
    fn default() -> Self {
        LightModel::classical()
    }
}

/// Why a [`Lighting`] could not be prepared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightError {
    /// More lights than the [`Lighting`] has room for.
    TooManyLights {
        /// Lights given.
        given: usize,
        /// Capacity.
        max: usize,
    },
    /// The power table size parameter is below 2 entries.
    TableTooSmall,
}
