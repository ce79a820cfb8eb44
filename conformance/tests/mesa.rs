//! microshade against Mesa (OpenGL 1.x fixed function, llvmpipe), scene by scene, in RGB565.
//!
//! Each scene is rendered twice by microshade: with the vertices snapped to the most subpixel
//! bits the image size allows (7 here, next to llvmpipe's 8), and with `Renderer::new`'s 4.
//! Nearly all the ±1 differences at 4 bits come from the snapping, not from the lighting:
//! per-vertex colours are within 0.02 RGB565 step of the f64 reference in every scene, while
//! moving a vertex by up to 1/32 pixel moves the colour interpolated at a pixel by that much of
//! the colour gradient (several steps per pixel in a highlight).
//!
//! A third rendering goes through the immediate-mode context (`microshade::gl`), which snaps
//! as finely as the size allows by itself: a GL program gets the fine figures (at least 99 %
//! exact in every scene) without choosing anything.
//!
//! The thresholds sit a little below the figures measured when they were set (Mesa 22.3.6).
//! `max steps` counts the worst pixel: flat shading, no culling and clipping have pixels that
//! the two rasterizers give to different triangles (edges snapped differently, 16- against
//! 24-bit depth where front and back faces meet), which carry whole colour differences.

use microshade_conformance::{compare, mesa, save_ppm, scenes, Comparison};

/// (scene, min exact % at max subpixel bits, max steps, max coverage diff,
///  min exact % at 4 bits, max coverage diff at 4 bits)
const LIMITS: [(&str, f64, u8, usize, f64, usize); 13] = [
    ("S1", 99.7, 1, 2, 99.4, 12),
    ("flat-directional", 99.9, 6, 2, 99.6, 3),
    ("two-directional", 99.4, 1, 3, 98.2, 9),
    ("point-attenuated", 99.6, 1, 2, 98.8, 15),
    ("torus-spot-local", 99.1, 1, 3, 96.8, 12),
    ("grid-spot-edge", 99.5, 1, 2, 98.0, 2),
    ("torus-two-sided-clipped", 99.5, 8, 2, 97.7, 2),
    ("cull-front-cw", 99.7, 1, 3, 98.8, 12),
    ("cull-front-ccw", 99.7, 1, 3, 98.9, 12),
    ("floor-flat-local", 99.9, 25, 2, 99.7, 2),
    ("floor-smooth-local", 99.2, 1, 2, 98.0, 2),
    ("shininess-zero", 99.7, 1, 2, 99.3, 10),
    ("eight-lights", 99.3, 1, 2, 97.5, 12),
];

#[test]
fn scenes_match_mesa() {
    if !mesa::AVAILABLE {
        assert!(
            std::env::var_os("MICROSHADE_REQUIRE_MESA").is_none(),
            "MICROSHADE_REQUIRE_MESA is set but libOSMesa was not found at build time"
        );
        eprintln!("SKIPPED: libOSMesa not found (apt-get install libosmesa6-dev)");
        return;
    }
    let dump = std::env::var_os("MICROSHADE_CONFORMANCE_DUMP").map(std::path::PathBuf::from);
    let all = scenes::all();
    assert_eq!(all.len(), LIMITS.len());
    println!("| scene | common px | exact RGB565 | max steps | coverage diff | exact at 4 subpixel bits | coverage diff at 4 | exact through gl::Context | coverage diff |");
    println!("|---|--:|--:|--:|--:|--:|--:|--:|--:|");
    let mut failed = Vec::new();
    for (s, &(name, exact, steps, cov, exact4, cov4)) in all.iter().zip(&LIMITS) {
        assert_eq!(s.name, name);
        let gl = s.render_mesa().expect("mesa");
        let fine = s
            .render_microshade(s.max_subpixel_bits())
            .expect("microshade");
        let coarse = s.render_microshade(4).expect("microshade");
        let via_gl = s.render_gl().expect("gl::Context");
        let (c, c4): (Comparison, Comparison) = (compare(&fine, &gl), compare(&coarse, &gl));
        let cg = compare(&via_gl, &gl);
        println!(
            "| {} | {} | {:.2} % | {} | {} | {:.2} % | {} | {:.2} % | {} |",
            s.name,
            c.common,
            c.exact_pct(),
            c.max_steps,
            c.coverage_diff,
            c4.exact_pct(),
            c4.coverage_diff,
            cg.exact_pct(),
            cg.coverage_diff
        );
        if c.exact_pct() < exact
            || c.max_steps > steps
            || c.coverage_diff > cov
            || c4.exact_pct() < exact4
            || c4.coverage_diff > cov4
            || cg.exact_pct() < exact.max(99.0)
            || cg.max_steps > steps
            || cg.coverage_diff > cov
        {
            failed.push(s.name);
        }
        if let Some(d) = &dump {
            std::fs::create_dir_all(d).expect("dump dir");
            save_ppm(&d.join(format!("{}-mesa.ppm", s.name)), &gl).expect("write");
            save_ppm(&d.join(format!("{}-microshade.ppm", s.name)), &fine).expect("write");
        }
    }
    assert!(
        failed.is_empty(),
        "below the conformance limits: {failed:?}"
    );
}
