//! The run-time renderer (`Dynamic`) with every choice left open, into RGB565 only: what a
//! firmware like the board crates links. `measure.py` builds it twice: with the library's
//! optional subsystems (`dynamic565`) and without them (`dynamic565_lean`: flat and Gouraud,
//! no clipper, as `default-features = false` gives).
#![no_std]
#![no_main]

use embedded_graphics_core::pixelcolor::Rgb565;
use microshade::pipeline::config::Dynamic;
use microshade::pipeline::{Interpolation, PhongEval, Shading};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

fn every_choice(r: &mut microshade::pipeline::Renderer<'_, 1, 128, Dynamic>) {
    // Opaque to the optimizer: every mode stays reachable.
    r.shading = core::hint::black_box(Shading::Gouraud);
    r.interpolation = core::hint::black_box(Interpolation::Linear);
    r.phong = core::hint::black_box(PhongEval::QUADRATIC);
    r.depth_test = core::hint::black_box(true);
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    microshade_sizes::frame::<_, Rgb565>(
        microshade_sizes::Prep::Run,
        Dynamic::default(),
        every_choice,
    );
    loop {}
}
