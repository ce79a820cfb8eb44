//! The results of the `tradeoff` program: rows, their Pareto fronts, the Markdown report and
//! the SVG plot.

use std::fmt::Write;
use std::time::Duration;

use microshade::pipeline::{Interpolation, PhongEval, Shading};

use crate::cases::{mode_name, Case, Group, Reference, Sweep, MODES, SCENES};
use crate::metrics::Errors;
use crate::pareto::{dominates, front, Point};

/// Relative tolerance of host times on the front: medians closer than this count as the same
/// cost (the machine is shared; repeated runs of the program move medians by a few percent).
pub const HOST_TIME_TOLERANCE: f64 = 0.05;

/// One configuration's results.
#[derive(Clone, Debug)]
pub struct Row {
    /// What was rendered.
    pub case: Case,
    /// Its errors against the reference.
    pub errors: Errors,
    /// Pixels whose coverage differs from the render with the finest subpixel bits.
    pub coverage_vs_finest: usize,
    /// Median host wall time per frame.
    pub host: Duration,
    /// Instructions per frame on the Cortex-M0 (thumbv6m), if the emulator ran it.
    pub m0: Option<u64>,
    /// Instructions per frame on the Cortex-M4F (thumbv7em), if the emulator ran it.
    pub m4f: Option<u64>,
    /// `Lighting::prepare` instructions on the Cortex-M4F, if the emulator ran it.
    pub m4f_prepare: Option<u64>,
    /// Bytes of the prepared lighting (`Lighting<8, K>`).
    pub lighting_bytes: usize,
    /// Triangles sent to the rasterizer in the host frame (`DrawStats::rasterized`).
    pub rasterized: u32,
    /// Of those, drawn by quadratic Phong (`DrawStats::quadratic`; the rest exactly).
    pub quadratic: u32,
    /// On the front of error against cost (M4F instructions or host time).
    pub front: bool,
    /// On the front of error against cost, coverage difference and lighting memory.
    pub front_all: bool,
    /// Whether the cost of its group is M4F instructions (else host time).
    pub cost_is_instructions: bool,
}

impl Row {
    /// The cost the front uses: M4F instructions if `instructions`, else host nanoseconds.
    pub fn cost(&self, instructions: bool) -> f64 {
        if instructions {
            self.m4f.map_or(f64::NAN, |c| c as f64)
        } else {
            self.host.as_nanos() as f64
        }
    }
}

impl Row {
    /// The row as the plain front sees it: mean error against cost.
    pub fn point(&self, instructions: bool) -> Point {
        Point::new(self.cost(instructions), self.errors.mean)
    }

    /// The row as the wider front sees it: mean error against cost, coverage difference
    /// (the geometric error the mean does not see) and lighting memory.
    pub fn point_all(&self, instructions: bool) -> Point {
        Point {
            costs: vec![
                self.cost(instructions),
                self.coverage_vs_finest as f64,
                self.lighting_bytes as f64,
            ],
            error: self.errors.mean,
        }
    }
}

/// The cost tolerances of a group: M4F instructions are exact, host times are not.
pub fn tolerances(instructions: bool) -> [f64; 3] {
    [
        if instructions {
            0.0
        } else {
            HOST_TIME_TOLERANCE
        },
        0.0,
        0.0,
    ]
}

/// Marks the fronts: per [`Group`], the cost is M4F instructions if every row of the group
/// has them, else host time (with [`HOST_TIME_TOLERANCE`]).
pub fn mark_fronts(rows: &mut [Row]) {
    for g in groups_in_order(rows) {
        let idx: Vec<usize> = (0..rows.len())
            .filter(|&i| rows[i].case.group() == g)
            .collect();
        let instr = idx.iter().all(|&i| rows[i].m4f.is_some());
        let tol = tolerances(instr);
        let pts: Vec<Point> = idx.iter().map(|&i| rows[i].point(instr)).collect();
        let pts_all: Vec<Point> = idx.iter().map(|&i| rows[i].point_all(instr)).collect();
        let f = front(&pts, &tol);
        let fr = front(&pts_all, &tol);
        for (k, &i) in idx.iter().enumerate() {
            rows[i].front = f[k];
            rows[i].front_all = fr[k];
            rows[i].cost_is_instructions = instr;
        }
    }
}

/// What the report says about how it was made.
#[derive(Clone, Debug, Default)]
pub struct Meta {
    /// Image size (square).
    pub size: u16,
    /// Timed runs per configuration.
    pub runs: usize,
    /// Library commit (and whether `src/` was modified).
    pub commit: String,
    /// The processor, from /proc/cpuinfo.
    pub cpu: String,
    /// Logical processors.
    pub cpus: usize,
    /// How the instruction counts were obtained, or why there are none.
    pub fw_status: String,
    /// Normative scenes' frame instructions (S1, S2, S3) on M0 and M4F, from the normative
    /// binary.
    pub normative: Vec<(String, Option<u64>, Option<u64>)>,
    /// Wall time of the whole program, seconds.
    pub seconds: f64,
}

/// The setting a row varies, as the tables show it.
pub fn setting(case: &Case) -> String {
    let c = &case.config;
    match case.sweep {
        Sweep::Default => match case.reference {
            Reference::Linear => "**defaults**".into(),
            Reference::Perspective => "**defaults** (linear)".into(),
        },
        Sweep::PowTable => format!("K = {}", c.k),
        Sweep::Subpixel => format!("{} subpixel bits", c.subpixel_bits),
        Sweep::Interpolation => match c.interpolation {
            Interpolation::Perspective { log2_step } => {
                format!("perspective, every {} px", 1u32 << log2_step)
            }
            Interpolation::Linear => "linear".into(),
        },
        Sweep::PhongEval => phong_text(c.phong),
    }
}

/// A Phong evaluation as the tables name it: `exact Phong`, `quadratic Phong, tolerance ½
/// level`, `… unchecked`.
pub fn phong_text(p: PhongEval) -> String {
    match p {
        PhongEval::Exact => "exact Phong".into(),
        PhongEval::Quadratic { tolerance } => {
            format!("quadratic Phong, {}", tolerance_text(tolerance))
        }
    }
}

/// A quadratic Phong tolerance (eighths of a level) in words.
fn tolerance_text(t: u8) -> String {
    match t {
        u8::MAX => "unchecked".into(),
        0 => "tolerance 0".into(),
        4 => "tolerance ½ level".into(),
        8 => "tolerance 1 level".into(),
        t if t % 8 == 0 => format!("tolerance {} levels", t / 8),
        t => format!("tolerance {t}/8 level"),
    }
}

/// The setting without Markdown.
pub fn setting_plain(case: &Case) -> String {
    setting(case).replace("**", "")
}

/// An integer with thin-space thousands separators.
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push('\u{2009}');
        }
        out.push(ch);
    }
    out
}

fn opt(n: Option<u64>) -> String {
    n.map_or("–".into(), thousands)
}

fn psnr_text(e: &Errors) -> String {
    let p = e.psnr();
    if p.is_infinite() {
        "∞".into()
    } else {
        format!("{p:.2}")
    }
}

fn micros(d: Duration) -> String {
    format!("{:.0}", d.as_secs_f64() * 1e6)
}

fn mark(b: bool) -> &'static str {
    if b {
        "●"
    } else {
        ""
    }
}

fn pct(a: f64, b: f64) -> String {
    format!("{:+.1} %", 100.0 * (a / b - 1.0))
}

fn default_of<'a>(rows: &'a [Row], g: &Group) -> Option<&'a Row> {
    rows.iter()
        .find(|r| r.case.group() == *g && r.case.config.is_default())
}

fn groups_in_order(rows: &[Row]) -> Vec<Group> {
    let mut out: Vec<Group> = Vec::new();
    for r in rows {
        let g = r.case.group();
        if !out.contains(&g) {
            out.push(g);
        }
    }
    out
}

/// The Markdown report.
pub fn markdown(rows: &[Row], meta: &Meta) -> String {
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "# Run time against error\n");
    let _ = writeln!(
        w,
        "Generated by `cargo run --release -p microshade-bench --bin tradeoff` (library \
         {}, {} configurations, {:.0} s); do not edit by hand. The plot is \
         [tradeoff.svg](tradeoff.svg).\n",
        meta.commit,
        rows.len(),
        meta.seconds
    );
    let _ = writeln!(w, "![Mean error against cost](tradeoff.svg)\n");

    method(w, rows, meta);
    defaults_section(w, rows);
    sweep_summary(w, rows);
    phong_section(w, rows);
    s1_section(w, rows, meta);

    let _ = writeln!(w, "## Every configuration\n");
    let _ = writeln!(
        w,
        "One table per scene; within it by mode, reference and setting. ● marks the front \
         of its group (scene, mode, reference).\n"
    );
    for scene in SCENES {
        let rs: Vec<&Row> = rows.iter().filter(|r| r.case.scene == scene).collect();
        if rs.is_empty() {
            continue;
        }
        let _ = writeln!(w, "### {scene}\n");
        let _ = writeln!(
            w,
            "| mode | ref | setting | covered | cov Δ | max | mean | PSNR dB | exact % | host µs | M0 instr | M4F instr | lighting B | front | front* |"
        );
        let _ = writeln!(
            w,
            "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|:-:|:-:|"
        );
        for r in rs {
            let e = &r.errors;
            let _ = writeln!(
                w,
                "| {} | {} | {} | {} | {} | {} | {:.4} | {} | {:.2} | {} | {} | {} | {} | {} | {} |",
                mode_name(r.case.config.shading),
                r.case.reference.name(),
                setting(&r.case),
                e.covered,
                r.coverage_vs_finest,
                e.max,
                e.mean,
                psnr_text(e),
                100.0 * e.exact,
                micros(r.host),
                opt(r.m0),
                opt(r.m4f),
                r.lighting_bytes,
                mark(r.front),
                mark(r.front_all),
            );
        }
        let _ = writeln!(w);
    }
    s
}

fn method(w: &mut String, rows: &[Row], meta: &Meta) {
    let mismatches: usize = rows.iter().map(|r| r.errors.coverage_mismatch).sum();
    let _ = writeln!(w, "## Method\n");
    let _ = writeln!(
        w,
        "- **What is rendered.** Every scene of the scenes crate (sphere, torus, cube, teapot, \
         bunny, and the floor at a grazing angle) and the emulator benchmark's S1 sphere \
         (`bench-fw`: the same mesh, camera, light and material), {0} × {0}, in flat, Gouraud \
         and Phong shading, into an RGB888 framebuffer. Each configuration changes one setting \
         from the library's defaults (K = 128 power-table entries, 4 subpixel bits, \
         screen-linear interpolation): K ∈ {{16, 32, 64, 256}} (Gouraud and Phong: flat \
         shading lights once per triangle), subpixel bits ∈ {{2, 3, 6}}, and on the floor, \
         the sphere and S1 perspective-correct interpolation exact every 1, 4, 8 or 16 pixels \
         (`Interpolation::Perspective {{ log2_step: 0, 2, 3, 4 }}`). The lighting is \
         `Lighting::<8, K>::prepare` (one instantiation of the library per K).",
        meta.size
    );
    let _ = writeln!(
        w,
        "- **Phong evaluation.** Exact per-pixel Phong (`PhongEval::Exact`, the default: the \
         full lighting at every pixel from the interpolated, renormalized normal) against \
         second-order forward-difference Phong in the style of Bishop and Weimer \
         (`PhongEval::Quadratic {{ tolerance }}`: per triangle and light, N·L and the specular \
         argument are fitted by the quadratic through their exact values at the corners and \
         the edge midpoints and stepped by two additions per pixel; each triangle's error is \
         bounded before it is drawn, the fit's remainder estimated at ten more points and \
         amplified by the highlight's slope at the triangle's peak, and the triangle is \
         evaluated exactly instead where the bound exceeds `tolerance` eighths of a level). Tolerances {}, against the \
         screen-linear reference. Quadratic Phong applies to directional lights with an \
         infinite viewer only (other lightings silently take the exact path), so the sweep is \
         on S1 (one directional light) and on {}: the demo scenes with every positional light \
         made directional, spot cone and attenuation dropped \
         (`microshade_scenes::directional_scene`), in Phong shading only, each compared with \
         its own f64 reference. The cube is left out (its faces' normals are constant: any \
         quadratic fits them).",
        crate::cases::PHONG_TOLERANCES
            .iter()
            .map(|&t| format!("{t} ({})", tolerance_text(t)))
            .collect::<Vec<_>>()
            .join(", "),
        crate::cases::DIRECTIONAL_SCENES.join(", ")
    );
    let _ = writeln!(
        w,
        "- **Reference.** The f64 reference renderer (`reference/src/raster.rs`) draws the \
         triangles the library's rasterizer receives (`Renderer::capture`: culled, clipped and \
         snapped with the configuration's subpixel bits, and the reference is told the same \
         subpixel size), and does its own lighting and interpolation in f64. The K and \
         subpixel rows are compared with the screen-linear reference (`ref` = linear: the \
         model the default interpolation implements); the interpolation rows, and the \
         defaults beside them, with the perspective-correct one (`ref` = persp). Coverage \
         is therefore the same by construction ({mismatches} pixels differ in coverage \
         over all rows); what snapping does to the geometry is the `cov Δ` column."
    );
    let _ = writeln!(
        w,
        "- **Error.** Per channel in 8-bit levels at the pixels both images cover, as \
         `tests/render_accuracy.rs` measures it (where a fragment within 2/65535 in depth of \
         the reference's visible one gives a smaller error, that one counts: a tie the \
         16-bit depth buffer may break the other way)."
    );
    let _ = writeln!(
        w,
        "- **Host time.** Wall time (`std::time::Instant`) of one frame: colour and depth \
         clear plus `Renderer::draw_mesh` (vertex stage and rasterization; the lighting \
         preparation and renderer setup are outside), the median of {} frames, release build \
         (LTO, one codegen unit). After one untimed frame each, the frames are drawn in \
         rounds that render every configuration of the scene once, so that a change in the \
         machine's load falls on all of them alike. The machine is shared ({} \
         logical processors, {}; other builds may run at the same time), so the times are \
         indicative: differences of a few percent are noise, and the fronts treat host times \
         within {:.0} % as equal.",
        meta.runs,
        meta.cpus,
        meta.cpu,
        100.0 * HOST_TIME_TOLERANCE
    );
    let _ = writeln!(
        w,
        "- **Instructions.** For S1 only: `bench-fw/run.sh` renders every S1 configuration \
         under QEMU (`-icount`, exact and repeatable counts) as the configuration variants \
         of `bench-fw` (`S1-…` Gouraud, `S2-…` Phong, `S3-…` flat), frame = clear + \
         vertex + raster in RGB565, and checks each against the host's pixels. The variants \
         binary holds all five K instantiations, so the compiler inlines a little \
         differently there than in the normative binary: its default controls (`S1-K128`, \
         `S2-K128`, `S3-K128`) stand for the defaults here, and the normative binary's \
         counts are given beside them in the S1 section. {}",
        meta.fw_status
    );
    let _ = writeln!(
        w,
        "- **Front.** Within each group (one scene, mode and reference: the configurations \
         that aim at the same image), a configuration is on the front (`front` ●) if no other \
         has a lower mean error at no higher cost, or the same error at a lower cost. The \
         cost is M4F instructions per frame where the emulator has every configuration of \
         the group (all S1 groups; exact), else host time (times within {:.0} % count as \
         equal). `front*` adds two objectives the mean error and the frame cost do not see: \
         the coverage difference `cov Δ` (what fewer subpixel bits cost: their error is \
         measured against a reference snapped the same way, so it cannot show it) and the \
         lighting's memory (what K costs: the table size changes the memory and the \
         preparation, hardly the frame).\n",
        100.0 * HOST_TIME_TOLERANCE
    );
    let _ = writeln!(w, "### Columns\n");
    let _ = writeln!(
        w,
        "| column | meaning |\n|---|---|\n\
         | mode | flat, Gouraud or Phong shading |\n\
         | ref | the reference: `linear` (screen-linear interpolation) or `persp` (perspective-correct) |\n\
         | setting | what differs from the defaults (K = 128, 4 subpixel bits, screen-linear, exact Phong) |\n\
         | covered | pixels the reference covers |\n\
         | cov Δ | pixels whose coverage differs from the library's own render with {} subpixel bits (the finest a 240-pixel viewport allows): the geometric cost of snapping, which the error columns do not see |\n\
         | max | largest channel error, 8-bit levels |\n\
         | mean | mean channel error, levels |\n\
         | PSNR dB | `10·log10(255² / mean squared channel error)` over covered pixels (∞: every channel exact) |\n\
         | exact % | share of channels equal to the reference's |\n\
         | host µs | median host wall time per frame (indicative) |\n\
         | M0 instr, M4F instr | instructions per frame on the emulated Cortex-M0 (thumbv6m) and Cortex-M4F (thumbv7em), S1 only |\n\
         | lighting B | `size_of::<Lighting<8, K>>()`: the prepared lighting's memory |\n\
         | front | on the front of mean error against cost |\n\
         | front* | on the front of mean error against cost, coverage difference and lighting memory |\n",
        crate::render::FINEST_SUBPIXEL_BITS
    );
}

fn defaults_section(w: &mut String, rows: &[Row]) {
    let _ = writeln!(w, "## The library's defaults and the front\n");
    let groups = groups_in_order(rows);
    let (mut on, mut on_all) = (0, 0);
    let mut lines = String::new();
    for g in &groups {
        let Some(d) = default_of(rows, g) else {
            continue;
        };
        on += usize::from(d.front);
        on_all += usize::from(d.front_all);
        let instr = d.cost_is_instructions;
        let tol = tolerances(instr);
        let by = |all: bool| {
            let v: Vec<String> = rows
                .iter()
                .filter(|r| r.case.group() == *g)
                .filter(|r| {
                    if all {
                        dominates(&r.point_all(instr), &d.point_all(instr), &tol)
                    } else {
                        dominates(&r.point(instr), &d.point(instr), &tol)
                    }
                })
                .map(|r| format!("{} ({:.4})", setting_plain(&r.case), r.errors.mean))
                .collect();
            if v.is_empty() {
                "–".to_string()
            } else {
                v.join(", ")
            }
        };
        let _ = writeln!(
            lines,
            "| {} | {} | {} | {:.4} | {} | {} | {} | {} | {} |",
            g.scene,
            mode_name(g.shading),
            g.reference.name(),
            d.errors.mean,
            if instr {
                format!("{} M4F instr", opt(d.m4f))
            } else {
                format!("{} µs host", micros(d.host))
            },
            if d.front { "yes" } else { "no" },
            by(false),
            if d.front_all { "yes" } else { "no" },
            by(true),
        );
    }
    let _ = writeln!(
        w,
        "The defaults are K = 128, 4 subpixel bits and screen-linear interpolation: in every \
         table below the row **defaults** (in the perspective groups **defaults** (linear), \
         compared with the perspective-correct reference). Of {} groups, the defaults are on \
         the front of mean error against cost (`front`) in {}, and on the front that also \
         counts the coverage difference and the lighting's memory (`front*`) in {}. Where they \
         are not, the configurations that dominate them are named, with their mean error.\n",
        groups.len(),
        on,
        on_all
    );
    // What 6 subpixel bits cost on the M4F (S1), and how far the subpixel settings alone
    // move the mean error (the spread within each linear-reference group).
    let sub6: Vec<String> = rows
        .iter()
        .filter(|r| {
            r.case.scene == "S1"
                && r.case.sweep == Sweep::Subpixel
                && r.case.config.subpixel_bits == 6
        })
        .filter_map(|r| {
            let d = default_of(rows, &r.case.group())?;
            Some(format!(
                "{} {}",
                mode_name(r.case.config.shading),
                pct(r.m4f? as f64, d.m4f? as f64)
            ))
        })
        .collect();
    let spread = groups
        .iter()
        .filter(|g| g.reference == Reference::Linear)
        .map(|g| {
            let m: Vec<f64> = rows
                .iter()
                .filter(|r| {
                    r.case.group() == *g && matches!(r.case.sweep, Sweep::Default | Sweep::Subpixel)
                })
                .map(|r| r.errors.mean)
                .collect();
            m.iter().copied().fold(0.0, f64::max) - m.iter().copied().fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    let _ = writeln!(
        w,
        "Reading it: on the host the fronts cannot see cost differences under {:.0} %, so \
         settings whose real cost is a percent or so look free there and, with a slightly \
         lower error, dominate the defaults: K = 256 costs memory and preparation, not frame \
         time, and 6 subpixel bits cost {} M4F instructions per frame on S1. The S1 groups, \
         priced in exact instruction counts, are the ones that tell what a microcontroller \
         pays. Changing the subpixel bits alone moves a group's mean error by up to {:.4} \
         level (the snapped triangles change, and the reference with them): smaller \
         differences say little.\n",
        100.0 * HOST_TIME_TOLERANCE,
        if sub6.is_empty() {
            "(no counts)".to_string()
        } else {
            sub6.join(", ")
        },
        spread
    );
    let _ = writeln!(
        w,
        "| scene | mode | ref | mean (defaults) | cost (defaults) | on front | dominated by | on front* | dominated by (front*) |"
    );
    let _ = writeln!(w, "|---|---|---|--:|--:|:-:|---|:-:|---|");
    w.push_str(&lines);
    let _ = writeln!(w);
}

fn sweep_summary(w: &mut String, rows: &[Row]) {
    let _ = writeln!(w, "## Each setting over the scenes\n");
    let _ = writeln!(
        w,
        "Per mode and setting: the scenes it was rendered on, the mean error averaged over \
         them and the worst max error, against the same averages for the defaults on the same \
         scenes and reference; the host time relative to the defaults (median over the \
         scenes of the ratio); and the M4F instructions relative to the defaults on S1.\n"
    );
    let _ = writeln!(
        w,
        "| mode | ref | setting | scenes | mean (defaults) | mean | worst max (defaults) | worst max | host time vs defaults | S1 M4F vs defaults |"
    );
    let _ = writeln!(w, "|---|---|---|--:|--:|--:|--:|--:|--:|--:|");
    for shading in MODES {
        // Settings in first-seen order.
        let mut settings: Vec<(Reference, String)> = Vec::new();
        for r in rows.iter().filter(|r| r.case.config.shading == shading) {
            let key = (r.case.reference, setting_plain(&r.case));
            if r.case.sweep != Sweep::Default && !settings.contains(&key) {
                settings.push(key);
            }
        }
        for (reference, name) in settings {
            let pairs: Vec<(&Row, &Row)> = rows
                .iter()
                .filter(|r| {
                    r.case.config.shading == shading
                        && r.case.reference == reference
                        && setting_plain(&r.case) == name
                })
                .filter_map(|r| default_of(rows, &r.case.group()).map(|d| (r, d)))
                .collect();
            if pairs.is_empty() {
                continue;
            }
            let n = pairs.len() as f64;
            let mean = pairs.iter().map(|(r, _)| r.errors.mean).sum::<f64>() / n;
            let dmean = pairs.iter().map(|(_, d)| d.errors.mean).sum::<f64>() / n;
            let max = pairs.iter().map(|(r, _)| r.errors.max).max().unwrap_or(0);
            let dmax = pairs.iter().map(|(_, d)| d.errors.max).max().unwrap_or(0);
            let mut ratios: Vec<f64> = pairs
                .iter()
                .map(|(r, d)| r.host.as_secs_f64() / d.host.as_secs_f64())
                .collect();
            ratios.sort_by(|a, b| a.total_cmp(b));
            let ratio = ratios[ratios.len() / 2];
            let s1 = pairs
                .iter()
                .find(|(r, _)| r.case.scene == "S1")
                .and_then(|(r, d)| Some((r.m4f? as f64, d.m4f? as f64)))
                .map_or("–".into(), |(a, b)| pct(a, b));
            let _ = writeln!(
                w,
                "| {} | {} | {} | {} | {:.4} | {:.4} | {} | {} | {:.2}× | {} |",
                mode_name(shading),
                reference.name(),
                name,
                pairs.len(),
                dmean,
                mean,
                dmax,
                max,
                ratio,
                s1
            );
        }
    }
    let _ = writeln!(w);
}

/// Exact against quadratic Phong: per group with the Phong evaluation sweep, its rows, and
/// which Phong evaluations are on the front.
fn phong_section(w: &mut String, rows: &[Row]) {
    let groups: Vec<Group> = groups_in_order(rows)
        .into_iter()
        .filter(|g| {
            rows.iter()
                .any(|r| r.case.group() == *g && r.case.sweep == Sweep::PhongEval)
        })
        .collect();
    if groups.is_empty() {
        return;
    }
    let _ = writeln!(
        w,
        "## Exact against quadratic Phong
"
    );
    let _ = writeln!(
        w,
        "Per group with the Phong evaluation sweep: exact Phong (the defaults) and quadratic \
         Phong at each tolerance, with the share of the rasterized triangles the quadratic \
         path drew (the rest failed the check, or are slivers, and were evaluated exactly) \
         and the cost against exact Phong: M4F instructions on S1 (the front's cost there; \
         M0 beside it), host time elsewhere. The other Phong rows of these groups (K, \
         subpixel bits) are on the same front but not listed here.\n"
    );
    let _ = writeln!(
        w,
        "| scene | Phong evaluation | quadratic triangles | mean | max | PSNR dB | exact % | cost | vs exact | M0 vs exact | front |"
    );
    let _ = writeln!(w, "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|:-:|");
    let mut verdicts = Vec::new();
    let (mut dominating, mut quad_on_front) = (0, 0);
    for g in &groups {
        let Some(d) = default_of(rows, g) else {
            continue;
        };
        let instr = d.cost_is_instructions;
        let tol = tolerances(instr);
        let phong_rows: Vec<&Row> = std::iter::once(d)
            .chain(
                rows.iter()
                    .filter(|r| r.case.group() == *g && r.case.sweep == Sweep::PhongEval),
            )
            .collect();
        for r in &phong_rows {
            let e = &r.errors;
            let quad = if r.case.config.phong == PhongEval::Exact {
                "–".to_string()
            } else if r.rasterized == 0 {
                "0".to_string()
            } else {
                format!(
                    "{} of {} ({:.0} %)",
                    r.quadratic,
                    r.rasterized,
                    100.0 * f64::from(r.quadratic) / f64::from(r.rasterized)
                )
            };
            let (cost, vs) = if instr {
                (
                    format!("{} M4F instr", opt(r.m4f)),
                    pct(r.cost(true), d.cost(true)),
                )
            } else {
                (
                    format!("{} µs host", micros(r.host)),
                    pct(r.cost(false), d.cost(false)),
                )
            };
            let m0 = match (r.m0, d.m0) {
                (Some(a), Some(b)) => pct(a as f64, b as f64),
                _ => "–".into(),
            };
            let _ = writeln!(
                w,
                "| {} | {} | {} | {:.4} | {} | {} | {:.2} | {} | {} | {} | {} |",
                g.scene,
                phong_text(r.case.config.phong),
                quad,
                e.mean,
                e.max,
                psnr_text(e),
                100.0 * e.exact,
                cost,
                if std::ptr::eq(*r, d) {
                    "–".into()
                } else {
                    vs
                },
                if std::ptr::eq(*r, d) {
                    "–".into()
                } else {
                    m0
                },
                mark(r.front)
            );
        }
        // Which evaluations are on the front, and whether a quadratic one dominates exact.
        let quad = &phong_rows[1..];
        let on: Vec<String> = phong_rows
            .iter()
            .filter(|r| r.front)
            .map(|r| short_phong(r.case.config.phong))
            .collect();
        let over_exact: Vec<String> = quad
            .iter()
            .filter(|r| dominates(&r.point(instr), &d.point(instr), &tol))
            .map(|r| short_phong(r.case.config.phong))
            .collect();
        let cheaper: Vec<String> = quad
            .iter()
            .filter(|r| r.cost(instr) < d.cost(instr) * (1.0 - tol[0]))
            .map(|r| {
                format!(
                    "{} {}",
                    short_phong(r.case.config.phong),
                    pct(r.cost(instr), d.cost(instr))
                )
            })
            .collect();
        let exact_by: Vec<String> = rows
            .iter()
            .filter(|r| r.case.group() == *g && !std::ptr::eq(*r, d))
            .filter(|r| dominates(&r.point(instr), &d.point(instr), &tol))
            .map(|r| format!("{} ({:.4})", setting_plain(&r.case), r.errors.mean))
            .collect();
        let exact_state = if d.front {
            "exact Phong stays on the front".to_string()
        } else {
            format!(
                "exact Phong is off the front, dominated by {}",
                exact_by.join(", ")
            )
        };
        let on_text = if on.is_empty() {
            "none of them (other rows of the group dominate them all)".to_string()
        } else {
            on.join(", ")
        };
        let verdict = if !over_exact.is_empty() {
            format!(
                "Quadratic Phong dominates exact Phong ({}: lower mean error at no higher \
                 cost, or the same error for less); {exact_state}",
                over_exact.join(", ")
            )
        } else if !cheaper.is_empty() {
            format!(
                "Quadratic Phong does not dominate exact Phong: it is cheaper ({}) but less \
                 accurate, a trade of error for cost; {exact_state}",
                cheaper.join(", ")
            )
        } else {
            format!(
                "Quadratic Phong is no cheaper than exact Phong here (beyond the noise), so \
                 it buys nothing; {exact_state}"
            )
        };
        verdicts.push(format!(
            "- **{}** ({}): Phong evaluations on the front: {}. {}.",
            g.scene,
            if instr {
                "cost M4F instructions"
            } else {
                "cost host time"
            },
            on_text,
            verdict
        ));
        dominating += usize::from(!over_exact.is_empty());
        quad_on_front += usize::from(quad.iter().any(|r| r.front));
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Which Phong evaluation is on the front, per group: of {} groups, quadratic Phong \
         dominates exact Phong (a lower mean error at no higher cost, or the same error for \
         less) in {dominating}, and some quadratic configuration is on the front in \
         {quad_on_front}.\n",
        verdicts.len()
    );
    for v in verdicts {
        let _ = writeln!(w, "{v}");
    }
    let _ = writeln!(w);
}

/// A Phong evaluation in a list: `exact`, `quadratic (tolerance ½ level)`.
fn short_phong(p: PhongEval) -> String {
    match p {
        PhongEval::Exact => "exact".into(),
        PhongEval::Quadratic { tolerance } => format!("quadratic ({})", tolerance_text(tolerance)),
    }
}

fn s1_section(w: &mut String, rows: &[Row], meta: &Meta) {
    let rs: Vec<&Row> = rows.iter().filter(|r| r.case.scene == "S1").collect();
    if rs.is_empty() {
        return;
    }
    let _ = writeln!(w, "## S1 on the microcontrollers\n");
    let _ = writeln!(
        w,
        "The S1 rows with their emulator variant and the instruction counts against the \
         defaults of the same mode (the variants binary's control). M4F prepare is \
         `Lighting::prepare` (once per change of lights or material; K sets the table sizes)."
    );
    if !meta.normative.is_empty() {
        let list: Vec<String> = meta
            .normative
            .iter()
            .map(|(s, m0, m4)| format!("{s} {} (M0) / {} (M4F)", opt(*m0), opt(*m4)))
            .collect();
        let _ = writeln!(
            w,
            "The normative binary's frames for the same defaults: {}.",
            list.join(", ")
        );
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "| mode | ref | setting | variant | mean | max | M0 instr | M0 vs defaults | M4F instr | M4F vs defaults | M4F prepare | host µs | front |"
    );
    let _ = writeln!(w, "|---|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|:-:|");
    for r in rs {
        let d = default_of(rows, &r.case.group());
        let rel = |a: Option<u64>, b: Option<u64>| match (a, b) {
            (Some(a), Some(b)) => pct(a as f64, b as f64),
            _ => "–".into(),
        };
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {:.4} | {} | {} | {} | {} | {} | {} | {} | {} |",
            mode_name(r.case.config.shading),
            r.case.reference.name(),
            setting(&r.case),
            r.case.fw_variant().map_or("–", |v| v.name),
            r.errors.mean,
            r.errors.max,
            opt(r.m0),
            rel(r.m0, d.and_then(|d| d.m0)),
            opt(r.m4f),
            rel(r.m4f, d.and_then(|d| d.m4f)),
            opt(r.m4f_prepare),
            micros(r.host),
            mark(r.front)
        );
    }
    let _ = writeln!(w);
}

/// Colour of a mode in the plot.
fn colour(s: Shading) -> &'static str {
    match s {
        Shading::Flat => "#1b9e77",
        Shading::Gouraud => "#d95f02",
        Shading::Phong => "#7570b3",
    }
}

/// An SVG marker for a sweep at `(x, y)`.
fn marker(sweep: Sweep, x: f64, y: f64, fill: &str, stroke: &str, title: &str) -> String {
    let r = 4.5;
    let shape = match sweep {
        Sweep::Default => format!(r#"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}""#, r + 1.0),
        Sweep::PowTable => format!(
            r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}""#,
            x,
            y - r - 1.0,
            x + r + 1.0,
            y,
            x,
            y + r + 1.0,
            x - r - 1.0,
            y
        ),
        Sweep::Subpixel => format!(
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}""#,
            x - r,
            y - r,
            2.0 * r,
            2.0 * r
        ),
        Sweep::Interpolation => format!(
            r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}""#,
            x,
            y - r - 1.0,
            x + r + 1.0,
            y + r,
            x - r - 1.0,
            y + r
        ),
        Sweep::PhongEval => {
            // A five-pointed star.
            let (outer, inner) = (r + 2.0, 0.45 * (r + 2.0));
            let pts: Vec<String> = (0..10)
                .map(|i| {
                    let a = std::f64::consts::PI * (f64::from(i) / 5.0 - 0.5);
                    let d = if i % 2 == 0 { outer } else { inner };
                    format!("{:.1},{:.1}", x + d * a.cos(), y + d * a.sin())
                })
                .collect();
            format!(r#"<polygon points="{}""#, pts.join(" "))
        }
    };
    format!(
        r#"{shape} fill="{fill}" stroke="{stroke}" stroke-width="1.5"><title>{}</title></{}>"#,
        xml(title),
        match sweep {
            Sweep::Default => "circle",
            Sweep::Subpixel => "rect",
            _ => "polygon",
        }
    )
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Powers of ten covering `[lo, hi]` (both > 0): exponents.
fn decades(lo: f64, hi: f64) -> (i32, i32) {
    (lo.log10().floor() as i32, hi.log10().ceil() as i32)
}

/// The 1-2-5 values (…, 0.5, 1, 2, 5, 10, …) from the largest at or below `lo` to the
/// smallest at or above `hi`: the bounds of a log axis that fits the data closely.
fn nice_bounds(lo: f64, hi: f64) -> (f64, f64) {
    let steps = |e: i32| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e));
    let e = lo.log10().floor() as i32;
    let low = steps(e)
        .into_iter()
        .chain(steps(e + 1))
        .filter(|&v| v <= lo * 1.0001)
        .fold(10f64.powi(e), f64::max);
    let e = hi.log10().floor() as i32;
    let high = steps(e)
        .into_iter()
        .chain(steps(e + 1))
        .filter(|&v| v >= hi / 1.0001)
        .fold(10f64.powi(e + 1), f64::min);
    (low, high)
}

/// The 1-2-5 values within `[lo, hi]`.
fn ticks_125(lo: f64, hi: f64) -> Vec<f64> {
    let mut t = Vec::new();
    for e in (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32) {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(e);
            if v >= lo / 1.0001 && v <= hi * 1.0001 {
                t.push(v);
            }
        }
    }
    t
}

/// Ticks on a log axis between 10^a and 10^b: 1, 2, 5 per decade when few decades.
fn log_ticks(a: i32, b: i32) -> Vec<f64> {
    let mults: &[f64] = if b - a <= 2 { &[1.0, 2.0, 5.0] } else { &[1.0] };
    let mut t = Vec::new();
    for e in a..=b {
        for m in mults {
            let v = m * 10f64.powi(e);
            if v <= 10f64.powi(b) * 1.0001 {
                t.push(v);
            }
        }
    }
    t
}

fn tick_label(v: f64, unit_scale: f64) -> String {
    let x = v / unit_scale;
    if x >= 1000.0 {
        format!("{:.0}", x)
    } else if x >= 1.0 {
        format!("{}", (x * 100.0).round() / 100.0)
    } else {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').to_string()
    }
}

/// One panel: points `(cost, error, row)`, log axes.
#[allow(clippy::too_many_arguments)]
fn panel(
    out: &mut String,
    x0: f64,
    y0: f64,
    width: f64,
    height: f64,
    title: &str,
    xlabel: &str,
    x_unit: f64,
    pts: &[(f64, f64, &Row)],
    err_range: (f64, f64),
) {
    let (left, right, top, bottom) = (64.0, 14.0, 30.0, 46.0);
    let (px0, px1) = (x0 + left, x0 + width - right);
    let (py0, py1) = (y0 + top, y0 + height - bottom);
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"##,
        (px0 + px1) / 2.0,
        y0 + 18.0,
        xml(title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{px0:.1}" y="{py0:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#333"/>"##,
        px1 - px0,
        py1 - py0
    );
    if pts.is_empty() {
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">no data</text>"##,
            (px0 + px1) / 2.0,
            (py0 + py1) / 2.0
        );
        return;
    }
    let cmin = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let cmax = pts.iter().map(|p| p.0).fold(0.0, f64::max);
    let (xlo, xhi) = nice_bounds(cmin * 0.92, cmax * 1.08);
    let (ya, yb) = decades(err_range.0, err_range.1);
    // The band below the axis minimum holds the exact (zero error) points.
    let zero_band = 28.0;
    let xs = |c: f64| px0 + (c / xlo).log10() / (xhi / xlo).log10() * (px1 - px0);
    let ys = |e: f64| {
        if e <= 0.0 {
            py1 - 9.0
        } else {
            let t = (e.log10() - f64::from(ya)) / f64::from(yb - ya);
            py1 - zero_band - t * (py1 - py0 - zero_band)
        }
    };
    for t in ticks_125(xlo, xhi) {
        let x = xs(t);
        let major = (t.log10().fract()).abs() < 1e-9;
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{py0:.1}" x2="{x:.1}" y2="{py1:.1}" stroke="{}" stroke-width="1"/>"##,
            if major { "#ddd" } else { "#f0f0f0" }
        );
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{py1:.1}" x2="{x:.1}" y2="{:.1}" stroke="#333"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" font-size="11">{}</text>"##,
            py1 + 5.0,
            py1 + 17.0,
            tick_label(t, x_unit)
        );
    }
    for t in log_ticks(ya, yb) {
        let y = ys(t);
        let major = (t.log10().fract()).abs() < 1e-9;
        let _ = writeln!(
            out,
            r##"<line x1="{px0:.1}" y1="{y:.1}" x2="{px1:.1}" y2="{y:.1}" stroke="{}" stroke-width="1"/>"##,
            if major { "#ddd" } else { "#f0f0f0" }
        );
        let _ = writeln!(
            out,
            r##"<line x1="{:.1}" y1="{y:.1}" x2="{px0:.1}" y2="{y:.1}" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text>"##,
            px0 - 5.0,
            px0 - 7.0,
            y + 4.0,
            tick_label(t, 1.0)
        );
    }
    let yz = ys(0.0);
    let _ = writeln!(
        out,
        r##"<line x1="{px0:.1}" y1="{:.1}" x2="{px1:.1}" y2="{:.1}" stroke="#999" stroke-dasharray="3,3"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">0</text>"##,
        py1 - 18.0,
        py1 - 18.0,
        px0 - 7.0,
        yz + 4.0
    );
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">{}</text>"##,
        (px0 + px1) / 2.0,
        py1 + 36.0,
        xml(xlabel)
    );
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12" transform="rotate(-90 {:.1} {:.1})">mean error (8-bit levels, log)</text>"##,
        x0 + 16.0,
        (py0 + py1) / 2.0,
        x0 + 16.0,
        (py0 + py1) / 2.0
    );
    // Dominated points first, the front on top.
    let mut order: Vec<&(f64, f64, &Row)> = pts.iter().collect();
    order.sort_by_key(|p| p.2.front);
    for (c, e, r) in order {
        let col = colour(r.case.config.shading);
        let fill = if r.front { col } else { "white" };
        let title = format!(
            "{} {} ({} ref): {} | mean {:.4}, max {} | {}",
            r.case.scene,
            mode_name(r.case.config.shading),
            r.case.reference.name(),
            setting_plain(&r.case),
            r.errors.mean,
            r.errors.max,
            if x_unit > 1.0 {
                format!("{} M4F instructions", opt(r.m4f))
            } else {
                format!("{} µs host", micros(r.host))
            }
        );
        let _ = writeln!(
            out,
            "{}",
            marker(r.case.sweep, xs(*c), ys(*e), fill, col, &title)
        );
    }
}

/// The plot: mean error (log) against cost, one marker per configuration; left S1 against
/// M4F instructions per frame, right the other scenes against host time.
pub fn svg(rows: &[Row]) -> String {
    let (w, h) = (1090.0, 576.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"##
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="0" width="{w}" height="{h}" fill="white"/>"##
    );
    let nonzero: Vec<f64> = rows
        .iter()
        .map(|r| r.errors.mean)
        .filter(|&e| e > 0.0)
        .collect();
    let lo = nonzero.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = nonzero.iter().copied().fold(0.0, f64::max);
    let range = if nonzero.is_empty() {
        (1e-3, 1.0)
    } else {
        (lo, hi)
    };
    let s1: Vec<(f64, f64, &Row)> = rows
        .iter()
        .filter(|r| r.case.scene == "S1")
        .filter_map(|r| r.m4f.map(|c| (c as f64, r.errors.mean, r)))
        .collect();
    let s1_host: Vec<(f64, f64, &Row)> = if s1.is_empty() {
        rows.iter()
            .filter(|r| r.case.scene == "S1")
            .map(|r| (r.host.as_secs_f64() * 1e6, r.errors.mean, r))
            .collect()
    } else {
        Vec::new()
    };
    let others: Vec<(f64, f64, &Row)> = rows
        .iter()
        .filter(|r| r.case.scene != "S1")
        .map(|r| (r.host.as_secs_f64() * 1e6, r.errors.mean, r))
        .collect();
    let pw = 470.0;
    if s1.is_empty() {
        panel(
            &mut out,
            0.0,
            0.0,
            pw,
            h - 106.0,
            "S1 (no emulator counts): host time",
            "host wall time per frame (µs, log; indicative)",
            1.0,
            &s1_host,
            range,
        );
    } else {
        panel(
            &mut out,
            0.0,
            0.0,
            pw,
            h - 106.0,
            "S1 on the Cortex-M4F (emulated)",
            "instructions per frame (millions, log)",
            1e6,
            &s1,
            range,
        );
    }
    panel(
        &mut out,
        pw,
        0.0,
        pw,
        h - 106.0,
        "Scenes crate (sphere … floor, *-dir): host",
        "host wall time per frame (µs, log; indicative)",
        1.0,
        &others,
        range,
    );
    // Legend.
    let lx = 2.0 * pw + 8.0;
    let mut y = 44.0;
    let _ = writeln!(
        out,
        r##"<text x="{lx}" y="{y}" font-size="13" font-weight="bold">mode</text>"##
    );
    for s in MODES {
        y += 20.0;
        let _ = writeln!(
            out,
            r##"<rect x="{lx}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{:.1}" font-size="12">{}</text>"##,
            y - 10.0,
            colour(s),
            lx + 18.0,
            y,
            mode_name(s)
        );
    }
    y += 32.0;
    let _ = writeln!(
        out,
        r##"<text x="{lx}" y="{y}" font-size="13" font-weight="bold">setting</text>"##
    );
    for (sw, name) in [
        (Sweep::Default, "defaults"),
        (Sweep::PowTable, "K (table size)"),
        (Sweep::Subpixel, "subpixel bits"),
        (Sweep::Interpolation, "perspective"),
        (Sweep::PhongEval, "quadratic Phong"),
    ] {
        y += 22.0;
        let _ = writeln!(
            out,
            "{}",
            marker(sw, lx + 6.0, y - 4.0, "#555", "#555", name)
        );
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="12">{}</text>"##,
            lx + 18.0,
            y,
            name
        );
    }
    y += 32.0;
    let _ = writeln!(
        out,
        r##"<text x="{lx}" y="{y}" font-size="13" font-weight="bold">front</text>"##
    );
    y += 22.0;
    let _ = writeln!(
        out,
        "{}",
        marker(
            Sweep::Default,
            lx + 6.0,
            y - 4.0,
            "#555",
            "#555",
            "on the front"
        )
    );
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="12">on it (filled)</text>"##,
        lx + 18.0,
        y
    );
    y += 22.0;
    let _ = writeln!(
        out,
        "{}",
        marker(
            Sweep::Default,
            lx + 6.0,
            y - 4.0,
            "white",
            "#555",
            "dominated"
        )
    );
    let _ = writeln!(
        out,
        r##"<text x="{:.1}" y="{:.1}" font-size="12">dominated</text>"##,
        lx + 18.0,
        y
    );
    let note = [
        "Mean channel error against the f64 reference (8-bit levels; 0 = every channel exact, drawn on the dashed band).",
        "Fronts are per scene, mode and reference: K and subpixel rows against the screen-linear reference, interpolation rows",
        "(with the defaults) against the perspective-correct one. Filled: on the front of mean error against cost (the axes).",
        "Host times are wall time on a shared machine: indicative. The cost on the left is exact (emulated instructions).",
        "Stars: quadratic (forward-difference) Phong, tolerances 0, ½ and 2 levels and unchecked, against exact Phong (the defaults).",
    ];
    for (i, line) in note.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<text x="20" y="{:.1}" font-size="11" fill="#444">{}</text>"##,
            h - 78.0 + 16.0 * i as f64,
            xml(line)
        );
    }
    let _ = writeln!(out, "</svg>");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_separates_groups_of_three() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1\u{2009}000");
        assert_eq!(thousands(3_353_633), "3\u{2009}353\u{2009}633");
    }

    #[test]
    fn nice_bounds_enclose_the_data() {
        assert_eq!(nice_bounds(2.3e6, 3.9e7), (2e6, 5e7));
        assert_eq!(nice_bounds(1e6, 1e7), (1e6, 1e7));
        assert_eq!(nice_bounds(95.0, 8700.0), (50.0, 1e4));
        assert_eq!(ticks_125(2e6, 5e7), vec![2e6, 5e6, 1e7, 2e7, 5e7]);
    }

    #[test]
    fn log_ticks_cover_the_decades() {
        assert_eq!(log_ticks(-1, 0), vec![0.1, 0.2, 0.5, 1.0]);
        assert_eq!(log_ticks(-4, 0).len(), 5);
    }
}
