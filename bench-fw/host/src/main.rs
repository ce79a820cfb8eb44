//! Renders every benchmark scene on the host with the same code as the firmware
//! (`microshade_bench::run`) and prints the same lines, with host nanoseconds in the timing
//! fields (target `host-ns`): the pixel counts and checksums are what the firmware must match.
//!
//! `--ppm DIR` also writes each image as a binary PPM into DIR.

use std::time::Instant;

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::pipeline::CachedVertex;
use microshade_bench::{
    generate_sphere, run, Buffers, Clock, Scene, HEIGHT, PIXELS, TRIANGLES, VERTICES, WIDTH,
};

struct Nanos(Instant);

impl Clock for Nanos {
    fn now(&mut self) -> u64 {
        self.0.elapsed().as_nanos() as u64
    }
}

fn write_ppm(path: &std::path::Path, px: &[Rgb565]) -> std::io::Result<()> {
    let mut out = format!("P6\n{WIDTH} {HEIGHT}\n255\n").into_bytes();
    for p in px {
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

    let mut positions = Box::new([microshade::math::Vec3::ZERO; VERTICES]);
    let mut triangles = Box::new([[0u16; 3]; TRIANGLES]);
    generate_sphere(&mut positions, &mut triangles);
    let mut color = vec![Rgb565::BLACK; PIXELS];
    let mut depth = vec![0u16; PIXELS];
    let mut cache = vec![CachedVertex::default(); VERTICES];
    let mut clock = Nanos(Instant::now());
    let mut failed = false;
    for scene in Scene::ALL {
        let mut buf = Buffers {
            color: &mut color,
            depth: &mut depth,
            cache: &mut cache,
        };
        match run(scene, &positions[..], &triangles[..], &mut buf, &mut clock) {
            Ok(m) => {
                let pp = m.per_pixel_x100();
                println!(
                    "{} host-ns frame={} clear={} vertex={} raster={} prepare={} pixels={} per_pixel={}.{:02} checksum=0x{:08x}",
                    scene.name(), m.frame, m.clear, m.vertex, m.raster, m.prepare, m.pixels,
                    pp / 100, pp % 100, m.checksum
                );
                println!(
                    "# {} host-ns setup={} triangles={} rasterized={} culled={} rejected={} clipped={}",
                    scene.name(), m.setup, m.stats.triangles, m.stats.rasterized,
                    m.stats.culled, m.stats.rejected, m.stats.clipped
                );
                if let (Some(dir), true) = (&ppm, scene != Scene::S1Bands) {
                    let _ = std::fs::create_dir_all(dir);
                    let path = dir.join(format!("{}.ppm", scene.name()));
                    if let Err(e) = write_ppm(&path, &color) {
                        eprintln!("{}: {e}", path.display());
                        failed = true;
                    }
                }
            }
            Err(e) => {
                println!("{} host-ns error={e:?}", scene.name());
                failed = true;
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
