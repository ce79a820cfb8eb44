//! The vertex stage's matrix arithmetic over its whole domain: any 16.16 entries, any
//! composition depth, any `Vec3`. Every product must equal the exact one (computed here in
//! `i128`) rounded to nearest and saturated, as `Mat4` documents; in this debug profile any
//! overflow would panic.

mod domain_support;

use domain_support::{exact_mul, exact_transform, round_sat, Rng};
use microshade::math::{Scalar, Vec3};
use microshade::transform::Mat4;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("in range")
}

/// `a · b` against the exact product, entry by entry.
fn check_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let got = a.mul(b);
    let want = exact_mul(a, b).map(|r| r.map(round_sat));
    assert_eq!(got.m, want, "{a:?} · {b:?}");
    got
}

/// The command-line case of issue 10: scale 32767, rotate 45° about (1, 1, 1), scale 32767
/// again, translate (32767, 32767, −32767). The second scale takes entries far beyond 16.16
/// (they saturate); the translation then sums products of 2⁶² each, which overflowed `i64`.
#[test]
fn cli_chain_saturates_instead_of_wrapping() {
    let s = Mat4::scale(v(32767.0, 32767.0, 32767.0));
    let steps = [
        s,
        Mat4::rotate(45.0, [1.0, 1.0, 1.0]),
        s,
        Mat4::translate(v(32767.0, 32767.0, -32767.0)),
    ];
    let mut m = Mat4::IDENTITY;
    for t in &steps {
        m = check_mul(&m, t);
    }
    // The upper 3 × 3 saturates; the translation column is then (±2³¹)·32767·3 in each row,
    // far beyond the range: every entry of it is at the edge, with the sign of the exact sum.
    for i in 0..3 {
        assert!(m.m[i][3] == i32::MAX || m.m[i][3] == i32::MIN, "{m:?}");
    }
    assert_eq!(m.m[3], [0, 0, 0, 1 << 16]);
}

/// `transform_point` and `transform_direction` with a large model-view and a vector near
/// ±32767 (how `gl::Context::light` overflowed).
#[test]
fn large_transforms_of_large_vectors_saturate() {
    let m = Mat4::scale(v(32767.0, 32767.0, 32767.0))
        .mul(&Mat4::rotate(45.0, [1.0, 1.0, 1.0]))
        .mul(&Mat4::scale(v(32767.0, -32767.0, 32767.0)));
    for d in [
        v(32767.0, 32767.0, 32767.0),
        v(-32767.0, 32767.0, -32767.0),
        v(32767.0, -32767.0, 1.0),
    ] {
        assert_eq!(
            m.transform_direction(d).bits_array(),
            exact_transform(&m, d, 0)
        );
        assert_eq!(m.transform_point(d).bits_array(), exact_transform(&m, d, 1));
    }
}

trait Bits {
    fn bits_array(self) -> [i32; 3];
}

impl Bits for Vec3 {
    fn bits_array(self) -> [i32; 3] {
        [self.x.to_bits(), self.y.to_bits(), self.z.to_bits()]
    }
}

/// Products of any matrices, to any depth (each step checked, so errors cannot cancel).
#[test]
fn products_of_any_matrices_are_exact_then_saturated() {
    let mut rng = Rng::new(1);
    for _ in 0..20_000 {
        let mut m = rng.mat4();
        for _ in 0..rng.below(12) {
            let t = rng.mat4();
            m = if rng.chance(1, 2) {
                check_mul(&m, &t)
            } else {
                check_mul(&t, &m)
            };
        }
    }
}

/// Points and directions: any matrix, any `Vec3`.
#[test]
fn transforms_of_any_vector_are_exact_then_saturated() {
    let mut rng = Rng::new(2);
    for _ in 0..200_000 {
        let m = rng.mat4();
        let p = rng.vec3();
        assert_eq!(
            m.transform_point(p).bits_array(),
            exact_transform(&m, p, 1),
            "{m:?} {p:?}"
        );
        assert_eq!(
            m.transform_direction(p).bits_array(),
            exact_transform(&m, p, 0),
            "{m:?} {p:?}"
        );
    }
}

/// The normal matrix of any matrix maps any normal to a unit vector, or to zero.
#[test]
fn normal_matrices_of_any_matrix_give_unit_or_zero_normals() {
    let mut rng = Rng::new(3);
    let one = 1.0f64;
    for _ in 0..100_000 {
        let m = rng.mat4();
        let nm = m.normal_matrix();
        let n = nm.transform(rng.vec3());
        let c = [n.x, n.y, n.z].map(|c: Scalar| c.to_num::<f64>());
        let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        assert!(
            len == 0.0 || (len - one).abs() < 2e-4,
            "{m:?}: length {len} ({n:?})"
        );
    }
}

/// The constructors take any `f32` arguments (NaN and infinities included) without panicking:
/// NaN entries become 0, others saturate to the 16.16 range, and degenerate arguments give the
/// identity.
#[test]
fn constructors_take_any_arguments() {
    let mut rng = Rng::new(4);
    let limit = 2_147_483_520; // ±32767.998: the largest f32 multiple of 2^-16 below 2^15
    for _ in 0..100_000 {
        let a: [f32; 16] = [(); 16].map(|_| rng.f32());
        let m = Mat4::from_f32([0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| a[4 * i + j])));
        for (k, &e) in m.m.iter().flatten().enumerate() {
            let want = if a[k].is_nan() {
                0
            } else {
                let b = (f64::from(a[k]) * 65536.0).clamp(-f64::from(limit), f64::from(limit));
                b.round() as i32
            };
            assert!((e - want).abs() <= 1, "{} -> {e}, want {want}", a[k]);
        }
        let (deg, axis) = (a[0], [a[1], a[2], a[3]]);
        let len2 = axis
            .iter()
            .map(|&c| f64::from(c) * f64::from(c))
            .sum::<f64>();
        let r = Mat4::rotate(deg, axis);
        if !deg.is_finite() || len2 == 0.0 || len2.is_nan() {
            assert_eq!(r, Mat4::IDENTITY, "rotate({deg}, {axis:?})");
        }
        let (fovy, aspect, near, far) = (a[4], a[5], a[6], a[7]);
        let proper = aspect > 0.0 && near > 0.0 && far > near;
        if !proper {
            assert_eq!(
                Mat4::perspective(fovy, aspect, near, far),
                Mat4::IDENTITY,
                "perspective({fovy}, {aspect}, {near}, {far})"
            );
        }
        let (l, rr, b, t, n, f) = (a[8], a[9], a[10], a[11], a[12], a[13]);
        if l == rr || t == b || f == n {
            assert_eq!(Mat4::ortho(l, rr, b, t, n, f), Mat4::IDENTITY);
        }
        let proper = n > 0.0 && f > n;
        if l == rr || t == b || !proper {
            assert_eq!(Mat4::frustum(l, rr, b, t, n, f), Mat4::IDENTITY);
        }
        let _ = rng.constructor();
    }
}
