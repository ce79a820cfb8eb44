//! The section `docs/tradeoff.md` leads with: per mode and fast setting, the max error and the
//! share of pixels over one level over the randomized worst-case suite (`worst`, read from
//! `docs/worst-cases.tsv`), next to the mean, priced in S1's instructions on the emulated M0
//! and M4F; the fronts on cost against max and against mean; and the presets by whether their
//! documented max holds and whether a cheaper configuration holds it too.
//!
//! The error is the suite's (every scene a user might render, the hard ones weighted up); the
//! cost is S1's frame (one scene, but the only one counted exactly on the targets). A mode's
//! rank in cost is what S1 says; its error is what the suite says.

use std::fmt::Write;

use crate::fw_results::{FwResults, M0, M4F};
use crate::pareto::{front, Point};
use crate::report::thousands;
use crate::worst_tsv::SuiteRow;

/// A suite mode, the emulator variant with its configuration on S1 (if there is one), and the
/// group whose rows aim at the same image (one shading and reference).
const MODES: &[(&str, Option<&str>, &str)] = &[
    ("gouraud", Some("S1-K128"), "Gouraud, screen-linear"),
    (
        "gouraud-persp1",
        Some("S1-persp0"),
        "Gouraud, perspective-correct",
    ),
    ("gouraud-persp2", None, "Gouraud, perspective-correct"),
    (
        "gouraud-persp4",
        Some("S1-persp2"),
        "Gouraud, perspective-correct",
    ),
    (
        "gouraud-persp8",
        Some("S1-persp3"),
        "Gouraud, perspective-correct",
    ),
    (
        "gouraud-persp16",
        Some("S1-persp4"),
        "Gouraud, perspective-correct",
    ),
    ("gouraud-persp256", None, "Gouraud, perspective-correct"),
    ("phong", Some("S2-K128"), "Phong, screen-linear"),
    ("quad0", Some("S2-quad0"), "Phong, screen-linear"),
    ("quad4", Some("S2-quad"), "Phong, screen-linear"),
    ("quad16", Some("S2-quad16"), "Phong, screen-linear"),
    (
        "quad-unchecked",
        Some("S2-quad-unchecked"),
        "Phong, screen-linear",
    ),
    (
        "phong-persp1",
        Some("S2-persp0"),
        "Phong, perspective-correct",
    ),
    ("phong-persp2", None, "Phong, perspective-correct"),
    (
        "phong-persp4",
        Some("S2-persp2"),
        "Phong, perspective-correct",
    ),
    (
        "phong-persp8",
        Some("S2-persp3"),
        "Phong, perspective-correct",
    ),
    (
        "phong-persp16",
        Some("S2-persp4"),
        "Phong, perspective-correct",
    ),
    ("phong-persp256", None, "Phong, perspective-correct"),
];

/// The presets (`microshade::pipeline::Preset`), the suite modes they set and the max error
/// their documentation states.
pub const PRESETS: &[(&str, &str, u8)] = &[
    ("Fast", "quad4", 1),
    ("Balanced", "gouraud", 1),
    ("Balanced", "phong", 1),
    ("PerspectiveCorrect", "gouraud-persp16", 1),
    ("PerspectiveCorrect", "phong-persp16", 1),
];

/// One mode with its cost.
struct Priced<'a> {
    row: &'a SuiteRow,
    variant: Option<&'static str>,
    group: &'static str,
    m0: Option<u64>,
    m4f: Option<u64>,
}

fn priced<'a>(suite: &'a [SuiteRow], fw: &FwResults) -> Vec<Priced<'a>> {
    MODES
        .iter()
        .filter_map(|(mode, variant, group)| {
            let row = suite.iter().find(|r| r.mode == *mode)?;
            let get = |t: &str| variant.and_then(|v| fw.get(v, t)).map(|r| r.frame);
            Some(Priced {
                row,
                variant: *variant,
                group,
                m0: get(M0),
                m4f: get(M4F),
            })
        })
        .collect()
}

/// Per row: on the front of M4F instructions against max away (`M`) and against mean (`m`),
/// within its group, among the rows with a count.
fn fronts(rows: &[Priced]) -> Vec<(bool, bool)> {
    let mut out = vec![(false, false); rows.len()];
    let mut groups: Vec<&str> = rows.iter().map(|r| r.group).collect();
    groups.dedup();
    for g in groups {
        let idx: Vec<usize> = (0..rows.len())
            .filter(|&i| rows[i].group == g && rows[i].m4f.is_some())
            .collect();
        let cost = |i: usize| rows[i].m4f.unwrap_or(0) as f64;
        let on_max = front(
            &idx.iter()
                .map(|&i| Point::new(cost(i), f64::from(rows[i].row.max_away)))
                .collect::<Vec<_>>(),
            &[0.0],
        );
        let on_mean = front(
            &idx.iter()
                .map(|&i| Point::new(cost(i), rows[i].row.mean()))
                .collect::<Vec<_>>(),
            &[0.0],
        );
        for (k, &i) in idx.iter().enumerate() {
            out[i] = (on_max[k], on_mean[k]);
        }
    }
    out
}

fn count(n: Option<u64>) -> String {
    n.map_or("–".into(), thousands)
}

/// The section's Markdown. `source` says where the suite's figures come from.
pub fn section(suite: &[SuiteRow], fw: &FwResults, source: &str) -> String {
    let rows = priced(suite, fw);
    let marks = fronts(&rows);
    let images = suite.first().map_or(0, |r| r.images);
    let seed = suite.first().map_or(0, |r| r.seed);
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "## Max error over the worst-case suite, against cost\n");
    let _ = writeln!(
        w,
        "The error side first, over every kind of scene rather than the benchmark's: the \
         randomized worst-case suite ([worst-cases.md](worst-cases.md): {images} seeded scenes \
         (seed {seed:#x}) at 160 × 160 with coarse meshes, close-ups through the near plane, \
         grazing views, shininess up to 128, spots and 1–8 lights, each against the f64 \
         reference rendered from the scene's inputs alone), read from {source}. *max* is the \
         largest channel error in 8-bit levels, *max away* the same away from the spot cutoff \
         and the `N·L > 0` gate (the model's two discontinuities, where either side is \
         accepted within 10⁻³ rad), *> 1* the share of the compared pixels more than one level \
         off away from them and the images with such a pixel, *mean* the mean channel error. \
         The cost is S1's frame in instructions on the emulated Cortex-M0 and M4F (the \
         configuration variant of `bench-fw` with the mode's settings; – where it has none): \
         exact counts, but of one scene. *front*: on the Pareto front, within the rows that \
         aim at the same image (one shading and reference), of M4F instructions against max \
         away (M) and against mean (m).\n"
    );
    if images < 1000 {
        let _ = writeln!(
            w,
            "**Only {images} scenes**: not the full suite (`cargo run --release -p \
             microshade-bench --bin worst` runs 1 000).\n"
        );
    }
    let _ = writeln!(
        w,
        "| shading, reference | mode | S1 variant | max | max away | > 1 (share of pixels) | images > 1 | mean | M0 instr | M4F instr | front |\n\
         |---|---|---|--:|--:|--:|--:|--:|--:|--:|---|"
    );
    for (p, (on_max, on_mean)) in rows.iter().zip(&marks) {
        let mark = match (on_max, on_mean) {
            (true, true) => "M m",
            (true, false) => "M",
            (false, true) => "m",
            _ => "",
        };
        let r = p.row;
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {:.4} % | {} / {} | {:.4} | {} | {} | {mark} |",
            p.group,
            r.mode,
            p.variant.map_or("–".into(), |v| format!("`{v}`")),
            r.max,
            r.max_away,
            100.0 * r.share_over1(),
            r.images_over1,
            r.images,
            r.mean(),
            count(p.m0),
            count(p.m4f),
        );
    }
    let _ = writeln!(
        w,
        "\nThe quadratic modes apply only to the scenes with directional lights and an \
         infinite viewer (the rest take exact Phong), so their rows mix both.\n"
    );
    presets(w, &rows);
    s
}

/// The presets against the suite: whether the documented max holds, and the cheapest row of
/// the same group (by M4F instructions on S1) where that max holds.
fn presets(w: &mut String, rows: &[Priced]) {
    let _ = writeln!(
        w,
        "**The presets** (`Renderer::apply_preset`), each by the rows it sets: the max its \
         documentation states, whether the suite's max away holds it, and the cheapest \
         configuration of the same shading and reference (M4F instructions on S1) whose max \
         away holds the same bound.\n\n\
         | preset | row | documented max | max away | holds | > 1 (share) | mean | M0 instr | M4F instr | cheapest where that max holds |\n\
         |---|---|--:|--:|---|--:|--:|--:|--:|---|"
    );
    for (preset, mode, bound) in PRESETS {
        let Some(p) = rows.iter().find(|p| p.row.mode == *mode) else {
            let _ = writeln!(
                w,
                "| {preset} | {mode} | {bound} | – | not in the suite | | | | | |"
            );
            continue;
        };
        let cheapest = rows
            .iter()
            .filter(|q| q.group == p.group && q.row.max_away <= *bound)
            .filter_map(|q| q.m4f.map(|c| (c, q.row.mode.as_str())))
            .min();
        let verdict = match (cheapest, p.m4f) {
            (Some((_, m)), _) if m == *mode => "this one".to_string(),
            (Some((c, m)), Some(own)) => {
                format!("{m} ({:+.1} % M4F)", 100.0 * (c as f64 / own as f64 - 1.0))
            }
            (Some((_, m)), None) => m.to_string(),
            (None, _) => "none".to_string(),
        };
        let r = p.row;
        let _ = writeln!(
            w,
            "| {preset} | {mode} | {bound} | {} | {} | {:.4} % | {:.4} | {} | {} | {verdict} |",
            r.max_away,
            if r.max_away <= *bound {
                "yes"
            } else {
                "**no**"
            },
            100.0 * r.share_over1(),
            r.mean(),
            count(p.m0),
            count(p.m4f),
        );
    }
    let _ = writeln!(w);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(mode: &str, max_away: u8, sum: u64) -> SuiteRow {
        SuiteRow {
            mode: mode.into(),
            images: 1000,
            pixels: 1000,
            max: max_away,
            max_away,
            over1_away: u64::from(max_away > 1),
            images_over1: u64::from(max_away > 1),
            sum,
            coverage_mismatch: 0,
            seed: 1,
        }
    }

    fn fw(lines: &[(&str, u64)]) -> FwResults {
        let mut t = String::from(
            "scene\ttarget\tframe\tclear\tvertex\traster\tprepare\tsetup\tpixels\tchecksum\tagrees\n",
        );
        for (v, f) in lines {
            for target in [M0, M4F] {
                t.push_str(&format!("{v}\t{target}\t{f}\t0\t0\t0\t0\t0\t1\t0x1\tok\n"));
            }
        }
        FwResults::parse(&t).unwrap()
    }

    #[test]
    fn fronts_and_presets_by_hand() {
        // Exact Phong: 100 instructions, max 1; quadratic at ½ level: 60, max 1 (cheaper,
        // holds); unchecked: 50, max 9 (cheapest, does not hold).
        let suite = [
            row("phong", 1, 30),
            row("quad4", 1, 60),
            row("quad-unchecked", 9, 300),
        ];
        let fw = fw(&[("S2-K128", 100), ("S2-quad", 60), ("S2-quad-unchecked", 50)]);
        let s = section(&suite, &fw, "test");
        let line = |mode: &str| {
            s.lines()
                .find(|l| l.contains(&format!("| {mode} | `")))
                .unwrap_or_else(|| panic!("{mode} missing in\n{s}"))
                .to_string()
        };
        // On the max front: quad4 (60, 1) and unchecked (50, 9); phong is dominated on max
        // by quad4 but has the lowest mean, so it stays on the mean front.
        assert!(line("quad4").ends_with("| M m |"), "{}", line("quad4"));
        assert!(line("quad-unchecked").ends_with("| M m |"));
        assert!(line("phong").ends_with("| m |"), "{}", line("phong"));
        // Balanced (phong, bound 1): quad4 holds it for 40 % fewer instructions; Fast (quad4,
        // bound 1) is itself the cheapest that holds 1.
        assert!(s.contains("| Balanced | phong | 1 | 1 | yes |"));
        assert!(s.contains("quad4 (-40.0 % M4F) |"), "{s}");
        assert!(s.contains("| Fast | quad4 | 1 | 1 | yes |") && s.contains("| this one |"));
        assert!(!s.contains("**Only"));
    }
}
