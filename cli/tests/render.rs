//! Rendering: every demo scene renders and shows something, through both the CLI's immediate
//! context and the library's mesh path; a scene rendered by the binary equals the same scene
//! written directly against the library API, pixel for pixel.

mod common;

use common::{differing, render_with_renderer, root, run_text, scene_file};
use embedded_graphics_core::pixelcolor::{Rgb888, RgbColor};
use microshade::geometry::{shapes, Mesh};
use microshade::light::{Attenuation, Light, LightModel, Lighting, Material, Spot, Viewer};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, Cull, FlatNormal, Interpolation, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_cli::image::RgbImage;
use microshade_cli::scene::Scene;

const DEMOS: [&str; 9] = [
    "teapot",
    "bunny",
    "shapes-sphere",
    "shapes-torus",
    "shapes-cube",
    "shapes-cylinder",
    "shapes-icosphere",
    "cube-crease",
    "immediate",
];

/// Pixels other than the clear colour, and distinct colours.
fn coverage(img: &RgbImage, clear: [u8; 3]) -> (usize, usize) {
    let covered = img.pixels.iter().filter(|&&p| p != clear).count();
    let mut colours = img.pixels.clone();
    colours.sort_unstable();
    colours.dedup();
    (covered, colours.len())
}

fn clear_of(scene: &Scene) -> [u8; 3] {
    let c = scene.image.clear;
    Rgb::from_f32(c[0], c[1], c[2]).unwrap().to_rgb888()
}

#[test]
fn every_demo_scene_renders_and_matches_the_mesh_path() {
    let dir = root().join("demo");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    found.sort();
    for d in DEMOS {
        assert!(found.iter().any(|f| f == d), "demo/{d}.toml is missing");
    }
    for name in &found {
        let path = dir.join(format!("{name}.toml"));
        let (mut scene, mesh) = microshade_cli::load_scene(&path).unwrap();
        // Small images keep the debug-build test fast; the aspect stays 1.
        scene.image.width = 96;
        scene.image.height = 96;
        let (img, stats) = microshade_cli::render::render(&scene, &mesh).unwrap();
        let (covered, colours) = coverage(&img, clear_of(&scene));
        assert!(
            covered > 96 * 96 / 8,
            "{name}: only {covered} pixels differ from the clear colour"
        );
        assert!(colours > 30, "{name}: only {colours} colours: no shading?");
        assert!(stats.rasterized > 0, "{name}: {stats:?}");
        let direct = render_with_renderer(&scene, &mesh.mesh().unwrap());
        assert_eq!(
            differing(&img, &direct),
            0,
            "{name}: the immediate context and Renderer::draw_mesh differ"
        );
    }
}

#[test]
fn the_binary_renders_a_demo_scene_to_png() {
    let tmp = common::temp_dir("demo-png");
    let out = tmp.join("cube.png");
    let scene = root().join("demo/shapes-cube.toml");
    let (code, stdout, err) = run_text(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("240×240, 12 triangles"), "{stdout}");
    let png = RgbImage::load_png(&out).unwrap();
    let (s, m) = microshade_cli::load_scene(&scene).unwrap();
    let (img, _) = microshade_cli::render::render(&s, &m).unwrap();
    assert_eq!(png, img);
}

const SCENE: &str = r#"
shade_model = "SHADE"
cull_face = "back"
interpolation = "perspective"
perspective_step = 2

[image]
width = 96
height = 96
clear = [0.1, 0.2, 0.3]

[camera]
perspective = { fovy = 45, near = 1, far = 10 }
look_at = { eye = [0.5, 2, 3], center = [0, 0, 0] }

[light_model]
ambient = [0.1, 0.1, 0.1]
local_viewer = true

[[light]]
position = [-1, 1, 1, 0]
diffuse = [0.9, 0.9, 0.8]
specular = [1, 1, 1]

[[light]]
position = [1, 2, 1, 1]
diffuse = [0.3, 0.5, 1]
specular = [0.5, 0.5, 1]
linear_attenuation = 0.2
spot_direction = [-1, -2, -1]
spot_cutoff = 30
spot_exponent = 4

[material]
ambient = [0.2, 0.6, 0.3]
diffuse = [0.2, 0.6, 0.3]
specular = [0.6, 0.6, 0.6]
shininess = 40

[[transform]]
translate = [0, 0.1, 0]

[[transform]]
rotate = [30, 1, 0, 0]

[[transform]]
scale = [1.2, 1, 1.2]

[mesh]
shape = "torus"
major = 0.7
minor = 0.3
segments = 24
sides = 12
"#;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).unwrap()
}

fn rgb(r: f32, g: f32, b: f32) -> Rgb {
    Rgb::from_f32(r, g, b).unwrap()
}

/// `SCENE`, written directly against the library: the torus generator, gluLookAt-style
/// matrices composed with `Mat4::mul`, lights moved into eye space by hand, `draw_mesh`.
fn library_render(shading: Shading) -> RgbImage {
    let size = shapes::torus_size(24, 12).unwrap();
    let mut p = vec![Vec3::ZERO; size.vertices];
    let mut n = vec![Vec3::ZERO; size.vertices];
    let mut t = vec![[0u16; 3]; size.triangles];
    shapes::torus(0.7, 0.3, 24, 12, &mut p, &mut n, &mut t).unwrap();
    let mesh = Mesh::new(&p, &n, &t).unwrap();

    let view = Mat4::look_at([0.5, 2.0, 3.0], [0.0; 3], [0.0, 1.0, 0.0]);
    let mut key = Light::directional(view.transform_direction(v(-1.0, 1.0, 1.0)));
    key.diffuse = rgb(0.9, 0.9, 0.8);
    let cone = Spot::from_degrees(view.transform_direction(v(-1.0, -2.0, -1.0)), 4, 30.0).unwrap();
    let mut spot = Light::spot(view.transform_point(v(1.0, 2.0, 1.0)), cone);
    spot.diffuse = rgb(0.3, 0.5, 1.0);
    spot.specular = rgb(0.5, 0.5, 1.0);
    spot.attenuation = Attenuation::from_f32(1.0, 0.2, 0.0).unwrap();
    let model = LightModel {
        global_ambient: rgb(0.1, 0.1, 0.1),
        viewer: Viewer::Local,
        ..LightModel::opengl()
    };
    let material = Material {
        ambient: rgb(0.2, 0.6, 0.3),
        diffuse: rgb(0.2, 0.6, 0.3),
        specular: rgb(0.6, 0.6, 0.6),
        shininess: 40,
        ..Material::DEFAULT
    };
    let lighting: Lighting = Lighting::new(&model, &[key, spot], &material).unwrap();

    let mut r = Renderer::new(&lighting, 96, 96).unwrap();
    r.set_modelview(
        view.mul(&Mat4::translate(v(0.0, 0.1, 0.0)))
            .mul(&Mat4::rotate(30.0, [1.0, 0.0, 0.0]))
            .mul(&Mat4::scale(v(1.2, 1.0, 1.2))),
    );
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    r.shading = shading;
    r.flat_normal = FlatNormal::Provoking; // glShadeModel(GL_FLAT): the provoking vertex
    r.cull = Cull::Back;
    r.depth_test = true;
    r.interpolation = Interpolation::Perspective { log2_step: 2 };

    let c = rgb(0.1, 0.2, 0.3).to_rgb888();
    let mut px = vec![Rgb888::new(c[0], c[1], c[2]); 96 * 96];
    let mut zb = vec![0u16; 96 * 96];
    let mut cache = vec![CachedVertex::default(); p.len()];
    let mut fb = Framebuffer::new(&mut px, 96, 96).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 96, 0..96).unwrap();
    depth.clear();
    r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth).unwrap();
    RgbImage {
        width: 96,
        height: 96,
        pixels: px.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
    }
}

#[test]
fn cli_render_equals_the_library_api() {
    for (shade, shading) in [
        ("smooth", Shading::Gouraud),
        ("flat", Shading::Flat),
        ("phong", Shading::Phong),
    ] {
        let (dir, scene) = scene_file(&format!("api-{shade}"), &SCENE.replace("SHADE", shade));
        let out = dir.join("out.png");
        let (code, _, err) = run_text(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let cli = RgbImage::load_png(&out).unwrap();
        let lib = library_render(shading);
        let (covered, colours) = coverage(&lib, rgb(0.1, 0.2, 0.3).to_rgb888());
        assert!(
            covered > 1500 && colours > 30,
            "{shade}: {covered} px, {colours} colours"
        );
        assert_eq!(differing(&cli, &lib), 0, "{shade}: CLI and library differ");
    }
}

#[test]
fn output_defaults_to_the_scene_name() {
    let (dir, scene) = scene_file(
        "default-out",
        "[image]\nwidth = 16\nheight = 16\n[mesh]\nshape = \"cube\"\nhalf = 0.5\n",
    );
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let img = RgbImage::load_png(&dir.join("scene.png")).unwrap();
    assert_eq!((img.width, img.height), (16, 16));
}
