//! Renders the demo scenes to PNG files (no display needed): the built-in scenes in flat,
//! Gouraud and Phong shading, the perspective floor, and every scene file in `demo/`
//! (through the same code as the `microshade render` command).
//!
//! `cargo run --release --example render [OUT_DIR]` (default `out/`).

use microshade::pipeline::{Interpolation, Shading};
use microshade_scenes::{render_fixed, render_fixed_with, save_png, scene, SCENE_NAMES};

fn main() -> std::io::Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "out".into());
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir)?;
    for name in SCENE_NAMES {
        let Some(s) = scene(name) else {
            eprintln!("{name}: mesh not found, skipped");
            continue;
        };
        for (mode, tag) in [
            (Shading::Flat, "flat"),
            (Shading::Gouraud, "gouraud"),
            (Shading::Phong, "phong"),
        ] {
            let img = render_fixed(&s, mode, 240, 240, [16, 16, 24]);
            let path = dir.join(format!("{name}-{tag}.png"));
            save_png(&path, &img)?;
            println!("{}", path.display());
        }
    }
    // Perspective: a floor at a grazing angle, screen-linear and perspective-correct.
    if let Some(s) = scene("floor") {
        for (interp, tag) in [
            (Interpolation::Linear, "linear"),
            (Interpolation::Perspective { log2_step: 3 }, "perspective"),
        ] {
            let img = render_fixed_with(&s, Shading::Gouraud, interp, 240, 240, [16, 16, 24]);
            let path = dir.join(format!("floor-gouraud-{tag}.png"));
            save_png(&path, &img)?;
            println!("{}", path.display());
        }
    }
    // The scene files (OpenGL-style state, meshes from OBJ files and procedural shapes).
    let demo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("demo");
    let mut files: Vec<_> = std::fs::read_dir(&demo)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    for f in files {
        let stem = f.file_stem().and_then(|s| s.to_str()).unwrap_or("scene");
        let out = dir.join(format!("demo-{stem}.png"));
        let result = microshade_cli::load_scene(&f)
            .and_then(|(scene, mesh)| microshade_cli::render::render(&scene, &mesh))
            .and_then(|(img, _)| img.save_png(&out));
        match result {
            Ok(()) => println!("{}", out.display()),
            Err(e) => {
                eprintln!("{}: {e}", f.display());
                std::process::exit(1);
            }
        }
    }
    Ok(())
}
