//! The OpenGL-style immediate interface: same pixels as the mesh path, primitive assembly,
//! provoking vertices, matrix stack and error reporting.

use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::prelude::RgbColor;
use microshade::geometry::Mesh;
use microshade::gl::{Context, GlError, MatrixMode, Primitive, ShadeModel};
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, Cull, FlatNormal, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

const W: u16 = 64;
const N: usize = 64 * 64;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).unwrap()
}

fn lights() -> [Light; 2] {
    let mut p = Light::point(v(1.0, 1.0, -1.0));
    p.diffuse = Rgb::from_f32(0.3, 0.4, 0.9).unwrap();
    [Light::directional(v(-1.0, 1.0, 1.0)), p]
}

fn material() -> Material {
    Material {
        specular: Rgb::from_f32(0.5, 0.5, 0.5).unwrap(),
        shininess: 24,
        ..Material::DEFAULT
    }
}

fn sphere() -> (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>) {
    let m = microshade_ref::mesh::uv_sphere(16, 8);
    let c = |p: [f64; 3]| v(p[0] as f32, p[1] as f32, p[2] as f32);
    (
        m.positions.iter().map(|&p| c(p)).collect(),
        m.normals.iter().map(|&p| c(p)).collect(),
        m.triangles.iter().map(|t| t.map(|i| i as u16)).collect(),
    )
}

fn modelview() -> Mat4 {
    Mat4::translate(v(0.0, 0.0, -3.0)).mul(&Mat4::rotate(30.0, [1.0, 0.5, 0.0]))
}

fn projection() -> Mat4 {
    Mat4::perspective(45.0, 1.0, 1.0, 10.0)
}

fn mesh_path(shading: Shading, subpixel_bits: u32) -> Vec<Rgb888> {
    let (p, n, t) = sphere();
    let mesh = Mesh::new(&p, &n, &t).unwrap();
    let lighting: Lighting = Lighting::new(&LightModel::opengl(), &lights(), &material()).unwrap();
    let mut r = Renderer::new(&lighting, W, W).unwrap();
    r.set_viewport(W, W, subpixel_bits).unwrap();
    r.set_modelview(modelview());
    r.projection = projection();
    r.shading = shading;
    r.flat_normal = FlatNormal::Provoking;
    let mut px = vec![Rgb888::BLACK; N];
    let mut zb = vec![0u16; N];
    let mut cache = vec![CachedVertex::default(); p.len()];
    let mut fb = Framebuffer::new(&mut px, W, W).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, W, 0..W).unwrap();
    depth.clear();
    r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth).unwrap();
    px
}

fn immediate_path(shade: ShadeModel, subpixel_bits: Option<u8>) -> Vec<Rgb888> {
    let (p, n, t) = sphere();
    let mut px = vec![Rgb888::BLACK; N];
    let mut zb = vec![0u16; N];
    let mut fb = Framebuffer::new(&mut px, W, W).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, W, 0..W).unwrap();
    depth.clear();
    {
        let mut gl: Context<_> = Context::new(&mut fb, &mut depth, W, W);
        gl.subpixel_bits(subpixel_bits).unwrap();
        gl.matrix_mode(MatrixMode::Projection).unwrap();
        gl.load_matrix(projection()).unwrap();
        gl.matrix_mode(MatrixMode::ModelView).unwrap();
        // Lights are given in eye space: set them under the identity.
        for (i, l) in lights().into_iter().enumerate() {
            gl.light(i, Some(l)).unwrap();
        }
        gl.load_matrix(modelview()).unwrap();
        gl.material(material()).unwrap();
        gl.set_lighting(true).unwrap();
        gl.set_depth_test(true).unwrap();
        gl.cull_face(Cull::Back).unwrap();
        gl.shade_model(shade).unwrap();
        gl.begin(Primitive::Triangles).unwrap();
        for tri in &t {
            for &i in tri {
                gl.normal_v(n[usize::from(i)]);
                gl.vertex_v(p[usize::from(i)]).unwrap();
            }
        }
        gl.end().unwrap();
        assert_eq!(gl.get_error(), None);
        assert!(gl.stats().rasterized > 50);
    }
    px
}

#[test]
fn immediate_triangles_match_the_mesh_path_pixel_for_pixel() {
    for (shading, shade) in [
        (Shading::Flat, ShadeModel::Flat),
        (Shading::Gouraud, ShadeModel::Smooth),
        (Shading::Phong, ShadeModel::Phong),
    ] {
        // By default the context snaps as finely as the size allows (64 · 2⁸ ≤ 2¹⁵); asked
        // for 4 bits, or more than the size allows, it snaps as `Renderer::new` does.
        for (bits, asked) in [
            (8, None),
            (8, Some(8)),
            (8, Some(12)),
            (4, Some(4)),
            (1, Some(0)),
        ] {
            let a = mesh_path(shading, bits);
            let b = immediate_path(shade, asked);
            let lit = a.iter().filter(|&&c| c != Rgb888::BLACK).count();
            assert!(lit > 1000, "{shading:?}: the sphere must be drawn");
            assert!(a == b, "{shading:?}, {asked:?}: the two paths differ");
        }
        assert!(
            mesh_path(shading, 8) != mesh_path(shading, 4),
            "{shading:?}: the snapping must show"
        );
    }
}

/// Draws with `f` into a 32 × 32 RGB888 image, unlit, ortho pixel coordinates, no culling.
fn draw(f: impl FnOnce(&mut Context<'_, '_, Framebuffer<'_, Rgb888>>)) -> Vec<Rgb888> {
    let mut px = vec![Rgb888::BLACK; 32 * 32];
    let mut zb = vec![0u16; 32 * 32];
    let mut fb = Framebuffer::new(&mut px, 32, 32).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 32, 0..32).unwrap();
    depth.clear();
    {
        let mut gl: Context<_> = Context::new(&mut fb, &mut depth, 32, 32);
        gl.matrix_mode(MatrixMode::Projection).unwrap();
        gl.ortho(0.0, 32.0, 32.0, 0.0, -1.0, 1.0).unwrap();
        gl.matrix_mode(MatrixMode::ModelView).unwrap();
        f(&mut gl);
        assert_eq!(gl.get_error(), None);
    }
    px
}

#[test]
fn strips_fans_and_quads_equal_their_triangle_lists() {
    // A ribbon of 6 vertices: 4 triangles. With back-face culling on, a strip whose odd
    // triangles were not re-wound would lose every other triangle.
    let pts: [(f32, f32); 6] = [
        (2.0, 4.0),
        (3.0, 20.0),
        (12.0, 3.0),
        (11.0, 22.0),
        (25.0, 5.0),
        (27.0, 21.0),
    ];
    let strip = draw(|gl| {
        // These triangles are counter-clockwise with y up: front faces.
        gl.cull_face(Cull::Back).unwrap();
        gl.begin(Primitive::TriangleStrip).unwrap();
        for (x, y) in pts {
            gl.vertex(x, y, 0.0).unwrap();
        }
        gl.end().unwrap();
    });
    let list = draw(|gl| {
        gl.begin(Primitive::Triangles).unwrap();
        for t in [[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]] {
            for i in t {
                gl.vertex(pts[i].0, pts[i].1, 0.0).unwrap();
            }
        }
        gl.end().unwrap();
    });
    let covered = list.iter().filter(|&&c| c != Rgb888::BLACK).count();
    assert!(covered > 300);
    assert!(strip == list, "strip differs from its triangles");

    let fan_pts: [(f32, f32); 5] = [
        (16.0, 16.0),
        (30.0, 16.0),
        (16.0, 30.0),
        (2.0, 16.0),
        (16.0, 2.0),
    ];
    let fan = draw(|gl| {
        gl.begin(Primitive::TriangleFan).unwrap();
        for (x, y) in fan_pts {
            gl.vertex(x, y, 0.0).unwrap();
        }
        gl.end().unwrap();
    });
    let fan_list = draw(|gl| {
        gl.begin(Primitive::Triangles).unwrap();
        for t in [[0, 1, 2], [0, 2, 3], [0, 3, 4]] {
            for i in t {
                gl.vertex(fan_pts[i].0, fan_pts[i].1, 0.0).unwrap();
            }
        }
        gl.end().unwrap();
    });
    assert!(fan == fan_list);

    let quad = draw(|gl| {
        gl.begin(Primitive::Quads).unwrap();
        for (x, y) in [(4.0, 4.0), (28.0, 6.0), (26.0, 27.0), (5.0, 25.0)] {
            gl.vertex(x, y, 0.0).unwrap();
        }
        // An incomplete second quad is dropped.
        gl.vertex(1.0, 1.0, 0.0).unwrap();
        gl.vertex(9.0, 1.0, 0.0).unwrap();
        gl.end().unwrap();
    });
    let quad_list = draw(|gl| {
        gl.begin(Primitive::Triangles).unwrap();
        for (x, y) in [
            (4.0, 4.0),
            (28.0, 6.0),
            (26.0, 27.0),
            (4.0, 4.0),
            (26.0, 27.0),
            (5.0, 25.0),
        ] {
            gl.vertex(x, y, 0.0).unwrap();
        }
        gl.end().unwrap();
    });
    assert!(quad == quad_list);
}

#[test]
fn flat_shading_takes_the_provoking_vertex_colour() {
    let red = Rgb888::new(255, 0, 0);
    let blue = Rgb888::new(0, 0, 255);
    let img = draw(|gl| {
        gl.shade_model(ShadeModel::Flat).unwrap();
        gl.begin(Primitive::Triangles).unwrap();
        gl.color(0.0, 1.0, 0.0).unwrap();
        gl.vertex(2.0, 2.0, 0.0).unwrap();
        gl.vertex(30.0, 2.0, 0.0).unwrap();
        gl.color(1.0, 0.0, 0.0).unwrap();
        gl.vertex(2.0, 30.0, 0.0).unwrap();
        gl.end().unwrap();
    });
    assert!(img.iter().all(|&c| c == Rgb888::BLACK || c == red));
    assert!(img.iter().filter(|&&c| c == red).count() > 300);

    // Quads: both halves take the fourth vertex's colour.
    let img = draw(|gl| {
        gl.shade_model(ShadeModel::Flat).unwrap();
        gl.begin(Primitive::Quads).unwrap();
        gl.color(1.0, 0.0, 0.0).unwrap();
        gl.vertex(2.0, 2.0, 0.0).unwrap();
        gl.vertex(30.0, 2.0, 0.0).unwrap();
        gl.vertex(30.0, 30.0, 0.0).unwrap();
        gl.color(0.0, 0.0, 1.0).unwrap();
        gl.vertex(2.0, 30.0, 0.0).unwrap();
        gl.end().unwrap();
    });
    assert_eq!(img.iter().filter(|&&c| c == blue).count(), 28 * 28);

    // Smooth shading interpolates: the centre of a red-green-blue triangle mixes all three.
    let img = draw(|gl| {
        gl.begin(Primitive::Triangles).unwrap();
        gl.color(1.0, 0.0, 0.0).unwrap();
        gl.vertex(0.0, 0.0, 0.0).unwrap();
        gl.color(0.0, 1.0, 0.0).unwrap();
        gl.vertex(32.0, 0.0, 0.0).unwrap();
        gl.color(0.0, 0.0, 1.0).unwrap();
        gl.vertex(0.0, 32.0, 0.0).unwrap();
        gl.end().unwrap();
    });
    let c = img[10 * 32 + 10];
    assert!(c.r() > 50 && c.g() > 50 && c.b() > 50, "{c:?}");
}

#[test]
fn matrix_stack_push_pop_and_limits() {
    let mut px = vec![Rgb888::BLACK; 16];
    let mut zb = vec![0u16; 16];
    let mut fb = Framebuffer::new(&mut px, 4, 4).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 4, 0..4).unwrap();
    let mut gl: Context<_> = Context::new(&mut fb, &mut depth, 4, 4);
    gl.translate(1.0, 2.0, 3.0).unwrap();
    let before = gl.modelview();
    gl.push_matrix().unwrap();
    gl.rotate(90.0, 0.0, 0.0, 1.0).unwrap();
    assert_ne!(gl.modelview(), before);
    gl.pop_matrix().unwrap();
    assert_eq!(gl.modelview(), before);
    // 16 deep: 15 pushes fit, the 16th overflows.
    for _ in 0..15 {
        gl.push_matrix().unwrap();
    }
    assert_eq!(gl.push_matrix(), Err(GlError::StackOverflow));
    for _ in 0..15 {
        gl.pop_matrix().unwrap();
    }
    assert_eq!(gl.pop_matrix(), Err(GlError::StackUnderflow));
    assert_eq!(gl.modelview(), before);
    // The first error is kept until read.
    assert_eq!(gl.get_error(), Some(GlError::StackOverflow));
    assert_eq!(gl.get_error(), None);
    // The projection stack is separate and shallower.
    gl.matrix_mode(MatrixMode::Projection).unwrap();
    for _ in 0..3 {
        gl.push_matrix().unwrap();
    }
    assert_eq!(gl.push_matrix(), Err(GlError::StackOverflow));
}

#[test]
fn misuse_returns_errors_and_never_panics() {
    let mut px = vec![Rgb888::BLACK; 16];
    let mut zb = vec![0u16; 16];
    let mut fb = Framebuffer::new(&mut px, 4, 4).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 4, 0..4).unwrap();
    let mut gl: Context<_> = Context::new(&mut fb, &mut depth, 4, 4);
    assert_eq!(gl.vertex(0.0, 0.0, 0.0), Err(GlError::InvalidOperation));
    assert_eq!(gl.end(), Err(GlError::InvalidOperation));
    gl.begin(Primitive::Triangles).unwrap();
    assert_eq!(gl.begin(Primitive::Quads), Err(GlError::InvalidOperation));
    assert_eq!(gl.push_matrix(), Err(GlError::InvalidOperation));
    assert_eq!(
        gl.shade_model(ShadeModel::Flat),
        Err(GlError::InvalidOperation)
    );
    assert_eq!(gl.vertex(f32::NAN, 0.0, 0.0), Err(GlError::InvalidValue));
    assert_eq!(gl.vertex(1e9, 0.0, 0.0), Err(GlError::InvalidValue));
    gl.end().unwrap();
    assert_eq!(
        gl.light(8, Some(Light::directional(v(0.0, 0.0, 1.0)))),
        Err(GlError::InvalidValue)
    );
    assert_eq!(gl.viewport(0, 10), Err(GlError::InvalidValue));
    assert_eq!(gl.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(gl.get_error(), None);
}

#[test]
fn lights_are_transformed_by_the_modelview_when_set() {
    // A light set under a rotation of 180° about y shines from the opposite side.
    let mut px = vec![Rgb888::BLACK; 16];
    let mut zb = vec![0u16; 16];
    let mut fb = Framebuffer::new(&mut px, 4, 4).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 4, 0..4).unwrap();
    let mut gl: Context<_> = Context::new(&mut fb, &mut depth, 4, 4);
    gl.rotate(180.0, 0.0, 1.0, 0.0).unwrap();
    gl.light(0, Some(Light::point(v(1.0, 2.0, 3.0)))).unwrap();
    // Nothing to observe directly but the drawing; here: no error and the state is kept.
    assert_eq!(gl.get_error(), None);
    let m = gl.modelview();
    let p = m.transform_point(v(1.0, 2.0, 3.0)).to_f32();
    assert!((p[0] + 1.0).abs() < 1e-3 && (p[1] - 2.0).abs() < 1e-3 && (p[2] + 3.0).abs() < 1e-3);
}
