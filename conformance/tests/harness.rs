//! The OSMesa harness itself: S1 straight from its definition must reproduce the Mesa image
//! that `../shared/bench/S1_mesa.png` holds.
//!
//! Measured here (Mesa 22.3.6, llvmpipe and softpipe alike): the same 32,720 covered pixels,
//! every colour equal except 3 pixels one 8-bit level off (2 with softpipe). The difference
//! survives every driver setting tried (vector width, `DRAW_USE_LLVM=0`, GL_NORMALIZE on or off,
//! the light direction normalized or not, glFrustum's f32 matrix), so it lies in an input the
//! image's author rounded differently, within one ulp of `f32`; the test allows that and no
//! more.

use microshade_conformance::{mesa, scenes};

fn require_mesa() -> bool {
    if mesa::AVAILABLE {
        return true;
    }
    assert!(
        std::env::var_os("MICROSHADE_REQUIRE_MESA").is_none(),
        "MICROSHADE_REQUIRE_MESA is set but libOSMesa was not found at build time"
    );
    eprintln!("SKIPPED: libOSMesa not found (apt-get install libosmesa6-dev)");
    false
}

#[test]
fn s1_reproduces_the_shared_mesa_image() {
    if !require_mesa() {
        return;
    }
    // A copy of `../shared/bench/S1_mesa.png` (Mesa 22.3.6 llvmpipe).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/S1_mesa.png");
    let file = std::fs::File::open(path).expect("S1_mesa.png");
    let mut dec = png::Decoder::new(file);
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png data");
    let ch = info.color_type.samples();
    let want: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let got = mesa::render(&scenes::s1_gl_exact(), mesa::Format::Rgba8).expect("mesa");
    assert_eq!((info.width, info.height), (240, 240));
    for (i, (a, b)) in got
        .rgb
        .iter()
        .zip(&want)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
    {
        println!(
            "  ({}, {}): harness {a:?}, S1_mesa.png {b:?}",
            i % 240,
            i / 240
        );
    }
    let diff = got.rgb.iter().zip(&want).filter(|(a, b)| a != b).count();
    let covered = got.covered.iter().filter(|&&c| c).count();
    println!("S1 harness: {diff} pixels differ from S1_mesa.png, {covered} covered");
    assert_eq!(covered, 32720, "S1.md: 32,720 covered pixels");
    let coverage_diff = got
        .rgb
        .iter()
        .zip(&want)
        .filter(|(a, b)| (a.iter().any(|&c| c > 0)) != (b.iter().any(|&c| c > 0)))
        .count();
    let max = got
        .rgb
        .iter()
        .zip(&want)
        .flat_map(|(a, b)| (0..3).map(move |k| a[k].abs_diff(b[k])))
        .max()
        .unwrap_or(0);
    assert_eq!(coverage_diff, 0);
    assert!(
        diff <= 3 && max <= 1,
        "{diff} pixels differ, max {max} levels"
    );
}
