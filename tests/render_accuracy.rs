//! Whole images against the f64 reference renderer: every demo scene in every shading mode.
//!
//! Requirements (8 bits per channel): coverage identical; flat and Gouraud within 1 level at
//! every covered pixel; Phong within 2 levels everywhere; in every mode the mean error and the
//! share of exact channels within a stated margin of the README's figures.

use microshade::pipeline::Shading;
use microshade_scenes::{
    compare, render_fixed, render_reference, render_reference_captured, scene, SCENE_NAMES,
};

const SIZE: u16 = 160;

/// `max`, `mean` and the smallest share of exact channels over the demo scenes: the README's
/// table with a stated margin (mean + 0.01, exact share − 1 %), so that a biased rounding (the
/// Gouraud bias cut from ½ to ¼ level: mean about ¼) fails clearly.
fn check(mode: Shading, max: u8, mean: f64, exact: f64) {
    let mut rows = Vec::new();
    for name in SCENE_NAMES {
        let s = scene(name).expect("scene");
        let img = render_fixed(&s, mode, SIZE, SIZE, [0, 0, 0]);
        // The independent reference (its own transform, clipping and snapping), except for
        // flat shading: its colour steps at every internal edge, where the two snappings
        // may give a pixel to different triangles (tests/raster_independent.rs bounds that).
        let reference = match mode {
            Shading::Flat => render_reference_captured(&s, mode, false, SIZE, SIZE),
            _ => render_reference(&s, mode, SIZE, SIZE),
        };
        let c = compare(&img, &reference);
        rows.push(format!(
            "{mode:?} {name}: covered {} mismatched {} max {} mean {:.4} exact {:.2}% ties {}",
            c.covered,
            c.coverage_mismatch,
            c.max,
            c.mean,
            100.0 * c.exact,
            c.depth_ties
        ));
        assert!(c.covered > 1000, "{name}: the scene must cover the image");
        assert_eq!(c.coverage_mismatch, 0, "{name} {mode:?}: coverage differs");
        assert!(
            c.max <= max,
            "{name} {mode:?}: max {} at {:?}",
            c.max,
            c.worst_at
        );
        assert!(c.mean < mean, "{name} {mode:?}: mean {}", c.mean);
        assert!(c.exact >= exact, "{name} {mode:?}: exact {}", c.exact);
    }
    for r in rows {
        println!("{r}");
    }
}

#[test]
fn flat_within_one_level() {
    // README: mean 0.000–0.016, exact ≥ 98.39 %.
    check(Shading::Flat, 1, 0.026, 0.9739);
}

#[test]
fn gouraud_within_one_level() {
    // README: mean 0.0036–0.0060, exact ≥ 99.40 %.
    check(Shading::Gouraud, 1, 0.016, 0.984);
}

#[test]
fn phong_within_two_levels_mean_near_the_readme() {
    // README: mean 0.0040–0.0084, exact ≥ 99.16 %.
    check(Shading::Phong, 2, 0.0184, 0.9816);
}
