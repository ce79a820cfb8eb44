//! Shared helpers for the integration tests: a seeded generator and the bridge from
//! microshade's fixed-point scene types to the f64 reference's plain ones.
#![allow(dead_code)]

use microshade::light::{Facing, Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade_ref as reference;

/// SplitMix64: small, seedable, good enough for test inputs.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.f() < p
    }
    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.1 && l <= 1.0 {
                return [v[0] / l, v[1] / l, v[2] / l];
            }
        }
    }
}

pub fn v3(v: [f64; 3]) -> Vec3 {
    Vec3::from_f32(v[0] as f32, v[1] as f32, v[2] as f32).expect("test vector in range")
}

pub fn rgb(c: [f64; 3]) -> Rgb {
    Rgb::from_f32(c[0] as f32, c[1] as f32, c[2] as f32).expect("test colour")
}

pub fn f(v: Vec3) -> [f64; 3] {
    [v.x.to_num(), v.y.to_num(), v.z.to_num()]
}

pub fn fc(c: Rgb) -> [f64; 3] {
    let c = c.to_f32();
    [c[0] as f64, c[1] as f64, c[2] as f64]
}

pub use microshade_scenes::{ref_light, ref_material, ref_model};

/// The margin by which the reference's two discontinuous tests are biased when the result
/// lies on the other side of a boundary within the fixed-point precision: an angle (radians,
/// 0.0057°), so that at a 2° cutoff it is a ninth of one Q15 step of the cosine (a cosine
/// margin of 2·10⁻⁴ was 0.33° there and let a cone 4 steps wider pass).
pub const BOUNDARY_MARGIN: f64 = 1e-4;

/// One point evaluated both ways.
pub struct Compared {
    pub fixed: [u8; 3],
    /// The reference at bias 0.
    pub exact: [u8; 3],
    /// The reference the result is judged against: at bias 0, or biased where that is closer.
    pub matched: [u8; 3],
    /// Largest per-channel difference against the closest of the biased references.
    pub err: u8,
    /// Largest per-channel difference against the unbiased reference.
    pub err_unbiased: u8,
}

pub fn max_diff(a: [u8; 3], b: [u8; 3]) -> u8 {
    (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0)
}

pub fn compare(
    model: &LightModel,
    lights: &[Light],
    material: &Material,
    p: Vec3,
    n: Vec3,
    facing: Facing,
) -> Compared {
    let lighting: Lighting = Lighting::new(model, lights, material).expect("prepare");
    let fixed = lighting.shade(p, n, facing).to_rgb888();
    let rm = ref_model(model);
    let rl: Vec<_> = lights.iter().map(ref_light).collect();
    let rmat = ref_material(material);
    let back = facing == Facing::Back;
    let at = |bias| reference::to_u8(reference::shade(&rm, &rl, &rmat, f(p), f(n), back, bias));
    let exact = at(0.0);
    let err_unbiased = max_diff(fixed, exact);
    let mut matched = exact;
    if err_unbiased > 1 {
        for bias in [BOUNDARY_MARGIN, -BOUNDARY_MARGIN] {
            let r = at(bias);
            if max_diff(fixed, r) < max_diff(fixed, matched) {
                matched = r;
            }
        }
    }
    let err = max_diff(fixed, matched);
    Compared {
        fixed,
        exact,
        matched,
        err,
        err_unbiased,
    }
}

/// The benchmark scene S1's lighting (`../shared/bench/S1.md`): one directional light from
/// (1, 1, 1), OpenGL's light model, a red-brown material with a grey highlight.
pub fn s1_lighting() -> Lighting {
    let kd = Rgb::from_f32(0.8, 0.3, 0.2).unwrap();
    let material = Material {
        emission: Rgb::BLACK,
        ambient: kd,
        diffuse: kd,
        specular: Rgb::from_f32(0.5, 0.5, 0.5).unwrap(),
        shininess: 32,
    };
    let light = Light::directional(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16));
    Lighting::new(&LightModel::opengl(), &[light], &material).unwrap()
}

/// The library's unit UV sphere of 32 × 16 segments: positions (which, on a unit sphere, are
/// also its normals) and triangles.
pub fn sphere_32x16() -> (Vec<Vec3>, Vec<[u16; 3]>) {
    use microshade::geometry::shapes;
    let size = shapes::uv_sphere_size(32, 16).unwrap();
    let mut positions = vec![Vec3::ZERO; size.vertices];
    let mut normals = vec![Vec3::ZERO; size.vertices];
    let mut triangles = vec![[0u16; 3]; size.triangles];
    shapes::uv_sphere(1.0, 32, 16, &mut positions, &mut normals, &mut triangles).unwrap();
    (positions, triangles)
}
