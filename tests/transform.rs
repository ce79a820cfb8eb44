//! The vertex stage against the f64 reference transforms: matrix constructors agree with the
//! OpenGL definitions to 16.16 precision, and vertices land within one subpixel of the exact
//! window position.

mod common;

use common::Rng;
use microshade::geometry::Mesh;
use microshade::light::{LightModel, Lighting, Material};
use microshade::math::Vec3;
use microshade::pipeline::{Cull, Renderer};
use microshade::transform::Mat4;
use microshade_ref::transform as rt;

fn close(a: &Mat4, b: &rt::Mat4, tol: f64) {
    let a = a.to_f32();
    for i in 0..4 {
        for j in 0..4 {
            assert!(
                (f64::from(a[i][j]) - b[i][j]).abs() <= tol,
                "entry {i},{j}: {} vs {}",
                a[i][j],
                b[i][j]
            );
        }
    }
}

const Q16: f64 = 1.0 / 65536.0;

#[test]
fn constructors_match_the_opengl_definitions() {
    close(
        &Mat4::perspective(45.0, 1.5, 1.0, 10.0),
        &rt::perspective(45.0, 1.5, 1.0, 10.0),
        Q16,
    );
    close(
        &Mat4::frustum(-1.0, 2.0, -0.5, 1.5, 1.0, 50.0),
        &rt::frustum(-1.0, 2.0, -0.5, 1.5, 1.0, 50.0),
        Q16,
    );
    close(
        &Mat4::ortho(0.0, 240.0, 240.0, 0.0, -1.0, 1.0),
        &rt::ortho(0.0, 240.0, 240.0, 0.0, -1.0, 1.0),
        Q16,
    );
    close(
        &Mat4::rotate(33.0, [1.0, 2.0, 3.0]),
        &rt::rotate(33.0, 1.0, 2.0, 3.0),
        Q16,
    );
    close(
        &Mat4::look_at([1.0, 2.0, 5.0], [0.0, 0.5, 0.0], [0.0, 1.0, 0.0]),
        &rt::look_at([1.0, 2.0, 5.0], [0.0, 0.5, 0.0], [0.0, 1.0, 0.0]),
        2.0 * Q16,
    );
    let t = Mat4::translate(Vec3::from_f32(1.5, -2.0, 3.25).unwrap());
    close(&t, &rt::translate(1.5, -2.0, 3.25), 0.0);
    // Products: rounding once per entry.
    let a = Mat4::rotate(20.0, [0.0, 1.0, 0.0]);
    let b = Mat4::perspective(60.0, 1.0, 0.5, 20.0);
    close(
        &b.mul(&a),
        &rt::mul(
            &rt::perspective(60.0, 1.0, 0.5, 20.0),
            &rt::rotate(20.0, 0.0, 1.0, 0.0),
        ),
        4.0 * Q16,
    );
    // Degenerate inputs give the identity, not NaN.
    assert_eq!(Mat4::perspective(0.0, 1.0, 1.0, 10.0), Mat4::IDENTITY);
    assert_eq!(Mat4::perspective(45.0, 1.0, 5.0, 1.0), Mat4::IDENTITY);
    assert_eq!(Mat4::rotate(10.0, [0.0; 3]), Mat4::IDENTITY);
    assert_eq!(Mat4::ortho(1.0, 1.0, 0.0, 1.0, 0.0, 1.0), Mat4::IDENTITY);
}

#[test]
fn vertices_snap_within_one_subpixel_of_the_exact_window_position() {
    let lighting: Lighting = Lighting::new(&LightModel::opengl(), &[], &Material::DEFAULT).unwrap();
    let mut r = Renderer::new(&lighting, 240, 240).unwrap();
    r.cull = Cull::None;
    let mv = Mat4::translate(Vec3::from_f32(0.1, -0.2, -3.0).unwrap())
        .mul(&Mat4::rotate(27.0, [1.0, 1.0, 0.0]));
    r.set_modelview(mv);
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    let mvf = mv.to_f32().map(|r| r.map(f64::from));
    let pf = r.projection.to_f32().map(|r| r.map(f64::from));
    let mut rng = Rng(99);
    let mut worst = 0f64;
    let mut exact = 0;
    let n = 3000;
    for _ in 0..n {
        let p: Vec<Vec3> = (0..3)
            .map(|_| {
                Vec3::from_f32(
                    rng.range(-1.0, 1.0) as f32,
                    rng.range(-1.0, 1.0) as f32,
                    rng.range(-1.0, 1.0) as f32,
                )
                .unwrap()
            })
            .collect();
        let normals = [Vec3::from_f32(0.0, 0.0, 1.0).unwrap(); 3];
        let tris = [[0u16, 1, 2]];
        let mesh = Mesh::new(&p, &normals, &tris).unwrap();
        r.capture(&mesh, |t| {
            for (k, c) in t.corners.iter().enumerate() {
                let v = [
                    p[k].x.to_num::<f64>(),
                    p[k].y.to_num(),
                    p[k].z.to_num(),
                    1.0,
                ];
                let w = rt::window(rt::mul_vec(&pf, rt::mul_vec(&mvf, v)), 240, 240);
                let (ex, ey) = (w[0] * 16.0, w[1] * 16.0);
                let d = (f64::from(c.x) - ex).abs().max((f64::from(c.y) - ey).abs());
                worst = worst.max(d);
                if c.x == ex.round() as i32 && c.y == ey.round() as i32 {
                    exact += 1;
                }
                let dz = (f64::from(c.z) / (64.0 * 65535.0) - w[2]).abs();
                assert!(dz < 2e-5, "depth {dz}");
            }
        });
    }
    println!(
        "snapping: worst {worst:.4} subpixel, {exact} of {} corners exactly rounded",
        3 * n
    );
    assert!(worst < 1.0, "worst {worst}");
}
