//! `bake` detects closed convex meshes (issue 9 §3: such a mesh drawn with back-face culling
//! needs no depth buffer) and says so in the file it writes; meshes that are not, it leaves
//! undeclared.

mod common;

use common::{root, run, temp_dir};
use microshade::geometry::shapes;
use microshade::math::Vec3;
use microshade_cli::convex::{closed_convex, CONVEX_TOLERANCE};

fn bake(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn the_s1_sphere_is_baked_closed_convex() {
    let obj = root().join("cli/tests/data/s1_sphere.obj");
    let text = bake(&[
        "bake",
        obj.to_str().unwrap(),
        "--normals",
        "file",
        "--name",
        "S1",
    ]);
    assert!(
        text.contains("pub const S1_CLOSED_CONVEX: bool = true;"),
        "{text}"
    );
    assert!(text.contains("Ok(m) => m.declare_closed_convex(),"));
    // Still one valid Rust file.
    syn::parse_file(&text).unwrap();
    // With crease normals the sphere's vertices are split at the seam: welded by position it
    // is still closed.
    let text = bake(&[
        "bake",
        obj.to_str().unwrap(),
        "--crease",
        "30",
        "--name",
        "S1",
    ]);
    assert!(text.contains("S1_CLOSED_CONVEX"));
}

#[test]
fn a_cube_with_split_corners_is_convex_and_a_dented_one_is_not() {
    let tmp = temp_dir("bake-convex");
    let corners =
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
    // Counter-clockwise from outside, as quads.
    let faces = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    let cube = tmp.join("cube.obj");
    std::fs::write(&cube, format!("{corners}{faces}")).unwrap();
    // Crease 30: every corner split three ways for its flat normals.
    let text = bake(&["bake", cube.to_str().unwrap(), "--crease", "30"]);
    assert!(
        text.contains("pub const CUBE_CLOSED_CONVEX: bool = true;"),
        "{text}"
    );
    // The top face's centre pushed down: a fan of four triangles into the cube.
    let dented = tmp.join("dented.obj");
    let fan = faces.replace("f 3 4 8 7\n", "f 3 4 9\nf 4 8 9\nf 8 7 9\nf 7 3 9\n");
    std::fs::write(&dented, format!("{corners}v 0 0.5 0\n{fan}")).unwrap();
    let text = bake(&["bake", dented.to_str().unwrap(), "--crease", "30"]);
    assert!(!text.contains("CLOSED_CONVEX") && !text.contains("declare_closed_convex"));
    // A face missing: open, so not declared either.
    let open = tmp.join("open.obj");
    std::fs::write(
        &open,
        format!("{corners}{}", faces.replace("f 1 2 6 5\n", "")),
    )
    .unwrap();
    let text = bake(&["bake", open.to_str().unwrap(), "--crease", "30"]);
    assert!(!text.contains("CLOSED_CONVEX"));
}

#[test]
fn the_teapot_and_the_bunny_are_not_declared() {
    for (file, name) in [("teapot", "TEAPOT"), ("bunny", "BUNNY")] {
        let obj = root().join(format!("assets/{file}.obj"));
        let text = bake(&[
            "bake",
            obj.to_str().unwrap(),
            "--crease",
            "60",
            "--name",
            name,
        ]);
        assert!(!text.contains("CLOSED_CONVEX"), "{file}");
    }
}

fn shape(
    size: shapes::ShapeSize,
    f: impl FnOnce(
        &mut [Vec3],
        &mut [Vec3],
        &mut [[u16; 3]],
    ) -> Result<shapes::ShapeSize, shapes::ShapeError>,
) -> (Vec<Vec3>, Vec<[u16; 3]>) {
    let mut p = vec![Vec3::ZERO; size.vertices];
    let mut n = vec![Vec3::ZERO; size.vertices];
    let mut t = vec![[0; 3]; size.triangles];
    f(&mut p, &mut n, &mut t).unwrap();
    (p, t)
}

#[test]
fn the_library_shapes_convex_or_not() {
    let convex = [
        shape(shapes::uv_sphere_size(32, 16).unwrap(), |p, n, t| {
            shapes::uv_sphere(1.0, 32, 16, p, n, t)
        }),
        shape(shapes::icosphere_size(3).unwrap(), |p, n, t| {
            shapes::icosphere(1.0, 3, p, n, t)
        }),
        shape(shapes::cube_size(), |p, n, t| shapes::cube(1.0, p, n, t)),
        shape(shapes::cylinder_size(24).unwrap(), |p, n, t| {
            shapes::cylinder(0.5, 2.0, 24, p, n, t)
        }),
    ];
    for (i, (p, t)) in convex.iter().enumerate() {
        let c = closed_convex(p, t);
        assert!(c.is_closed_convex(), "shape {i}: {c:?}");
    }
    let (p, t) = shape(shapes::torus_size(24, 12).unwrap(), |p, n, t| {
        shapes::torus(0.7, 0.3, 24, 12, p, n, t)
    });
    let c = closed_convex(&p, &t);
    // Closed, but its hole side lies far in front of the outer faces' planes.
    assert!(c.closed && c.worst > 100.0 * CONVEX_TOLERANCE, "{c:?}");
}
