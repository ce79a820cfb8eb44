//! Quadratic (second-order forward-difference) Phong against the f64 reference, against exact
//! Phong, and where it must step aside.
//!
//! The scenes are the demo scenes with every light made directional (the lighting the
//! quadratic path evaluates). Figures are printed; the bounds are a little above them.

use embedded_graphics::pixelcolor::{Rgb888, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, Cull, Interpolation, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_scenes::{
    compare, directional_scene, render_fixed_phong, render_reference, render_reference_with, scene,
    SCENE_NAMES,
};

const SIZE: u16 = 160;

fn render(s: &microshade_scenes::Scene, eval: PhongEval, persp: bool) -> microshade_scenes::Image {
    let interpolation = if persp {
        Interpolation::Perspective { log2_step: 0 }
    } else {
        Interpolation::Linear
    };
    render_fixed_phong(
        s,
        Shading::Phong,
        interpolation,
        eval,
        SIZE,
        SIZE,
        [0, 0, 0],
    )
}

#[test]
fn within_two_levels_at_the_default_tolerance() {
    let checked = [
        (PhongEval::QUADRATIC, 2, 0.05),
        (PhongEval::Quadratic { tolerance: 16 }, 12, 0.1),
        (PhongEval::Quadratic { tolerance: 0 }, 2, 0.01),
    ];
    for name in SCENE_NAMES {
        let s = directional_scene(name).expect("scene");
        let reference = render_reference(&s, Shading::Phong, SIZE, SIZE);
        let mut means = Vec::new();
        for (eval, max, mean) in checked {
            let c = compare(&render(&s, eval, false), &reference);
            println!(
                "{name} {eval:?}: covered {} max {} mean {:.4} exact {:.2}% worst at {:?}",
                c.covered,
                c.max,
                c.mean,
                100.0 * c.exact,
                c.worst_at
            );
            assert_eq!(c.coverage_mismatch, 0, "{name}: coverage");
            assert!(c.max <= max, "{name} {eval:?}: max {}", c.max);
            assert!(c.mean < mean, "{name} {eval:?}: mean {}", c.mean);
            means.push(c.mean);
        }
        // A looser tolerance can only let more triangles take the approximation.
        assert!(
            means[2] <= means[0] + 1e-3 && means[0] <= means[1] + 1e-3,
            "{name}: {means:?}"
        );
    }
}

/// The fine sphere (vertex normals at most 16° apart) needs no fallback at all.
#[test]
fn unchecked_on_a_smooth_mesh() {
    let s = directional_scene("sphere").expect("scene");
    let reference = render_reference(&s, Shading::Phong, SIZE, SIZE);
    let c = compare(
        &render(&s, PhongEval::Quadratic { tolerance: u8::MAX }, false),
        &reference,
    );
    println!("sphere unchecked: max {} mean {:.4}", c.max, c.mean);
    assert!(c.max <= 1 && c.mean < 0.05, "max {} mean {}", c.max, c.mean);
    // And unchecked on a coarse mesh the approximation shows: the check is what bounds it.
    let s = directional_scene("teapot").expect("scene");
    let reference = render_reference(&s, Shading::Phong, SIZE, SIZE);
    let c = compare(
        &render(&s, PhongEval::Quadratic { tolerance: u8::MAX }, false),
        &reference,
    );
    println!("teapot unchecked: max {} mean {:.4}", c.max, c.mean);
    assert!(
        c.max > 4,
        "the unchecked teapot should show the approximation"
    );
}

/// Perspective-correct interpolation moves the samples (the edge midpoints on screen are not
/// the midpoints in the eye) and the fit follows.
///
/// OpenGL's specular term is gated by `N·L > 0`: at the terminator the colour jumps by the
/// highlight's value there, and a pixel whose fitted `N·L` lies on the other side of zero than
/// the exact one takes the other side of the jump. Such pixels are few (they lie in a band as
/// wide as the fit's error in `N·L`) and are counted apart.
#[test]
fn perspective_correct_samples() {
    for name in ["sphere", "torus"] {
        let s = directional_scene(name).expect("scene");
        let reference = render_reference_with(&s, Shading::Phong, true, SIZE, SIZE);
        let c = compare(&render(&s, PhongEval::QUADRATIC, true), &reference);
        println!(
            "{name} perspective: max {} mean {:.4}, {} pixels above 2 levels, worst at {:?}",
            c.max, c.mean, c.above_two, c.worst_at
        );
        assert!(
            c.max <= 8 && c.mean < 0.05,
            "{name}: max {} mean {}",
            c.max,
            c.mean
        );
        assert!(
            c.above_two <= 3,
            "{name}: {} pixels above 2 levels",
            c.above_two
        );
    }
}

/// Point lights, spots or a local viewer: the terms depend on the position, and quadratic
/// Phong draws exactly what exact Phong draws.
#[test]
fn other_lightings_are_evaluated_exactly() {
    for name in SCENE_NAMES {
        let s = scene(name).expect("scene");
        let exact = render(&s, PhongEval::Exact, false);
        let quad = render(&s, PhongEval::QUADRATIC, false);
        assert_eq!(exact.rgb, quad.rgb, "{name}");
        assert_eq!(exact.depth, quad.depth, "{name}");
    }
}

/// One curved triangle seen from its back with two-sided lighting, and from its front: the
/// quadratic path flips the normals as the exact path does.
#[test]
fn two_sided_back_faces() {
    let material = Material {
        specular: Rgb::from_f32(0.7, 0.7, 0.7).expect("colour"),
        shininess: 20,
        ..Material::DEFAULT
    };
    let model = LightModel {
        two_sided: true,
        ..LightModel::opengl()
    };
    let lights = [
        Light::directional(Vec3::from_f32(0.2, 0.3, 1.0).expect("v")),
        Light::directional(Vec3::from_f32(-0.6, 0.1, 0.5).expect("v")),
    ];
    let lighting: Lighting = Lighting::new(&model, &lights, &material).expect("lighting");
    let p = [[-1.0, -1.0, 0.0], [1.0, -0.8, 0.0], [0.1, 1.0, 0.0]]
        .map(|[x, y, z]| Vec3::from_f32(x, y, z).expect("p"));
    let n = [[-0.3, -0.2, 1.0], [0.35, -0.1, 1.0], [0.0, 0.3, 1.0]]
        .map(|[x, y, z]| Vec3::from_f32(x, y, z).expect("n"));
    for (winding, flip) in [([0u16, 1, 2], false), ([0, 2, 1], true)] {
        let tris = [winding];
        let mesh = Mesh::new(&p, &n, &tris).expect("mesh");
        let draw = |eval: PhongEval| {
            let mut r = Renderer::new(&lighting, 96, 96).expect("renderer");
            r.set_modelview(Mat4::translate(Vec3::from_f32(0.0, 0.0, -3.0).expect("t")));
            r.projection = Mat4::perspective(50.0, 1.0, 1.0, 10.0);
            r.shading = Shading::Phong;
            r.cull = Cull::None;
            r.phong = eval;
            let mut px = vec![Rgb888::BLACK; 96 * 96];
            let mut zs = vec![0u16; 96 * 96];
            let mut cache = [CachedVertex::default(); 3];
            let mut fb = Framebuffer::new(&mut px, 96, 96).expect("fb");
            let mut zb = DepthBuffer::new(&mut zs, 96, 0..96).expect("zb");
            zb.clear();
            let stats = r
                .draw_mesh(&mesh, &mut cache, &mut fb, &mut zb)
                .expect("draw");
            (px, stats.quadratic)
        };
        let ((exact, none), (quad, one)) = (
            draw(PhongEval::Exact),
            draw(PhongEval::Quadratic { tolerance: u8::MAX }),
        );
        assert_eq!(
            (none, one),
            (0, 1),
            "back {flip}: the quadratic path was not taken"
        );
        let lit = exact.iter().filter(|p| **p != Rgb888::BLACK).count();
        assert!(lit > 1500, "back {flip}: {lit} pixels");
        let worst = exact
            .iter()
            .zip(&quad)
            .map(|(a, b)| {
                let d = |x: u8, y: u8| x.abs_diff(y);
                d(a.r(), b.r()).max(d(a.g(), b.g())).max(d(a.b(), b.b()))
            })
            .max()
            .unwrap_or(0);
        println!("back-facing {flip}: {lit} pixels, largest difference {worst}");
        // Vertex normals up to 30° apart over 2000 pixels, unchecked (measured: 0; with normals
        // 80° apart it is 14).
        assert!(worst <= 2, "back {flip}: {worst}");
    }
}
