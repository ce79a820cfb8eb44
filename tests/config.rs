//! Compile-time configurations draw exactly what the run-time configuration draws with the
//! same choices: every mode, interpolation, depth test and lighting path, in two pixel formats,
//! on the demo scenes. And a directional-only configuration refuses other lightings.

use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb565};
use microshade::light::Lighting;
use microshade::pipeline::config::{
    AnyLights, Config, DepthLess, Directional, Dynamic, Fixed, Flat, FlatFace, Gouraud, Linear,
    NoDepth, Perspective, Phong, PhongQuadratic,
};
use microshade::pipeline::{
    CachedVertex, DrawStats, FlatNormal, Interpolation, PhongEval, RenderError, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};
use microshade_scenes::{directional_scene, scene, Scene};

const W: u16 = 96;

fn render<C: Config, P: Pixel + Default + PartialEq>(
    s: &Scene,
    lighting: &Lighting,
    config: C,
    flat_normal: FlatNormal,
) -> (Vec<P>, Vec<u16>, DrawStats) {
    let mut r = Renderer::with_config(lighting, W, W, config).expect("renderer");
    r.set_modelview(s.modelview);
    r.projection = s.projection;
    r.cull = s.cull;
    r.flat_normal = flat_normal;
    let n = usize::from(W) * usize::from(W);
    let (mut px, mut zb) = (vec![P::default(); n], vec![0u16; n]);
    let mut cache = vec![CachedVertex::default(); s.mesh.positions.len()];
    let stats = {
        let mut fb = Framebuffer::new(&mut px, W, W).expect("framebuffer");
        let mut depth = DepthBuffer::new(&mut zb, W, 0..W).expect("depth");
        depth.clear();
        r.draw_mesh(&s.mesh.mesh(), &mut cache, &mut fb, &mut depth)
            .expect("draw")
    };
    (px, zb, stats)
}

/// The run-time configuration with `C`'s choices.
fn dynamic_of<C: Config>(c: &C) -> Dynamic {
    let mut d = Dynamic::default();
    d.shading = c.shading();
    d.interpolation = c.interpolation();
    d.depth_test = c.depth_test();
    d.phong = c.phong();
    d
}

/// `C` against `Dynamic` on `s`; returns the covered pixel count so callers can see that the
/// comparison is not between two empty images.
fn same<C: Config, P: Pixel + Default + PartialEq + core::fmt::Debug>(
    s: &Scene,
    config: C,
) -> usize {
    let lighting: Lighting = Lighting::new(&s.model, &s.lights, &s.material).expect("lighting");
    let mut covered = 0;
    for flat_normal in [FlatNormal::Face, FlatNormal::Provoking] {
        let (fp, fz, fs) = render::<C, P>(s, &lighting, config, flat_normal);
        // A mode that fixes the normal ignores the field: drawn with the field set otherwise.
        let dyn_normal = config.flat_normal().unwrap_or(flat_normal);
        let (dp, dz, ds) = render::<Dynamic, P>(s, &lighting, dynamic_of(&config), dyn_normal);
        assert!(
            fp == dp,
            "{}: colours differ from the run-time path",
            s.name
        );
        assert_eq!(fz, dz, "{}: depth differs from the run-time path", s.name);
        assert_eq!(fs, ds, "{}: statistics differ", s.name);
        covered = fz.iter().filter(|&&z| z != u16::MAX).count();
        if !config.depth_test() {
            covered = fp.iter().filter(|&&p| p != P::default()).count();
        }
        if config.shading() != Shading::Flat {
            break;
        }
    }
    covered
}

fn all_modes<I, D, Lt>(s: &Scene)
where
    I: microshade::pipeline::config::Interp,
    D: microshade::pipeline::config::Depth,
    Lt: microshade::pipeline::config::Lights,
{
    let c = [
        same::<Fixed<Flat, I, D, Lt>, Rgb565>(s, Fixed::NEW),
        same::<Fixed<FlatFace, I, D, Lt>, Rgb565>(s, Fixed::NEW),
        same::<Fixed<Gouraud, I, D, Lt>, Rgb565>(s, Fixed::NEW),
        same::<Fixed<Phong, I, D, Lt>, Rgb565>(s, Fixed::NEW),
        same::<Fixed<PhongQuadratic, I, D, Lt>, Rgb565>(s, Fixed::NEW),
        same::<Fixed<Gouraud, I, D, Lt>, BinaryColor>(s, Fixed::NEW),
        same::<Fixed<Phong, I, D, Lt>, BinaryColor>(s, Fixed::NEW),
    ];
    assert!(c.iter().all(|&n| n > 500), "{}: covered {c:?}", s.name);
}

#[test]
fn fixed_equals_dynamic_for_any_lights() {
    for name in ["sphere", "teapot", "cube"] {
        let s = scene(name).expect("scene");
        all_modes::<Linear, DepthLess, AnyLights>(&s);
        all_modes::<Perspective<2>, DepthLess, AnyLights>(&s);
        all_modes::<Linear, NoDepth, AnyLights>(&s);
    }
}

#[test]
fn fixed_equals_dynamic_for_directional_lights() {
    let mut drawn = 0;
    for name in microshade_scenes::SCENE_NAMES {
        let s = directional_scene(name).expect("scene");
        let lighting: Lighting = Lighting::new(&s.model, &s.lights, &s.material).expect("lighting");
        // Some demo scenes use the classical reflection-vector specular term: not the
        // directional path's.
        if !lighting.is_directional() {
            continue;
        }
        drawn += 1;
        all_modes::<Linear, DepthLess, Directional>(&s);
        all_modes::<Perspective<0>, DepthLess, Directional>(&s);
        all_modes::<Linear, NoDepth, Directional>(&s);
    }
    assert!(drawn >= 2, "{drawn} scenes");
}

#[test]
fn the_configurations_report_their_choices() {
    let c = Fixed::<PhongQuadratic<3>, Perspective<5>, NoDepth, Directional>::NEW;
    assert_eq!(c.shading(), Shading::Phong);
    assert_eq!(c.phong(), PhongEval::Quadratic { tolerance: 3 });
    assert_eq!(
        c.interpolation(),
        Interpolation::Perspective { log2_step: 5 }
    );
    assert!(!c.depth_test());
    assert!(c.directional_only());
    let c = Fixed::<Flat>::NEW;
    assert_eq!(
        (
            c.shading(),
            c.interpolation(),
            c.depth_test(),
            c.directional_only()
        ),
        (Shading::Flat, Interpolation::Linear, true, false)
    );
    // Only `FlatFace` fixes the flat normal; `Flat` leaves it to the renderer's field.
    assert_eq!(c.flat_normal(), None);
    assert_eq!(Fixed::<FlatFace>::NEW.flat_normal(), Some(FlatNormal::Face));
    // A zero-sized value whose `Debug` names the kind of configuration, as `Dynamic`'s
    // derived one does.
    assert_eq!(format!("{c:?}"), "Fixed");
    assert!(format!("{:?}", Dynamic::default()).starts_with("Dynamic {"));
}

/// `FlatFace` draws face normals whatever the renderer's `flat_normal` field says: set to
/// `Provoking`, it still draws what the run-time path draws with `Face`, which on the sphere
/// (vertex normals off the faces') is not what it draws with `Provoking`. (`same` takes the
/// expected normal from `Config::flat_normal`, the code under test.)
#[test]
fn flat_face_ignores_the_renderers_flat_normal() {
    let s = scene("sphere").expect("scene");
    let lighting: Lighting = Lighting::new(&s.model, &s.lights, &s.material).expect("lighting");
    let flat = dynamic_of(&Fixed::<Flat>::NEW);
    let (fp, fz, _) =
        render::<Fixed<FlatFace>, Rgb565>(&s, &lighting, Fixed::NEW, FlatNormal::Provoking);
    let (face, face_z, _) = render::<Dynamic, Rgb565>(&s, &lighting, flat, FlatNormal::Face);
    let (prov, _, _) = render::<Dynamic, Rgb565>(&s, &lighting, flat, FlatNormal::Provoking);
    assert!(face != prov, "the scene does not tell the normals apart");
    assert!(fp == face, "FlatFace read the renderer's flat_normal");
    assert_eq!(fz, face_z);
}

#[test]
fn directional_only_refuses_other_lightings() {
    // The demo teapot has a spot, the sphere a point light: neither is directional.
    for name in ["teapot", "sphere"] {
        // Both use OpenGL's light model, so their directional versions qualify.
        let s = scene(name).expect("scene");
        let lighting: Lighting = Lighting::new(&s.model, &s.lights, &s.material).expect("lighting");
        assert!(!lighting.is_directional());
        let r = Renderer::with_config(
            &lighting,
            W,
            W,
            Fixed::<Gouraud, Linear, DepthLess, Directional>::NEW,
        );
        assert_eq!(r.err(), Some(RenderError::Lighting), "{name}");
        // Any lights: accepted.
        assert!(Renderer::with_config(&lighting, W, W, Fixed::<Gouraud>::NEW).is_ok());
        let d = directional_scene(name).expect("scene");
        let lighting: Lighting = Lighting::new(&d.model, &d.lights, &d.material).expect("lighting");
        assert!(lighting.is_directional());
        assert!(Renderer::with_config(
            &lighting,
            W,
            W,
            Fixed::<Gouraud, Linear, DepthLess, Directional>::NEW
        )
        .is_ok());
    }
}

/// Without the clipper, a scene inside the view volume draws the same pixels; a triangle that
/// crosses the near plane is counted and not drawn, and nothing else changes.
#[test]
fn no_clip_drops_only_what_needs_clipping() {
    use microshade::math::Vec3;
    use microshade::pipeline::config::NoClip;
    use microshade::transform::Mat4;
    type G = Fixed<Gouraud, Linear, DepthLess, AnyLights, NoClip>;
    let s = scene("teapot").expect("scene");
    let covered = same::<G, Rgb565>(&s, Fixed::NEW);
    assert!(covered > 500);

    // Move the teapot so that the near plane (z = −1) cuts it.
    let mut near = scene("teapot").expect("scene");
    near.modelview =
        Mat4::translate(Vec3::from_f32(0.0, 0.0, 2.0).expect("in range")).mul(&s.modelview);
    let lighting: Lighting =
        Lighting::new(&near.model, &near.lights, &near.material).expect("lighting");
    let (np, _, ns) = render::<G, Rgb565>(&near, &lighting, Fixed::NEW, FlatNormal::Face);
    let (cp, _, cs) =
        render::<Fixed<Gouraud>, Rgb565>(&near, &lighting, Fixed::NEW, FlatNormal::Face);
    assert!(ns.dropped > 0 && ns.dropped == ns.clipped, "{ns:?}");
    assert_eq!(cs.dropped, 0);
    assert_eq!(ns.clipped, cs.clipped);
    // The dropped triangles only remove pixels: fewer are drawn, and some still are.
    let drawn = |p: &[Rgb565]| p.iter().filter(|&&c| c != Rgb565::default()).count();
    assert!(drawn(&np) < drawn(&cp), "{} {}", drawn(&np), drawn(&cp));
    assert!(drawn(&np) > 0);
}
