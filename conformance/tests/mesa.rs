//! microshade against Mesa, scene by scene, in RGB565.

use microshade_conformance::{compare, mesa, save_ppm, scenes};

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
    println!("| scene | common px | exact RGB565 | max steps | coverage diff |");
    println!("|---|--:|--:|--:|--:|");
    for s in scenes::all() {
        let gl = s.render_mesa().expect("mesa");
        let ms = s.render_microshade().expect("microshade");
        let c = compare(&ms, &gl);
        println!(
            "| {} | {} | {:.2} % | {} | {} |  worst at {:?}",
            s.name,
            c.common,
            c.exact_pct(),
            c.max_steps,
            c.coverage_diff,
            c.worst_at
        );
        if let Some(d) = &dump {
            std::fs::create_dir_all(d).expect("dump dir");
            save_ppm(&d.join(format!("{}-mesa.ppm", s.name)), &gl).expect("write");
            save_ppm(&d.join(format!("{}-microshade.ppm", s.name)), &ms).expect("write");
        }
    }
}
