//! Number formats and the integer arithmetic every later stage is built on.
//!
//! The public types here are what a scene is described with; the crate-internal helpers
//! (vector normalization, a 16-bit mantissa float for lengths and attenuation) are what the
//! per-point code uses. Everything per point stays within 32-bit multiplies.

mod fx;
#[cfg(test)]
pub(crate) mod test_rng;
mod vector;
mod wide;

pub(crate) use fx::{bit_length, bit_length16, recip_q24, Fx};
pub(crate) use vector::{
    inv_len_near_unit, normalize, normalize_const, normalize_near_unit, normalize_with_length,
    NEAR_UNIT_MAX, V3,
};
pub(crate) use wide::{dot3, row_point, Wide};

pub use fixed::types::{I16F16, U16F16, U1F15};

/// Coordinates, directions and normals: signed 16.16 fixed point.
pub type Scalar = I16F16;
/// Colour channels and intensities in [0, 1]: unsigned 1.15 fixed point.
pub type Unit = U1F15;
/// Attenuation coefficients: unsigned 16.16 fixed point.
pub type Coeff = U16F16;

/// ARMv6-M (Cortex-M0/M0+). `cfg` tells that profile from ARMv7-M only by its lack of
/// compare-and-swap atomics.
pub(crate) const ARMV6M: bool = cfg!(all(target_arch = "arm", not(target_has_atomic = "32")));

/// Whether 64-bit products are library calls: ARMv6-M has no `SMULL`, and `__aeabi_lmul` costs
/// about 40 instructions a call.
pub(crate) const SLOW_MUL64: bool = ARMV6M;

/// The exact product `a · b`. Where 64-bit products are calls it is built from four 32-bit
/// products of 16-bit halves (about 15 instructions inline); elsewhere it is one instruction.
#[inline(always)]
pub(crate) fn mul_wide(a: i32, b: i32) -> i64 {
    if SLOW_MUL64 {
        mul_wide_split(a, b)
    } else {
        i64::from(a) * i64::from(b)
    }
}

/// [`mul_wide`] from 16-bit halves, in 32-bit operations only.
#[inline(always)]
pub(crate) fn mul_wide_split(a: i32, b: i32) -> i64 {
    // a = ah·2^16 + al with al in [0, 2^16): ah·bl and al·bh stay within i32, al·bl within u32.
    let (ah, al) = (a >> 16, a & 0xFFFF);
    let (bh, bl) = (b >> 16, b & 0xFFFF);
    let (m1, m2) = (ah * bl, al * bh);
    // a·b = ah·bh·2^32 + (m1 + m2)·2^16 + al·bl, each m·2^16 split into a high word m >> 16
    // and a low word (m & 0xFFFF) << 16, the carries of the low sum going to the high one.
    let (lo, c1) = (al as u32 * bl as u32).overflowing_add((m1 as u32) << 16);
    let (lo, c2) = lo.overflowing_add((m2 as u32) << 16);
    let hi = (ah * bh)
        .wrapping_add(m1 >> 16)
        .wrapping_add(m2 >> 16)
        .wrapping_add(i32::from(c1) + i32::from(c2));
    (i64::from(hi) << 32) | i64::from(lo)
}

/// `v` if it fits `i32`.
#[inline(always)]
pub(crate) fn to_i32(v: i64) -> Option<i32> {
    i32::try_from(v).ok()
}

/// Q15 one: the internal representation of 1.0 for unit vectors, cosines and colours.
pub(crate) const ONE: i32 = 1 << 15;

/// An error converting a floating-point value at the API boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumError {
    /// The value was NaN or infinite.
    NotFinite,
    /// The value lies outside the range of the fixed-point type.
    OutOfRange,
}

pub(crate) fn scalar_from_f32(v: f32) -> Result<Scalar, NumError> {
    if !v.is_finite() {
        return Err(NumError::NotFinite);
    }
    Scalar::checked_from_num(v).ok_or(NumError::OutOfRange)
}

/// A vector (or point) of three [`Scalar`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Vec3 {
    /// x component.
    pub x: Scalar,
    /// y component.
    pub y: Scalar,
    /// z component.
    pub z: Scalar,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3::new(Scalar::ZERO, Scalar::ZERO, Scalar::ZERO);

    /// A vector from its components.
    pub const fn new(x: Scalar, y: Scalar, z: Scalar) -> Self {
        Vec3 { x, y, z }
    }

    /// A vector from raw 16.16 bit patterns (1.0 = 65536), for `const` scene data.
    pub const fn from_bits(x: i32, y: i32, z: i32) -> Self {
        Vec3::new(
            Scalar::from_bits(x),
            Scalar::from_bits(y),
            Scalar::from_bits(z),
        )
    }

    /// A vector from `f32` components; `Err` for NaN, infinities and values beyond ±32768.
    pub fn from_f32(x: f32, y: f32, z: f32) -> Result<Self, NumError> {
        Ok(Vec3::new(
            scalar_from_f32(x)?,
            scalar_from_f32(y)?,
            scalar_from_f32(z)?,
        ))
    }

    /// The components as `f32` (for host tools and tests).
    pub fn to_f32(self) -> [f32; 3] {
        [self.x.to_num(), self.y.to_num(), self.z.to_num()]
    }

    pub(crate) const fn bits(self) -> V3 {
        V3::new(self.x.to_bits(), self.y.to_bits(), self.z.to_bits())
    }
}

/// An RGB colour or intensity, each channel in [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rgb {
    /// Red.
    pub r: Unit,
    /// Green.
    pub g: Unit,
    /// Blue.
    pub b: Unit,
}

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb::grey(Unit::ZERO);
    /// White (1, 1, 1).
    pub const WHITE: Rgb = Rgb::grey(Unit::ONE);

    /// A colour from its channels. Channels above 1 are treated as 1 by the lighting.
    pub const fn new(r: Unit, g: Unit, b: Unit) -> Self {
        Rgb { r, g, b }
    }

    /// The same value in all three channels.
    pub const fn grey(v: Unit) -> Self {
        Rgb::new(v, v, v)
    }

    /// A colour from raw 1.15 bit patterns (1.0 = 32768), for `const` scene data.
    pub const fn from_bits(r: u16, g: u16, b: u16) -> Self {
        Rgb::new(Unit::from_bits(r), Unit::from_bits(g), Unit::from_bits(b))
    }

    /// A colour from `f32` channels, each clamped to [0, 1] and rounded to the nearest Q15
    /// step (ties to even); `Err` for NaN. A `const fn`: a scene fixed at build time carries
    /// its colours as data, not this conversion.
    pub const fn from_f32(r: f32, g: f32, b: f32) -> Result<Self, NumError> {
        // `v · 2¹⁵` is exact for v in [0, 1], and so is its fraction below: one rounding,
        // fixed's `saturating_from_num` rounding (checked against it in the tests), without
        // its generic float decoding (320 bytes on the M0 where it was linked).
        const fn ch(v: f32) -> Option<Unit> {
            if v.is_nan() {
                return None;
            }
            let x = v.clamp(0.0, 1.0) * 32768.0;
            let i = x as u16;
            let f = x - i as f32;
            let up = f > 0.5 || (f == 0.5 && i & 1 == 1);
            Some(Unit::from_bits(i + up as u16))
        }
        match (ch(r), ch(g), ch(b)) {
            (Some(r), Some(g), Some(b)) => Ok(Rgb::new(r, g, b)),
            _ => Err(NumError::NotFinite),
        }
    }

    /// The channels as `f32`, as the lighting sees them (clamped to [0, 1]).
    pub fn to_f32(self) -> [f32; 3] {
        let q = self.q15();
        [q[0], q[1], q[2]].map(|c| c as f32 / ONE as f32)
    }

    /// The channels in 8 bits, `floor(c·255 + 0.5)` (OpenGL's conversion), after clamping to
    /// [0, 1].
    pub const fn to_rgb888(self) -> [u8; 3] {
        let q = self.q15();
        const fn c(v: u32) -> u8 {
            ((v * 255 + (1 << 14)) >> 15) as u8
        }
        [c(q[0]), c(q[1]), c(q[2])]
    }

    /// The channels as Q15 integers, clamped to [0, 1].
    pub(crate) const fn q15(self) -> [u32; 3] {
        const fn c(u: Unit) -> u32 {
            let b = u.to_bits() as u32;
            if b > ONE as u32 {
                ONE as u32
            } else {
                b
            }
        }
        [c(self.r), c(self.g), c(self.b)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Rgb::from_f32`'s own rounding against fixed's conversion, which it replaced: every
    /// tie and its neighbours, a dense sweep and the edges.
    #[test]
    fn colour_from_f32_rounds_as_fixed_does() {
        let fixed = |v: f32| Unit::saturating_from_num(v.clamp(0.0, 1.0));
        let check = |v: f32| {
            let got = Rgb::from_f32(v, v, v).map(|c| c.r);
            assert_eq!(got, Ok(fixed(v)), "{v:e}");
        };
        for i in 0..=65536u32 {
            // Every multiple of 2⁻¹⁶ (the ties among them) and its two f32 neighbours.
            let v = i as f32 / 65536.0;
            check(v);
            check(f32::from_bits(v.to_bits().wrapping_add(1)));
            check(f32::from_bits(v.to_bits().saturating_sub(1)));
        }
        let mut bits = 0u32;
        while bits < 0x3F80_0000 {
            check(f32::from_bits(bits));
            bits += 997;
        }
        for v in [
            -0.0,
            -1.0,
            2.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
        ] {
            check(v);
        }
        assert_eq!(Rgb::from_f32(f32::NAN, 0.0, 0.0), Err(NumError::NotFinite));
        assert_eq!(Rgb::from_f32(0.0, 0.0, f32::NAN), Err(NumError::NotFinite));
    }
}
