//! One directional light seen by an infinite viewer, prepared for exact per-pixel Phong
//! ([`DirectionalOne`]): the common case of a firmware's Phong, with no light list and no call
//! per pixel.

use super::pow::{PowKind, PowTable};
use super::prepare::Source;
use super::shade::GATE_Q30;
use super::Lighting;
use crate::math::{inv_len_near_unit, normalize, NEAR_UNIT_MAX, ONE, V3};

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

#[cfg(test)]
mod tests;
