//! The vertex stage: 4 × 4 fixed-point matrices (OpenGL conventions: column vectors, the eye
//! looking down −z), eye-space positions and normals, clip coordinates.
//!
//! Matrix entries are 16.16. Products are accumulated exactly per vertex (64-bit products:
//! cheap on the M4, built from 32-bit ones on the M0, and done once per vertex, not per pixel)
//! and rounded once.
//!
//! Domain: every function here accepts every value of its argument types. Sums of products
//! that could leave `i64` (a row times a vector when entries and coordinates both come near
//! ±32768) are accumulated wider (`math::Wide`), so the exact value is always known; results
//! in 16.16 are then rounded and saturated to the 16.16 range, and clip coordinates, which
//! are `i64`, need no saturation at all.

// `!(x > 0.0)` is meant: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(test)]
use crate::math::mul_wide_split;
use crate::math::{dot3, mul_wide, normalize, row_point, Scalar, Vec3, Wide, SLOW_MUL64, V3};

/// A 4 × 4 matrix of 16.16 entries, `m[row][col]`, acting on column vectors.
///
/// Any entries are accepted (the whole `i32` range of each), by every operation. Products
/// ([`Mat4::mul`], [`Mat4::transform_point`], [`Mat4::transform_direction`]) are computed
/// exactly, then rounded to nearest 16.16 and **saturated**: an entry or component whose exact
/// value lies beyond the 16.16 range (about ±32768) becomes `i32::MAX` or `i32::MIN` bits, so
/// a chain of large scales ends at the range's edge rather than wrapping around.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mat4 {
    /// Rows of 16.16 bit patterns (1.0 = 65536).
    pub m: [[i32; 4]; 4],
}

const ONE16: i32 = 1 << 16;

const fn to_bits(v: f32) -> i32 {
    // Saturating: callers' documented range is ±32767.
    let v = (v * 65536.0).clamp(-2_147_483_520.0, 2_147_483_520.0);
    if v.is_nan() {
        0
    } else if v >= 0.0 {
        (v + 0.5) as i32
    } else {
        (v - 0.5) as i32
    }
}

/// `sin` and `cos` of `x` radians in `f32`, to about 1e-7: a Taylor polynomial after reduction to
/// [−π/4, π/4] (micromath's 2·10⁻³ would misplace vertices by a pixel on a 240-pixel screen).
pub const fn sin_cos(x: f32) -> (f32, f32) {
    use core::f32::consts::FRAC_PI_2;
    if !x.is_finite() {
        return (0.0, 1.0);
    }
    let q = (x / FRAC_PI_2 + if x >= 0.0 { 0.5 } else { -0.5 }) as i64;
    // Reduce in two parts for precision.
    let r = (x - q as f32 * 1.570_796_4) + q as f32 * 4.371_139e-8;
    let r2 = r * r;
    let s = r * (1.0 - r2 / 6.0 * (1.0 - r2 / 20.0 * (1.0 - r2 / 42.0 * (1.0 - r2 / 72.0))));
    let c = 1.0 - r2 / 2.0 * (1.0 - r2 / 12.0 * (1.0 - r2 / 30.0 * (1.0 - r2 / 56.0)));
    match q.rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Mat4 {
    /// The identity.
    pub const IDENTITY: Mat4 = Mat4 {
        m: [
            [ONE16, 0, 0, 0],
            [0, ONE16, 0, 0],
            [0, 0, ONE16, 0],
            [0, 0, 0, ONE16],
        ],
    };

    /// From `f32` rows (saturating at ±32767; NaN becomes 0).
    pub const fn from_f32(rows: [[f32; 4]; 4]) -> Mat4 {
        let mut m = [[0; 4]; 4];
        let mut k = 0;
        while k < 16 {
            m[k / 4][k % 4] = to_bits(rows[k / 4][k % 4]);
            k += 1;
        }
        Mat4 { m }
    }

    /// The entries as `f32` rows.
    pub fn to_f32(&self) -> [[f32; 4]; 4] {
        self.m.map(|r| r.map(|v| v as f32 / 65536.0))
    }

    /// `self · o`, exact, then rounded to 16.16 and saturated (see [`Mat4`]).
    pub fn mul(&self, o: &Mat4) -> Mat4 {
        let mut m = [[0i32; 4]; 4];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                let mut w = Wide::new(1 << 15);
                for k in 0..4 {
                    w = w.mac(self.m[i][k], o.m[k][j]);
                }
                *e = w.shr16_sat();
            }
        }
        Mat4 { m }
    }

    /// Translation (`glTranslate`).
    pub fn translate(v: Vec3) -> Mat4 {
        let mut t = Mat4::IDENTITY;
        t.m[0][3] = v.x.to_bits();
        t.m[1][3] = v.y.to_bits();
        t.m[2][3] = v.z.to_bits();
        t
    }

    /// Scaling (`glScale`).
    pub fn scale(v: Vec3) -> Mat4 {
        let mut t = Mat4::IDENTITY;
        t.m[0][0] = v.x.to_bits();
        t.m[1][1] = v.y.to_bits();
        t.m[2][2] = v.z.to_bits();
        t
    }

    /// Rotation by `degrees` about `axis` (`glRotate`; the axis need not be unit, a zero axis
    /// gives the identity).
    pub fn rotate(degrees: f32, axis: [f32; 3]) -> Mat4 {
        let l = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt_approx();
        if !(l > 0.0) || !degrees.is_finite() {
            return Mat4::IDENTITY;
        }
        let (x, y, z) = (axis[0] / l, axis[1] / l, axis[2] / l);
        let (s, c) = sin_cos(degrees * (core::f32::consts::PI / 180.0));
        let t = 1.0 - c;
        Mat4::from_f32([
            [x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0],
            [y * x * t + z * s, y * y * t + c, y * z * t - x * s, 0.0],
            [z * x * t - y * s, z * y * t + x * s, z * z * t + c, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    /// Perspective projection (`gluPerspective`): vertical field of view in degrees, aspect
    /// width/height, near and far distances (positive). Degenerate inputs give the identity.
    /// A `const fn` (as are [`Mat4::frustum`] and [`Mat4::ortho`]): a fixed projection can be
    /// a constant, and a firmware then links none of this `f32` code.
    pub const fn perspective(fovy: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
        let (s, c) = sin_cos(fovy * (core::f32::consts::PI / 360.0));
        if !(s > 0.0) || !(aspect > 0.0) || !(near > 0.0) || !(far > near) {
            return Mat4::IDENTITY;
        }
        let f = c / s;
        let d = near - far;
        Mat4::from_f32([
            [f / aspect, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0],
            [0.0, 0.0, (far + near) / d, 2.0 * far * near / d],
            [0.0, 0.0, -1.0, 0.0],
        ])
    }

    /// Perspective frustum (`glFrustum`).
    pub const fn frustum(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
        if r == l || t == b || !(n > 0.0) || !(f > n) {
            return Mat4::IDENTITY;
        }
        Mat4::from_f32([
            [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
            [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
            [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
            [0.0, 0.0, -1.0, 0.0],
        ])
    }

    /// Orthographic projection (`glOrtho`).
    pub const fn ortho(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
        if r == l || t == b || f == n {
            return Mat4::IDENTITY;
        }
        Mat4::from_f32([
            [2.0 / (r - l), 0.0, 0.0, -(r + l) / (r - l)],
            [0.0, 2.0 / (t - b), 0.0, -(t + b) / (t - b)],
            [0.0, 0.0, -2.0 / (f - n), -(f + n) / (f - n)],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    /// Viewing transform (`gluLookAt`).
    pub fn look_at(eye: [f32; 3], center: [f32; 3], up: [f32; 3]) -> Mat4 {
        let sub = |a: [f32; 3], b: [f32; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let cross = |a: [f32; 3], b: [f32; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let norm = |a: [f32; 3]| {
            let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt_approx();
            if l > 0.0 {
                [a[0] / l, a[1] / l, a[2] / l]
            } else {
                [0.0; 3]
            }
        };
        let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let f = norm(sub(center, eye));
        let s = norm(cross(f, up));
        let u = cross(s, f);
        Mat4::from_f32([
            [s[0], s[1], s[2], -dot(s, eye)],
            [u[0], u[1], u[2], -dot(u, eye)],
            [-f[0], -f[1], -f[2], dot(f, eye)],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    /// `M · (v, 1)`: the transformed point (the `w` row is ignored), exact, then rounded to
    /// 16.16 and saturated.
    pub fn transform_point(&self, v: Vec3) -> Vec3 {
        let e = self.eye_point(v.bits());
        Vec3::from_bits(e.x, e.y, e.z)
    }

    /// `M · (v, 0)`: the transformed direction (upper 3 × 3 only), exact, then rounded to
    /// 16.16 and saturated.
    pub fn transform_direction(&self, v: Vec3) -> Vec3 {
        let v = v.bits();
        let row = |r: &[i32; 4]| {
            Wide::new(1 << 15)
                .mac(r[0], v.x)
                .mac(r[1], v.y)
                .mac(r[2], v.z)
                .shr16_sat()
        };
        Vec3::from_bits(row(&self.m[0]), row(&self.m[1]), row(&self.m[2]))
    }

    /// The eye-space position of a model-space point: the first three rows of `M · (v, 1)`,
    /// rounded to 16.16 and saturated, as [`Mat4::transform_point`] (for any matrix and point;
    /// points within ±16384, such as mesh vertices, take plain 64-bit sums).
    #[inline(always)]
    pub(crate) fn eye_point(&self, v: V3) -> V3 {
        let row = |r: &[i32; 4]| sat32(row_point(r, v));
        V3::new(row(&self.m[0]), row(&self.m[1]), row(&self.m[2]))
    }

    /// Whether the upper 3 × 3 is the identity (the matrix only translates), decided once
    /// per mesh so that the per-vertex code skips nine products that would give `p·2^16`.
    pub(crate) fn is_translation(&self) -> bool {
        let m = &self.m;
        (0..3).all(|i| (0..3).all(|j| m[i][j] == if i == j { ONE16 } else { 0 }))
    }

    /// Whether the matrix has the shape of [`Mat4::perspective`] (and of a centred
    /// [`Mat4::frustum`]): `x` and `y` scaled, `z` mapped affinely, `w = −z`. Four of sixteen
    /// products remain, and `w` needs none.
    pub(crate) fn is_perspective(&self) -> bool {
        let m = &self.m;
        m[0][1] == 0
            && m[0][2] == 0
            && m[0][3] == 0
            && m[1][0] == 0
            && m[1][2] == 0
            && m[1][3] == 0
            && m[2][0] == 0
            && m[2][1] == 0
            && m[3] == [0, 0, -ONE16, 0]
    }

    /// Clip coordinates of an eye-space point through a matrix for which
    /// [`Mat4::is_perspective`] holds: the general product's value with the zero terms left out
    /// (`w = (−2^16·z + 2^15) >> 16 = −z` exactly). One product per row cannot overflow:
    /// at most 2⁶² + 2⁴⁷ + 2¹⁵ < 2⁶³ for any matrix and any `e`.
    #[inline(always)]
    pub(crate) fn perspective_clip(&self, e: V3) -> [i64; 4] {
        let m = &self.m;
        let h = 1 << 15;
        [
            (mul_wide(m[0][0], e.x) + h) >> 16,
            (mul_wide(m[1][1], e.y) + h) >> 16,
            (mul_wide(m[2][2], e.z) + (i64::from(m[2][3]) << 16) + h) >> 16,
            -i64::from(e.z),
        ]
    }

    /// [`Mat4::perspective_clip`] in 32-bit operations, for points with every component in
    /// `[−bound, bound)` ([`VertexPlan::clip32`]; `None` outside, and always for `bound = 0`),
    /// where 64-bit products are calls. With `m = mh·2^16 + ml` and `e = eh·2^16 + el`
    /// (`ml`, `el` in `[0, 2^16)`), `(m·e + 2^15) >> 16 = mh·e + ml·eh + ((ml·el + 2^15) >> 16)`
    /// exactly (the first two terms are whole multiples of 2^16), the last term's sum below
    /// 2^32: three 32-bit products. Evaluated with wrapping, the sum is exact whenever the
    /// value fits `i32`, which `bound` guarantees for every row.
    #[inline(always)]
    pub(crate) fn perspective_clip32(&self, e: V3, bound: u32) -> Option<[i32; 4]> {
        let o = |c: i32| (c as u32).wrapping_add(bound);
        // bound = 0: every unsigned value is ≥ 0, so None.
        if (o(e.x) | o(e.y) | o(e.z)) >= bound.wrapping_mul(2) {
            return None;
        }
        let m = &self.m;
        let round16 = |m: i32, e: i32| {
            let (mh, ml) = (m >> 16, (m & 0xFFFF) as u32);
            let (eh, el) = (e >> 16, (e & 0xFFFF) as u32);
            mh.wrapping_mul(e)
                .wrapping_add((ml as i32).wrapping_mul(eh))
                .wrapping_add(((ml * el + (1 << 15)) >> 16) as i32)
        };
        Some([
            round16(m[0][0], e.x),
            round16(m[1][1], e.y),
            round16(m[2][2], e.z).wrapping_add(m[2][3]),
            e.z.wrapping_neg(),
        ])
    }

    /// The matrix that maps normals: the cofactor matrix of the upper 3 × 3 (the inverse
    /// transpose times the determinant; normals are renormalized, so the factor does not
    /// matter, and no division is needed). Rows scaled so the largest entry fits 16.16.
    // Out of line: a set-up step per model-view, kept out of its callers' frames (inlined
    // into a firmware's one caller it was 98 bytes more in the gouraud probe).
    #[inline(never)]
    pub fn normal_matrix(&self) -> NormalMatrix {
        // One loop over the nine cofactors, the largest magnitude kept as they come: made
        // once per model-view change, it is kept small rather than unrolled (638 bytes on the
        // M0 as iterator chains, which the probes all link).
        const NEXT: [usize; 5] = [1, 2, 0, 1, 2];
        let a = |i: usize, j: usize| i64::from(self.m[i][j]);
        let mut c = [0i64; 9];
        let mut max = 0u64;
        for (k, e) in c.iter_mut().enumerate() {
            let (i, j) = (k / 3, k % 3);
            let (i1, i2, j1, j2) = (NEXT[i], NEXT[i + 1], NEXT[j], NEXT[j + 1]);
            *e = a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1);
            max = max.max(e.unsigned_abs());
        }
        // Scale so the largest entry lies in [2^29, 2^30): products with Q15 normals fit i64
        // comfortably and the result keeps 30 bits.
        let mut shift = 0i32;
        if max > 0 {
            let bits = 64 - max.leading_zeros() as i32;
            shift = bits - 30;
        }
        let mut m = [[0i32; 3]; 3];
        for (k, v) in c.into_iter().enumerate() {
            m[k / 3][k % 3] = if shift >= 0 {
                (v >> shift) as i32
            } else {
                (v << -shift) as i32
            };
        }
        let identity = m == [[1 << 29, 0, 0], [0, 1 << 29, 0], [0, 0, 1 << 29]];
        NormalMatrix { m, identity }
    }
}

/// The shapes of the model-view and projection matrices, found once per mesh: each shape's
/// arithmetic gives the general product's exact value with the products by zero (and by one)
/// left out.
#[derive(Clone, Copy, Debug)]
pub(crate) struct VertexPlan {
    /// [`Mat4::is_translation`] of the model-view matrix.
    pub translation: bool,
    /// [`Mat4::is_perspective`] of the projection matrix.
    pub perspective: bool,
    /// A power of two below which every eye coordinate gives clip coordinates within `i32`
    /// through a projection of that shape (the domain of [`Mat4::perspective_clip32`]); 0
    /// where there is none or where 64-bit products are cheap.
    pub clip32: u32,
}

impl VertexPlan {
    /// Every product computed.
    pub const GENERAL: VertexPlan = VertexPlan {
        translation: false,
        perspective: false,
        clip32: 0,
    };

    pub fn new(modelview: &Mat4, projection: &Mat4) -> VertexPlan {
        let perspective = projection.is_perspective();
        VertexPlan {
            translation: modelview.is_translation(),
            perspective,
            clip32: if perspective && SLOW_MUL64 {
                clip32_bound(projection)
            } else {
                0
            },
        }
    }
}

/// The largest `2^k` (k ≤ 30) such that for `|e| ≤ 2^k` each row of a perspective-shaped
/// `p` gives `|round16(m·e) + t| < 2^31`: `|m|·2^k/2^16 + 1 + |t| < 2^31` (0 if none).
///
/// The condition is monotone in `|m|` and in `k`, so only the largest `|m|` = `mm` is tested,
/// as `mm·2^k < (2^31 − 1 − |t|)·2^16` (the same for an integer bound): one short loop, made
/// once per mesh (as a search over `k` of a test over the rows it was about 200 bytes on the
/// M0, inline in every vertex stage).
fn clip32_bound(p: &Mat4) -> u32 {
    let mm = [p.m[0][0], p.m[1][1], p.m[2][2]]
        .iter()
        .fold(0, |a, &v| a.max(i64::from(v).abs()));
    let r = (1i64 << 31) - 1 - i64::from(p.m[2][3]).abs();
    if r <= 0 {
        return 0;
    }
    // mm ≤ 2^31: mm·2^30 < 2^62; r·2^16 < 2^47.
    let mut k = 30;
    while k > 0 && mm << k >= r << 16 {
        k -= 1;
    }
    if k == 0 {
        0
    } else {
        1 << k
    }
}

/// Maps model-space normals to eye space (see [`Mat4::normal_matrix`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NormalMatrix {
    m: [[i32; 3]; 3],
    /// `m` is `2^29·I` (the normal matrix of any model-view matrix whose upper 3 × 3 is the
    /// identity): the products are shifts.
    identity: bool,
}

impl NormalMatrix {
    /// The normal matrix of [`Mat4::IDENTITY`] (and of every translation).
    pub(crate) const IDENTITY: NormalMatrix = NormalMatrix {
        m: [[1 << 29, 0, 0], [0, 1 << 29, 0], [0, 0, 1 << 29]],
        identity: true,
    };

    /// The eye-space unit normal (Q15 internally) of a model-space normal of any length.
    /// Inline for the identity, which is a normalization alone; the products out of line, and
    /// one normalization after either (inlined into the product it was linked twice, 330 bytes
    /// more on the M0).
    #[inline(always)]
    pub(crate) fn apply(&self, n: V3) -> V3 {
        let v = if self.identity {
            // r = n·2^29 and s = max(bitlen(max|n|) − 2, 0) below: r >> s is n shifted left by
            // 29 − s ≥ 0, unless a component is i32::MIN (then s = 30: n >> 1). normalize()
            // brings its input to the same 15-bit range whatever power of two scales it, with
            // the same rounding, so the left shift may be left out.
            let min = |c: i32| c == i32::MIN;
            if min(n.x) || min(n.y) || min(n.z) {
                V3::new(n.x >> 1, n.y >> 1, n.z >> 1)
            } else {
                n
            }
        } else {
            self.product(n)
        };
        normalize(v)
    }

    /// The product with a normal, brought to 31 bits for [`normalize`] (which keeps only the
    /// direction).
    #[inline(never)]
    fn product(&self, n: V3) -> V3 {
        // Entries below 2^30 (see `normal_matrix`): each row's sum fits i64.
        let r = self.m.map(|r| dot3(r, n));
        let max = r.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let bits = 64 - max.leading_zeros() as i32;
        let s = (bits - 31).max(0);
        V3::new((r[0] >> s) as i32, (r[1] >> s) as i32, (r[2] >> s) as i32)
    }

    /// The eye-space unit normal as a [`Vec3`] (for tests and host tools).
    pub fn transform(&self, n: Vec3) -> Vec3 {
        let u = self.apply(n.bits());
        Vec3::new(
            Scalar::from_bits(u.x << 1),
            Scalar::from_bits(u.y << 1),
            Scalar::from_bits(u.z << 1),
        )
    }
}

/// `v` saturated to `i32`.
pub(crate) fn sat32(v: i64) -> i32 {
    v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

/// `sqrt` for the few setup computations done in `f32` (a Newton-refined bit trick, relative
/// error about 1e-7; `core` has no `f32::sqrt` in `no_std`).
pub(crate) trait SqrtApprox {
    fn sqrt_approx(self) -> f32;
}

impl SqrtApprox for f32 {
    fn sqrt_approx(self) -> f32 {
        if !(self > 0.0) || !self.is_finite() {
            return if self == f32::INFINITY { self } else { 0.0 };
        }
        let mut y = f32::from_bits(0x1fbd_1df5 + (self.to_bits() >> 1));
        for _ in 0..3 {
            y = 0.5 * (y + self / y);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A projection made in a `const` is the one made at run time, bit for bit (the probes and
    /// firmware with a fixed projection rely on it).
    #[test]
    fn const_projections_equal_run_time_ones() {
        const P: Mat4 = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
        const F: Mat4 = Mat4::frustum(-1.0, 2.0, -0.5, 0.75, 0.5, 40.0);
        const O: Mat4 = Mat4::ortho(-3.0, 3.0, -2.0, 2.5, -1.0, 9.0);
        let bb = core::hint::black_box;
        assert_eq!(P, Mat4::perspective(bb(45.0), bb(1.0), bb(1.0), bb(10.0)));
        assert_eq!(F, Mat4::frustum(bb(-1.0), 2.0, -0.5, 0.75, 0.5, 40.0));
        assert_eq!(O, Mat4::ortho(bb(-3.0), 3.0, -2.0, 2.5, -1.0, 9.0));
        // gluPerspective's entries for S1, to the 16.16 step: f = cot(22.5°) = 2.414 214.
        let f = 2.414_213_5f64;
        let want = [f, f, -11.0 / 9.0, -20.0 / 9.0, -1.0];
        let got = [P.m[0][0], P.m[1][1], P.m[2][2], P.m[2][3], P.m[3][2]];
        for (g, w) in got.iter().zip(want) {
            assert!(
                (f64::from(*g) / 65536.0 - w).abs() < 1.0 / 65536.0,
                "{g} {w}"
            );
        }
    }

    /// The projections are the OpenGL matrices (gluPerspective, glFrustum, glOrtho), every
    /// entry to the 16.16 step against the formulas in f64, for arguments where no factor is
    /// 1 and no sum equals a difference: near planes other than 1, aspects other than 1, windows
    /// off centre on both axes with neither edge at 0, reversed ones, and a far plane before
    /// the near one for `ortho` (which allows it). With `n = 1` or `l = 0`, `2n/(r − l)` and
    /// `2/(n(r − l))`, or `(r + l)` and `(r − l)`, are the same number.
    #[test]
    fn projections_are_the_opengl_matrices() {
        let check = |got: Mat4, want: [[f64; 4]; 4], what: &dyn core::fmt::Debug| {
            for (i, (row, want)) in got.m.iter().zip(want).enumerate() {
                for (j, (&e, w)) in row.iter().zip(want).enumerate() {
                    let g = f64::from(e) / 65536.0;
                    assert!(
                        (g - w).abs() <= 1.0 / 65536.0,
                        "{what:?}: entry {i},{j}: {g} vs {w}"
                    );
                }
            }
        };
        for (fovy, aspect, n, f) in [
            (60.0f32, 0.75f32, 0.5f32, 40.0f32),
            (90.0, 2.0, 3.0, 7.5),
            (120.0, 1.25, 0.25, 100.0),
            (30.0, 0.5, 2.0, 2.5),
        ] {
            let [a, n, f] = [aspect, n, f].map(f64::from);
            let c = 1.0 / (f64::from(fovy).to_radians() / 2.0).tan();
            let want = [
                [c / a, 0.0, 0.0, 0.0],
                [0.0, c, 0.0, 0.0],
                [0.0, 0.0, (f + n) / (n - f), 2.0 * f * n / (n - f)],
                [0.0, 0.0, -1.0, 0.0],
            ];
            let p = Mat4::perspective(fovy, aspect, n as f32, f as f32);
            check(p, want, &(fovy, aspect, n, f));
        }
        for args in [
            [-1.0f32, 2.0, -0.5, 0.75, 0.5, 40.0],
            [-3.0, 1.0, 2.0, 5.0, 2.5, 6.0],
            [1.5, -0.5, -2.0, -1.0, 4.0, 12.0],
        ] {
            let [l, r, b, t, n, f] = args.map(f64::from);
            let want = [
                [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
                [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
                [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
                [0.0, 0.0, -1.0, 0.0],
            ];
            let [l, r, b, t, n, f] = args;
            check(Mat4::frustum(l, r, b, t, n, f), want, &args);
        }
        for args in [
            [-3.0f32, 5.0, 1.0, 4.0, -1.0, 9.0],
            [2.0, 10.0, -6.0, -1.0, 0.5, 3.0],
            [0.5, -4.0, 3.0, -2.0, 5.0, -5.0],
        ] {
            let [l, r, b, t, n, f] = args.map(f64::from);
            let want = [
                [2.0 / (r - l), 0.0, 0.0, -(r + l) / (r - l)],
                [0.0, 2.0 / (t - b), 0.0, -(t + b) / (t - b)],
                [0.0, 0.0, -2.0 / (f - n), -(f + n) / (f - n)],
                [0.0, 0.0, 0.0, 1.0],
            ];
            let [l, r, b, t, n, f] = args;
            check(Mat4::ortho(l, r, b, t, n, f), want, &args);
        }
    }

    /// `look_at` is gluLookAt, entry by entry to two 16.16 steps against the f64 formula, for
    /// up vectors off every axis (with `up = (0, 1, 0)` the side vector's `y` is 0, and with
    /// it the cross products' terms that a wrong sign would change).
    #[test]
    fn look_at_is_glu_look_at() {
        for (eye, center, up) in [
            ([1.0f32, 2.0, 5.0], [0.0f32, 0.5, 0.0], [0.3f32, 1.0, -0.2]),
            ([-4.0, 1.5, -2.0], [3.0, -1.0, 0.5], [0.5, -0.7, 1.1]),
            ([0.25, -3.0, 2.0], [-1.0, 2.0, -2.5], [-1.0, 0.2, 0.4]),
        ] {
            let [e, c, u] = [eye, center, up].map(|v| v.map(f64::from));
            let cross = |a: [f64; 3], b: [f64; 3]| {
                [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ]
            };
            let unit = |a: [f64; 3]| {
                let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                a.map(|c| c / l)
            };
            let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            let f = unit([c[0] - e[0], c[1] - e[1], c[2] - e[2]]);
            let s = unit(cross(f, u));
            let u = cross(s, f);
            let want = [
                [s[0], s[1], s[2], -dot(s, e)],
                [u[0], u[1], u[2], -dot(u, e)],
                [-f[0], -f[1], -f[2], dot(f, e)],
                [0.0, 0.0, 0.0, 1.0],
            ];
            let got = Mat4::look_at(eye, center, up);
            for (row, want) in got.m.iter().zip(want) {
                for (&g, w) in row.iter().zip(want) {
                    let g = f64::from(g) / 65536.0;
                    assert!(
                        (g - w).abs() <= 2.0 / 65536.0,
                        "{eye:?} {center:?} {up:?}: {g} {w}"
                    );
                }
            }
        }
    }

    /// A view direction or side vector too short to normalize in `f32` (its squared length
    /// underflows to 0, the vector does not) gives zero rows, as a zero one does: the
    /// rotation's entries stay within ±1 for any arguments, never `1/0` saturated to ±32768.
    #[test]
    fn look_at_rows_are_unit_or_zero_for_tiny_vectors() {
        let one = 1 << 16;
        for (eye, center, up) in [
            (
                [0.0f32, 0.0, 0.0],
                [1e-30f32, -1e-30, 0.0],
                [0.0f32, 1.0, 0.0],
            ),
            ([0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1e-30, 1e-30, 0.0]),
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ] {
            let m = Mat4::look_at(eye, center, up);
            for row in &m.m[..3] {
                for &e in &row[..3] {
                    assert!(
                        (-one..=one).contains(&e),
                        "{eye:?} {center:?} {up:?}: {m:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn sin_cos_accuracy() {
        let mut worst = 0f64;
        for i in -4000..4000 {
            let x = i as f32 * 0.0025;
            let (s, c) = sin_cos(x);
            worst = worst
                .max((s as f64 - (x as f64).sin()).abs())
                .max((c as f64 - (x as f64).cos()).abs());
        }
        assert!(worst < 5e-7, "{worst}");
    }

    #[test]
    fn sqrt_accuracy() {
        for v in [1e-6f32, 0.5, 2.0, 9.0, 12345.0, 1e9] {
            let r = v.sqrt_approx() as f64;
            assert!((r / (v as f64).sqrt() - 1.0).abs() < 1e-6, "{v}");
        }
        assert_eq!(0f32.sqrt_approx(), 0.0);
        assert_eq!((-1f32).sqrt_approx(), 0.0);
    }

    #[test]
    fn normal_matrix_of_nonuniform_scale() {
        // Scale (2, 1, 1) maps the plane x + y = c to x/2 + y = c, whose normal is
        // (0.5, 1, 0) normalized.
        let m = Mat4::scale(Vec3::from_f32(2.0, 1.0, 1.0).unwrap());
        let n = m
            .normal_matrix()
            .apply(Vec3::from_f32(1.0, 1.0, 0.0).unwrap().bits());
        let want = [0.5f64 / 1.25f64.sqrt(), 1.0 / 1.25f64.sqrt(), 0.0];
        let got = [n.x, n.y, n.z].map(|c| c as f64 / 32768.0);
        for i in 0..3 {
            assert!((got[i] - want[i]).abs() < 1e-4, "{got:?}");
        }
    }

    /// `NormalMatrix::transform` is the unit normal of the transformed surface: the direction
    /// of the inverse transpose (the cofactor matrix, in f64 from the entries) times the
    /// normal, for rotated non-uniform scales (signs and ratios to 16) and normals of any
    /// direction, within two Q15 steps (measured: 4.9·10⁻⁵, 1.6 steps).
    #[test]
    fn normal_transform_is_the_inverse_transpose_direction() {
        let mut st = 17u64;
        let unit = |st: &mut u64| (next(st) % 2001) as f32 / 1000.0 - 1.0;
        let mut worst = 0f64;
        for _ in 0..20_000 {
            let s = [0; 3].map(|_| {
                let v = 0.25 + 3.75 * (unit(&mut st) + 1.0) / 2.0;
                if next(&mut st).is_multiple_of(2) {
                    v
                } else {
                    -v
                }
            });
            let axis = [0; 3].map(|_| unit(&mut st));
            let m = Mat4::rotate(unit(&mut st) * 180.0, axis)
                .mul(&Mat4::scale(Vec3::from_f32(s[0], s[1], s[2]).unwrap()));
            let n = [0; 3].map(|_| unit(&mut st) * 2.0);
            let n = Vec3::from_f32(n[0], n[1], n[2]).unwrap();
            let got = m.normal_matrix().transform(n);
            let nb = [got.x, got.y, got.z].map(|c| f64::from(c.to_bits()) / 65536.0);
            let a = |i: usize, j: usize| f64::from(m.m[i][j]) / 65536.0;
            let cof = |i: usize, j: usize| {
                let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
                a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1)
            };
            let nf = [n.x, n.y, n.z].map(|c| f64::from(c.to_bits()) / 65536.0);
            let w = [0, 1, 2].map(|i| (0..3).map(|j| cof(i, j) * nf[j]).sum::<f64>());
            let len = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            if len < 1e-3 {
                continue;
            }
            for i in 0..3 {
                worst = worst.max((nb[i] - w[i] / len).abs());
            }
        }
        assert!(worst < 1e-4, "{worst}");
    }

    fn next(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A value of any magnitude: random bits shifted right by a random amount, either sign.
    fn any(st: &mut u64) -> i32 {
        let s = (next(st) % 32) as u32;
        (next(st) as i32) >> s
    }

    /// The normal matrix is the cofactor matrix of the upper 3 × 3, scaled by the power of two
    /// that brings its largest entry to [2²⁹, 2³⁰), computed here in i128 from the textbook
    /// formula, entry by entry, for matrices of every scale.
    #[test]
    fn normal_matrix_is_the_scaled_cofactor_matrix() {
        let mut st = 7u64;
        for t in 0..20_000 {
            let mut m = Mat4::IDENTITY;
            for r in 0..3 {
                for c in 0..3 {
                    m.m[r][c] = if t % 5 == 0 && r != c {
                        0
                    } else {
                        any(&mut st)
                    };
                }
            }
            let a = |i: usize, j: usize| i128::from(m.m[i][j]);
            let cof = |i: usize, j: usize| {
                let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
                a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1)
            };
            let max = (0..9)
                .map(|k| cof(k / 3, k % 3).unsigned_abs())
                .max()
                .unwrap();
            let shift = if max == 0 {
                0
            } else {
                128 - max.leading_zeros() as i32 - 30
            };
            let want = core::array::from_fn::<[i32; 3], 3, _>(|i| {
                core::array::from_fn(|j| {
                    let v = cof(i, j);
                    (if shift >= 0 { v >> shift } else { v << -shift }) as i32
                })
            });
            let n = m.normal_matrix();
            assert_eq!(n.m, want, "{:?}", m.m);
            let id = [[1 << 29, 0, 0], [0, 1 << 29, 0], [0, 0, 1 << 29]];
            assert_eq!(n.identity, want == id);
        }
    }

    /// `is_perspective` holds for exactly the matrices whose shortcut is the general product:
    /// those where `perspective_clip` gives the general product's clip coordinates (in i128)
    /// at the origin and at the three unit points, which see every entry it leaves out (a
    /// nonzero one there changes that row's value at one of them). Matrices are perspective
    /// projections with entries replaced, a few at a time, by values of any magnitude (0 and
    /// the pattern's own −1 among them), so that every entry is the only wrong one somewhere.
    #[test]
    fn perspective_shape_is_where_its_shortcut_is_exact() {
        let mut st = 13u64;
        let base = Mat4::perspective(45.0, 1.3, 0.5, 100.0);
        let probes = [[0, 0, 0], [ONE16, 0, 0], [0, ONE16, 0], [0, 0, ONE16]];
        let (mut shaped, mut not) = (0, 0);
        for t in 0..100_000 {
            let mut p = base;
            for _ in 0..1 + t % 3 {
                let k = (next(&mut st) % 16) as usize;
                p.m[k / 4][k % 4] = match next(&mut st) % 4 {
                    0 => 0,
                    1 => -ONE16,
                    _ => any(&mut st),
                };
            }
            let exact = probes.iter().all(|&[x, y, z]| {
                let general = p.m.map(|r| {
                    let [a, b, c, d] = r.map(i128::from);
                    let s = a * i128::from(x) + b * i128::from(y) + c * i128::from(z);
                    ((s + (d << 16) + (1 << 15)) >> 16) as i64
                });
                p.perspective_clip(V3::new(x, y, z)) == general
            });
            assert_eq!(p.is_perspective(), exact, "{:?}", p.m);
            if exact {
                shaped += 1;
            } else {
                not += 1;
            }
        }
        assert!(shaped > 10_000 && not > 10_000, "{shaped} {not}");
    }

    /// The shortcuts for special matrices give the general products' values.
    #[test]
    fn special_shapes_equal_general_products() {
        let mut st = 5u64;
        let nm = Mat4::IDENTITY.normal_matrix();
        assert!(nm.identity);
        assert_eq!(nm, NormalMatrix::IDENTITY);
        let general = NormalMatrix {
            identity: false,
            ..nm
        };
        for v in [
            V3::new(i32::MIN, 0, 0),
            V3::new(i32::MIN, i32::MAX, -1),
            V3::new(i32::MAX, i32::MIN, i32::MIN),
            V3::new(0, 0, 0),
            V3::new(3, -4, 1),
            V3::new(1 << 30, -(1 << 30), 7),
        ] {
            assert_eq!(nm.apply(v), general.apply(v), "{v:?}");
        }
        let proj = Mat4::perspective(45.0, 1.3, 0.5, 100.0);
        assert!(proj.is_perspective());
        for _ in 0..200_000 {
            let v = V3::new(any(&mut st), any(&mut st), any(&mut st));
            assert_eq!(nm.apply(v), general.apply(v), "{v:?}");
            let mut t = Mat4::translate(Vec3::from_bits(any(&mut st), any(&mut st), any(&mut st)));
            t.m[3] = [any(&mut st), any(&mut st), any(&mut st), any(&mut st)];
            assert!(t.is_translation());
            let e = t.eye_point(v);
            let q = t.transform_point(Vec3::from_bits(v.x, v.y, v.z)).bits();
            assert_eq!(e, q);
            let want = [
                v.x.saturating_add(t.m[0][3]),
                v.y.saturating_add(t.m[1][3]),
                v.z.saturating_add(t.m[2][3]),
            ];
            assert_eq!([e.x, e.y, e.z], want);
            let general = proj.m.map(|r| {
                (i64::from(r[0]) * i64::from(v.x)
                    + i64::from(r[1]) * i64::from(v.y)
                    + i64::from(r[2]) * i64::from(v.z)
                    + (i64::from(r[3]) << 16)
                    + (1 << 15))
                    >> 16
            });
            assert_eq!(proj.perspective_clip(v), general, "{v:?}");
        }
    }

    /// The 32-bit clip coordinates are the general product's, inside the bound, for any
    /// perspective-shaped matrix (scales up to the ends of 16.16), and refused outside it.
    #[test]
    fn clip32_equals_general_products_within_its_bound() {
        let mut st = 11u64;
        let base = Mat4::perspective(45.0, 1.3, 0.5, 100.0);
        let mut wide = base;
        (wide.m[0][0], wide.m[1][1], wide.m[2][2]) = (i32::MIN, i32::MAX, -(1 << 30));
        wide.m[2][3] = -(1 << 29);
        let mats = [
            base,
            Mat4::perspective(45.0, 1.0, 1.0, 10.0),
            Mat4::frustum(-0.01, 0.01, -0.02, 0.02, 0.01, 1000.0),
            wide,
        ];
        assert!(clip32_bound(&base) >= 1 << 28);
        assert_eq!(clip32_bound(&wide), 1 << 15);
        for p in &mats {
            assert!(p.is_perspective());
            let bound = clip32_bound(p);
            for i in 0..200_000 {
                let s = (next(&mut st) % 32) as u32;
                let mut c = || match i % 3 {
                    0 => any(&mut st),
                    _ => any(&mut st) >> s,
                };
                let v = V3::new(c(), c(), c());
                let inside = [v.x, v.y, v.z]
                    .iter()
                    .all(|&c| (-i64::from(bound)..i64::from(bound)).contains(&i64::from(c)));
                let general = p.perspective_clip(v);
                let want = inside.then(|| general.map(|c| c as i32));
                assert_eq!(p.perspective_clip32(v, bound), want, "{v:?} {bound}");
                if inside {
                    assert!(general.iter().all(|&c| i32::try_from(c).is_ok()), "{v:?}");
                }
                assert_eq!(p.perspective_clip32(v, 0), None);
            }
        }
    }

    /// `clip32_bound` against its definition (the largest `2^k`, k in 1..=30, for which every
    /// row's bound holds), at random scales and at the ends of 16.16. Translations near the
    /// ends leave a small remainder `r = 2^31 − 1 − |t|` (1 for `±(i32::MAX − 1)`), where
    /// with large scales the search fails at every `k` down to 1, and for `r ≤ 2^15` would
    /// fail at 0 too: it must stop there with 0 (a search that also tried `k = 0` would step
    /// to −1).
    #[test]
    fn clip32_bound_is_its_definition() {
        let definition = |p: &Mat4| {
            let m = [p.m[0][0], p.m[1][1], p.m[2][2]].map(|v| i64::from(v).abs());
            let t = i64::from(p.m[2][3]).abs();
            let fits = |k: u32| m.iter().all(|&m| (m << k >> 16) + 1 + t < 1 << 31);
            (1..=30).rev().find(|&k| fits(k)).map_or(0, |k| 1 << k)
        };
        let mut st = 21u64;
        let ends = [
            0,
            1,
            -1,
            65535,
            65536,
            1 << 30,
            i32::MAX,
            i32::MIN,
            i32::MIN + 1,
            i32::MAX - 1,
            i32::MIN + 2,
            i32::MAX - 40_000,
        ];
        let mut p = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
        let mut seen = [0u32; 33];
        for i in 0..300_000 {
            let mut c = || match i % 4 {
                0 => ends[(next(&mut st) % ends.len() as u64) as usize],
                _ => any(&mut st) >> (next(&mut st) % 32),
            };
            (p.m[0][0], p.m[1][1], p.m[2][2], p.m[2][3]) = (c(), c(), c(), c());
            let want = definition(&p);
            assert_eq!(clip32_bound(&p), want, "{:?}", p.m);
            seen[want.trailing_zeros() as usize] += 1;
        }
        // No bound (0), 2^30 and every scale down to 2^14 were reached (entries below 2^31
        // allow no smaller one).
        assert!(seen[32] > 0, "{seen:?}");
        assert!(seen[14..=30].iter().all(|&n| n > 0), "{seen:?}");
    }

    #[test]
    fn wide_product_is_exact() {
        let mut st = 9u64;
        let edges = [
            i32::MIN,
            i32::MIN + 1,
            i32::MAX,
            -1,
            0,
            1,
            65535,
            -65536,
            65536,
        ];
        for a in edges {
            for b in edges {
                assert_eq!(mul_wide_split(a, b), i64::from(a) * i64::from(b), "{a} {b}");
            }
        }
        for _ in 0..300_000 {
            let (a, b) = (any(&mut st), any(&mut st));
            assert_eq!(mul_wide_split(a, b), i64::from(a) * i64::from(b), "{a} {b}");
            assert_eq!(mul_wide(a, b), i64::from(a) * i64::from(b));
        }
    }
}
