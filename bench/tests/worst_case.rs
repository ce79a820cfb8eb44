//! The worst-case suite, small (`microshade_bench::worst`, the first `CI_IMAGES` of its
//! seeded random scenes, every mode): the exact modes' bound, and every figure that
//! `docs/worst-cases.md` quotes for these scenes, each within the margin the document states
//! (so that the document cannot go stale: after a change to the library, regenerate it with
//! `cargo run --release -p microshade-bench --bin worst`).

use std::sync::OnceLock;

use microshade_bench::worst::{self, Summary, CI_IMAGES};

/// One run shared by the tests (about 35 s in the test profile).
fn rows() -> &'static [Summary] {
    static ROWS: OnceLock<Vec<Summary>> = OnceLock::new();
    ROWS.get_or_init(|| {
        let rows = worst::run(worst::SEED, 0..CI_IMAGES, |_, _| {}).expect("suite");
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
        rows
    })
}

fn row<'a>(rows: &'a [Summary], name: &str) -> &'a Summary {
    rows.iter().find(|r| r.name == name).expect("mode")
}

#[test]
fn exact_modes_hold_one_level_on_random_hard_scenes() {
    let rows = rows();
    // Not vacuous: every mode saw every image and most of them drew plenty.
    for r in rows {
        assert_eq!(r.images, CI_IMAGES as u64, "{}", r.name);
        assert!(r.pixels > 100_000, "{}: only {} pixels", r.name, r.pixels);
    }
    // The exact modes are within one level of the reference away from the spot cutoff and
    // the N·L gate, at every pixel of these scenes (docs/raster-model.md: the reference takes
    // the library's rounding of a corner only within the 16.16 precision; that happened, so
    // the sliver corners that made the old worst cases are in these scenes too).
    // Perspective correction at every interval too: the interval bound
    // (docs/raster-model.md) shortens the segments where the chord would stray.
    for name in [
        "gouraud",
        "gouraud-persp1",
        "gouraud-persp4",
        "gouraud-persp16",
        "gouraud-persp256",
        "phong",
        "phong-persp1",
        "phong-persp4",
        "phong-persp16",
        "phong-persp256",
    ] {
        let r = row(rows, name);
        assert!(
            r.max_away <= 1,
            "{name}: {} levels off at {:?}",
            r.max_away,
            r.worst
        );
        assert_eq!(r.over1_away, 0, "{name}: {r:?}");
        assert!(r.mean() < 0.02, "{name}: mean {}", r.mean());
        assert!(r.snapping.adopted > 0 && r.snapping.beyond == 0, "{r:?}");
    }
    // Coverage: the library's snapping and the reference's disagree only at edges (the
    // independent comparison, tests/raster_independent.rs, bounds where); here under 1 in 200
    // of the compared pixels.
    for r in rows {
        assert!(
            r.coverage_mismatch * 200 <= r.pixels,
            "{}: {} of {} pixels differ in coverage",
            r.name,
            r.coverage_mismatch,
            r.pixels
        );
    }
}

/// A row of the document's CI table: mode, max, max away, pixels over one level, pixels,
/// mean.
#[derive(Debug)]
struct Quoted {
    name: String,
    max: u8,
    max_away: u8,
    over1: u64,
    pixels: u64,
    mean: f64,
}

/// The rows of `docs/worst-cases.md`'s table of the first scenes.
fn quoted() -> Vec<Quoted> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/worst-cases.md");
    let doc = std::fs::read_to_string(path).expect("docs/worst-cases.md");
    let heading = format!("## The first {CI_IMAGES} scenes (CI)");
    let table = doc
        .split_once(&heading)
        .unwrap_or_else(|| panic!("no section {heading:?}"))
        .1;
    table
        .lines()
        .take_while(|l| !l.starts_with("## "))
        .filter(|l| l.starts_with("| ") && !l.starts_with("| mode"))
        .map(|l| {
            let c: Vec<&str> = l.split('|').map(str::trim).collect();
            let n = |i: usize| c[i].parse::<f64>().unwrap_or_else(|e| panic!("{l}: {e}"));
            Quoted {
                name: c[1].to_string(),
                max: n(2) as u8,
                max_away: n(3) as u8,
                over1: n(4) as u64,
                pixels: n(5) as u64,
                mean: n(6),
            }
        })
        .collect()
}

#[test]
fn figures_match_the_document() {
    let rows = rows();
    let quoted = quoted();
    // Every mode is quoted, once.
    assert_eq!(quoted.len(), rows.len(), "{quoted:?}");
    let near = |fresh: f64, doc: f64, rel: f64, abs: f64| (fresh - doc).abs() <= rel * doc + abs;
    for q in &quoted {
        let r = row(rows, &q.name);
        let what = format!("{}: fresh {r:?}, docs/worst-cases.md {q:?}", q.name);
        // The margins the document states: max and max away ±1 level, pixels over one level
        // ±(10 % + 2), mean ±(10 % + 0.0005); the pixel count compared (coverage) ±1 %.
        assert!(r.max.abs_diff(q.max) <= 1, "{what}");
        assert!(r.max_away.abs_diff(q.max_away) <= 1, "{what}");
        assert!(
            near(r.over1_away as f64, q.over1 as f64, 0.1, 2.0),
            "{what}"
        );
        assert!(near(r.pixels as f64, q.pixels as f64, 0.01, 0.0), "{what}");
        assert!(near(r.mean(), q.mean, 0.1, 0.0005), "{what}");
    }
}

/// The presets hold the maxima their documentation states (`pipeline::Preset`, the
/// presets table of docs/worst-cases.md): one level for `Fast` (quadratic Phong at half a
/// level), `Balanced` and `PerspectiveCorrect` (exact points at most 16 pixels apart, closer
/// where the interval bound requires).
#[test]
fn presets_meet_their_documented_bounds() {
    let rows = rows();
    for (name, max) in [
        ("quad4", 1),
        ("gouraud", 1),
        ("phong", 1),
        ("gouraud-persp16", 1),
        ("phong-persp16", 1),
    ] {
        let r = row(rows, name);
        assert!(r.max_away <= max, "{name}: {r:?}");
    }
}
