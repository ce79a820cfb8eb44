//! The worst-case suite, small (`microshade_bench::worst`, the first 40 of its seeded random
//! scenes, every mode): the bounds that hold by construction are asserted with their margins;
//! the fast modes' figures are printed (the full suite, `--bin worst`, reports them).

use microshade_bench::worst::{self, Summary};

const IMAGES: usize = 40;

fn row<'a>(rows: &'a [Summary], name: &str) -> &'a Summary {
    rows.iter().find(|r| r.name == name).expect("mode")
}

#[test]
fn exact_modes_hold_their_measured_bounds_on_random_hard_scenes() {
    let rows = worst::run(worst::SEED, 0..IMAGES, |_| {}).expect("suite");
    for r in &rows {
        println!(
            "{:16} max {:3} away {:3} >1 {:6} ({:.4} %) in {:2} images, mean {:.4}, coverage {}",
            r.name,
            r.max,
            r.max_away,
            r.over1_away,
            100.0 * r.share_over1(),
            r.images_over1,
            r.mean(),
            r.coverage_mismatch
        );
    }
    // Not vacuous: every mode saw every image and most of them drew plenty.
    for r in &rows {
        assert_eq!(r.images, IMAGES as u64, "{}", r.name);
        assert!(r.pixels > 100_000, "{}: only {} pixels", r.name, r.pixels);
    }
    // Measured on main de1cd50 (these 40 scenes): Gouraud screen-linear max 1; Gouraud
    // perspective-correct at every pixel max 2 (2 pixels, near-plane close-ups); exact
    // Phong max 5 (case 8, a bunny under spot and point lights, 4 pixels over 1 level) and
    // 4 perspective-correct; means 0.005–0.007. Asserted with those maxima, a pixel count
    // over 1 level of at most 1 in 20 000, and a mean under 0.02 (3× the measured one).
    for (name, max) in [
        ("gouraud", 1),
        ("gouraud-persp1", 2),
        ("phong", 5),
        ("phong-persp1", 5),
    ] {
        let r = row(&rows, name);
        assert!(
            r.max_away <= max,
            "{name}: {} levels off at {:?}",
            r.max_away,
            r.worst
        );
        assert!(r.over1_away * 20_000 <= r.pixels, "{name}: {r:?}");
        assert!(r.mean() < 0.02, "{name}: mean {}", r.mean());
    }
    // Coverage: the library's snapping and the reference's disagree only at edges (the
    // independent comparison, tests/raster_independent.rs, bounds where); here under 1 in 200
    // of the compared pixels.
    for r in &rows {
        assert!(
            r.coverage_mismatch * 200 <= r.pixels,
            "{}: {} of {} pixels differ in coverage",
            r.name,
            r.coverage_mismatch,
            r.pixels
        );
    }
}

/// The README's claims (exact Phong and Gouraud within one level; perspective-correct every
/// 4 px "within one level"; quadratic Phong at the default tolerance "max 1–2") do not hold
/// on this suite (issue 12; measured on main de1cd50: exact Phong 5, Gouraud every pixel 2,
/// Phong every 4 px 43, quadratic at ½ level 5, see docs/worst-cases.md). Kept as the
/// reproduction until the bounds hold; run with `--ignored`.
#[test]
#[ignore = "library: documented bounds fail on random hard scenes (issue 12)"]
fn modes_meet_the_readme_bounds() {
    let rows = worst::run(worst::SEED, 0..IMAGES, |_| {}).expect("suite");
    for (name, max) in [
        ("gouraud-persp1", 1),
        ("phong", 1),
        ("phong-persp4", 1),
        ("quad4", 2),
    ] {
        let r = row(&rows, name);
        assert!(r.max_away <= max, "{name}: {r:?}");
    }
}
