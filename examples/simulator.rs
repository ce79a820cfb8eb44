//! The embedded-graphics simulator demo, headless: renders 12 frames (the teapot, the bunny,
//! the S1 sphere and a torus in flat, Gouraud and Phong shading, whole and in bands) through
//! `DrawTargetSpans` into a `SimulatorDisplay` and writes them as PNG files.
//!
//! `cargo run --release --example simulator [OUT_DIR]` (default `out/simulator`). The
//! interactive window is the `microshade-simulator` crate in `examples/simulator/`:
//! `cargo run --release -p microshade-simulator --features window -- --window` (needs
//! libsdl2-dev).

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/simulator".into());
    match microshade_simulator::headless(12, std::path::Path::new(&out)) {
        Ok(paths) => paths.iter().for_each(|p| println!("{}", p.display())),
        Err(e) => {
            eprintln!("simulator: {e}");
            std::process::exit(1);
        }
    }
}
