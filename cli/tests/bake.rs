//! `microshade bake`: the committed `baked/teapot.rs` and `baked/bunny.rs` (which the emulator
//! benchmark renders) are exactly what the tool writes, and the teapot's `const` mesh renders
//! exactly like the OBJ loaded by the CLI with crease 60.

mod common;

use common::{differing, render_with_renderer, root, run, temp_dir};
use microshade::geometry::Mesh;
use microshade_cli::scene::Scene;

mod baked {
    include!("baked/teapot.rs");
}
use baked::{TEAPOT_NORMALS, TEAPOT_POSITIONS, TEAPOT_TRIANGLES};

/// Built at compile time: `Mesh::new` is a `const fn` and validates the data there.
const TEAPOT: Mesh<'static> = match Mesh::new(&TEAPOT_POSITIONS, &TEAPOT_NORMALS, &TEAPOT_TRIANGLES)
{
    Ok(m) => m,
    Err(_) => panic!("the baked teapot is not a valid mesh"),
};

const COMMITTED: &str = include_str!("baked/teapot.rs");

#[test]
fn bake_reproduces_the_committed_file() {
    let obj = root().join("assets/teapot.obj");
    let obj = obj.to_str().unwrap();
    // To standard output…
    let o = run(&["bake", obj, "--crease", "60", "--name", "TEAPOT"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        o.stdout == COMMITTED.as_bytes(),
        "`microshade bake assets/teapot.obj --crease 60 --name TEAPOT` no longer writes \
         cli/tests/baked/teapot.rs: regenerate it with `-o cli/tests/baked/teapot.rs`"
    );
    // …and to a file, with the default name and weighting spelled out: the same bytes.
    let tmp = temp_dir("bake");
    let out = tmp.join("teapot.rs");
    let o = run(&[
        "bake",
        obj,
        "--crease=60",
        "--weighting",
        "angle",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), COMMITTED);
}

#[test]
fn bake_reproduces_the_committed_bunny() {
    let obj = root().join("assets/bunny.obj");
    let o = run(&[
        "bake",
        obj.to_str().unwrap(),
        "--crease",
        "60",
        "--name",
        "BUNNY",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        o.stdout == include_bytes!("baked/bunny.rs"),
        "`microshade bake assets/bunny.obj --crease 60 --name BUNNY` no longer writes \
         cli/tests/baked/bunny.rs: regenerate it with `-o cli/tests/baked/bunny.rs`"
    );
}

#[test]
fn baked_teapot_renders_like_the_obj() {
    // The runtime build agrees with the const one.
    let runtime = Mesh::new(&TEAPOT_POSITIONS, &TEAPOT_NORMALS, &TEAPOT_TRIANGLES).unwrap();
    assert_eq!(runtime.positions().len(), TEAPOT.positions().len());
    assert_eq!(TEAPOT.triangles().len(), 992);

    let text = r#"
shade_model = "phong"
[image]
width = 96
height = 96
clear = [0.1, 0.1, 0.1]
[camera]
perspective = { fovy = 40, near = 1, far = 20 }
look_at = { eye = [0, 2.2, 5.0], center = [0, 0.1, 0] }
[light_model]
two_side = true
[[light]]
position = [-1, 1.2, 1, 0]
specular = [1, 1, 1]
[[light]]
position = [3, 2.5, 1, 1]
diffuse = [0.5, 0.7, 1]
spot_direction = [-2.6, -2.6, -1]
spot_cutoff = 12
[material]
specular = [0.7, 0.7, 0.7]
shininess = 48
[[transform]]
rotate = [-25, 0, 1, 0]
[[transform]]
scale = [0.1, 0.1, 0.1]
[mesh]
obj = "teapot.obj"
crease = 60
"#;
    let scene = Scene::parse(text, &root().join("assets")).unwrap();
    let data = microshade_cli::meshdata::build(&scene.mesh, &scene.base_dir).unwrap();
    // The same data…
    assert_eq!(data.positions, TEAPOT_POSITIONS);
    assert_eq!(data.normals, TEAPOT_NORMALS);
    assert_eq!(data.triangles, TEAPOT_TRIANGLES);
    // …and the same pixels: the CLI's immediate-mode render of the OBJ against the baked
    // const mesh drawn with `Renderer::draw_mesh`.
    let (cli, stats) = microshade_cli::render::render(&scene, &data).unwrap();
    assert_eq!(stats.triangles, 992);
    let baked = render_with_renderer(&scene, &TEAPOT);
    let clear = cli.pixels[0];
    let covered = baked.pixels.iter().filter(|&&p| p != clear).count();
    assert!(covered > 1500, "the teapot covers only {covered} pixels");
    assert_eq!(differing(&cli, &baked), 0);
}

#[test]
fn bake_errors() {
    let tmp = temp_dir("bake-errors");
    let missing = tmp.join("missing.obj");
    let o = run(&["bake", missing.to_str().unwrap(), "--crease", "30"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("missing.obj") && err.contains("cannot read OBJ file"),
        "{err}"
    );
    let bad = tmp.join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap();
    let o = run(&["bake", bad.to_str().unwrap(), "--crease", "30"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.obj:line 3"), "{err}");
}

/// `--normals file` bakes the file's own `vn` normals: the data the renderer takes from the
/// same file (`tests/data/s1.toml`), and a header whose command says so.
#[test]
fn bake_with_the_files_normals() {
    let obj = root().join("cli/tests/data/s1_sphere.obj");
    let o = run(&[
        "bake",
        obj.to_str().unwrap(),
        "--normals",
        "file",
        "--name",
        "S1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("//     microshade bake s1_sphere.obj --normals file --name S1\n"),
        "{text}"
    );
    assert!(text.contains("482 OBJ vertices and 960 triangles; 482 vertices"));
    let (_, mesh) = microshade_cli::load_scene(&root().join("cli/tests/data/s1.toml")).unwrap();
    // The baked normals, read back from the text, are the renderer's.
    let normals: Vec<[i32; 3]> = text
        .split("pub const S1_NORMALS")
        .nth(1)
        .unwrap()
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with("    microshade"))
        .map(|l| {
            let inner = l.split('(').nth(1).unwrap().trim_end_matches("),");
            let v: Vec<i32> = inner.split(", ").map(|c| c.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let want: Vec<[i32; 3]> = mesh
        .normals
        .iter()
        .map(|n| [n.x.to_bits(), n.y.to_bits(), n.z.to_bits()])
        .collect();
    assert_eq!(normals, want);
    // --normals and --crease (or --weighting) exclude each other; one of them is needed.
    for args in [
        &["--normals", "file", "--crease", "30"][..],
        &["--normals", "file", "--weighting", "area"][..],
        &["--normals", "crease"][..],
        &[][..],
    ] {
        let mut all = vec!["bake", obj.to_str().unwrap()];
        all.extend_from_slice(args);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
    }
    // A file without normals on every face is refused, with the face's line.
    let tmp = temp_dir("bake-normals");
    let half = tmp.join("half.obj");
    std::fs::write(&half, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1 2 3\n").unwrap();
    let o = run(&["bake", half.to_str().unwrap(), "--normals", "file"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("the face at line 5 gives no normals"), "{err}");
}
