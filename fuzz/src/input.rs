//! Fuzz input as a stream of choices: every byte string decodes to a valid test case, and an
//! exhausted input reads as zeros, so libFuzzer's mutations and the seeded tests' random
//! bytes explore the same domain.

use microshade::light::{
    Attenuation, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use microshade::math::{Coeff, Rgb, Scalar, Unit, Vec3};
use microshade::transform::Mat4;

/// Values at the edges of the stages' ranges (16.16 bits): zero, one step, one, the mesh
/// limit ±16384 and one step beyond, the largest `from_f32` value ±32767, and the extremes.
const EDGES: [i32; 16] = [
    0,
    1,
    -1,
    1 << 16,
    -(1 << 16),
    16384 << 16,
    -(16384 << 16),
    (16384 << 16) + 1,
    -(16384 << 16) - 1,
    32767 << 16,
    -(32767 << 16),
    i32::MAX,
    i32::MIN,
    i32::MIN + 1,
    1 << 30,
    -(1 << 30),
];

/// A reader of choices from fuzz bytes.
pub struct Input<'a> {
    data: &'a [u8],
    pos: usize,
    /// Only matrices whose products cannot reach the 64-bit limits: rotations, translations
    /// by at most 4, scalings by at most 1, the perspective camera, and `f32`s within ±1.
    pub bounded: bool,
}

impl<'a> Input<'a> {
    /// Reads `data` from its start, over the whole domain.
    pub fn new(data: &'a [u8]) -> Self {
        Input {
            data,
            pos: 0,
            bounded: false,
        }
    }

    /// Reads `data` from its start, with bounded matrices (see [`Input::bounded`]).
    pub fn new_bounded(data: &'a [u8]) -> Self {
        Input {
            bounded: true,
            ..Input::new(data)
        }
    }

    /// The next byte, 0 once the input is used up.
    pub fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// Whether every byte has been read.
    pub fn exhausted(&self) -> bool {
        self.pos >= self.data.len()
    }

    /// Little-endian `u16`.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }

    /// Little-endian `u32`.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    /// Any `i32`.
    pub fn i32(&mut self) -> i32 {
        self.u32() as i32
    }

    /// A coin.
    pub fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// A value in `0..n` (`n` ≥ 1), from one byte when `n` ≤ 256.
    pub fn below(&mut self, n: u32) -> u32 {
        if n <= 1 {
            return 0;
        }
        if n <= 256 {
            u32::from(self.byte()) % n
        } else {
            self.u32() % n
        }
    }

    /// A value in `lo..=hi`.
    pub fn range(&mut self, lo: u32, hi: u32) -> u32 {
        lo + self.below(hi - lo + 1)
    }

    /// Any 16.16 bit pattern, the whole `i32` range reachable: raw bits, an edge value, a small
    /// value with a fine fraction, or a whole number up to ±128.
    pub fn scalar_bits(&mut self) -> i32 {
        match self.byte() % 4 {
            0 => self.i32(),
            1 => EDGES[usize::from(self.byte()) % EDGES.len()],
            2 => i32::from(self.u16() as i16) << 3,
            _ => i32::from(self.byte() as i8) << 16,
        }
    }

    /// A [`Scalar`] from [`Input::scalar_bits`].
    pub fn scalar(&mut self) -> Scalar {
        Scalar::from_bits(self.scalar_bits())
    }

    /// Any `Vec3`.
    pub fn vec3(&mut self) -> Vec3 {
        Vec3::from_bits(self.scalar_bits(), self.scalar_bits(), self.scalar_bits())
    }

    /// A small vector (each component within ±4, fine steps): what lands on screen.
    pub fn small_vec3(&mut self) -> Vec3 {
        let c = |s: &mut Self| i32::from(s.u16() as i16) << 3;
        Vec3::from_bits(c(self), c(self), c(self))
    }

    /// Any `f32`, NaN and the infinities included: raw bits, an edge value, or a small value.
    pub fn f32(&mut self) -> f32 {
        const E: [f32; 16] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            1e-40,
            32767.0,
            32768.0,
            -32768.0,
            -32769.0,
            1e10,
            -1e10,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
        ];
        if self.bounded {
            return f32::from(self.u16() as i16) / 32768.0;
        }
        match self.byte() % 4 {
            0 => f32::from_bits(self.u32()),
            1 => E[usize::from(self.byte()) % E.len()],
            _ => f32::from(self.u16() as i16) / 4096.0,
        }
    }

    /// Three `f32`s.
    pub fn f32x3(&mut self) -> [f32; 3] {
        [self.f32(), self.f32(), self.f32()]
    }

    /// Any 1.15 colour channel, values above 1 included.
    pub fn unit(&mut self) -> Unit {
        Unit::from_bits(match self.byte() % 4 {
            0 => self.u16(),
            1 => [0, 1 << 15, u16::MAX, (1 << 15) + 1][usize::from(self.byte() & 3)],
            _ => self.u16() >> 1,
        })
    }

    /// Any colour.
    pub fn rgb(&mut self) -> Rgb {
        Rgb::new(self.unit(), self.unit(), self.unit())
    }

    /// Any attenuation coefficient.
    pub fn coeff(&mut self) -> Coeff {
        Coeff::from_bits(match self.byte() % 4 {
            0 => self.u32(),
            1 => [0, 1, 1 << 16, u32::MAX][usize::from(self.byte() & 3)],
            _ => u32::from(self.u16()),
        })
    }

    /// Any matrix, composed up to four deep: raw entries over the whole `i32` range, edge
    /// values, the identity, or the library's constructors from arbitrary `f32`s; half of the
    /// time (always if bounded) instead a product of the rotations, small translations and
    /// moderate scalings that keep a model in view.
    pub fn matrix(&mut self) -> Mat4 {
        let sane = self.bool() || self.bounded;
        let depth = 1 + self.below(4);
        let mut m = Mat4::IDENTITY;
        for _ in 0..depth {
            let f = if sane {
                self.sane_factor()
            } else {
                self.matrix_factor()
            };
            m = m.mul(&f);
        }
        m
    }

    fn sane_factor(&mut self) -> Mat4 {
        match self.byte() % 4 {
            0 => Mat4::IDENTITY,
            1 => Mat4::rotate(
                f32::from(self.byte()) * (360.0 / 256.0),
                [0; 3].map(|_: u8| f32::from(self.byte() as i8)),
            ),
            2 => Mat4::translate(self.small_vec3()),
            _ => {
                let up = if self.bounded { 3 } else { 5 };
                let s = Scalar::from_bits(1 << (14 + self.below(up)));
                Mat4::scale(Vec3::new(s, s, s))
            }
        }
    }

    /// A perspective camera three units back from the origin: field of view 20..=160°,
    /// near 0.1..1.1, far 2..257.
    pub fn camera(&mut self) -> Mat4 {
        Mat4::perspective(
            20.0 + f32::from(self.byte()) * 140.0 / 255.0,
            0.5 + f32::from(self.byte()) / 128.0,
            0.1 + f32::from(self.byte()) / 256.0,
            2.0 + f32::from(self.byte()),
        )
        .mul(&Mat4::translate(Vec3::from_bits(0, 0, -(3 << 16))))
    }

    fn matrix_factor(&mut self) -> Mat4 {
        match self.byte() % 10 {
            0 => {
                let mut m = Mat4::IDENTITY;
                for r in m.m.iter_mut() {
                    for e in r.iter_mut() {
                        *e = self.scalar_bits();
                    }
                }
                m
            }
            1 => Mat4::IDENTITY,
            2 => Mat4::translate(self.vec3()),
            3 => Mat4::scale(self.vec3()),
            4 => Mat4::rotate(self.f32(), self.f32x3()),
            5 => Mat4::frustum(
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
            ),
            6 => Mat4::ortho(
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
                self.f32(),
            ),
            7 => Mat4::look_at(self.f32x3(), self.f32x3(), self.f32x3()),
            8 => Mat4::translate(self.small_vec3()),
            _ => self.camera(),
        }
    }

    /// A directional light without a spot cone (what quadratic Phong evaluates).
    pub fn plain_light(&mut self) -> Light {
        Light {
            position: LightPosition::Directional(self.vec3()),
            spot: None,
            ..self.light()
        }
    }

    /// Any light: either kind, any position or direction, colours, attenuation and spot.
    pub fn light(&mut self) -> Light {
        let position = if self.bool() {
            LightPosition::Directional(self.vec3())
        } else {
            LightPosition::Positional(self.vec3())
        };
        let spot = self.bool().then(|| Spot {
            direction: self.vec3(),
            exponent: self.byte(),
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
    pub fn light_model(&mut self) -> LightModel {
        LightModel {
            global_ambient: self.rgb(),
            viewer: if self.bool() {
                Viewer::Local
            } else {
                Viewer::Infinite
            },
            two_sided: self.bool(),
            specular: if self.bool() {
                Specular::HalfVector
            } else {
                Specular::Reflection
            },
            clamp_attenuation: self.bool(),
            spot_on_directional: self.bool(),
        }
    }

    /// Any material.
    pub fn material(&mut self) -> Material {
        Material {
            emission: self.rgb(),
            ambient: self.rgb(),
            diffuse: self.rgb(),
            specular: self.rgb(),
            shininess: self.byte(),
        }
    }
}
