//! The per-point evaluation of a prepared [`Lighting`]: the general path (any lights, local
//! or infinite viewer) and, for directional lights seen by an infinite viewer, the path that
//! needs neither weights nor a per-light half vector.

use super::prepare::{att_weight, clamp_pos, Att, Cone, Source, Weight};
use super::{Facing, Lighting};
use crate::math::{normalize, normalize_with_length, Rgb, Unit, Vec3, ONE, V3};

/// The specular gate `N·L > 0` on the Q30 dot product of two Q15 unit vectors.
///
/// Each vector's components are rounded to Q15, which moves the dot product by up to
/// `|ΔN| + |ΔL| ≤ 2·(√3/2)` Q15 steps (2¹⁵·√3 ≈ 56 756 in Q30) from the value of the exact unit
/// vectors. Gating at zero therefore opened the gate for exactly perpendicular inputs (with
/// shininess 0 that added the whole specular colour where GL adds none); gating two Q15 steps
/// above zero keeps every such case closed, and costs only points within 6·10⁻⁵ of the
/// terminator, where the diffuse term is below one Q15 step.
pub(super) const GATE_Q30: i32 = 1 << 16;

impl<const L: usize, const K: usize> Lighting<L, K> {
    /// Whether back faces are lit with the reversed normal.
    pub fn two_sided(&self) -> bool {
        self.two_sided
    }

    /// Whether the lighting depends on the position of the point (a positional light or a
    /// local viewer); if not, per-pixel shading need not interpolate positions.
    pub fn needs_position(&self) -> bool {
        self.uses_position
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
        self.shade_specular(n)
    }

    /// [`Lighting::shade_directional`] without its no-specular shortcut: the same values for
    /// every lighting that [`Lighting::is_directional`] (without a specular product the
    /// specular terms add 0, and above the gate `ndl.min(ONE)` is `shade_diffuse`'s clamp).
    /// For flat shading's one evaluation a triangle, which then links one loop, not two (228
    /// bytes of the flat probes on the M0).
    #[inline(always)]
    pub(crate) fn shade_specular(&self, n: V3) -> [u32; 3] {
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

#[cfg(test)]
mod tests;
