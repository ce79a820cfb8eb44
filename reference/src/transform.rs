//! f64 4×4 matrices with OpenGL conventions: column vectors (`v' = M·v`), matrices stored
//! row-major (`m[row][col]`), right-handed eye space looking down −z.
//!
//! The constructors are the classical fixed-function ones (`glTranslate`, `glScale`,
//! `glRotate`, `glFrustum`, `glOrtho`, `gluPerspective`, `gluLookAt`), written from their
//! published formulas. [`window`] is the window transform of `docs/raster-model.md`.

use crate::{normalize, sub, Vec3};

/// A 4×4 matrix, row-major: `m[row][col]`; it multiplies column vectors.
pub type Mat4 = [[f64; 4]; 4];

/// The identity matrix.
pub fn identity() -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

/// The product `a·b` (apply `b` first, then `a`).
pub fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// The product `m·v` of a matrix and a column vector.
pub fn mul_vec(m: &Mat4, v: [f64; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, row) in out.iter_mut().zip(m.iter()) {
        *o = row[0] * v[0] + row[1] * v[1] + row[2] * v[2] + row[3] * v[3];
    }
    out
}

/// Translation by `(x, y, z)` (`glTranslate`).
pub fn translate(x: f64, y: f64, z: f64) -> Mat4 {
    let mut m = identity();
    m[0][3] = x;
    m[1][3] = y;
    m[2][3] = z;
    m
}

/// Scaling by `(x, y, z)` (`glScale`).
pub fn scale(x: f64, y: f64, z: f64) -> Mat4 {
    let mut m = identity();
    m[0][0] = x;
    m[1][1] = y;
    m[2][2] = z;
    m
}

/// Rotation by `angle_deg` degrees counter-clockwise about the axis `(x, y, z)` (any
/// non-zero length; normalized here), as `glRotate`.
pub fn rotate(angle_deg: f64, x: f64, y: f64, z: f64) -> Mat4 {
    let [x, y, z] = normalize([x, y, z]);
    let (s, c) = angle_deg.to_radians().sin_cos();
    let t = 1.0 - c;
    [
        [x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0],
        [y * x * t + z * s, y * y * t + c, y * z * t - x * s, 0.0],
        [x * z * t - y * s, y * z * t + x * s, z * z * t + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Perspective projection (`gluPerspective`): vertical field of view `fovy_deg` degrees,
/// `aspect = width/height`, near and far plane distances (positive).
pub fn perspective(fovy_deg: f64, aspect: f64, near: f64, far: f64) -> Mat4 {
    let f = 1.0 / (fovy_deg.to_radians() / 2.0).tan();
    [
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [
            0.0,
            0.0,
            (far + near) / (near - far),
            2.0 * far * near / (near - far),
        ],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

/// Perspective projection of the frustum `l, r, b, t` at the near plane `n`, far plane `f`
/// (`glFrustum`).
pub fn frustum(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Mat4 {
    [
        [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
        [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

/// Orthographic projection of the box `l..r, b..t`, depth `n..f` (distances; `glOrtho`).
pub fn ortho(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Mat4 {
    [
        [2.0 / (r - l), 0.0, 0.0, -(r + l) / (r - l)],
        [0.0, 2.0 / (t - b), 0.0, -(t + b) / (t - b)],
        [0.0, 0.0, -2.0 / (f - n), -(f + n) / (f - n)],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// `a × b`.
fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Viewing transform (`gluLookAt`): the eye at `eye` looking at `center`, `up` giving the
/// upward direction (not parallel to the line of sight).
///
/// With `F = normalize(center − eye)`, `s = normalize(F × up)`, `u = s × F`, the rotation
/// has rows `s, u, −F`, followed by a translation by `−eye`.
pub fn look_at(eye: Vec3, center: Vec3, up: Vec3) -> Mat4 {
    let f = normalize(sub(center, eye));
    let s = normalize(cross(f, up));
    let u = cross(s, f);
    let r = [
        [s[0], s[1], s[2], 0.0],
        [u[0], u[1], u[2], 0.0],
        [-f[0], -f[1], -f[2], 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    mul(&r, &translate(-eye[0], -eye[1], -eye[2]))
}

/// The normal matrix: the inverse transpose of the upper-left 3×3 of `m`.
///
/// Computed as the cofactor matrix divided by the determinant. If the 3×3 part is singular
/// (determinant 0) the cofactor matrix alone is returned; it still maps normals to the right
/// directions where that is defined, up to scale.
pub fn normal_matrix(m: &Mat4) -> [[f64; 3]; 3] {
    let r0 = [m[0][0], m[0][1], m[0][2]];
    let r1 = [m[1][0], m[1][1], m[1][2]];
    let r2 = [m[2][0], m[2][1], m[2][2]];
    // Rows of the cofactor matrix of a 3×3 with rows r0, r1, r2.
    let c = [cross(r1, r2), cross(r2, r0), cross(r0, r1)];
    let det = crate::dot(r0, c[0]);
    let k = if det == 0.0 { 1.0 } else { 1.0 / det };
    c.map(|row| row.map(|x| x * k))
}

/// Window coordinates `(x, y, z)` of a clip-space point, per `docs/raster-model.md`:
/// `x = (x/w + 1)·W/2`, `y = (1 − y/w)·H/2` (row 0 at the top), `z = (z/w + 1)/2`.
pub fn window(clip: [f64; 4], width: usize, height: usize) -> [f64; 3] {
    let [x, y, z, w] = clip;
    let (xn, yn, zn) = (x / w, y / w, z / w);
    [
        (xn + 1.0) * width as f64 / 2.0,
        (1.0 - yn) * height as f64 / 2.0,
        (zn + 1.0) / 2.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-12;

    fn close4(got: [f64; 4], want: [f64; 4]) {
        for i in 0..4 {
            assert!((got[i] - want[i]).abs() < EPS, "got {got:?}, want {want:?}");
        }
    }

    fn close_m(a: &Mat4, b: &Mat4) {
        for i in 0..4 {
            close4(a[i], b[i]);
        }
    }

    /// Clip → NDC.
    fn ndc(c: [f64; 4]) -> [f64; 3] {
        [c[0] / c[3], c[1] / c[3], c[2] / c[3]]
    }

    fn close3(got: [f64; 3], want: [f64; 3]) {
        close4(
            [got[0], got[1], got[2], 0.0],
            [want[0], want[1], want[2], 0.0],
        );
    }

    #[test]
    fn identity_and_mul_order() {
        let t = translate(1.0, 2.0, 3.0);
        close_m(&mul(&identity(), &t), &t);
        close_m(&mul(&t, &identity()), &t);
        let p = [1.0, 1.0, 1.0, 1.0];
        // T·S: scale first (2,2,2), then translate ⇒ (3,4,5).
        close4(
            mul_vec(&mul(&t, &scale(2.0, 2.0, 2.0)), p),
            [3.0, 4.0, 5.0, 1.0],
        );
        // S·T: translate first (2,3,4), then scale ⇒ (4,6,8).
        close4(
            mul_vec(&mul(&scale(2.0, 2.0, 2.0), &t), p),
            [4.0, 6.0, 8.0, 1.0],
        );
        // Directions (w = 0) ignore translation.
        close4(mul_vec(&t, [1.0, 0.0, 0.0, 0.0]), [1.0, 0.0, 0.0, 0.0]);
        close4(
            mul_vec(&scale(2.0, 3.0, 4.0), [1.0, 1.0, 1.0, 1.0]),
            [2.0, 3.0, 4.0, 1.0],
        );
    }

    #[test]
    fn rotate_like_gl_rotate() {
        // Counter-clockwise 90° about z: x → y, y → −x.
        let r = rotate(90.0, 0.0, 0.0, 1.0);
        close4(mul_vec(&r, [1.0, 0.0, 0.0, 1.0]), [0.0, 1.0, 0.0, 1.0]);
        close4(mul_vec(&r, [0.0, 1.0, 0.0, 1.0]), [-1.0, 0.0, 0.0, 1.0]);
        // The axis length does not matter.
        close_m(&rotate(90.0, 0.0, 0.0, 2.0), &r);
        // About x: y → z; about y: z → x.
        close4(
            mul_vec(&rotate(90.0, 1.0, 0.0, 0.0), [0.0, 1.0, 0.0, 1.0]),
            [0.0, 0.0, 1.0, 1.0],
        );
        close4(
            mul_vec(&rotate(90.0, 0.0, 1.0, 0.0), [0.0, 0.0, 1.0, 1.0]),
            [1.0, 0.0, 0.0, 1.0],
        );
        // 120° about (1,1,1) cycles the axes x → y → z → x.
        let c = rotate(120.0, 1.0, 1.0, 1.0);
        close4(mul_vec(&c, [1.0, 0.0, 0.0, 1.0]), [0.0, 1.0, 0.0, 1.0]);
        close4(mul_vec(&c, [0.0, 1.0, 0.0, 1.0]), [0.0, 0.0, 1.0, 1.0]);
        // 180° about z: x → −x.
        close4(
            mul_vec(&rotate(180.0, 0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 1.0]),
            [-1.0, 0.0, 0.0, 1.0],
        );
    }

    #[test]
    fn perspective_maps_near_far_and_edges() {
        // fovy 90°, aspect 1, n = 1, f = 10: f = cot 45° = 1,
        // z_clip = (11/−9)·z + (20/−9)·w, w_clip = −z.
        let p = perspective(90.0, 1.0, 1.0, 10.0);
        // (0,0,−1): z_clip = 11/9 − 20/9 = −1, w = 1 ⇒ ndc z = −1.
        close3(ndc(mul_vec(&p, [0.0, 0.0, -1.0, 1.0])), [0.0, 0.0, -1.0]);
        // (1,0,−1): x = 1, w = 1 ⇒ ndc x = 1 (the right edge of the 90° frustum).
        close3(ndc(mul_vec(&p, [1.0, 0.0, -1.0, 1.0])), [1.0, 0.0, -1.0]);
        // (0,−10,−10): z_clip = 110/9 − 20/9 = 10, w = 10 ⇒ ndc (0, −1, 1).
        close3(ndc(mul_vec(&p, [0.0, -10.0, -10.0, 1.0])), [0.0, -1.0, 1.0]);
        // Aspect 2 halves x: (2,0,−1) ⇒ ndc x = 1.
        let p2 = perspective(90.0, 2.0, 1.0, 10.0);
        close3(ndc(mul_vec(&p2, [2.0, 1.0, -1.0, 1.0])), [1.0, 1.0, -1.0]);
        // glFrustum(−1,1,−1,1,1,10) is the same matrix (tan 45° = 1).
        close_m(&frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0), &p);
    }

    #[test]
    fn frustum_off_centre() {
        // l = 0, r = 2, b = 0, t = 1, n = 1, f = 3. The near-plane corners (0,0,−1) and
        // (2,1,−1) map to ndc (−1,−1,−1) and (1,1,−1); the far point (6,3,−3) (on the ray
        // through (2,1,−1)) maps to (1,1,1).
        let m = frustum(0.0, 2.0, 0.0, 1.0, 1.0, 3.0);
        close3(ndc(mul_vec(&m, [0.0, 0.0, -1.0, 1.0])), [-1.0, -1.0, -1.0]);
        close3(ndc(mul_vec(&m, [2.0, 1.0, -1.0, 1.0])), [1.0, 1.0, -1.0]);
        close3(ndc(mul_vec(&m, [6.0, 3.0, -3.0, 1.0])), [1.0, 1.0, 1.0]);
    }

    #[test]
    fn ortho_maps_box_to_cube() {
        // Box x −2..2, y −1..1, depth 1..3 (z = −1..−3).
        let m = ortho(-2.0, 2.0, -1.0, 1.0, 1.0, 3.0);
        close4(mul_vec(&m, [2.0, 1.0, -1.0, 1.0]), [1.0, 1.0, -1.0, 1.0]);
        close4(mul_vec(&m, [-2.0, -1.0, -3.0, 1.0]), [-1.0, -1.0, 1.0, 1.0]);
        close4(mul_vec(&m, [0.0, 0.0, -2.0, 1.0]), [0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn look_at_cases() {
        // From (0,0,5) at the origin, up y: F = −z, s = F × y = +x, u = y ⇒ translate(0,0,−5).
        close_m(
            &look_at([0.0, 0.0, 5.0], [0.0; 3], [0.0, 1.0, 0.0]),
            &translate(0.0, 0.0, -5.0),
        );
        // From (5,0,0) at the origin: F = −x, s = (−x) × y = −z, u = s × F = +y.
        // The origin is at (0,0,−5); world +z (point (0,0,1)) is to the viewer's left.
        let m = look_at([5.0, 0.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0]);
        close4(mul_vec(&m, [0.0, 0.0, 0.0, 1.0]), [0.0, 0.0, -5.0, 1.0]);
        close4(mul_vec(&m, [0.0, 0.0, 1.0, 1.0]), [-1.0, 0.0, -5.0, 1.0]);
        close4(mul_vec(&m, [0.0, 2.0, 0.0, 1.0]), [0.0, 2.0, -5.0, 1.0]);
        // The up vector need not be perpendicular or unit.
        close_m(&look_at([5.0, 0.0, 0.0], [0.0; 3], [1.0, 3.0, 0.0]), &m);
    }

    #[test]
    fn normal_matrix_cases() {
        let close33 = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
            for i in 0..3 {
                close3(a[i], b[i]);
            }
        };
        let id3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        // Translation does not affect normals.
        close33(normal_matrix(&translate(3.0, 4.0, 5.0)), id3);
        // Scale (2,1,1): inverse transpose diag(1/2, 1, 1).
        close33(
            normal_matrix(&scale(2.0, 1.0, 1.0)),
            [[0.5, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        );
        // A rotation is its own inverse transpose.
        let r = rotate(30.0, 1.0, 2.0, 3.0);
        let r3 = [
            [r[0][0], r[0][1], r[0][2]],
            [r[1][0], r[1][1], r[1][2]],
            [r[2][0], r[2][1], r[2][2]],
        ];
        close33(normal_matrix(&r), r3);
        // Shear x += y: M = [[1,1,0],[0,1,0],[0,0,1]], M⁻¹ = [[1,−1,0],[0,1,0],[0,0,1]],
        // (M⁻¹)ᵀ = [[1,0,0],[−1,1,0],[0,0,1]].
        let mut sh = identity();
        sh[0][1] = 1.0;
        close33(
            normal_matrix(&sh),
            [[1.0, 0.0, 0.0], [-1.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        );
    }

    #[test]
    fn window_transform() {
        // W = 240, H = 160.
        close3(window([0.0, 0.0, 0.0, 1.0], 240, 160), [120.0, 80.0, 0.5]);
        // ndc (1,1,1) (top-right, far) ⇒ (240, 0, 1); w = 2 divides first.
        close3(window([2.0, 2.0, 2.0, 2.0], 240, 160), [240.0, 0.0, 1.0]);
        // ndc (−1,−1,−1) (bottom-left, near) ⇒ (0, 160, 0).
        close3(window([-1.0, -1.0, -1.0, 1.0], 240, 160), [0.0, 160.0, 0.0]);
        // ndc (0.5, −0.5, 0) ⇒ (180, 120, 0.5).
        close3(window([2.0, -2.0, 0.0, 4.0], 240, 160), [180.0, 120.0, 0.5]);
    }
}
