//! The worst cases the suite (`microshade_bench::worst`, `docs/worst-cases.md`) found at
//! de1cd50, each alone, with the exact modes within one level away from the discontinuities.
//! Each failed before its fix:
//!
//! - #225 (teapot, Gouraud 27 levels) and #481 (grazing teapot with spots, exact Phong 61,
//!   66 perspective-correct): a corner within 0.004 and 0.001 subpixel of a rounding tie,
//!   rounded the other way by the library's 16.16 transform, on a sliver; the reference now
//!   takes the library's rounding where the 16.16 precision explains it
//!   (`microshade_bench::worst_snap`).
//! - #946 (teapot under spots, Gouraud 3): two corners of one triangle on the two sides of a
//!   spot cutoff; the suite now lets each corner take either side (`raster::gouraud_range`).
//! - #420 (close-up floor, exact Phong 3 levels over 2 338 pixels): the library's guard-band
//!   crossings carried the attributes at the clip-space parameter, which bends screen-linear
//!   interpolation; they now carry them at the projected edge's parameter
//!   (`src/clip/mod.rs`, `screen_lerp`).

use microshade_bench::worst;

fn check(index: usize, modes: &[&str]) {
    let rows = worst::run(worst::SEED, index..index + 1, |_, _| {}).expect("suite");
    for name in modes {
        let r = rows.iter().find(|r| r.name == *name).expect("mode");
        assert!(r.pixels > 2_000, "#{index} {name}: {r:?}");
        assert!(
            r.max_away <= 1 && r.over1_away == 0,
            "#{index} {name}: {} levels off at {:?} ({} pixels over one level)",
            r.max_away,
            r.worst,
            r.over1_away
        );
    }
}

#[test]
fn sliver_corner_on_a_rounding_tie_gouraud() {
    check(225, &["gouraud", "gouraud-persp1"]);
}

#[test]
fn sliver_corner_on_a_rounding_tie_phong() {
    check(481, &["phong", "phong-persp1"]);
}

#[test]
fn corners_on_both_sides_of_a_spot_cutoff() {
    check(946, &["gouraud", "gouraud-persp1"]);
}

#[test]
fn guard_band_crossings_keep_screen_linear_interpolation() {
    check(420, &["phong", "gouraud", "phong-persp1", "gouraud-persp1"]);
}
