//! Run time against error: renders every scene in every mode and numeric configuration
//! (`microshade_bench::cases`), compares each with the f64 reference, times it on the host,
//! joins the emulator's instruction counts for S1, and writes `docs/tradeoff.md` and
//! `docs/tradeoff.svg`.
//!
//! ```text
//! cargo run --release -p microshade-bench --bin tradeoff -- [options]
//!   --runs N            timed frames per configuration (median; default 21, at least 15)
//!   --fw-results FILE   read the emulator's counts from FILE (bench-fw/run.sh's results)
//!                       instead of running bench-fw/run.sh
//!   --no-fw             no emulator counts (host time is the cost everywhere)
//!   --out DIR           where to write tradeoff.md and tradeoff.svg (default: docs/)
//!   --scenes A,B        only these scenes (for a quick look; the report says so)
//!   --worst FILE        the worst-case suite's figures the report leads with (default
//!                       docs/worst-cases.tsv, written by the `worst` program)
//! ```
//!
//! By default it runs `bench-fw/run.sh --check` first (Cortex-M0 and M4F only), which builds
//! the firmware and runs it under QEMU (about half a minute warm), and reads the results file
//! it writes.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use microshade::pipeline::Shading;
use microshade_bench::cases::{self, Case};
use microshade_bench::fw_results::{FwResults, M0, M4F};
use microshade_bench::metrics::{compare, coverage_difference};
use microshade_bench::render::{self, Config, BACKGROUND, FINEST_SUBPIXEL_BITS};
use microshade_bench::report::{self, Meta, Row};
use microshade_bench::{worst_front, worst_tsv};

const SIZE: u16 = 240;

struct Args {
    runs: usize,
    fw: FwSource,
    out: PathBuf,
    scenes: Option<Vec<String>>,
    worst: PathBuf,
}

enum FwSource {
    Run,
    File(PathBuf),
    None,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        runs: 21,
        fw: FwSource::Run,
        out: root().join("docs"),
        scenes: None,
        worst: root().join("docs/worst-cases.tsv"),
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = || it.next().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--runs" => {
                a.runs = value()?.parse().map_err(|e| format!("--runs: {e}"))?;
                if a.runs < 15 {
                    return Err("--runs: at least 15".into());
                }
            }
            "--fw-results" => a.fw = FwSource::File(value()?.into()),
            "--no-fw" => a.fw = FwSource::None,
            "--out" => a.out = value()?.into(),
            "--worst" => a.worst = value()?.into(),
            "--scenes" => a.scenes = Some(value()?.split(',').map(str::to_string).collect()),
            "-h" | "--help" => {
                println!(
                    "usage: tradeoff [--runs N] [--fw-results FILE | --no-fw] [--out DIR] [--scenes A,B] [--worst FILE]"
                );
                std::process::exit(0);
            }
            _ => return Err(format!("unknown argument {arg}")),
        }
    }
    Ok(a)
}

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root())
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn commit() -> String {
    let c = git(&["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = git(&["status", "--porcelain", "--", "src"]).is_some_and(|s| !s.is_empty());
    if dirty {
        format!("commit {c} with src/ modified")
    } else {
        format!("commit {c}")
    }
}

fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown processor".into())
}

/// Runs the emulator benchmark (M0 and M4F) and reads its results.
fn run_fw() -> Result<(FwResults, String), String> {
    let dir = root().join("target");
    let _ = std::fs::create_dir_all(&dir);
    let results = dir.join("tradeoff-fw-results.tsv");
    let log = dir.join("tradeoff-fw.log");
    let _ = std::fs::remove_file(&results);
    eprintln!(
        "== bench-fw/run.sh --check (Cortex-M0, M4F); log in {}",
        log.display()
    );
    let t0 = Instant::now();
    let out = Command::new("bash")
        .arg(root().join("bench-fw/run.sh"))
        .arg("--check")
        .env("BENCH_TARGETS", "thumbv6m-none-eabi thumbv7em-none-eabihf")
        .env("BENCH_RESULTS", &results)
        .output()
        .map_err(|e| format!("cannot run bench-fw/run.sh: {e}"))?;
    let mut text = String::from_utf8_lossy(&out.stdout).to_string();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::write(&log, &text);
    let secs = t0.elapsed().as_secs_f64();
    let parsed = std::fs::read_to_string(&results)
        .map_err(|e| {
            format!(
                "bench-fw/run.sh wrote no results ({e}; exit {:?}); see {}",
                out.status.code(),
                log.display()
            )
        })
        .and_then(|t| FwResults::parse(&t))?;
    let status = if out.status.success() {
        format!(
            "The counts are from `bench-fw/run.sh --check` run by this program ({secs:.0} s), \
             every frame equal to the host's."
        )
    } else {
        format!(
            "`bench-fw/run.sh --check` failed (exit {:?}): only frames that agree with the host \
             are used; see `target/tradeoff-fw.log`.",
            out.status.code()
        )
    };
    Ok((parsed, status))
}

/// The report with the worst-case suite's section first, before the method.
fn lead_with(md: String, suite: &[worst_tsv::SuiteRow], fw: &FwResults, path: &Path) -> String {
    let source = path
        .strip_prefix(root())
        .map_or_else(|_| path.display().to_string(), |p| p.display().to_string());
    let section = worst_front::section(suite, fw, &format!("`{source}`"));
    match md.find("## Method") {
        Some(i) => format!("{}{section}{}", &md[..i], &md[i..]),
        None => format!("{md}\n{section}"),
    }
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("tradeoff: {e}");
            std::process::exit(2);
        }
    };
    let start = Instant::now();
    // The suite's figures first: without them the report would lead with the benchmark's.
    let suite = match std::fs::read_to_string(&args.worst)
        .map_err(|e| e.to_string())
        .and_then(|t| worst_tsv::read(&t))
    {
        Ok(s) => s,
        Err(e) => {
            eprintln!(
                "tradeoff: {}: {e} (`cargo run --release -p microshade-bench --bin worst` writes it)",
                args.worst.display()
            );
            std::process::exit(1);
        }
    };
    let (fw, mut fw_status) = match &args.fw {
        FwSource::None => (
            FwResults::default(),
            "No counts in this run (`--no-fw`).".to_string(),
        ),
        FwSource::File(p) => match std::fs::read_to_string(p)
            .map_err(|e| e.to_string())
            .and_then(|t| FwResults::parse(&t))
        {
            Ok(r) => (r, format!("The counts are read from `{}`.", p.display())),
            Err(e) => {
                eprintln!("tradeoff: {}: {e}", p.display());
                std::process::exit(1);
            }
        },
        FwSource::Run => match run_fw() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("tradeoff: warning: {e}: continuing without instruction counts");
                (FwResults::default(), format!("No counts in this run: {e}."))
            }
        },
    };
    let bad = fw.disagreements();
    if !bad.is_empty() {
        eprintln!("tradeoff: warning: the emulator disagrees with the host on {bad:?}");
    }

    let all = cases::all();
    let wanted: Vec<&str> = cases::SCENES
        .into_iter()
        .filter(|s| {
            args.scenes
                .as_ref()
                .is_none_or(|l| l.iter().any(|x| x == s))
        })
        .collect();
    if let Some(l) = &args.scenes {
        fw_status.push_str(&format!(" Scenes restricted to {}.", l.join(", ")));
    }
    let mut rows: Vec<Row> = Vec::new();
    for scene_name in wanted {
        let Some(scene) = render::scene(scene_name) else {
            eprintln!("tradeoff: scene {scene_name} not found (assets missing?)");
            std::process::exit(1);
        };
        let t_scene = Instant::now();
        // Coverage with the finest subpixel precision, for the cov Δ column.
        let finest = render::render(
            &scene,
            &Config {
                subpixel_bits: FINEST_SUBPIXEL_BITS,
                ..Config::defaults(Shading::Gouraud)
            },
            SIZE,
            SIZE,
            BACKGROUND,
            0,
        )
        .unwrap_or_else(|e| panic!("{scene_name}: {e}"));
        let mut refs: HashMap<(u8, u32, bool), microshade_ref::raster::Image> = HashMap::new();
        let scene_cases: Vec<&Case> = all.iter().filter(|c| c.scene == scene_name).collect();
        // Every configuration of the scene prepared, one untimed frame each, then `runs`
        // rounds that render each configuration once: load changes on the shared machine fall
        // on all of them alike.
        let mut prepared = Vec::new();
        for case in &scene_cases {
            let mut p = render::prepare(&scene, &case.config, SIZE, SIZE, BACKGROUND)
                .unwrap_or_else(|e| panic!("{scene_name} {:?}: {e}", case.config));
            p.frame()
                .unwrap_or_else(|e| panic!("{scene_name} {:?}: {e}", case.config));
            prepared.push(p);
        }
        let mut times = vec![Vec::with_capacity(args.runs); prepared.len()];
        for _ in 0..args.runs {
            for (p, t) in prepared.iter_mut().zip(times.iter_mut()) {
                t.push(p.frame().unwrap_or_else(|e| panic!("{scene_name}: {e}")));
            }
        }
        for ((case, p), t) in scene_cases.iter().zip(&prepared).zip(&times) {
            let cfg = case.config;
            let persp = case.reference == cases::Reference::Perspective;
            let key = (cfg.shading as u8, cfg.subpixel_bits, persp);
            let reference = refs.entry(key).or_insert_with(|| {
                render::reference(&scene, cfg.shading, cfg.subpixel_bits, persp, SIZE, SIZE)
                    .unwrap_or_else(|e| panic!("{scene_name} reference: {e}"))
            });
            let (px, depth) = p.buffers();
            let stats = p.stats();
            let errors = compare(&render::image(px, depth, SIZE, SIZE), reference);
            let v = case.fw_variant();
            let get = |t: &str| v.and_then(|v| fw.get(v.name, t));
            rows.push(Row {
                case: **case,
                errors,
                coverage_vs_finest: coverage_difference(depth, &finest.depth),
                host: render::median(t),
                m0: get(M0).map(|r| r.frame),
                m4f: get(M4F).map(|r| r.frame),
                m4f_prepare: get(M4F).map(|r| r.prepare),
                lighting_bytes: cfg.lighting_bytes(),
                rasterized: stats.rasterized,
                quadratic: stats.quadratic,
                front: false,
                front_all: false,
                cost_is_instructions: false,
            });
        }
        eprintln!(
            "{scene_name}: {} configurations in {:.1} s",
            scene_cases.len(),
            t_scene.elapsed().as_secs_f64()
        );
    }
    report::mark_fronts(&mut rows);

    let meta = Meta {
        size: SIZE,
        runs: args.runs,
        commit: commit(),
        cpu: cpu(),
        cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
        fw_status,
        normative: ["S1", "S2", "S3"]
            .iter()
            .map(|s| {
                (
                    s.to_string(),
                    fw.get(s, M0).map(|r| r.frame),
                    fw.get(s, M4F).map(|r| r.frame),
                )
            })
            .filter(|(_, a, b)| a.is_some() || b.is_some())
            .collect(),
        seconds: start.elapsed().as_secs_f64(),
    };
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("tradeoff: {}: {e}", args.out.display());
        std::process::exit(1);
    }
    let md = args.out.join("tradeoff.md");
    let svg = args.out.join("tradeoff.svg");
    for (path, text) in [
        (
            &md,
            lead_with(report::markdown(&rows, &meta), &suite, &fw, &args.worst),
        ),
        (&svg, report::svg(&rows)),
    ] {
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("tradeoff: {}: {e}", path.display());
            std::process::exit(1);
        }
        println!("{}", path.display());
    }
}
