//! Gouraud into RGB888 against the f64 reference, scene by scene, with limits from each
//! scene's own measurement: for the `cargo mutants` survivor `packs -> true` in
//! src/raster/span.rs (docs/mutants.md). Packing 8-bit red and blue into 16-bit halves
//! leaves 8 fractional bits, and the steps' drift moves the cube from mean 0.0036 to 0.0152:
//! inside tests/render_accuracy.rs's one limit for every scene (0.016, set by the worst,
//! the torus at 0.0088), but four times the cube's own figure.

use microshade::pipeline::Shading;
use microshade_scenes::{compare, render_fixed, render_reference, scene};

const SIZE: u16 = 160;

/// Per scene: mean error below twice the measured mean, exact share within 0.3 % of the
/// measured share (`cargo test --test mutants_render -- --nocapture`, 160 × 160).
const LIMITS: [(&str, f64, f64); 3] = [
    // Measured: mean 0.0036, exact 99.64 % (under `packs -> true`: 0.0152, 98.48 %).
    ("cube", 0.0072, 0.9934),
    // Measured: mean 0.0050, exact 99.50 % (under the mutant: 0.0055, 99.45 %).
    ("bunny", 0.0100, 0.9920),
    // Measured: mean 0.0071, exact 99.29 % (under the mutant: 0.0081, 99.19 %).
    ("sphere", 0.0142, 0.9899),
];

#[test]
fn gouraud_mean_error_holds_scene_by_scene() {
    for (name, mean, exact) in LIMITS {
        let s = scene(name).expect("scene");
        let img = render_fixed(&s, Shading::Gouraud, SIZE, SIZE, [0, 0, 0]);
        let reference = render_reference(&s, Shading::Gouraud, SIZE, SIZE);
        let c = compare(&img, &reference);
        println!(
            "{name}: covered {} max {} mean {:.4} exact {:.2}%",
            c.covered,
            c.max,
            c.mean,
            100.0 * c.exact
        );
        assert!(c.covered > 1000, "{name}");
        assert_eq!(c.coverage_mismatch, 0, "{name}: coverage differs");
        assert!(c.max <= 1, "{name}: max {}", c.max);
        assert!(c.mean < mean, "{name}: mean {:.4}, limit {mean}", c.mean);
        assert!(
            c.exact >= exact,
            "{name}: exact {:.4}, limit {exact}",
            c.exact
        );
    }
}
