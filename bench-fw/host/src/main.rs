//! Renders every benchmark scene on the host with the same code as the firmware
//! (`microshade_bench::run`) and prints the same lines, with host nanoseconds in the timing
//! fields (target `host-ns`): the pixel counts and checksums are what the firmware must match.
//!
//! The configuration variants ([`microshade_bench::VARIANTS`]) follow the normative scenes;
//! `--no-variants` leaves them out. `--ppm DIR` also writes each image as a binary PPM into
//! DIR.

use std::time::Instant;

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::pipeline::{ActiveTriangle, CachedVertex, GouraudVertex, GouraudVertexNoDepth};
use microshade_bench::{
    run, run_variant, BenchError, Buffers, Clock, Measure, Scene, PIXELS, VARIANTS,
};
use microshade_bench_host::{compare, decode_565_png, MESA_S1_PNG};

struct Nanos(Instant);

impl Clock for Nanos {
    fn now(&mut self) -> u64 {
        self.0.elapsed().as_nanos() as u64
    }
}

fn write_ppm(path: &std::path::Path, px: &[Rgb565], (w, h): (u16, u16)) -> std::io::Result<()> {
    let mut out = format!("P6\n{w} {h}\n255\n").into_bytes();
    for p in &px[..usize::from(w) * usize::from(h)] {
        let c = |v: u8, max: u32| ((u32::from(v) * 255 + max / 2) / max) as u8;
        out.extend_from_slice(&[c(p.r(), 31), c(p.g(), 63), c(p.b(), 31)]);
    }
    std::fs::write(path, out)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let ppm = args
        .iter()
        .position(|a| a == "--ppm")
        .and_then(|i| args.get(i + 1))
        .map(std::path::PathBuf::from);

    let mut color = vec![Rgb565::BLACK; PIXELS];
    let mut depth = vec![0u16; PIXELS];
    let mut cache = vec![CachedVertex::default(); microshade_bench::MAX_VERTICES];
    let mut frame_cache = vec![GouraudVertex::default(); microshade_bench::VERTICES];
    let mut frame_cache_nodepth = vec![GouraudVertexNoDepth::default(); microshade_bench::VERTICES];
    let mut bins = vec![0u16; microshade_bench::S1_BIN_ENTRIES];
    let mut active = vec![ActiveTriangle::EMPTY; microshade_bench::S1_ACTIVE_SLOTS];
    let mut clock = Nanos(Instant::now());
    let mut failed = false;
    // The normative scenes, then the small-band ones (the 16 KiB firmware's), then the
    // variants.
    let scenes: Vec<Scene> = Scene::ALL.iter().chain(&Scene::SMALL).copied().collect();
    // Each job's name and, drawn whole, its frame's size.
    let mut jobs: Vec<(&str, Option<(u16, u16)>)> = scenes
        .iter()
        .map(|s| (s.name(), s.band_rows().is_none().then(|| s.size())))
        .collect();
    if !args.iter().any(|a| a == "--no-variants") {
        jobs.extend(VARIANTS.iter().map(|v| (v.name, Some(v.scene.size()))));
    }
    for (i, &(name, whole)) in jobs.iter().enumerate() {
        let mut buf = Buffers {
            color: &mut color,
            depth: &mut depth,
            cache: &mut cache,
            frame_cache: &mut frame_cache,
            frame_cache_nodepth: &mut frame_cache_nodepth,
            bins: &mut bins,
            active: &mut active,
        };
        let result: Result<Measure, BenchError> = match scenes.get(i) {
            Some(&scene) => run(scene, &mut buf, &mut clock),
            None => run_variant(&VARIANTS[i - scenes.len()], &mut buf, &mut clock),
        };
        match result {
            Ok(m) => {
                let pp = m.per_pixel_x100();
                println!(
                    "{} host-ns frame={} clear={} vertex={} raster={} prepare={} pixels={} per_pixel={}.{:02} checksum=0x{:08x}",
                    name, m.frame, m.clear, m.vertex, m.raster, m.prepare, m.pixels,
                    pp / 100, pp % 100, m.checksum
                );
                println!(
                    "# {} host-ns setup={} buffers={} triangles={} rasterized={} culled={} rejected={} clipped={}",
                    name, m.setup, m.buffer_bytes, m.stats.triangles, m.stats.rasterized,
                    m.stats.culled, m.stats.rejected, m.stats.clipped
                );
                if name == Scene::S1.name() {
                    // S1 against Mesa's image (S1.md's reference for RGB565).
                    match decode_565_png(MESA_S1_PNG)
                        .ok()
                        .and_then(|(r, _, _)| compare(&color, &r))
                    {
                        Some(c) => {
                            let bp = c.exact_basis_points();
                            println!(
                                "mesa {} host-ns exact={}.{:02} max_steps={} coverage_difference={} both={}",
                                name, bp / 100, bp % 100, c.max_steps, c.coverage_difference, c.both
                            );
                        }
                        None => {
                            println!("{name} host-ns error=cannot compare with Mesa's image");
                            failed = true;
                        }
                    }
                }
                if let (Some(dir), Some(size)) = (&ppm, whole) {
                    let _ = std::fs::create_dir_all(dir);
                    let path = dir.join(format!("{name}.ppm"));
                    if let Err(e) = write_ppm(&path, &color, size) {
                        eprintln!("{}: {e}", path.display());
                        failed = true;
                    }
                }
            }
            Err(e) => {
                println!("{name} host-ns error={e:?}");
                failed = true;
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
