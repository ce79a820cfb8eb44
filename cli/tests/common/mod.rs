//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use embedded_graphics_core::pixelcolor::{Rgb888, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::Lighting;
use microshade::pipeline::{CachedVertex, FlatNormal, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_cli::image::RgbImage;
use microshade_cli::scene::{Projection, Scene, ShadeModel, Transform};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs the `microshade` binary.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_microshade"))
        .args(args)
        .output()
        .expect("run microshade")
}

/// Runs the binary; returns (exit code, stdout, stderr).
pub fn run_text(args: &[&str]) -> (i32, String, String) {
    let o = run(args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A fresh, empty directory for one test, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// The directory.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// A path inside it.
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A fresh, empty directory named after the process and `tag`.
pub fn temp_dir(tag: &str) -> TempDir {
    let d = std::env::temp_dir().join(format!("microshade-cli-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    TempDir(d)
}

/// Writes `text` as `scene.toml` in a fresh directory; returns the directory and the file.
pub fn scene_file(tag: &str, text: &str) -> (TempDir, PathBuf) {
    let dir = temp_dir(tag);
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).expect("write scene");
    (dir, p)
}

/// Renders `mesh` under `scene` with the library's `Renderer::draw_mesh` (the mesh path, not
/// the immediate context the CLI uses): the matrices multiplied with `Mat4`, the lights
/// transformed by the view matrix by hand.
pub fn render_with_renderer(scene: &Scene, mesh: &Mesh) -> RgbImage {
    let c = microshade::math::Rgb::from_f32(
        scene.image.clear[0],
        scene.image.clear[1],
        scene.image.clear[2],
    )
    .unwrap()
    .to_rgb888();
    let px = draw_with_renderer(scene, mesh, Rgb888::new(c[0], c[1], c[2]));
    RgbImage {
        width: scene.image.width,
        height: scene.image.height,
        pixels: px.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
    }
}

/// [`render_with_renderer`] into an RGB565 framebuffer cleared to `clear`: the raw pixels.
pub fn render_565_with_renderer(scene: &Scene, mesh: &Mesh, clear: u16) -> Vec<u16> {
    use embedded_graphics_core::pixelcolor::raw::RawU16;
    use embedded_graphics_core::pixelcolor::Rgb565;
    use embedded_graphics_core::prelude::RawData;
    let px = draw_with_renderer(scene, mesh, Rgb565::from(RawU16::new(clear)));
    px.iter().map(|&p| RawU16::from(p).into_inner()).collect()
}

fn draw_with_renderer<P: microshade::target::Pixel>(
    scene: &Scene,
    mesh: &Mesh,
    clear: P,
) -> Vec<P> {
    let (w, h) = (scene.image.width, scene.image.height);
    let projection = match &scene.camera.projection {
        Projection::Identity => Mat4::IDENTITY,
        Projection::Perspective(p) => Mat4::perspective(
            p.fovy,
            p.aspect.unwrap_or(f32::from(w) / f32::from(h)),
            p.near,
            p.far,
        ),
        Projection::Frustum(p) => Mat4::frustum(p.left, p.right, p.bottom, p.top, p.near, p.far),
        Projection::Ortho(p) => Mat4::ortho(p.left, p.right, p.bottom, p.top, p.near, p.far),
    };
    let view = match &scene.camera.look_at {
        Some(l) => Mat4::look_at(l.eye, l.center, l.up),
        None => Mat4::IDENTITY,
    };
    let lights: Vec<_> = scene
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let mut light = microshade_cli::render::light(i, l).unwrap();
            use microshade::light::LightPosition as P;
            light.position = match light.position {
                P::Directional(d) => P::Directional(view.transform_direction(d)),
                P::Positional(p) => P::Positional(view.transform_point(p)),
            };
            if let Some(s) = light.spot.as_mut() {
                s.direction = view.transform_direction(s.direction);
            }
            light
        })
        .collect();
    let mut modelview = view;
    for t in &scene.transforms {
        let m = match *t {
            Transform::Translate(v) => {
                Mat4::translate(microshade::math::Vec3::from_f32(v[0], v[1], v[2]).unwrap())
            }
            Transform::Rotate([a, x, y, z]) => Mat4::rotate(a, [x, y, z]),
            Transform::Scale(v) => {
                Mat4::scale(microshade::math::Vec3::from_f32(v[0], v[1], v[2]).unwrap())
            }
        };
        modelview = modelview.mul(&m);
    }
    let model = microshade_cli::render::light_model(&scene.light_model).unwrap();
    let material = microshade_cli::render::material(&scene.material).unwrap();
    let lighting: Lighting = Lighting::new(&model, &lights, &material).unwrap();
    let mut r = Renderer::new(&lighting, w, h).unwrap();
    r.set_modelview(modelview);
    r.projection = projection;
    r.shading = match scene.shade_model {
        ShadeModel::Smooth => Shading::Gouraud,
        ShadeModel::Flat => Shading::Flat,
        ShadeModel::Phong => Shading::Phong,
    };
    r.flat_normal = FlatNormal::Provoking;
    r.cull = microshade_cli::render::cull(scene.cull_face);
    r.front_face = microshade_cli::render::front_face(scene.front_face);
    r.depth_test = scene.image.depth;
    r.interpolation = microshade_cli::render::interpolation(scene);
    let n = usize::from(w) * usize::from(h);
    let mut px = vec![clear; n];
    let mut zb = vec![0u16; n];
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    {
        let mut fb = Framebuffer::new(&mut px, w, h).unwrap();
        let mut depth = DepthBuffer::new(&mut zb, w, 0..h).unwrap();
        depth.clear();
        r.draw_mesh(mesh, &mut cache, &mut fb, &mut depth).unwrap();
    }
    px
}

/// How many pixels differ between two images of the same size.
pub fn differing(a: &RgbImage, b: &RgbImage) -> usize {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(p, q)| p != q)
        .count()
}
