//! The numeric presets set what they say, and refuse image sizes they cannot serve.

use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::Vec3;
use microshade::pipeline::{Interpolation, PhongEval, Preset, RenderError, Renderer};

fn lighting() -> Lighting {
    let light = Light::directional(Vec3::from_f32(0.0, 0.0, 1.0).expect("v"));
    Lighting::new(&LightModel::opengl(), &[light], &Material::DEFAULT).expect("lighting")
}

#[test]
fn presets_set_interpolation_and_phong() {
    let l = lighting();
    let mut r = Renderer::new(&l, 240, 240).expect("renderer");
    let fresh = (r.interpolation, r.phong);
    for (preset, want) in [
        (Preset::Fast, (Interpolation::Linear, PhongEval::QUADRATIC)),
        (
            Preset::PerspectiveCorrect,
            (
                Interpolation::Perspective { log2_step: 4 },
                PhongEval::Exact,
            ),
        ),
        (Preset::Balanced, (Interpolation::Linear, PhongEval::Exact)),
    ] {
        r.apply_preset(preset)
            .expect("240 × 240 takes 4 subpixel bits");
        assert_eq!((r.interpolation, r.phong), want, "{preset:?}");
    }
    // Balanced is what a new renderer has.
    assert_eq!((r.interpolation, r.phong), fresh);
}

#[test]
fn presets_need_four_subpixel_bits() {
    let l = lighting();
    // 3000 pixels fit 3 subpixel bits (24 000 ≤ 2¹⁵) but not 4.
    let mut r = Renderer::new(&l, 64, 64).expect("renderer");
    r.set_viewport(3000, 64, 3).expect("3 bits");
    assert_eq!(r.apply_preset(Preset::Fast), Err(RenderError::Viewport));
}
