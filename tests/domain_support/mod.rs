//! Generators for the whole-domain property tests (`tests/domain_*.rs`): a seeded xorshift and
//! values over the full range of each argument type, biased towards the ends of the range,
//! where sums of products overflow.
#![allow(dead_code)]

use microshade::geometry::COORDINATE_LIMIT;
use microshade::light::{
    Attenuation, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use microshade::math::{Coeff, Rgb, Unit, Vec3};
use microshade::transform::Mat4;

/// xorshift64* (Vigna): seeded, stable across platforms.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    pub fn chance(&mut self, num: u64, den: u64) -> bool {
        self.below(den) < num
    }

    pub fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[self.below(v.len() as u64) as usize]
    }

    /// Any `i32`: a third from the ends and the small values around 0 and ±1.0, a third of
    /// every magnitude (random bits shifted right by a random amount), a third uniform.
    pub fn bits(&mut self) -> i32 {
        match self.below(3) {
            0 => self.pick(&[
                i32::MIN,
                i32::MIN + 1,
                i32::MAX,
                i32::MAX - 1,
                0,
                1,
                -1,
                1 << 16,
                -(1 << 16),
                32767 << 16,
                -(32767 << 16),
                1 << 30,
                -(1 << 30),
            ]),
            1 => (self.next() as i32) >> self.below(32),
            _ => self.next() as i32,
        }
    }

    /// Any `u16` bit pattern, biased to 0, 1.0 (Q15) and the top.
    pub fn u16_bits(&mut self) -> u16 {
        match self.below(3) {
            0 => self.pick(&[0, 1, 1 << 15, (1 << 15) - 1, u16::MAX]),
            _ => self.next() as u16,
        }
    }

    /// Any `Vec3`.
    pub fn vec3(&mut self) -> Vec3 {
        Vec3::from_bits(self.bits(), self.bits(), self.bits())
    }

    /// Any component within the mesh limit (±16384, both ends included).
    pub fn mesh_bits(&mut self) -> i32 {
        let l = COORDINATE_LIMIT;
        match self.below(4) {
            0 => self.pick(&[l, -l, l - 1, -l + 1, 0, 1, -1, 1 << 16, -(1 << 16)]),
            1 => ((self.next() as i32) >> self.below(32)).clamp(-l, l),
            _ => (self.below(2 * l as u64 + 1) as i64 - i64::from(l)) as i32,
        }
    }

    /// Any `Vec3` that `Mesh::new` accepts.
    pub fn mesh_vec3(&mut self) -> Vec3 {
        if self.chance(1, 16) {
            return Vec3::ZERO;
        }
        Vec3::from_bits(self.mesh_bits(), self.mesh_bits(), self.mesh_bits())
    }

    /// Any matrix: raw entries over the whole `i32` range, or (half the time) one of the
    /// constructors with arguments over their whole domain, or a product of those.
    pub fn mat4(&mut self) -> Mat4 {
        match self.below(4) {
            0 => Mat4 {
                m: [(); 4].map(|_| [(); 4].map(|_| self.bits())),
            },
            1 => self.constructor(),
            2 => {
                // Sparse: a few extreme entries in an identity.
                let mut m = Mat4::IDENTITY;
                for _ in 0..self.below(5) {
                    m.m[self.below(4) as usize][self.below(4) as usize] = self.bits();
                }
                m
            }
            _ => {
                let mut m = self.constructor();
                for _ in 0..self.below(6) {
                    m = m.mul(&self.constructor());
                }
                m
            }
        }
    }

    /// An `f32` over its domain: ordinary values, huge ones, zero, and the non-finite.
    pub fn f32(&mut self) -> f32 {
        match self.below(8) {
            0 => self.pick(&[
                0.0,
                -0.0,
                1.0,
                -1.0,
                32767.0,
                -32767.0,
                32768.0,
                f32::MAX,
                f32::MIN,
                f32::MIN_POSITIVE,
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::NAN,
            ]),
            1 => f32::from_bits(self.next() as u32),
            2 => (self.next() as i32) as f32 / 65536.0,
            _ => (self.below(2_000_001) as f32 - 1_000_000.0) / 1000.0,
        }
    }

    /// One of the matrix constructors with arguments over their domain.
    pub fn constructor(&mut self) -> Mat4 {
        let a: [f32; 16] = [(); 16].map(|_| self.f32());
        let [x, y, z] = [0, 1, 2].map(|_| self.f32());
        match self.below(8) {
            0 => Mat4::translate(self.vec3()),
            1 => Mat4::scale(self.vec3()),
            2 => Mat4::rotate(a[0], [x, y, z]),
            3 => Mat4::perspective(a[0], a[1], a[2], a[3]),
            4 => Mat4::frustum(a[0], a[1], a[2], a[3], a[4], a[5]),
            5 => Mat4::ortho(a[0], a[1], a[2], a[3], a[4], a[5]),
            6 => Mat4::look_at([a[0], a[1], a[2]], [a[3], a[4], a[5]], [x, y, z]),
            _ => Mat4::from_f32(
                [0, 1, 2, 3].map(|i| [a[4 * i], a[4 * i + 1], a[4 * i + 2], a[4 * i + 3]]),
            ),
        }
    }

    pub fn unit(&mut self) -> Unit {
        Unit::from_bits(self.u16_bits())
    }

    /// Any colour, channels above 1 included.
    pub fn rgb(&mut self) -> Rgb {
        Rgb::new(self.unit(), self.unit(), self.unit())
    }

    pub fn coeff(&mut self) -> Coeff {
        Coeff::from_bits(self.bits() as u32)
    }

    /// Any light.
    pub fn light(&mut self) -> Light {
        let position = if self.chance(1, 2) {
            LightPosition::Directional(self.vec3())
        } else {
            LightPosition::Positional(self.vec3())
        };
        let spot = self.chance(1, 2).then(|| Spot {
            direction: self.vec3(),
            exponent: self.next() as u8,
            cos_cutoff: self.unit(),
        });
        Light {
            position,
            ambient: self.rgb(),
            diffuse: self.rgb(),
            specular: self.rgb(),
            attenuation: Attenuation {
                constant: self.coeff(),
                linear: self.coeff(),
                quadratic: self.coeff(),
            },
            spot,
        }
    }

    /// Any light model.
    pub fn model(&mut self) -> LightModel {
        LightModel {
            global_ambient: self.rgb(),
            viewer: self.pick(&[Viewer::Infinite, Viewer::Local]),
            two_sided: self.chance(1, 2),
            specular: self.pick(&[Specular::Reflection, Specular::HalfVector]),
            clamp_attenuation: self.chance(1, 2),
            spot_on_directional: self.chance(1, 2),
        }
    }

    /// Any material.
    pub fn material(&mut self) -> Material {
        Material {
            emission: self.rgb(),
            ambient: self.rgb(),
            diffuse: self.rgb(),
            specular: self.rgb(),
            shininess: self.next() as u8,
        }
    }
}

/// The exact `a · b` of 16.16 matrices in 32 fractional bits.
pub fn exact_mul(a: &Mat4, b: &Mat4) -> [[i128; 4]; 4] {
    let mut m = [[0i128; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = (0..4)
                .map(|k| i128::from(a.m[i][k]) * i128::from(b.m[k][j]))
                .sum();
        }
    }
    m
}

/// A 32-fraction-bit value rounded to nearest 16.16 and saturated: the documented result of
/// every 16.16 product.
pub fn round_sat(v: i128) -> i32 {
    ((v + (1 << 15)) >> 16).clamp(i32::MIN.into(), i32::MAX.into()) as i32
}

/// `M · (v, w)` rounded and saturated, from exact `i128` sums.
pub fn exact_transform(m: &Mat4, v: Vec3, w: i128) -> [i32; 3] {
    let c = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()].map(i128::from);
    [0, 1, 2].map(|i| {
        let r = m.m[i].map(i128::from);
        round_sat(r[0] * c[0] + r[1] * c[1] + r[2] * c[2] + (r[3] << 16) * w)
    })
}
