//! The worst-case suite's three documents agree: `docs/worst-cases.tsv` (what `worst` measured,
//! the full suite), the main table of `docs/worst-cases.md` (written by the same run) and the
//! table `docs/tradeoff.md` leads with (written by `tradeoff` from the TSV). A regenerated TSV
//! without the reports regenerated, or a hand edit of either report, fails here. Nothing is
//! rendered: `tests/worst_case.rs` holds the figures against a fresh run of the first scenes.

use std::path::Path;

use microshade_bench::worst_tsv::{self, SuiteRow};

fn doc(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn suite() -> Vec<SuiteRow> {
    worst_tsv::read(&doc("worst-cases.tsv")).expect("docs/worst-cases.tsv")
}

/// The cells of the table row whose `column`-th cell is `mode`, in the first table with one.
fn cells(text: &str, column: usize, mode: &str) -> Vec<String> {
    text.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.split('|')
                .map(|c| c.trim().to_string())
                .collect::<Vec<_>>()
        })
        .find(|c| c.get(column + 1).is_some_and(|m| m == mode))
        .unwrap_or_else(|| panic!("no row for {mode}"))
}

#[test]
fn the_summary_is_the_full_suite() {
    let rows = suite();
    assert!(rows.len() >= 18, "{} modes", rows.len());
    for r in &rows {
        assert!(r.images >= 1000, "{}: {} scenes", r.mode, r.images);
        assert!(r.pixels > 1_000_000, "{}: {} pixels", r.mode, r.pixels);
    }
}

#[test]
fn worst_cases_md_shows_the_summary() {
    let md = doc("worst-cases.md");
    for r in suite() {
        // | group | mode | max | max away | > 1 (pixels, share) | images > 1 | mean | ...
        let c = cells(&md, 1, &r.mode);
        assert_eq!(c[3], r.max.to_string(), "{} max", r.mode);
        assert_eq!(c[4], r.max_away.to_string(), "{} max away", r.mode);
        assert_eq!(
            c[5],
            format!("{} ({:.4} %)", r.over1_away, 100.0 * r.share_over1()),
            "{} > 1",
            r.mode
        );
        assert_eq!(
            c[6],
            format!("{} / {}", r.images_over1, r.images),
            "{}",
            r.mode
        );
        assert_eq!(c[7], format!("{:.4}", r.mean()), "{} mean", r.mode);
    }
}

#[test]
fn tradeoff_md_leads_with_the_summary() {
    let md = doc("tradeoff.md");
    let lead = md
        .find("## Max error over the worst-case suite")
        .expect("lead section");
    assert!(
        lead < md.find("## Method").expect("method"),
        "the suite's section comes first"
    );
    for r in suite() {
        // | shading, reference | mode | S1 variant | max | max away | > 1 | images > 1 | mean | ...
        let c = cells(&md[lead..], 1, &r.mode);
        assert_eq!(c[4], r.max.to_string(), "{} max", r.mode);
        assert_eq!(c[5], r.max_away.to_string(), "{} max away", r.mode);
        assert_eq!(
            c[6],
            format!("{:.4} %", 100.0 * r.share_over1()),
            "{}",
            r.mode
        );
        assert_eq!(
            c[7],
            format!("{} / {}", r.images_over1, r.images),
            "{}",
            r.mode
        );
        assert_eq!(c[8], format!("{:.4}", r.mean()), "{} mean", r.mode);
    }
}
