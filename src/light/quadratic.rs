//! What quadratic Phong reads of a prepared [`Lighting`]: its two smooth terms per light,
//! fitted per triangle, their error bound's slope, and the per-pixel evaluation from them
//! ([`QuadShade`]).

use super::pow::{PowKind, PowTable};
use super::prepare::Source;
use super::shade::GATE_Q30;
use super::Lighting;
use crate::math::{normalize, ONE, V3};

impl<const L: usize, const K: usize> Lighting<L, K> {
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
mod tests;
