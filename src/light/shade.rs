//! The prepared lighting state and the per-point evaluation.
//!
//! Preparation folds every product that does not vary per point (light × material colours,
//! `ke + ga·ka`), normalizes light and spot directions, builds the power tables and, for
//! directional lights seen by an infinite viewer, the half vector. The per-point code that
//! remains uses 32-bit multiplies only.

use super::pow::{PowKind, PowTable};
use super::{Facing, Light, LightError, LightModel, LightPosition, Material, Specular, Viewer};
use crate::math::{
    inv_len_near_unit, normalize, normalize_const, normalize_with_length, Fx, Rgb, Unit, Vec3,
    NEAR_UNIT_MAX, ONE, V3,
};

/// The specular gate `N·L > 0` on the Q30 dot product of two Q15 unit vectors.
///
/// Each vector's components are rounded to Q15, which moves the dot product by up to
/// `|ΔN| + |ΔL| ≤ 2·(√3/2)` Q15 steps (2¹⁵·√3 ≈ 56 756 in Q30) from the value of the exact unit
/// vectors. Gating at zero therefore opened the gate for exactly perpendicular inputs (with
/// shininess 0 that added the whole specular colour where GL adds none); gating two Q15 steps
/// above zero keeps every such case closed, and costs only points within 6·10⁻⁵ of the
/// terminator, where the diffuse term is below one Q15 step.
const GATE_Q30: i32 = 1 << 16;

/// Positions are clamped to ±2¹⁴ (in 16.16 bits: ±2³⁰ − 1) so that differences fit 32 bits.
const POS_LIMIT: i32 = (1 << 30) - 1;

/// A weight `m · 2^s / 2¹⁵`: an attenuation-and-spot factor, which may exceed 1 when
/// attenuation is not clamped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Weight {
    m: u32,
    s: u32,
}

impl Weight {
    const ONE: Weight = Weight {
        m: ONE as u32,
        s: 0,
    };

    #[inline(always)]
    fn scale(self, q15: u32) -> Weight {
        Weight {
            m: (self.m * q15 + (1 << 14)) >> 15,
            s: self.s,
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Att {
    /// Constant: no distance terms.
    Const(Weight),
    /// `1/max(kc + kl·d + kq·d², 1/64)`, optionally clamped to 1.
    Var { kc: Fx, kl: Fx, kq: Fx, clamp: bool },
}

/// 1/64, the floor of the attenuation denominator: it bounds the factor (OpenGL has none)
/// where fixed-point errors, amplified by it, would exceed one 8-bit level.
const DEN_FLOOR: Fx = Fx::new(1, -6);

const fn att_weight(den: Fx, clamp: bool) -> Weight {
    let den = if den.ge(DEN_FLOOR) { den } else { DEN_FLOOR };
    let a = den.recip();
    if clamp && a.ge(Fx::new(1, 0)) {
        return Weight::ONE;
    }
    let (m, s) = a.to_scaled_q15();
    Weight { m, s }
}

#[derive(Clone, Copy, Debug)]
enum Source {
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
enum Cone {
    /// Wide cones (cutoff above 60°): compare the cosine directly.
    Cos(i32),
    /// Narrow cones: `cs > 0` and `sin² ≤ sin²(cutoff)` (Q30), which resolves angles near
    /// the axis that a Q15 cosine cannot (cos 0.2° rounds to 1).
    Sin2(u32),
}

#[derive(Clone, Copy, Debug)]
struct PreparedSpot<const K: usize> {
    /// Unit vector along the cone axis, reversed: `cs = L · axis`.
    axis: V3,
    cone: Cone,
    pow: PowTable<K>,
}

#[derive(Clone, Copy, Debug)]
struct PreparedLight<const K: usize> {
    source: Source,
    /// `la·ka`, `ld·kd`, `ls·ks` in Q15.
    amb: [u32; 3],
    dif: [u32; 3],
    spe: [u32; 3],
    spot: Option<PreparedSpot<K>>,
}

const fn is_zero3(c: [u32; 3]) -> bool {
    c[0] | c[1] | c[2] == 0
}

impl<const K: usize> PreparedLight<K> {
    /// A placeholder for the unused entries of [`Lights`].
    const UNUSED: Self = PreparedLight {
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
    const fn contributes(&self) -> bool {
        !is_zero3(self.amb) || !is_zero3(self.dif) || !is_zero3(self.spe)
    }

    /// Directional, without a spot, with its half vector (an infinite viewer): its terms
    /// depend on the normal alone.
    const fn normal_only(&self) -> bool {
        self.spot.is_none() && matches!(self.source, Source::Directional { h: Some(_), .. })
    }
}

/// [`Lighting::all_lights`]: whether every prepared light is
/// [`PreparedLight::normal_only`], has no specular product, is directional.
struct AllLights {
    normal_only: bool,
    no_specular: bool,
    directional: bool,
}

/// The prepared lights: an array and a count, read as the slice of the first `len` (what a
/// `heapless::Vec` held, which a `const fn` cannot fill).
#[derive(Clone)]
struct Lights<const K: usize, const L: usize> {
    items: [PreparedLight<K>; L],
    len: usize,
}

impl<const K: usize, const L: usize> Lights<K, L> {
    const EMPTY: Self = Lights {
        items: [PreparedLight::UNUSED; L],
        len: 0,
    };

    #[inline(always)]
    fn as_slice(&self) -> &[PreparedLight<K>] {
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
    base: [u32; 3],
    lights: Lights<K, L>,
    shine: PowTable<K>,
    local_viewer: bool,
    two_sided: bool,
    half_vector: bool,
    uses_position: bool,
    /// Every light is directional without a spot and the viewer infinite: the lighting depends
    /// on the normal alone (what quadratic Phong evaluates).
    normal_only: bool,
    /// `normal_only` with Blinn's specular term (OpenGL's defaults): each light's weight is
    /// exactly one and its half vector fixed, so `shade_unit` takes a path with neither.
    /// Judged on the lights kept (see `prepare_with`).
    directional: bool,
    /// Every light's specular product `ls·ks` is zero: the specular power is not evaluated
    /// (its product would be 0 whatever it is).
    no_specular: bool,
    /// The material's specular exponent (as the power table takes it, at most 128).
    shininess: u8,
}

const fn mul_rgb(a: Rgb, b: Rgb) -> [u32; 3] {
    let (a, b) = (a.q15(), b.q15());
    const fn m(a: u32, b: u32) -> u32 {
        (a * b + (1 << 14)) >> 15
    }
    [m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2])]
}

const fn clamp_pos(v: V3) -> V3 {
    const fn c(x: i32) -> i32 {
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

const fn coeff(c: crate::math::Coeff) -> Fx {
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

    const fn prepare_with(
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
    const fn all_lights(&self) -> AllLights {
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

    /// Whether back faces are lit with the reversed normal.
    pub fn two_sided(&self) -> bool {
        self.two_sided
    }

    /// Whether the lighting depends on the position of the point (a positional light or a
    /// local viewer); if not, per-pixel shading need not interpolate positions.
    pub fn needs_position(&self) -> bool {
        self.uses_position
    }

    /// The number of lights if quadratic Phong can evaluate this lighting (directional lights
    /// only, no spot cones, an infinite viewer: then every term depends on the normal alone),
    /// else `None`.
    pub(crate) fn quadratic_lights(&self) -> Option<usize> {
        self.normal_only.then_some(self.lights.len())
    }

    /// The two smooth terms of light `j` at unit normal `n` that quadratic Phong fits per
    /// triangle: `N·L` in Q29, and the specular argument in the form the pixel reads it (a
    /// power-table position from [`PowTable::index_of`]; the cosine in Q29 for exponent 1;
    /// 0 for exponent 0). Only for lights [`Lighting::quadratic_lights`] accepts.
    pub(crate) fn quadratic_terms(&self, j: usize, n: V3) -> [i32; 2] {
        let Some(light) = self.lights.get(j) else {
            return [0, 0];
        };
        let Source::Directional { l, h } = light.source else {
            return [0, 0];
        };
        let v = V3::new(0, 0, ONE);
        let (c, sin2) = match h {
            Some(h) if self.half_vector => (n.dot(h), n.cross_sq(h)),
            _ => {
                let ndl = n.dot(l);
                let r = V3::new(
                    ((n.x * ndl + (1 << 13)) >> 14) - l.x,
                    ((n.y * ndl + (1 << 13)) >> 14) - l.y,
                    ((n.z * ndl + (1 << 13)) >> 14) - l.z,
                );
                (r.dot(v), r.cross_sq(v))
            }
        };
        let spec = match self.shine.kind() {
            PowKind::One => 0,
            PowKind::Linear => c.clamp(-ONE, ONE) << 14,
            PowKind::Dot => self.shine.index_of((ONE - c.clamp(-ONE, ONE)) as u32),
            // sin² does not tell the two hemispheres apart; past 90° the argument goes on
            // growing (2 − sin² = 1 + cos²), so that it stays continuous and beyond the table.
            PowKind::Cross => {
                let arg = if c > 0 {
                    sin2
                } else {
                    (2u32 << 30) - sin2.min(1 << 30)
                };
                self.shine.index_of(arg)
            }
        };
        [n.dot_q30(l) >> 1, spec]
    }

    /// For quadratic Phong's error bound: the unit vector `A` of light `j` whose cosine with
    /// the normal bounds the specular cosine (the half vector; for the reflection form the
    /// bisector of `L` and `V`, with `L·V` in Q15, where `R·V ≤ max(N·A, 0)²·(1 + L·V) − L·V`).
    pub(crate) fn quadratic_axis(&self, j: usize) -> Option<(V3, Option<i32>)> {
        let Source::Directional { l, h } = self.lights.get(j)?.source else {
            return None;
        };
        match h {
            Some(h) if self.half_vector => Some((h, None)),
            _ => {
                let s = V3::new(l.x, l.y, l.z + ONE);
                let a = if s == V3::ZERO {
                    V3::new(0, 0, ONE)
                } else {
                    normalize(s)
                };
                Some((a, Some(l.z)))
            }
        }
    }

    /// The specular argument of [`Lighting::quadratic_terms`] at specular cosine `c` (Q15);
    /// `true` with it if the argument is a table position, whose power falls as it grows.
    pub(crate) fn quadratic_arg(&self, c: i32) -> (i32, bool) {
        let c = c.clamp(-ONE, ONE);
        match self.shine.kind() {
            PowKind::One => (0, false),
            PowKind::Linear => (c << 14, false),
            PowKind::Dot => (self.shine.index_of((ONE - c) as u32), true),
            PowKind::Cross => {
                let sin2 = (1u32 << 30) - (c * c) as u32;
                let arg = if c > 0 { sin2 } else { (2u32 << 30) - sin2 };
                (self.shine.index_of(arg), true)
            }
        }
    }

    /// How far apart (Q15 colour, the largest channel) the colours of light `j` are from its
    /// terms `a` and `b` (as from [`Lighting::quadratic_terms`]): quadratic Phong's check of
    /// its fit against the exact terms.
    pub(crate) fn quadratic_gap(&self, j: usize, a: [i32; 2], b: [i32; 2]) -> u32 {
        let Some(light) = self.lights.get(j) else {
            return 0;
        };
        let terms = |t: [i32; 2]| {
            let (d, s) = quadratic_light(&self.shine, t[0], t[1]).unwrap_or((0, 0));
            (d as u32, s as u32)
        };
        let ((da, sa), (db, sb)) = (terms(a), terms(b));
        (0..3)
            .map(|i| (light.dif[i] * da.abs_diff(db) + light.spe[i] * sa.abs_diff(sb)) >> 15)
            .max()
            .unwrap_or(0)
    }

    /// Quadratic Phong's per-pixel constants for a pixel format with `scale` levels per
    /// channel and up to `M` lights: every product that does not vary per pixel, folded once
    /// (the base colour, light × material × scale), in units of 2⁻²¹ level.
    pub(crate) fn quadratic_shade<const M: usize>(&self, scale: [u32; 3]) -> QuadShade<'_, K, M> {
        let mut base = self.base;
        for light in &self.lights {
            for (acc, a) in base.iter_mut().zip(light.amb) {
                *acc = acc.saturating_add(a);
            }
        }
        let mut q = QuadShade {
            // Q15 · levels · 2⁶ = 2²¹ per level, plus half a level for rounding: ≤ 2²⁹ + 2²⁰.
            base: [0, 1, 2]
                .map(|i| (((base[i].min(ONE as u32) * scale[i]) << 6) + (1 << 20)) as i32),
            dif: [[0; 3]; M],
            spe: [[0; 3]; M],
            shine: &self.shine,
        };
        for (j, light) in self.lights.iter().take(M).enumerate() {
            // Q15 × levels / 2⁹ < 2¹⁴: times a Q15 term, below 2²⁹ and in 2⁻²¹ level.
            q.dif[j] = [0, 1, 2].map(|i| ((light.dif[i] * scale[i]) >> 9) as i32);
            q.spe[j] = [0, 1, 2].map(|i| ((light.spe[i] * scale[i]) >> 9) as i32);
        }
        q
    }

    /// The lit colour at eye-space point `p` with normal `n` (any length; zero gives only the
    /// ambient and emitted terms), seen from side `facing`. Each channel is clamped to [0, 1].
    ///
    /// Coordinates beyond ±16384 are clamped to that range.
    pub fn shade(&self, p: Vec3, n: Vec3, facing: Facing) -> Rgb {
        let mut n = normalize(n.bits());
        if self.two_sided && facing == Facing::Back {
            n = n.neg();
        }
        let c = self.shade_unit(p.bits(), n);
        Rgb::new(
            Unit::from_bits(c[0] as u16),
            Unit::from_bits(c[1] as u16),
            Unit::from_bits(c[2] as u16),
        )
    }

    /// The core evaluation: `p` in clamped 16.16 bits, `n` a unit (or zero) Q15 normal already
    /// oriented. Returns Q15 channels in [0, 2¹⁵].
    ///
    /// Out of line: inlined into the rasterizer's per-triangle and per-pixel code, it changed
    /// that code's register allocation (S1 raster on the M4F +13k instructions, though Phong
    /// on the M0 −1M, S2 18.7M -> 17.7M). The vertex stage calls
    /// [`Lighting::shade_unit_inline`].
    #[inline(never)]
    pub(crate) fn shade_unit(&self, p: V3, n: V3) -> [u32; 3] {
        self.shade_unit_inline(p, n)
    }

    /// [`Lighting::shade_unit`] with its common case inline: a call and its saved registers
    /// cost about 20 instructions per vertex.
    #[inline(always)]
    pub(crate) fn shade_unit_inline(&self, p: V3, n: V3) -> [u32; 3] {
        if self.directional {
            self.shade_directional(n)
        } else {
            self.shade_general(p, n)
        }
    }

    #[inline(never)]
    fn shade_general(&self, p: V3, n: V3) -> [u32; 3] {
        // Only positional lights and a local viewer read the position.
        let p = if self.uses_position { clamp_pos(p) } else { p };
        let v = if self.local_viewer {
            normalize(p.neg())
        } else {
            V3::new(0, 0, ONE)
        };
        let mut sum = self.base;
        for light in &self.lights {
            let (l, mut w, h) = match light.source {
                Source::Directional { l, h } => (l, Weight::ONE, h),
                Source::Positional { q, att } => {
                    let (l, len, len2) = normalize_with_length(q.sub(p));
                    let w = match att {
                        Att::Const(w) => w,
                        Att::Var { kc, kl, kq, clamp } => {
                            // 16.16 units: d = len · 2^-16, d² = len2 · 2^-32.
                            let den = kc.add(kl.mul(len.shl(-16))).add(kq.mul(len2.shl(-32)));
                            att_weight(den, clamp)
                        }
                    };
                    (l, w, None)
                }
            };
            if let Some(spot) = &light.spot {
                let cs = l.dot(spot.axis);
                let sp = match spot.cone {
                    Cone::Cos(cc) => {
                        if cs < cc {
                            continue;
                        }
                        spot.pow.eval(cs, || l.cross_sq(spot.axis))
                    }
                    Cone::Sin2(s2) => {
                        let t = l.cross_sq(spot.axis);
                        if cs <= 0 || t > s2 {
                            continue;
                        }
                        spot.pow.eval(cs, || t)
                    }
                };
                w = w.scale(sp);
            }
            if w.m == 0 {
                continue;
            }
            let ndl30 = n.dot_q30(l);
            let ndl = (ndl30 + (1 << 14)) >> 15;
            let (dif, spec) = if ndl30 > GATE_Q30 {
                // With every `ls·ks` zero the power's value is multiplied by 0.
                let spec = if self.no_specular {
                    0
                } else if self.half_vector {
                    let h = match h {
                        Some(h) => h,
                        None => normalize(l.add(v)),
                    };
                    self.shine.eval(n.dot(h), || n.cross_sq(h))
                } else {
                    // R = 2N(N·L) − L.
                    let r = V3::new(
                        ((n.x * ndl + (1 << 13)) >> 14) - l.x,
                        ((n.y * ndl + (1 << 13)) >> 14) - l.y,
                        ((n.z * ndl + (1 << 13)) >> 14) - l.z,
                    );
                    self.shine.eval(r.dot(v), || r.cross_sq(v))
                };
                (ndl.min(ONE) as u32, spec)
            } else {
                (ndl.clamp(0, ONE) as u32, 0)
            };
            for (i, acc) in sum.iter_mut().enumerate() {
                // Each product ≤ 2^30: the sum fits u32, and so does its product with the
                // weight after the shift back to Q15 (≤ 3·2^30); the weight's shift is ≤ 7.
                let inner = (light.amb[i] << 15) + light.dif[i] * dif + light.spe[i] * spec;
                let t = ((((inner + (1 << 14)) >> 15) * w.m + (1 << 14)) >> 15) << w.s;
                *acc = acc.saturating_add(t);
            }
        }
        sum.map(|c| c.min(ONE as u32))
    }

    /// Whether every light is directional without a spot cone, the viewer infinite and the
    /// specular term Blinn's (OpenGL's defaults): then the lighting depends on the normal alone
    /// and takes the short path that a renderer configured with
    /// [`Directional`](crate::pipeline::config::Directional) links alone.
    pub fn is_directional(&self) -> bool {
        self.directional
    }

    /// [`Lighting::shade_unit`] for a lighting that [`Lighting::is_directional`], out of line
    /// for the per-pixel code (see [`Lighting::shade_unit`]).
    #[inline(never)]
    pub(crate) fn shade_unit_directional(&self, n: V3) -> [u32; 3] {
        self.shade_directional(n)
    }

    /// [`Lighting::shade_unit`] when `self.directional` holds: the general loop's values with
    /// the weight one (`((x·2^15 + 2^14) >> 15) << 0 = x`) and the stored half vector.
    #[inline(always)]
    pub(crate) fn shade_directional(&self, n: V3) -> [u32; 3] {
        if self.no_specular {
            return self.shade_diffuse(n);
        }
        let mut sum = self.base;
        for light in &self.lights {
            // Every source is such when `directional` is set.
            let Source::Directional { l, h: Some(h) } = light.source else {
                continue;
            };
            let ndl30 = n.dot_q30(l);
            let ndl = (ndl30 + (1 << 14)) >> 15;
            let (dif, spec) = if ndl30 > GATE_Q30 {
                (
                    ndl.min(ONE) as u32,
                    self.shine.eval(n.dot(h), || n.cross_sq(h)),
                )
            } else {
                (ndl.clamp(0, ONE) as u32, 0)
            };
            for (i, acc) in sum.iter_mut().enumerate() {
                let inner = (light.amb[i] << 15) + light.dif[i] * dif + light.spe[i] * spec;
                *acc = acc.saturating_add((inner + (1 << 14)) >> 15);
            }
        }
        sum.map(|c| c.min(ONE as u32))
    }

    /// [`Lighting::shade_directional`] when no light has a specular product: its values with
    /// `spec = 0`. Both of its diffuse cases are `ndl.clamp(0, ONE)` (above the gate `ndl ≥ 0`),
    /// so the gate and the power drop out; the branch is taken once per point, not per light.
    #[inline(always)]
    fn shade_diffuse(&self, n: V3) -> [u32; 3] {
        let mut sum = self.base;
        for light in &self.lights {
            let Source::Directional { l, .. } = light.source else {
                continue;
            };
            let dif = ((n.dot_q30(l) + (1 << 14)) >> 15).clamp(0, ONE) as u32;
            for (i, acc) in sum.iter_mut().enumerate() {
                let inner = (light.amb[i] << 15) + light.dif[i] * dif;
                *acc = acc.saturating_add((inner + (1 << 14)) >> 15);
            }
        }
        sum.map(|c| c.min(ONE as u32))
    }

    /// For lightings that depend on the normal alone: how fast the colour (Q15, the largest
    /// channel) can change with the unit normal, per unit of its change, over normals whose
    /// cosine with light `j`'s axis ([`Lighting::quadratic_axis`]) is at most `peak(axis)`
    /// (Q15). Per light `dif` for `N·L` (slope 1), and `spe` times the slope of the power
    /// `c^n` of the specular cosine: `n·c_max^(n−1)` (the power is convex on [0, 1]), `c_max`
    /// from the peak (for the reflection form `R·V ≤ max(N·A, 0)²·(1 + L·V) − L·V`), and the
    /// cosine changes as fast as the normal for the half vector, at most four times as fast for
    /// the reflection form (`R = 2(N·L)N − L`). The clamp to 1 only slows it; the `N·L > 0`
    /// gate is a discontinuity, not a slope. A light without an axis takes the slope `n`.
    pub(crate) fn normal_gain(&self, peak: impl Fn(V3) -> i32) -> u64 {
        let kf: u64 = if self.half_vector { 1 } else { 4 };
        let n = u32::from(self.shininess);
        let one = ONE as u64;
        (0..self.lights.len())
            .map(|j| {
                let l = &self.lights[j];
                // Q15 slope of the power at the peak cosine.
                let slope = match (n, self.quadratic_axis(j)) {
                    (0, _) => 0,
                    (_, None) => u64::from(n) * one,
                    (_, Some((a, lv))) => {
                        let c = i64::from(peak(a).clamp(0, ONE));
                        let c = match lv {
                            None => c,
                            Some(lv) => {
                                let (lv, o) = (i64::from(lv), i64::from(ONE));
                                let c2 = (c * c + o - 1) >> 15;
                                ((c2 * (o + lv) + o - 1) >> 15) - lv
                            }
                        };
                        u64::from(n) * pow_up(c.clamp(0, i64::from(ONE)) as u64, n - 1)
                    }
                };
                (0..3)
                    .map(|i| (u64::from(l.dif[i]) << 15) + u64::from(l.spe[i]) * slope * kf)
                    .max()
                    .map_or(0, |g| (g >> 15) + 1)
            })
            .sum()
    }

    /// Whether preparation found every specular product `ls·ks` zero, so that the specular
    /// power is never evaluated.
    pub fn skips_specular(&self) -> bool {
        self.no_specular
    }

    /// The number of lights the per-point evaluation visits: those with a non-zero product
    /// with the material (the others add exactly nothing and are dropped), or every light
    /// where quadratic Phong may fit the lighting (directional lights only, no spots, an
    /// infinite viewer).
    pub fn active_lights(&self) -> usize {
        self.lights.len()
    }
}

/// Which specular term a per-pixel loop over [`DirectionalOne::levels`] is made for:
/// [`SPEC_CROSS`] (shininess above 16, by far the common case) needs no dispatch per pixel;
/// [`SPEC_ANY`] dispatches on the table's kind.
pub(crate) const SPEC_ANY: u8 = 0;
/// See [`SPEC_ANY`]: the power table is [`PowKind::Cross`].
pub(crate) const SPEC_CROSS: u8 = 1;

/// One directional light under [`Lighting::is_directional`] lighting, prepared for exact
/// per-pixel evaluation into a pixel format (see [`Lighting::directional_one`]).
///
/// The evaluation works in a frame turned so that the half vector is −z: the reflection
/// `R = I − 2wwᵀ`, `w` the unit vector along `h + z` (`h_z ≥ 0` for an infinite viewer, so
/// `|h + z| ≥ 1`: well conditioned). It is orthogonal, so dot products and angles are those
/// of the eye frame, and a triangle's corner normals are turned once ([`DirectionalOne::turn`])
/// and interpolated in it (a linear map commutes with linear interpolation). There `N·H` is
/// `−n_z` and `|N × H|²` is `n_x² + n_y²`: two squares instead of a cross product's six
/// products, and no half-vector dot product.
///
/// Colours are folded with the format's scale, Mesa-style: per channel
/// `(ke + ga·ka + la·ka)·scale + ½`, `ld·kd·scale` and `ls·ks·scale` in units of 2⁻²¹ level, so
/// that a pixel is rounded once (`⌊base + dif·d + spe·s⌋`, clamped to the scale), not twice.
#[derive(Clone, Copy)]
pub(crate) struct DirectionalOne<'a, const K: usize> {
    /// The rows of `R` (Q15; symmetric).
    rot: [V3; 3],
    /// The unit vector towards the light, turned.
    l: V3,
    base: [i32; 3],
    dif: [i32; 3],
    spe: [i32; 3],
    shine: &'a PowTable<K>,
}

impl<const L: usize, const K: usize> Lighting<L, K> {
    /// The lighting as one directional light, if it [`Lighting::is_directional`] with exactly
    /// one light, prepared for a format with `scale` levels per channel (at most 255, so that
    /// every folded product fits 32 bits): per pixel, [`DirectionalOne::levels`] then needs
    /// neither the light list nor a call.
    pub(crate) fn directional_one(&self, scale: [u32; 3]) -> Option<DirectionalOne<'_, K>> {
        let [light] = self.lights.as_slice() else {
            return None;
        };
        let Source::Directional { l, h: Some(h) } = light.source else {
            return None;
        };
        // `directional` without `normal_only`: preparation dropped a light that adds nothing
        // (a positional one or a spot). The general evaluation keeps it, and these pixels must
        // be that evaluation's, bit for bit (the skip is exact): so not this path, which rounds
        // differently.
        if !self.directional || !self.normal_only || scale.iter().any(|&s| s > 255) {
            return None;
        }
        let w = normalize(h.add(V3::new(0, 0, ONE)));
        let w = [w.x, w.y, w.z];
        // 2·w_i·w_j in Q15: each product ≤ 2³⁰.
        let rot = [0, 1, 2].map(|i| {
            let e = |j: usize| i32::from(i == j) * ONE - ((w[i] * w[j] + (1 << 13)) >> 14);
            V3::new(e(0), e(1), e(2))
        });
        let turned = |v: V3| {
            let c = |r: V3| (r.dot_q30(v) + (1 << 14)) >> 15;
            V3::new(c(rot[0]), c(rot[1]), c(rot[2]))
        };
        let base = |i: usize| self.base[i].saturating_add(light.amb[i]).min(ONE as u32);
        // Q15 · levels · 2⁶ = 2²¹ per level, plus half a level: ≤ 2²⁹ + 2²⁰. Q15 · levels / 2⁹
        // (rounded) < 2¹⁴: times a Q15 factor, below 2²⁹; the sum of the three < 2³¹.
        let fold = |c: u32, i: usize| ((c * scale[i] + (1 << 8)) >> 9) as i32;
        // Light straight from behind the eye: `L + V = 0` and the half vector is zero, so
        // `N·H = 0`, and the power is 0 (1 for shininess 0) wherever the gate opens, as in
        // the general evaluation; in the turned frame `−n_z` would not be 0.
        let spe = if h == V3::ZERO && self.shine.kind() != PowKind::One {
            [0; 3]
        } else {
            light.spe
        };
        Some(DirectionalOne {
            rot,
            l: normalize(turned(l)),
            base: [0, 1, 2].map(|i| (((base(i) * scale[i]) << 6) + (1 << 20)) as i32),
            dif: [0, 1, 2].map(|i| fold(light.dif[i], i)),
            spe: [0, 1, 2].map(|i| fold(spe[i], i)),
            shine: &self.shine,
        })
    }
}

impl<const K: usize> DirectionalOne<'_, K> {
    /// A corner normal (Q15, at most unit length) in the light's frame, rounded to Q15.
    #[inline]
    pub(crate) fn turn(&self, n: [i32; 3]) -> [i32; 3] {
        // A row of `R` has length 1 (to rounding): for a unit normal each sum stays within
        // 2³⁰ + a few units. Wrapping: corner data that is no normal gives some value, never
        // a panic.
        self.rot.map(|r| {
            let d = (r.x.wrapping_mul(n[0]))
                .wrapping_add(r.y.wrapping_mul(n[1]))
                .wrapping_add(r.z.wrapping_mul(n[2]));
            d.wrapping_add(1 << 14) >> 15
        })
    }

    /// Whether [`SPEC_CROSS`] loops apply.
    pub(crate) fn is_cross(&self) -> bool {
        self.shine.kind() == PowKind::Cross
    }

    /// The levels at an interpolated turned normal `a` (with `frac` fractional bits beyond
    /// Q15) for a format with `scale` levels (the format's constant, at most 255). `SPEC`:
    /// [`SPEC_CROSS`] only where [`DirectionalOne::is_cross`].
    #[inline(always)]
    pub(crate) fn levels<const SPEC: u8>(
        &self,
        a: &[i32; 3],
        frac: u32,
        scale: [u32; 3],
    ) -> [u32; 3] {
        let (x, y, z) = (a[0] >> frac, a[1] >> frac, a[2] >> frac);
        // Each component within [−2¹⁵, 2¹⁵), tested at once: `c + 2¹⁵` below 2¹⁶. Then each
        // square is at most 2³⁰ and their sum fits u32.
        let small = ((x + (1 << 15)) | (y + (1 << 15)) | (z + (1 << 15))) as u32 >> 16 == 0;
        let sq = if small {
            (x * x) as u32 + (y * y) as u32 + (z * z) as u32
        } else {
            0
        };
        let n = if sq.wrapping_sub(1 << 28) < NEAR_UNIT_MAX - (1 << 28) {
            // |s|·r ≈ 2³⁰: every product below 2³¹.
            let r = inv_len_near_unit(sq) as i32;
            V3::new(
                (x * r + (1 << 14)) >> 15,
                (y * r + (1 << 14)) >> 15,
                (z * r + (1 << 14)) >> 15,
            )
        } else {
            // Shorter than ½ (or zero), longer than 1.03, or beyond the unit cube: off the
            // fast path.
            normalize_cold(V3::new(a[0], a[1], a[2]))
        };
        self.levels_unit::<SPEC>(n, scale)
    }

    /// [`DirectionalOne::levels`] at a unit (or zero) turned normal `n` in Q15.
    #[inline(always)]
    fn levels_unit<const SPEC: u8>(&self, n: V3, scale: [u32; 3]) -> [u32; 3] {
        let ndl30 = n.dot_q30(self.l);
        let ndl = (ndl30 + (1 << 14)) >> 15;
        let (dif, spec) = if ndl30 > GATE_Q30 {
            (ndl.min(ONE), self.specular::<SPEC>(n))
        } else {
            // At most 2 here: only the lower clamp can apply.
            (ndl.max(0), 0)
        };
        // Spelled out, not `[0, 1, 2].map`: LLVM called `array::map` out of line from the
        // Phong span once a second span used this pixel (measured, S2 on the M4F: 8.42 M
        // instructions against 5.42 M).
        let ch = |i: usize| {
            let acc = self.base[i] + self.dif[i] * dif + self.spe[i] * spec;
            (acc >> 21).clamp(0, scale[i] as i32) as u32
        };
        [ch(0), ch(1), ch(2)]
    }

    /// `max(N·H, 0)^shininess` in Q15 at a unit turned normal: `N·H = −n_z`.
    #[inline(always)]
    fn specular<const SPEC: u8>(&self, n: V3) -> i32 {
        let c = -n.z;
        let kind = if SPEC == SPEC_CROSS {
            PowKind::Cross
        } else {
            self.shine.kind()
        };
        let s = match kind {
            PowKind::Cross => {
                if c <= 0 {
                    return 0;
                }
                // |N × H|² in Q30: each square ≤ 2³⁰ (to rounding).
                self.shine.lookup((n.x * n.x) as u32 + (n.y * n.y) as u32)
            }
            PowKind::One => ONE as u32,
            PowKind::Linear => c.clamp(0, ONE) as u32,
            PowKind::Dot => self.shine.lookup((ONE - c.clamp(0, ONE)) as u32),
        };
        s as i32
    }
}

/// [`normalize`] off the per-pixel fast path, out of line so that the loop keeps its
/// registers.
#[cold]
#[inline(never)]
fn normalize_cold(v: V3) -> V3 {
    normalize(v)
}

/// One light's diffuse and specular factors (Q15) from its interpolated quadratic Phong terms
/// (`N·L` in Q29 and the specular argument, see [`Lighting::quadratic_terms`]), or `None`
/// where `N·L ≤ 0` and the light adds only its ambient term.
#[inline(always)]
fn quadratic_light<const K: usize>(shine: &PowTable<K>, ndl: i32, arg: i32) -> Option<(i32, i32)> {
    if ndl <= 0 {
        return None;
    }
    let s = match shine.kind() {
        _ if ndl <= GATE_Q30 >> 1 => 0,
        PowKind::One => ONE,
        PowKind::Linear => (arg >> 14).clamp(0, ONE),
        _ => shine.at_index(arg) as i32,
    };
    Some(((ndl >> 14).min(ONE), s))
}

/// Quadratic Phong's per-pixel evaluation for one pixel format (see
/// [`Lighting::quadratic_shade`]): from the interpolated terms of
/// [`Lighting::quadratic_terms`], two per light, to the format's levels.
pub(crate) struct QuadShade<'a, const K: usize, const M: usize> {
    base: [i32; 3],
    dif: [[i32; 3]; M],
    spe: [[i32; 3]; M],
    shine: &'a PowTable<K>,
}

impl<const K: usize, const M: usize> QuadShade<'_, K, M> {
    /// The levels at a pixel with terms `a` (`N = 2·M`), for a format with `scale` levels
    /// (the format's constant: `2^k − 1`, so that each clamp is one saturation).
    #[inline(always)]
    pub(crate) fn levels<const N: usize>(&self, a: &[i32; N], scale: [u32; 3]) -> [u32; 3] {
        let mut acc = self.base;
        // Lights beyond the lighting's own (padding up to M) have zero terms and products.
        for j in 0..M {
            let Some((dq, s)) = quadratic_light(self.shine, a[2 * j], a[2 * j + 1]) else {
                continue;
            };
            for (i, acc) in acc.iter_mut().enumerate() {
                let t = self.dif[j][i] * dq + self.spe[j][i] * s;
                // One light: base + t < 1.5·2³⁰ fits; more may saturate.
                *acc = if M == 1 {
                    *acc + t
                } else {
                    acc.saturating_add(t)
                };
            }
        }
        [0, 1, 2].map(|i| (acc[i] >> 21).clamp(0, scale[i] as i32) as u32)
    }
}

/// `c^e` for `c` in Q15 (at most 1), rounded up at every step: an upper bound.
fn pow_up(c: u64, mut e: u32) -> u64 {
    let one = ONE as u64;
    let (mut r, mut b) = (one, c.min(one));
    while e > 0 {
        if e & 1 == 1 {
            r = (r * b + one - 1) >> 15;
        }
        b = (b * b + one - 1) >> 15;
        e >>= 1;
    }
    r
}

#[cfg(test)]
mod tests {
    //! The per-pixel path of one directional light ([`DirectionalOne`]) against OpenGL's
    //! equation in f64, written from docs/lighting-model.md: `ke + ga·ka + la·ka +
    //! ld·kd·max(N·L, 0) + ls·ks·max(N·H, 0)^n` (the last term only where `N·L > 0`), each
    //! channel clamped to 1, times the format's scale, rounded to the nearest level.
    extern crate std;
    use super::*;
    use crate::math::Vec3;

    /// A seeded generator (SplitMix64), so that every run samples the same normals.
    struct Rng(u64);

    impl Rng {
        fn f(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn norm(v: [f64; 3]) -> [f64; 3] {
        let l = dot(v, v).sqrt();
        v.map(|c| c / l)
    }

    /// The colours of one case, each channel different so that no channel stands in for
    /// another: emission, global ambient, and light × material for ambient, diffuse, specular.
    struct Colours {
        ke: [f32; 3],
        ga: [f32; 3],
        ka: [f32; 3],
        la: [f32; 3],
        kd: [f32; 3],
        ld: [f32; 3],
        ks: [f32; 3],
        ls: [f32; 3],
    }

    const DIM: Colours = Colours {
        ke: [0.02, 0.0, 0.05],
        ga: [0.2, 0.3, 0.1],
        ka: [0.3, 0.2, 0.4],
        la: [0.1, 0.25, 0.0],
        kd: [0.5, 0.3, 0.6],
        ld: [0.9, 0.7, 0.5],
        ks: [0.6, 0.9, 0.3],
        ls: [0.8, 0.5, 1.0],
    };

    /// Bright enough that channels clamp at the highlight.
    const BRIGHT: Colours = Colours {
        ke: [0.1, 0.2, 0.0],
        ga: [0.5, 0.5, 0.5],
        ka: [0.6, 0.3, 0.9],
        la: [0.3, 0.6, 0.2],
        kd: [0.9, 0.8, 1.0],
        ld: [1.0, 0.9, 0.8],
        ks: [1.0, 1.0, 0.9],
        ls: [1.0, 0.8, 1.0],
    };

    fn rgb(c: [f32; 3]) -> Rgb {
        Rgb::from_f32(c[0], c[1], c[2]).expect("colour")
    }

    fn lighting(l: [f64; 3], c: &Colours, n: u8) -> Lighting<1> {
        let dir = Vec3::from_f32(l[0] as f32, l[1] as f32, l[2] as f32).expect("direction");
        let mut light = Light::directional(dir);
        light.ambient = rgb(c.la);
        light.diffuse = rgb(c.ld);
        light.specular = rgb(c.ls);
        let model = LightModel {
            global_ambient: rgb(c.ga),
            viewer: Viewer::Infinite,
            specular: Specular::HalfVector,
            ..LightModel::opengl()
        };
        let material = Material {
            emission: rgb(c.ke),
            ambient: rgb(c.ka),
            diffuse: rgb(c.kd),
            specular: rgb(c.ks),
            shininess: n,
        };
        Lighting::new(&model, &[light], &material).expect("lighting")
    }

    /// The level, unrounded, of channel `i` at unit normal `nv`.
    fn want(l: [f64; 3], c: &Colours, n: u8, nv: [f64; 3], i: usize, scale: u32) -> f64 {
        let f = |a: [f32; 3]| f64::from(a[i]);
        let l = norm(l);
        let nl = dot(nv, l);
        let hv = [l[0], l[1], l[2] + 1.0];
        let spec = if nl <= 0.0 {
            0.0
        } else if dot(hv, hv) == 0.0 {
            // L + V = 0: GL's N·H is 0, and 0^0 = 1.
            if n == 0 {
                1.0
            } else {
                0.0
            }
        } else {
            dot(nv, norm(hv)).max(0.0).powi(i32::from(n))
        };
        let v = f(c.ke)
            + f(c.ga) * f(c.ka)
            + f(c.la) * f(c.ka)
            + f(c.ld) * f(c.kd) * nl.max(0.0)
            + f(c.ls) * f(c.ks) * spec;
        v.min(1.0) * f64::from(scale)
    }

    fn q15(v: f64) -> i32 {
        (v * 32768.0).round() as i32
    }

    /// Per-channel error statistics over one sweep.
    #[derive(Default)]
    struct Stats {
        max: f64,
        signed: f64,
        count: u64,
        clamped: u64,
        lit: u64,
    }

    /// Normals around the half vector (half of them within the highlight's width) and
    /// anywhere; each through `turn` and `levels` at lengths and fractional bits the
    /// interpolation produces: exactly unit at frac 0, then shorter and longer (the fast
    /// path's range, up to 1.03, and both sides off it: 0.4, 1.1, 1.3) at frac 3 to 6, and
    /// 1.9 at frac 0, whose components reach [2¹⁵, 2¹⁶): beyond the fast path, whose squares
    /// would overflow.
    fn sweep(l: [f64; 3], c: &Colours, n: u8, scale: [u32; 3], st: &mut Stats) {
        let lt = lighting(l, c, n);
        let one = lt.directional_one(scale).expect("one directional light");
        let ln = norm(l);
        // With no half vector (`L + V = 0`), around `L`, where the gate is open.
        let h = match [ln[0], ln[1], ln[2] + 1.0] {
            [0.0, 0.0, 0.0] => ln,
            hv => norm(hv),
        };
        let width = 1.5 / f64::from(n.max(1)).sqrt();
        let mut rng = Rng(u64::from(n) * 7 + u64::from(scale[1]));
        for k in 0..300 {
            let spread = if k % 2 == 0 { width } else { 1.5 };
            let d = [0, 1, 2].map(|_| (rng.f() * 2.0 - 1.0) * spread);
            let nv = norm([h[0] + d[0], h[1] + d[1], h[2] + d[2]]);
            // The gate's Q15 rounding decides ties: checked elsewhere.
            if dot(nv, ln).abs() < 2e-3 {
                continue;
            }
            let t = one.turn(nv.map(q15));
            for (len, frac) in [
                (1.0, 0),
                (0.97, 3),
                (1.02, 6),
                (0.4, 3),
                (1.1, 4),
                (1.3, 6),
                (1.9, 0),
                (3.0, 2),
            ] {
                let a = t.map(|x| (f64::from(x) * len * f64::from(1u32 << frac)).round() as i32);
                let got = if one.is_cross() {
                    let g = one.levels::<SPEC_CROSS>(&a, frac, scale);
                    assert_eq!(g, one.levels::<SPEC_ANY>(&a, frac, scale));
                    g
                } else {
                    one.levels::<SPEC_ANY>(&a, frac, scale)
                };
                for i in 0..3 {
                    let w = want(l, c, n, nv, i, scale[i]);
                    let e = f64::from(got[i]) - w;
                    st.max = st.max.max(e.abs());
                    st.signed += e;
                    st.count += 1;
                    st.clamped += u64::from(w >= f64::from(scale[i]));
                    st.lit += u64::from(dot(nv, ln) > 0.0 && dot(nv, h) > 0.9);
                }
            }
        }
    }

    /// Every kind of power table (exponents 0, 1, 2–16, above 16), two light directions,
    /// dim and clamping colours, 8-bit and 5/6-bit scales: each channel within 0.6 of a level
    /// of the f64 value (rounding alone is 0.5), and the signed mean within 0.05 level (a
    /// bias of half a level, truncation for rounding, fails it by tenfold).
    #[test]
    fn directional_one_levels_follow_the_f64_equation() {
        let mut st = Stats::default();
        for l in [[0.3, 0.4, 0.866], [-0.6, 0.2, 0.5]] {
            for c in [&DIM, &BRIGHT] {
                for n in [0u8, 1, 2, 5, 16, 17, 40, 128] {
                    for scale in [[255, 255, 255], [31, 63, 31], [15, 255, 1]] {
                        sweep(l, c, n, scale, &mut st);
                    }
                }
            }
        }
        let mean = st.signed / st.count as f64;
        std::println!(
            "max {:.3} level, signed mean {mean:.4}, {} values, {} clamped, {} near the highlight",
            st.max,
            st.count,
            st.clamped,
            st.lit
        );
        assert!(st.clamped > st.count / 50, "{} clamped", st.clamped);
        assert!(st.lit > st.count / 10, "{} lit", st.lit);
        assert!(st.max <= 0.6, "max {:.3}", st.max);
        assert!(mean.abs() <= 0.05, "signed mean {mean:.4}");
    }

    /// Turned normals whose squared length is exactly the fast path's bound 2³⁰ + 2²⁶
    /// (2²⁶·17 = (3·2¹³)² + (2·2¹³)² + (2·2¹³)², every sign and order): the bound is
    /// excluded, and they must be normalized like any other. The eye-frame normal is `R·a`,
    /// `R = I − 2wwᵀ` with `w` along `H + V`, in f64.
    #[test]
    fn normals_at_the_fast_paths_bound_are_normalized() {
        let (l, n) = ([0.3, 0.4, 0.866], 40);
        let lt = lighting(l, &DIM, n);
        let one = lt.directional_one([255; 3]).expect("one directional light");
        let ln = norm(l);
        let h = norm([ln[0], ln[1], ln[2] + 1.0]);
        let w = norm([h[0], h[1], h[2] + 1.0]);
        for perm in [[0, 1, 2], [1, 0, 2], [1, 2, 0]] {
            for signs in 0..8 {
                let base = [3 << 13, 2 << 13, 2 << 13];
                let a: [i32; 3] = [0, 1, 2].map(|i| {
                    let v = base[perm[i]];
                    if signs >> i & 1 == 1 {
                        -v
                    } else {
                        v
                    }
                });
                let sq: i64 = a.iter().map(|&c| i64::from(c) * i64::from(c)).sum();
                assert_eq!(sq, (1 << 30) + (1 << 26));
                let t = norm(a.map(f64::from));
                let wt = dot(w, t);
                let nv = [0, 1, 2].map(|i| t[i] - 2.0 * w[i] * wt);
                let got = one.levels::<SPEC_CROSS>(&a, 0, [255; 3]);
                for i in 0..3 {
                    let e = (f64::from(got[i]) - want(l, &DIM, n, nv, i, 255)).abs();
                    assert!(e <= 0.6, "{a:?} channel {i}: {got:?}, error {e:.3}");
                }
            }
        }
    }

    /// Light straight from behind the eye: `L + V = 0`, no half vector. GL's `N·H` is then 0:
    /// no specular term for `n > 0`, the whole of `ls·ks` for `n = 0` wherever `N·L > 0`.
    #[test]
    fn light_behind_the_eye_adds_no_highlight() {
        let mut st = Stats::default();
        for n in [0u8, 1, 5, 40] {
            sweep([0.0, 0.0, -1.0], &DIM, n, [255, 255, 255], &mut st);
        }
        let mean = st.signed / st.count as f64;
        assert!(st.max <= 0.6, "max {:.3}", st.max);
        assert!(mean.abs() <= 0.05, "signed mean {mean:.4}");
    }

    /// Only one directional light, seen by an infinite viewer with Blinn's term, at scales
    /// up to 255 takes this path; any other lighting is the general evaluation's.
    #[test]
    fn directional_one_only_for_one_directional_light() {
        let lt = lighting([0.3, 0.4, 0.866], &DIM, 20);
        assert!(lt.directional_one([255, 255, 255]).is_some());
        assert!(lt.directional_one([255, 256, 255]).is_none());
        assert!(lt.directional_one([255, 255, 300]).is_none());
        let light = Light::directional(Vec3::from_f32(0.0, 0.0, 1.0).expect("direction"));
        let material = Material::DEFAULT;
        let two: Lighting<2> =
            Lighting::new(&LightModel::opengl(), &[light, light], &material).expect("two");
        assert!(two.directional_one([255; 3]).is_none());
        let local = LightModel {
            viewer: Viewer::Local,
            ..LightModel::opengl()
        };
        let l1: Lighting<1> = Lighting::new(&local, &[light], &material).expect("local");
        assert!(l1.directional_one([255; 3]).is_none());
        let reflect = LightModel {
            specular: Specular::Reflection,
            ..LightModel::opengl()
        };
        let l1: Lighting<1> = Lighting::new(&reflect, &[light], &material).expect("reflect");
        assert!(l1.directional_one([255; 3]).is_none());
        // A positional light that adds nothing is dropped: one light is left, directional,
        // but the pixels must be the unskipped evaluation's bit for bit, which rounds twice.
        let mut dark = Light::directional(Vec3::from_f32(0.0, 1.0, 0.0).expect("direction"));
        dark.position = LightPosition::Positional(Vec3::from_f32(1.0, 2.0, 3.0).expect("p"));
        dark.diffuse = Rgb::BLACK;
        dark.specular = Rgb::BLACK;
        let l2: Lighting<2> =
            Lighting::new(&LightModel::opengl(), &[light, dark], &material).expect("dropped");
        assert!(l2.is_directional() && l2.active_lights() == 1);
        assert!(l2.directional_one([255; 3]).is_none());
    }
}
