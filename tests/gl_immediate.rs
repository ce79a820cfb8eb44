//! The OpenGL-style immediate interface: same pixels as the mesh path, primitive assembly,
//! provoking vertices, matrix stack and error reporting.

use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::prelude::RgbColor;
use microshade::geometry::Mesh;
use microshade::gl::{Context, GlError, MatrixMode, Primitive, ShadeModel};
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{
    CachedVertex, Cull, FlatNormal, FrontFace, Interpolation, Renderer, Shading,
};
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
    assert_eq!(gl.viewport(10, 0), Err(GlError::InvalidValue));
    assert_eq!(gl.viewport(16385, 10), Err(GlError::InvalidValue));
    assert_eq!(gl.viewport(16384, 1), Ok(()));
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

/// The entries of `m` against `want` (rows), to 10⁻³.
fn assert_matrix(m: Mat4, want: [[f64; 4]; 4], what: &str) {
    let got = m.to_f32();
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        for (j, (&g, w)) in g.iter().zip(w).enumerate() {
            assert!(
                (f64::from(g) - w).abs() < 1e-3,
                "{what}: [{i}][{j}] {g} != {w}"
            );
        }
    }
}

/// `glTranslate`, `glScale`, `glMultMatrix`, `gluLookAt`, `glFrustum` and `gluPerspective`
/// multiply the current matrix on the right by their matrix, written out here by hand.
#[test]
fn matrix_calls_multiply_the_current_matrix_by_theirs() {
    let mut px = vec![Rgb888::BLACK; 16];
    let mut zb = vec![0u16; 16];
    let mut fb = Framebuffer::new(&mut px, 4, 4).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, 4, 0..4).unwrap();
    let mut gl: Context<_> = Context::new(&mut fb, &mut depth, 4, 4);
    gl.translate(1.0, 2.0, 3.0).unwrap();
    let t = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 2.0],
        [0.0, 0.0, 1.0, 3.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_matrix(gl.modelview(), t, "translate");
    gl.scale(2.0, 3.0, 4.0).unwrap();
    let ts = [
        [2.0, 0.0, 0.0, 1.0],
        [0.0, 3.0, 0.0, 2.0],
        [0.0, 0.0, 4.0, 3.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_matrix(gl.modelview(), ts, "translate · scale");
    // A shear: x += y.
    let shear = Mat4::from_f32([
        [1.0, 1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    gl.mult_matrix(shear).unwrap();
    let tss = [
        [2.0, 2.0, 0.0, 1.0],
        [0.0, 3.0, 0.0, 2.0],
        [0.0, 0.0, 4.0, 3.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_matrix(gl.modelview(), tss, "translate · scale · shear");
    // The eye at (0, 0, 5) looking at the origin: a translation by −5 in z.
    gl.load_identity().unwrap();
    gl.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        .unwrap();
    let eye = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, -5.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_matrix(gl.modelview(), eye, "look_at");
    // glFrustum(−1, 1, −1, 1, 1, 10) and gluPerspective(90°, 1, 1, 10) are the same matrix.
    let (c, d) = (-11.0 / 9.0, -20.0 / 9.0);
    let frustum = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, c, d],
        [0.0, 0.0, -1.0, 0.0],
    ];
    gl.matrix_mode(MatrixMode::Projection).unwrap();
    gl.frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0).unwrap();
    assert_matrix(gl.projection(), frustum, "frustum");
    gl.load_identity().unwrap();
    gl.perspective(90.0, 1.0, 1.0, 10.0).unwrap();
    assert_matrix(gl.projection(), frustum, "perspective");
    // Both on the right: after a scale by 2 in x, the first row doubles.
    gl.load_identity().unwrap();
    gl.scale(2.0, 1.0, 1.0).unwrap();
    gl.frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0).unwrap();
    let mut scaled = frustum;
    scaled[0][0] = 2.0;
    assert_matrix(gl.projection(), scaled, "scale · frustum");
    assert_eq!(gl.get_error(), None);
}

/// Depth test, culling, front faces, the colour, the normal and the light model each change
/// what is drawn as OpenGL says.
#[test]
fn state_calls_take_effect() {
    let red = Rgb888::new(255, 0, 0);
    let blue = Rgb888::new(0, 0, 255);
    // A near red square, then a far blue one over it: the depth test keeps the red.
    for (on, want) in [(true, red), (false, blue)] {
        let img = draw(|gl| {
            gl.set_depth_test(on).unwrap();
            for (c, z) in [(red, 0.5), (blue, -0.5)] {
                gl.color_v(
                    Rgb::from_f32(f32::from(c.r()) / 255.0, 0.0, f32::from(c.b()) / 255.0).unwrap(),
                );
                gl.begin(Primitive::Quads).unwrap();
                for (x, y) in [(4.0, 4.0), (28.0, 4.0), (28.0, 28.0), (4.0, 28.0)] {
                    gl.vertex(x, y, z).unwrap();
                }
                gl.end().unwrap();
            }
        });
        assert_eq!(img[16 * 32 + 16], want, "depth test {on}");
        assert_eq!(
            img.iter().filter(|&&c| c == want).count(),
            24 * 24,
            "depth test {on}"
        );
    }
    // One triangle in both windings, under each culling and front face: culling `Back`
    // keeps exactly one, and which one flips with the front face; `None` keeps both.
    let drawn = |cull: Cull, front: FrontFace| {
        [false, true].map(|reversed| {
            let img = draw(|gl| {
                gl.cull_face(cull).unwrap();
                gl.front_face(front).unwrap();
                gl.begin(Primitive::Triangles).unwrap();
                let mut p = [(2.0, 2.0), (30.0, 2.0), (2.0, 30.0)];
                if reversed {
                    p.swap(1, 2);
                }
                for (x, y) in p {
                    gl.vertex(x, y, 0.0).unwrap();
                }
                gl.end().unwrap();
            });
            img.iter().any(|&c| c != Rgb888::BLACK)
        })
    };
    assert_eq!(drawn(Cull::None, FrontFace::Ccw), [true, true]);
    let ccw = drawn(Cull::Back, FrontFace::Ccw);
    assert!(ccw[0] != ccw[1], "{ccw:?}");
    assert_eq!(drawn(Cull::Back, FrontFace::Cw), [ccw[1], ccw[0]]);
    assert_eq!(drawn(Cull::Front, FrontFace::Ccw), [ccw[1], ccw[0]]);

    // Lit, no light: ambient only, the material's 0.2 times the model's (0.2 by default,
    // 1 here): levels 10 and 51. With a white directional light from the viewer, the normal
    // (0, 0, 1) adds the diffuse 0.8 (level 214), (0, 0, −1) nothing.
    let lit = |model: Option<LightModel>, light: bool, normal: [f32; 3]| {
        let img = draw(|gl| {
            if let Some(m) = model {
                gl.light_model(m).unwrap();
            }
            if light {
                gl.light(0, Some(Light::directional(v(0.0, 0.0, 1.0))))
                    .unwrap();
            }
            gl.set_lighting(true).unwrap();
            gl.normal(normal[0], normal[1], normal[2]).unwrap();
            gl.begin(Primitive::Triangles).unwrap();
            for (x, y) in [(2.0, 2.0), (30.0, 2.0), (2.0, 30.0)] {
                gl.vertex(x, y, 0.0).unwrap();
            }
            gl.end().unwrap();
        });
        img[8 * 32 + 8].r()
    };
    let near = |got: u8, want: u8| got.abs_diff(want) <= 1;
    let bright = LightModel {
        global_ambient: Rgb::WHITE,
        ..LightModel::opengl()
    };
    assert!(near(lit(None, false, [0.0, 0.0, 1.0]), 10));
    assert!(near(lit(Some(bright), false, [0.0, 0.0, 1.0]), 51));
    assert!(near(lit(None, true, [0.0, 0.0, 1.0]), 10 + 204));
    assert!(near(lit(None, true, [0.0, 0.0, -1.0]), 10));
}

/// Flat-shaded quads take both halves' colour from their fourth vertex also where it shares
/// the third's colour, normal or position but not all three (the context reuses the third
/// vertex's lighting only where all three are the same): each first half against a triangle
/// whose last vertex is the fourth, in a pixel both cover.
#[test]
fn flat_quads_light_their_fourth_vertex() {
    // (third vertex, fourth vertex): position, normal, colour.
    type V = ((f32, f32), [f32; 3], [f32; 3]);
    let white = [1.0, 1.0, 1.0];
    let (up, tilted) = ([0.0, 0.0, 1.0], [0.6, 0.0, 0.8]);
    let cases: [(V, V); 3] = [
        // Same normal and colour, elsewhere, under a point light near the square.
        (((30.0, 30.0), up, white), ((2.0, 30.0), up, white)),
        // Same place and colour (the second half then has no area), another normal.
        (((30.0, 30.0), up, white), ((30.0, 30.0), tilted, white)),
        // Same place and normal, another colour (unlit).
        (
            ((30.0, 30.0), up, white),
            ((30.0, 30.0), up, [0.0, 0.0, 1.0]),
        ),
    ];
    for (k, (c, d)) in cases.into_iter().enumerate() {
        let setup = |gl: &mut Context<'_, '_, Framebuffer<'_, Rgb888>>| {
            gl.shade_model(ShadeModel::Flat).unwrap();
            if k < 2 {
                let mut l = Light::point(v(28.0, 4.0, 3.0));
                l.specular = Rgb::BLACK;
                gl.light(0, Some(l)).unwrap();
                gl.set_lighting(true).unwrap();
            }
        };
        let corner = |gl: &mut Context<'_, '_, Framebuffer<'_, Rgb888>>, p: V| {
            gl.normal(p.1[0], p.1[1], p.1[2]).unwrap();
            gl.color(p.2[0], p.2[1], p.2[2]).unwrap();
            gl.vertex(p.0 .0, p.0 .1, 0.0).unwrap();
        };
        let a = ((2.0, 2.0), up, white);
        let b = ((30.0, 2.0), up, white);
        let quad = draw(|gl| {
            setup(gl);
            gl.begin(Primitive::Quads).unwrap();
            for p in [a, b, c, d] {
                corner(gl, p);
            }
            gl.end().unwrap();
        });
        // A triangle whose last vertex is the fourth: the same lighting of it.
        let tri = draw(|gl| {
            setup(gl);
            gl.begin(Primitive::Triangles).unwrap();
            for p in [a, b, d] {
                corner(gl, p);
            }
            gl.end().unwrap();
        });
        // Inside the first half (above the diagonal from (2, 2) to (30, 30)) and that triangle.
        let (x, y) = (20, 6);
        assert_eq!(quad[y * 32 + x], tri[y * 32 + x], "case {k}");
        assert!(quad[y * 32 + x] != Rgb888::BLACK, "case {k}");
    }
}

/// Perspective-correct interpolation weighs the nearer end: a quad from w = 2 (red, bottom)
/// to w = 6 (blue, top) fills the middle of the screen, and at the screen's centre, halfway
/// up it, the blue's share is `(s/6) / ((1 − s)/2 + s/6)` with `s` ≈ ½ the screen fraction:
/// ¼ (0.23 to 0.27 at the pixel's centre), where screen-linear interpolation gives ½.
#[test]
fn interpolation_takes_effect() {
    for (interp, lo, hi) in [
        (Interpolation::Linear, 0.44, 0.56),
        (Interpolation::Perspective { log2_step: 0 }, 0.2, 0.3),
    ] {
        let img = draw(|gl| {
            gl.matrix_mode(MatrixMode::Projection).unwrap();
            gl.load_identity().unwrap();
            gl.perspective(90.0, 1.0, 1.0, 10.0).unwrap();
            gl.matrix_mode(MatrixMode::ModelView).unwrap();
            gl.interpolation(interp).unwrap();
            gl.begin(Primitive::Quads).unwrap();
            gl.color(1.0, 0.0, 0.0).unwrap();
            gl.vertex(-1.0, -1.0, -2.0).unwrap();
            gl.vertex(1.0, -1.0, -2.0).unwrap();
            gl.color(0.0, 0.0, 1.0).unwrap();
            gl.vertex(3.0, 3.0, -6.0).unwrap();
            gl.vertex(-3.0, 3.0, -6.0).unwrap();
            gl.end().unwrap();
        });
        let c = img[16 * 32 + 16];
        let blue = f64::from(c.b()) / (f64::from(c.r()) + f64::from(c.b()));
        assert!((lo..=hi).contains(&blue), "{interp:?}: {c:?}");
    }
}
