//! The prepared lighting state ([`Lighting`]) and its preparation.
//!
//! Preparation folds every product that does not vary per point (light × material colours,
//! `ke + ga·ka`), normalizes light and spot directions, builds the power tables and, for
//! directional lights seen by an infinite viewer, the half vector, so that the per-point
//! code (`shade`, `directional_one`, `quadratic`) uses 32-bit multiplies only.

use super::pow::PowTable;
use super::{Light, LightError, LightModel, LightPosition, Material, Specular, Viewer};
use crate::math::{normalize_const, Fx, Rgb, ONE, V3};

/// Positions are clamped to ±2¹⁴ (in 16.16 bits: ±2³⁰ − 1) so that differences fit 32 bits.
pub(super) const POS_LIMIT: i32 = (1 << 30) - 1;

/// A weight `m · 2^s / 2¹⁵`: an attenuation-and-spot factor, which may exceed 1 when
/// attenuation is not clamped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Weight {
    pub(super) m: u32,
    pub(super) s: u32,
}

impl Weight {
    pub(super) const ONE: Weight = Weight {
        m: ONE as u32,
        s: 0,
    };

    #[inline(always)]
    pub(super) fn scale(self, q15: u32) -> Weight {
        Weight {
            m: (self.m * q15 + (1 << 14)) >> 15,
            s: self.s,
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) enum Att {
    /// Constant: no distance terms.
    Const(Weight),
    /// `1/max(kc + kl·d + kq·d², 1/64)`, optionally clamped to 1.
    Var { kc: Fx, kl: Fx, kq: Fx, clamp: bool },
}

/// 1/64, the floor of the attenuation denominator: it bounds the factor (OpenGL has none)
/// where fixed-point errors, amplified by it, would exceed one 8-bit level.
pub(super) const DEN_FLOOR: Fx = Fx::new(1, -6);

pub(super) const fn att_weight(den: Fx, clamp: bool) -> Weight {
    let den = if den.ge(DEN_FLOOR) { den } else { DEN_FLOOR };
    let a = den.recip();
    if clamp && a.ge(Fx::new(1, 0)) {
        return Weight::ONE;
    }
    let (m, s) = a.to_scaled_q15();
    Weight { m, s }
}

#[derive(Clone, Copy, Debug)]
pub(super) enum Source {
    Directional {
        /// Unit vector towards the light.
        l: V3,
        /// The half vector, when the viewer is infinite.
        h: Option<V3>,
    },
    Positional {
        /// Position in 16.16 bits, clamped.
        q: V3,
        att: Att,
    },
}

/// The cone test `cs ≥ cos(cutoff)`, in whichever form is precise for the cutoff.
#[derive(Clone, Copy, Debug)]
pub(super) enum Cone {
    /// Wide cones (cutoff above 60°): compare the cosine directly.
    Cos(i32),
    /// Narrow cones: `cs > 0` and `sin² ≤ sin²(cutoff)` (Q30), which resolves angles near
    /// the axis that a Q15 cosine cannot (cos 0.2° rounds to 1).
    Sin2(u32),
}

#[derive(Clone, Copy, Debug)]
pub(super) struct PreparedSpot<const K: usize> {
    /// Unit vector along the cone axis, reversed: `cs = L · axis`.
    pub(super) axis: V3,
    pub(super) cone: Cone,
    pub(super) pow: PowTable<K>,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct PreparedLight<const K: usize> {
    pub(super) source: Source,
    /// `la·ka`, `ld·kd`, `ls·ks` in Q15.
    pub(super) amb: [u32; 3],
    pub(super) dif: [u32; 3],
    pub(super) spe: [u32; 3],
    pub(super) spot: Option<PreparedSpot<K>>,
}

pub(super) const fn is_zero3(c: [u32; 3]) -> bool {
    c[0] | c[1] | c[2] == 0
}

impl<const K: usize> PreparedLight<K> {
    /// A placeholder for the unused entries of [`Lights`].
    pub(super) const UNUSED: Self = PreparedLight {
        source: Source::Directional {
            l: V3::ZERO,
            h: None,
        },
        amb: [0; 3],
        dif: [0; 3],
        spe: [0; 3],
        spot: None,
    };

    /// Whether the light can add anything: with its three products zero, each channel's term
    /// is `((0 + 2¹⁴) >> 15)·w …` = 0 whatever the weight, spot and geometry.
    pub(super) const fn contributes(&self) -> bool {
        !is_zero3(self.amb) || !is_zero3(self.dif) || !is_zero3(self.spe)
    }

    /// Directional, without a spot, with its half vector (an infinite viewer): its terms
    /// depend on the normal alone.
    pub(super) const fn normal_only(&self) -> bool {
        self.spot.is_none() && matches!(self.source, Source::Directional { h: Some(_), .. })
    }
}

/// [`Lighting::all_lights`]: whether every prepared light is
/// [`PreparedLight::normal_only`], has no specular product, is directional.
pub(super) struct AllLights {
    pub(super) normal_only: bool,
    pub(super) no_specular: bool,
    pub(super) directional: bool,
}

/// The prepared lights: an array and a count, read as the slice of the first `len` (what a
/// `heapless::Vec` held, which a `const fn` cannot fill).
#[derive(Clone)]
pub(super) struct Lights<const K: usize, const L: usize> {
    pub(super) items: [PreparedLight<K>; L],
    pub(super) len: usize,
}

impl<const K: usize, const L: usize> Lights<K, L> {
    pub(super) const EMPTY: Self = Lights {
        items: [PreparedLight::UNUSED; L],
        len: 0,
    };

    #[inline(always)]
    pub(super) fn as_slice(&self) -> &[PreparedLight<K>] {
        // `len ≤ L` always; the fallback only keeps the slicing free of a panic.
        self.items.get(..self.len).unwrap_or(&[])
    }
}

impl<const K: usize, const L: usize> core::ops::Deref for Lights<K, L> {
    type Target = [PreparedLight<K>];
    #[inline(always)]
    fn deref(&self) -> &[PreparedLight<K>] {
        self.as_slice()
    }
}

impl<'a, const K: usize, const L: usize> IntoIterator for &'a Lights<K, L> {
    type Item = &'a PreparedLight<K>;
    type IntoIter = core::slice::Iter<'a, PreparedLight<K>>;
    #[inline(always)]
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl<const K: usize, const L: usize> core::fmt::Debug for Lights<K, L> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

/// Lights, material and light model prepared for per-point evaluation.
///
/// `L` is the light capacity (default 8, OpenGL's minimum); `K` the number of entries in each
/// power table (default 128: tabulation error below a quarter of an 8-bit level). Memory is
/// about `(2K + 80)·L + 2K` bytes: about 2.9 KiB for the defaults.
#[derive(Clone, Debug)]
pub struct Lighting<const L: usize = 8, const K: usize = 128> {
    /// `ke + ga·ka` in Q15.
    pub(super) base: [u32; 3],
    pub(super) lights: Lights<K, L>,
    pub(super) shine: PowTable<K>,
    pub(super) local_viewer: bool,
    pub(super) two_sided: bool,
    pub(super) half_vector: bool,
    pub(super) uses_position: bool,
    /// Every light is directional without a spot and the viewer infinite: the lighting depends
    /// on the normal alone (what quadratic Phong evaluates).
    pub(super) normal_only: bool,
    /// `normal_only` with Blinn's specular term (OpenGL's defaults): each light's weight is
    /// exactly one and its half vector fixed, so `shade_unit` takes a path with neither.
    /// Judged on the lights kept (see `prepare_with`).
    pub(super) directional: bool,
    /// Every light's specular product `ls·ks` is zero: the specular power is not evaluated
    /// (its product would be 0 whatever it is).
    pub(super) no_specular: bool,
    /// The material's specular exponent (as the power table takes it, at most 128).
    pub(super) shininess: u8,
}

pub(super) const fn mul_rgb(a: Rgb, b: Rgb) -> [u32; 3] {
    let (a, b) = (a.q15(), b.q15());
    pub(super) const fn m(a: u32, b: u32) -> u32 {
        (a * b + (1 << 14)) >> 15
    }
    [m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2])]
}

pub(super) const fn clamp_pos(v: V3) -> V3 {
    pub(super) const fn c(x: i32) -> i32 {
        if x < -POS_LIMIT {
            -POS_LIMIT
        } else if x > POS_LIMIT {
            POS_LIMIT
        } else {
            x
        }
    }
    V3::new(c(v.x), c(v.y), c(v.z))
}

pub(super) const fn coeff(c: crate::math::Coeff) -> Fx {
    Fx::new(c.to_bits(), -16)
}

impl<const L: usize, const K: usize> Lighting<L, K> {
    /// Prepares up to `L` lights with `K`-entry power tables: `Lighting::<1>::new(…)` for one
    /// light, or `let l: Lighting = Lighting::new(…)` for the default 8. Same as
    /// [`Lighting::prepare`].
    pub const fn new(
        model: &LightModel,
        lights: &[Light],
        material: &Material,
    ) -> Result<Self, LightError> {
        Self::prepare(model, lights, material)
    }

    /// Prepares `lights` (at most `L`) with `material` under `model`.
    ///
    /// Light positions and spot directions are taken as given in eye space. Uses 64-bit
    /// arithmetic and divisions, once. The result is built on the stack and moved out (about
    /// `size_of::<Self>()` several times over, 3.4 KB each for the defaults): where stack is
    /// scarce, keep one `Lighting` and use [`Lighting::prepare_into`].
    ///
    /// A `const fn`: a scene whose lights and material are fixed can prepare its lighting in a
    /// `const`, and a firmware then carries the prepared tables as data and none of this code.
    ///
    /// ```
    /// use microshade::light::{Light, LightModel, Lighting, Material};
    /// use microshade::math::Vec3;
    /// const L: Lighting<1> = match Lighting::prepare(
    ///     &LightModel::opengl(),
    ///     &[Light::directional(Vec3::from_bits(0, 0, 1 << 16))],
    ///     &Material::DEFAULT,
    /// ) {
    ///     Ok(l) => l,
    ///     Err(_) => panic!("one light fits"),
    /// };
    /// assert!(L.is_directional());
    /// ```
    pub const fn prepare(
        model: &LightModel,
        lights: &[Light],
        material: &Material,
    ) -> Result<Self, LightError> {
        let mut out = Self::empty();
        match out.prepare_into(model, lights, material) {
            Ok(()) => Ok(out),
            Err(e) => Err(e),
        }
    }

    /// No lights, shininess 0, OpenGL's switches off: shades every point black. A `const fn`,
    /// so that a `Lighting` can live in a `static` or be made once and re-prepared in place with
    /// [`Lighting::prepare_into`].
    pub const fn empty() -> Self {
        Lighting {
            base: [0; 3],
            lights: Lights::EMPTY,
            shine: PowTable::one(),
            local_viewer: false,
            two_sided: false,
            half_vector: false,
            uses_position: false,
            normal_only: true,
            directional: true,
            no_specular: true,
            shininess: 0,
        }
    }

    /// [`Lighting::prepare`] into `self`, building each light's tables in place: the stack
    /// holds one prepared light at a time (about 400 bytes for `K = 128`), not the whole
    /// `Lighting`. On `Err`, `self` is left unchanged.
    pub const fn prepare_into(
        &mut self,
        model: &LightModel,
        lights: &[Light],
        material: &Material,
    ) -> Result<(), LightError> {
        self.prepare_with(model, lights, material, true)
    }

    /// [`Lighting::prepare_into`] without the preparation's skips (zero terms, inactive
    /// lights, constant attenuation): the general evaluation of every term, which the skips
    /// must match to the bit. For tests and the benchmark's comparisons only.
    #[doc(hidden)]
    pub const fn prepare_into_unskipped(
        &mut self,
        model: &LightModel,
        lights: &[Light],
        material: &Material,
    ) -> Result<(), LightError> {
        self.prepare_with(model, lights, material, false)
    }

    pub(super) const fn prepare_with(
        &mut self,
        model: &LightModel,
        lights: &[Light],
        material: &Material,
        skip: bool,
    ) -> Result<(), LightError> {
        if K < 2 {
            return Err(LightError::TableTooSmall);
        }
        if lights.len() > L {
            return Err(LightError::TooManyLights {
                given: lights.len(),
                max: L,
            });
        }
        let ga_ka = mul_rgb(model.global_ambient, material.ambient);
        let ke = material.emission.q15();
        let local_viewer = matches!(model.viewer, Viewer::Local);
        let half_vector = matches!(model.specular, Specular::HalfVector);
        // Loops by index and `const` helpers throughout: this runs in `const` context too.
        self.lights.len = 0;
        let mut i = 0;
        while i < lights.len() {
            let light = &lights[i];
            i += 1;
            let (source, directional) = match light.position {
                LightPosition::Directional(d) => {
                    let l = normalize_const(d.bits());
                    let h = if local_viewer {
                        None
                    } else {
                        Some(normalize_const(l.add(V3::new(0, 0, ONE))))
                    };
                    (Source::Directional { l, h }, true)
                }
                LightPosition::Positional(q) => {
                    let a = light.attenuation;
                    let clamp = model.clamp_attenuation;
                    let (kc, kl, kq) = (coeff(a.constant), coeff(a.linear), coeff(a.quadratic));
                    let att = if skip && kl.is_zero() && kq.is_zero() {
                        Att::Const(att_weight(kc, clamp))
                    } else {
                        Att::Var { kc, kl, kq, clamp }
                    };
                    let q = clamp_pos(q.bits());
                    (Source::Positional { q, att }, false)
                }
            };
            let spot = match light.spot {
                Some(s) if !directional || model.spot_on_directional => {
                    let cc = Rgb::grey(s.cos_cutoff).q15()[0];
                    let cone = if cc >= ONE as u32 / 2 {
                        Cone::Sin2((1 << 30) - cc * cc)
                    } else {
                        Cone::Cos(cc as i32)
                    };
                    Some(PreparedSpot {
                        axis: normalize_const(s.direction.bits()).neg(),
                        cone,
                        pow: PowTable::new(s.exponent),
                    })
                }
                _ => None,
            };
            let prepared = PreparedLight {
                source,
                amb: mul_rgb(light.ambient, material.ambient),
                dif: mul_rgb(light.diffuse, material.diffuse),
                spe: mul_rgb(light.specular, material.specular),
                spot,
            };
            // Capacity was checked above.
            if self.lights.len < L {
                self.lights.items[self.lights.len] = prepared;
                self.lights.len += 1;
            }
        }
        // Directional sources carry their half vector exactly when the viewer is infinite.
        // Quadratic Phong's choice (and its number of terms) is made on every light: dropping
        // one there would change the fit, not just skip a zero.
        self.normal_only = self.all_lights().normal_only;
        // Lights whose three products are zero add exactly 0: dropped, except where quadratic
        // Phong may fit the lighting (`normal_only`), whose terms come one pair per light.
        // (A slice of the kept lights instead cost S2's per-pixel loop 8 instructions a pixel
        // on the M4F.)
        if skip && !self.normal_only {
            let (mut r, mut w) = (0, 0);
            while r < self.lights.len && r < L {
                if self.lights.items[r].contributes() {
                    self.lights.items[w] = self.lights.items[r];
                    w += 1;
                }
                r += 1;
            }
            self.lights.len = w;
        }
        let all = self.all_lights();
        self.directional = all.normal_only && half_vector;
        self.no_specular = skip && all.no_specular;
        self.base = [ke[0] + ga_ka[0], ke[1] + ga_ka[1], ke[2] + ga_ka[2]];
        self.shine = PowTable::new(material.shininess);
        self.shininess = if material.shininess < 128 {
            material.shininess
        } else {
            128
        };
        self.local_viewer = local_viewer;
        self.two_sided = model.two_sided;
        self.half_vector = half_vector;
        self.uses_position = local_viewer || !all.directional;
        Ok(())
    }

    /// What holds for every prepared light (a loop by index: this runs in `const` context).
    pub(super) const fn all_lights(&self) -> AllLights {
        let mut all = AllLights {
            normal_only: true,
            no_specular: true,
            directional: true,
        };
        let mut i = 0;
        while i < self.lights.len && i < L {
            let l = &self.lights.items[i];
            all.normal_only &= l.normal_only();
            all.no_specular &= is_zero3(l.spe);
            all.directional &= matches!(l.source, Source::Directional { .. });
            i += 1;
        }
        all
    }
}

#[cfg(test)]
mod tests;
