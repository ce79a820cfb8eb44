//! Perspective-correct interpolation against the reference, on a floor seen at a grazing
//! angle where screen-space linear interpolation visibly errs.

use microshade::pipeline::{Interpolation, Shading};
use microshade_scenes::{compare, render_fixed_with, render_reference_with, scene};

const SIZE: u16 = 128;

fn errors(shading: Shading, interp: Interpolation, perspective_ref: bool) -> (u8, f64) {
    errors_at(shading, interp, perspective_ref, SIZE, SIZE)
}

fn errors_at(
    shading: Shading,
    interp: Interpolation,
    perspective_ref: bool,
    w: u16,
    h: u16,
) -> (u8, f64) {
    let s = scene("floor").expect("scene");
    let img = render_fixed_with(&s, shading, interp, w, h, [0, 0, 0]);
    let r = render_reference_with(&s, shading, perspective_ref, w, h);
    let c = compare(&img, &r);
    assert!(c.covered > 4000, "the floor must fill much of the image");
    assert_eq!(c.coverage_mismatch, 0);
    (c.max, c.mean)
}

#[test]
fn linear_interpolation_is_not_perspective_correct_here() {
    // Guard: the scene must make the two interpolations differ, or the next tests prove
    // nothing.
    let (max, _) = errors(Shading::Gouraud, Interpolation::Linear, true);
    assert!(
        max >= 4,
        "linear vs perspective reference differ by only {max}"
    );
}

#[test]
fn perspective_correct_matches_the_reference() {
    for shading in [Shading::Gouraud, Shading::Phong] {
        let (max, mean) = errors(shading, Interpolation::Perspective { log2_step: 0 }, true);
        println!("{shading:?} perspective every pixel: max {max} mean {mean:.4}");
        assert!(max <= 1, "{shading:?}: max {max}");
        assert!(mean < 0.1, "{shading:?}: mean {mean}");
    }
}

#[test]
fn correction_intervals_trade_accuracy() {
    // Between exact points the attributes are linear; the points are closer where the
    // interval bound requires, so that every longest interval stays within one level.
    let (lin_max, lin_mean) = errors(Shading::Gouraud, Interpolation::Linear, true);
    println!("Gouraud screen-linear: max {lin_max} mean {lin_mean:.4}");
    for shading in [Shading::Gouraud, Shading::Phong] {
        let mut last = 0.0;
        for log2_step in [0u8, 2, 3, 4, 5, 8] {
            let (max, mean) = errors(shading, Interpolation::Perspective { log2_step }, true);
            println!(
                "{shading:?} perspective, at most {} px: max {max} mean {mean:.4}",
                1 << log2_step
            );
            assert!(
                mean + 1e-3 >= last,
                "longer intervals should not be more accurate"
            );
            assert!(
                max <= 1,
                "{shading:?} at most {} px: max {max}",
                1 << log2_step
            );
            if shading == Shading::Gouraud {
                assert!(mean < lin_mean, "at most {} px", 1 << log2_step);
            }
            last = mean;
        }
    }
}

/// Issue 10's case: spans 2048 pixels long with exact points at most 256 pixels apart were 5
/// levels off; the interval bound shortens them where needed.
#[test]
fn long_spans_with_the_longest_interval_hold_one_level() {
    for shading in [Shading::Gouraud, Shading::Phong] {
        let (max, mean) = errors_at(
            shading,
            Interpolation::Perspective { log2_step: 8 },
            true,
            2048,
            48,
        );
        println!("{shading:?} 2048 × 48, at most 256 px: max {max} mean {mean:.4}");
        assert!(max <= 1, "{shading:?}: max {max}");
    }
}
