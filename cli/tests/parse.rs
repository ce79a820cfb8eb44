//! Scene-file parsing: every error names its key (or file) and exits non-zero; omitted keys
//! take OpenGL's defaults.

mod common;

use common::{run_text, scene_file};
use microshade::light::{Light, LightModel, Material};
use microshade::math::Vec3;
use microshade_cli::scene::*;

const CUBE: &str = "[mesh]\nshape = \"cube\"\n";

/// Renders `text` through the binary, expecting failure with exit code 1; returns stderr.
fn render_error(tag: &str, text: &str) -> String {
    let (_dir, scene) = scene_file(tag, text);
    let out = scene.with_extension("png");
    let (code, _, err) = run_text(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "exit code for {tag}: stderr {err}");
    assert!(!out.exists(), "no image is written on error");
    assert!(err.contains("scene.toml"), "names the file: {err}");
    err
}

#[test]
fn unknown_top_level_key() {
    let err = render_error(
        "unknown-top",
        &format!("# a scene\nshading = \"flat\"\n{CUBE}"),
    );
    assert!(err.contains("key `shading`"), "{err}");
    assert!(err.contains("unknown field `shading`"), "{err}");
    assert!(err.contains("scene.toml:2:1:"), "line and column: {err}");
    assert!(err.contains("shade_model"), "lists the valid keys: {err}");
}

#[test]
fn unknown_key_inside_a_light() {
    let text =
        format!("{CUBE}\n[[light]]\nposition = [0, 0, 1, 0]\n\n[[light]]\ncolour = [1, 0, 0]\n");
    let err = render_error("unknown-light", &text);
    assert!(err.contains("key `light[1].colour`"), "{err}");
    assert!(err.contains(":8:1:"), "line 8: {err}");
    assert!(err.contains("spot_cutoff"), "lists the valid keys: {err}");
}

#[test]
fn unknown_key_in_a_nested_table() {
    let err = render_error(
        "unknown-camera",
        &format!("{CUBE}[camera]\nperspective = {{ fovy = 40, near = 1, far = 10, aspct = 1 }}\n"),
    );
    assert!(err.contains("key `camera.perspective.aspct`"), "{err}");
}

#[test]
fn wrong_types() {
    let err = render_error(
        "type-shininess",
        &format!("{CUBE}[material]\nshininess = \"shiny\"\n"),
    );
    assert!(err.contains("key `material.shininess`"), "{err}");
    assert!(err.contains("invalid type"), "{err}");
    let err = render_error("type-width", &format!("{CUBE}[image]\nwidth = 1.5\n"));
    assert!(err.contains("key `image.width`"), "{err}");
    let err = render_error(
        "type-colour",
        &format!("{CUBE}[[light]]\ndiffuse = [1, \"x\", 0]\n"),
    );
    assert!(err.contains("key `light[0].diffuse[1]`"), "{err}");
    let err = render_error("type-depth", &format!("{CUBE}[image]\ndepth = 1\n"));
    assert!(err.contains("key `image.depth`"), "{err}");
    let err = render_error("type-enum", &format!("shade_model = \"gouraud\"\n{CUBE}"));
    assert!(err.contains("key `shade_model`"), "{err}");
    assert!(
        err.contains("`smooth`, `flat`"),
        "lists the variants: {err}"
    );
    let err = render_error(
        "type-len",
        &format!("{CUBE}[[transform]]\nrotate = [30, 0, 1]\n"),
    );
    assert!(err.contains("key `transform[0].rotate`"), "{err}");
}

#[test]
fn missing_obj_file() {
    let err = render_error("missing-obj", "[mesh]\nobj = \"no-such-mesh.obj\"\n");
    assert!(err.contains("mesh.obj"), "{err}");
    assert!(err.contains("no-such-mesh.obj"), "names the path: {err}");
    assert!(err.contains("cannot read OBJ file"), "{err}");
}

#[test]
fn missing_scene_file() {
    let dir = common::temp_dir("missing-scene");
    let p = dir.join("absent.toml");
    let (code, _, err) = run_text(&["render", p.to_str().unwrap(), "-o", "x.png"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("absent.toml") && err.contains("cannot read scene file"),
        "{err}"
    );
}

#[test]
fn obj_errors_name_file_and_line() {
    let (_dir, scene) = scene_file("bad-obj", "[mesh]\nobj = \"bad.obj\"\n");
    let obj = scene.with_file_name("bad.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(err.contains("bad.obj:line 4"), "{err}");
    // A face the library would reject: two corners at the same position (welded).
    std::fs::write(
        &obj,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("the face at line 6") && err.contains("twice"),
        "{err}"
    );
    // Coordinates beyond the library's ±16384 (without normalize).
    std::fs::write(&obj, "v 0 0 0\nv 20000 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.obj: the vertex at line 2 ") && err.contains("16384"),
        "{err}"
    );
}

#[test]
fn nine_lights() {
    let text = format!("{CUBE}{}", "[[light]]\n".repeat(9));
    let err = render_error("nine-lights", &text);
    assert!(err.contains("key `light`"), "{err}");
    assert!(err.contains("at most 8"), "{err}");
}

#[test]
fn bad_shininess() {
    let err = render_error("shininess", &format!("{CUBE}[material]\nshininess = 129\n"));
    assert!(err.contains("key `material.shininess`"), "{err}");
    assert!(err.contains("0..=128"), "{err}");
    assert!(err.contains(":4:13:"), "points at the value: {err}");
    let err = render_error(
        "shininess-neg",
        &format!("{CUBE}[material]\nshininess = -1\n"),
    );
    assert!(err.contains("key `material.shininess`"), "{err}");
}

#[test]
fn transform_with_two_operations() {
    let text = format!("{CUBE}[[transform]]\ntranslate = [0, 0, -3]\nscale = [2, 2, 2]\n");
    let err = render_error("two-ops", &text);
    assert!(err.contains("key `transform[0]`"), "{err}");
    assert!(
        err.contains("exactly one of `translate`, `rotate` and `scale`"),
        "{err}"
    );
    assert!(err.contains("`translate` and `scale`"), "{err}");
    let err = render_error("no-op", &format!("{CUBE}[[transform]]\n"));
    assert!(err.contains("this one has none"), "{err}");
}

#[test]
fn out_of_range_values_name_their_keys() {
    for (tag, text, key) in [
        ("cutoff", "[[light]]\nspot_cutoff = 100\n", "light[0].spot_cutoff"),
        ("colour", "[material]\ndiffuse = [1.5, 0, 0]\n", "material.diffuse"),
        ("atten", "[[light]]\nlinear_attenuation = -1\n", "light[0].linear_attenuation"),
        ("exponent", "[[light]]\nspot_exponent = 200\n", "light[0].spot_exponent"),
        ("size", "[image]\nwidth = 4096\n", "image.width"),
        ("step", "perspective_step = 9\n", "perspective_step"),
        ("fovy", "[camera]\nperspective = { fovy = 180, near = 1, far = 9 }\n", "camera.perspective"),
        ("near", "[camera]\nfrustum = { left = -1, right = 1, bottom = -1, top = 1, near = 0, far = 9 }\n", "camera"),
        ("two-proj", "[camera]\northo = { left = -1, right = 1, bottom = -1, top = 1, near = 1, far = 9 }\nfrustum = { left = -1, right = 1, bottom = -1, top = 1, near = 1, far = 9 }\n", "camera"),
        ("lookat", "[camera]\nlook_at = { eye = [0, 0, 1], center = [0, 0, 1] }\n", "camera.look_at"),
        ("nan", "[[transform]]\ntranslate = [nan, 0, 0]\n", "transform[0].translate"),
    ] {
        let text = if text.starts_with('[') {
            format!("{CUBE}{text}")
        } else {
            format!("{text}{CUBE}")
        };
        let err = render_error(tag, &text);
        assert!(err.contains(&format!("key `{key}`")), "{tag}: {err}");
    }
}

#[test]
fn mesh_errors_name_their_keys() {
    for (tag, text, needle) in [
        (
            "no-mesh",
            "shade_model = \"flat\"\n",
            "missing field `mesh`",
        ),
        (
            "two-sources",
            "[mesh]\nshape = \"cube\"\nobj = \"a.obj\"\n",
            "exactly one of",
        ),
        (
            "bad-param",
            "[mesh]\nshape = \"cube\"\nradius = 2\n",
            "`radius` does not apply to shape \"cube\"",
        ),
        (
            "bad-shape",
            "[mesh]\nshape = \"torus\"\nmajor = 0.2\nminor = 0.5\n",
            "0 < minor < major",
        ),
        (
            "param-no-shape",
            "[mesh]\nobj = \"a.obj\"\nsegments = 8\n",
            "`segments` is a shape parameter",
        ),
        (
            "crease",
            "[mesh]\nobj = \"a.obj\"\ncrease = 200\n",
            "crease must be in 0..=180",
        ),
        (
            "shape-kind",
            "[mesh]\nshape = \"teapot\"\n",
            "unknown variant `teapot`",
        ),
        ("empty", "[mesh]\ntriangles = []\n", "`triangles` is empty"),
    ] {
        let err = render_error(tag, text);
        assert!(err.contains(needle), "{tag}: {err}");
        if tag != "no-mesh" {
            assert!(err.contains("key `mesh"), "{tag}: {err}");
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &[][..],
        &["draw", "x.toml"][..],
        &["render"][..],
        &["render", "a.toml", "b.toml"][..],
        &["render", "a.toml", "--size", "3"][..],
        &["render", "a.toml", "-o"][..],
        &["bake", "a.obj"][..],
        &["bake", "a.obj", "--crease", "x"][..],
        &["bake", "a.obj", "--crease", "200"][..],
        &["bake", "a.obj", "--crease", "30", "--weighting", "mean"][..],
        &["bake", "a.obj", "--crease", "30", "--name", "lower"][..],
        &["bake", "a.obj", "--crease", "30", "-o", "x", "-o", "y"][..],
        &["render", "a.toml", "--format", "rgb444"][..],
        &["render", "a.toml", "--turntable", "0"][..],
        &["render", "a.toml", "--stats=yes"][..],
    ] {
        let (code, _, err) = run_text(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("microshade: error:"), "{args:?}: {err}");
    }
    // Every subcommand has its help, on standard output, with exit code 0.
    let (code, out, _) = run_text(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("render") && out.contains("bake") && out.contains("Exit codes"));
    for (cmd, options) in [
        (
            "render",
            &["--output", "--format", "--turntable", "--stats"][..],
        ),
        (
            "bake",
            &[
                "--crease",
                "--name",
                "--output",
                "--weighting",
                "--normalize",
            ][..],
        ),
    ] {
        for args in [&[cmd, "--help"][..], &["help", cmd][..], &[cmd, "-h"][..]] {
            let (code, out, err) = run_text(args);
            assert_eq!(code, 0, "{args:?}: {err}");
            for o in options {
                assert!(out.contains(o), "{args:?} documents {o}: {out}");
            }
        }
    }
}

#[test]
fn omitted_keys_take_the_gl_defaults() {
    let s = Scene::parse(CUBE, std::path::Path::new("")).unwrap();
    assert_eq!(
        s.image,
        ImageSpec {
            width: 240,
            height: 240,
            clear: [0.0; 3],
            depth: true
        }
    );
    assert_eq!(s.camera.projection, Projection::Identity);
    assert_eq!(s.camera.look_at, None);
    assert_eq!(
        s.light_model,
        LightModelSpec {
            ambient: [0.2; 3],
            local_viewer: false,
            two_side: false,
            specular: SpecularForm::HalfVector,
            attenuation: AttenuationForm::Unclamped,
            spot_on_directional: true,
        }
    );
    assert_eq!(s.shade_model, ShadeModel::Smooth);
    assert_eq!(s.cull_face, CullFace::None);
    assert_eq!(s.front_face, FrontFace::Ccw);
    assert_eq!(s.interpolation, InterpolationMode::Linear);
    assert_eq!(s.perspective_step, 0);
    assert!(
        s.lights.is_empty(),
        "no [[light]]: no light enabled, as in OpenGL"
    );
    assert_eq!(
        s.material,
        MaterialSpec {
            ambient: [0.2; 3],
            diffuse: [0.8; 3],
            specular: [0.0; 3],
            emission: [0.0; 3],
            shininess: 0,
        }
    );
    assert!(s.transforms.is_empty());
    assert_eq!(s.mesh.source, MeshSource::Shape(Shape::Cube { half: 1.0 }));
    assert_eq!(s.mesh.crease, None, "a shape keeps its own normals");

    // The library values they map to are OpenGL's.
    use microshade_cli::render;
    assert_eq!(
        render::light_model(&s.light_model).unwrap(),
        LightModel::opengl()
    );
    assert_eq!(render::material(&s.material).unwrap(), Material::DEFAULT);
}

#[test]
fn light_defaults_depend_on_the_index() {
    let s = Scene::parse(
        &format!("{CUBE}[[light]]\n[[light]]\n"),
        std::path::Path::new(""),
    )
    .unwrap();
    let l0 = LightSpec {
        position: [0.0, 0.0, 1.0, 0.0],
        ambient: [0.0; 3],
        diffuse: [1.0; 3],
        specular: [1.0; 3],
        constant_attenuation: 1.0,
        linear_attenuation: 0.0,
        quadratic_attenuation: 0.0,
        spot_direction: [0.0, 0.0, -1.0],
        spot_exponent: 0,
        spot_cutoff: 180.0,
    };
    assert_eq!(s.lights[0], l0);
    assert_eq!(
        s.lights[1],
        LightSpec {
            diffuse: [0.0; 3],
            specular: [0.0; 3],
            ..l0.clone()
        }
    );
    let z = Vec3::from_f32(0.0, 0.0, 1.0).unwrap();
    assert_eq!(
        microshade_cli::render::light(0, &s.lights[0]).unwrap(),
        Light::directional(z),
        "GL_LIGHT0's defaults: a white directional light along +z"
    );
}

#[test]
fn given_keys_are_read() {
    let text = r#"
shade_model = "phong"
cull_face = "back"
front_face = "cw"
interpolation = "perspective"
perspective_step = 3

[image]
width = 96
height = 64
clear = [0.1, 0.2, 0.3]
depth = false

[camera]
perspective = { fovy = 45, near = 0.5, far = 50 }
look_at = { eye = [1, 2, 3], center = [0, 0, 0] }

[light_model]
ambient = [0.1, 0.1, 0.1]
local_viewer = true
two_side = true
specular = "reflection"
attenuation = "clamped"
spot_on_directional = false

[[light]]
position = [1, 2, 3, 1]
spot_cutoff = 30
spot_exponent = 10
spot_direction = [-1, -2, -3]
quadratic_attenuation = 0.5

[material]
shininess = 128
emission = [0.1, 0, 0]

[[transform]]
translate = [0, 0, -3]
[[transform]]
rotate = [30, 0, 1, 0]
[[transform]]
scale = [2, 2, 2]

[mesh]
obj = "x.obj"
normalize = true
weighting = "area"
"#;
    let s = Scene::parse(text, std::path::Path::new("base")).unwrap();
    assert_eq!(s.shade_model, ShadeModel::Phong);
    assert_eq!(s.cull_face, CullFace::Back);
    assert_eq!(s.front_face, FrontFace::Cw);
    assert_eq!(s.interpolation, InterpolationMode::Perspective);
    assert_eq!(s.perspective_step, 3);
    assert_eq!(
        (s.image.width, s.image.height, s.image.depth),
        (96, 64, false)
    );
    match &s.camera.projection {
        Projection::Perspective(p) => {
            assert_eq!((p.fovy, p.aspect, p.near, p.far), (45.0, None, 0.5, 50.0))
        }
        p => panic!("{p:?}"),
    }
    assert_eq!(s.camera.look_at.as_ref().unwrap().up, [0.0, 1.0, 0.0]);
    assert!(s.light_model.local_viewer && s.light_model.two_side);
    assert_eq!(s.lights[0].spot_cutoff, 30.0);
    assert_eq!(s.lights[0].diffuse, [1.0; 3]);
    assert_eq!(s.material.shininess, 128);
    assert_eq!(
        s.transforms,
        vec![
            Transform::Translate([0.0, 0.0, -3.0]),
            Transform::Rotate([30.0, 0.0, 1.0, 0.0]),
            Transform::Scale([2.0; 3]),
        ]
    );
    assert_eq!(
        s.mesh,
        MeshSpec {
            source: MeshSource::Obj {
                path: "x.obj".into(),
                normalize: true,
                normals: ObjNormals::Auto,
            },
            crease: None,
            weighting: WeightingSpec::Area,
        }
    );
    assert_eq!(s.base_dir, std::path::PathBuf::from("base"));
}
