//! Exact Phong with one directional light (the per-pixel path of its own,
//! `Lighting::directional_one`) against the f64 reference renderer: the demo scenes lit by
//! one white directional light instead of their own lights (which include positional ones
//! and spots, so `tests/render_accuracy.rs` never reaches that path), at every kind of
//! specular power (shininess 0, 1, 8 by `1 − cos`, 32 and 128 by `sin²`), and lights from
//! the side, from the eye and from behind.

use microshade::light::Light;
use microshade::math::Vec3;
use microshade::pipeline::Shading;
use microshade_scenes::{compare, render_fixed, render_reference, scene, SCENE_NAMES};

const SIZE: u16 = 160;

#[test]
fn one_directional_light_within_two_levels_mean_near_the_general_path() {
    let towards = [(1.0, 1.0, 1.0), (0.0, 0.0, 1.0), (-0.3, 0.8, -0.5)];
    let (mut worst, mut mean_sum, mut exact_min, mut images) = (0u8, 0f64, 1f64, 0);
    for name in SCENE_NAMES {
        for &(x, y, z) in &towards {
            for shininess in [0u8, 1, 8, 32, 128] {
                let mut s = scene(name).expect("scene");
                s.lights = vec![Light::directional(Vec3::from_f32(x, y, z).expect("dir"))];
                s.material.shininess = shininess;
                let img = render_fixed(&s, Shading::Phong, SIZE, SIZE, [0, 0, 0]);
                let c = compare(&img, &render_reference(&s, Shading::Phong, SIZE, SIZE));
                println!(
                    "{name} towards ({x}, {y}, {z}) shininess {shininess}: covered {} max {} \
                     mean {:.4} exact {:.2}%",
                    c.covered,
                    c.max,
                    c.mean,
                    100.0 * c.exact
                );
                assert!(c.covered > 1000, "{name}: the scene must cover the image");
                assert_eq!(c.coverage_mismatch, 0, "{name}: coverage differs");
                // As for every Phong image (tests/render_accuracy.rs), where the specular
                // term is continuous. OpenGL switches it on where `N·L` turns positive, so
                // with a low shininess or a light from behind (`N·H` far from 0 on the
                // terminator) a pixel on the terminator is off by that step whichever side of
                // it rounding puts the pixel (measured, before and after the turned frame: up
                // to 153 levels at shininess 0, 71 at 1): there only the mean and the share
                // exact are bounded.
                if shininess >= 8 && z >= 0.0 {
                    assert!(c.max <= 2, "{name} {x} {y} {z} {shininess}: max {}", c.max);
                    worst = worst.max(c.max);
                }
                assert!(
                    c.mean < 0.03,
                    "{name} {x} {y} {z} {shininess}: mean {}",
                    c.mean
                );
                assert!(
                    c.exact >= 0.98,
                    "{name} {x} {y} {z} {shininess}: {}",
                    c.exact
                );
                mean_sum += c.mean;
                exact_min = exact_min.min(c.exact);
                images += 1;
            }
        }
    }
    println!(
        "{images} images: max {worst} (where bounded), mean of means {:.4}, least exact {:.2}%",
        mean_sum / images as f64,
        100.0 * exact_min
    );
}
