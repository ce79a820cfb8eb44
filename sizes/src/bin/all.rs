//! Every mode and pixel format, chosen at run time (the `Dynamic` configuration): what a
//! firmware links when it keeps every choice open.
#![no_std]
#![no_main]

use embedded_graphics_core::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use microshade::pipeline::config::Dynamic;
use microshade::pipeline::{Interpolation, PhongEval, Shading};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

fn every_choice(r: &mut microshade::pipeline::Renderer<'_, 1, 128, Dynamic>) {
    // Opaque to the optimizer: every mode stays reachable.
    r.shading = core::hint::black_box(Shading::Phong);
    r.interpolation = core::hint::black_box(Interpolation::Perspective { log2_step: 2 });
    r.phong = core::hint::black_box(PhongEval::QUADRATIC);
    r.depth_test = core::hint::black_box(true);
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    use microshade_sizes::{frame, Prep};
    frame::<_, Rgb565>(Prep::Run, Dynamic::default(), every_choice);
    frame::<_, Rgb888>(Prep::Run, Dynamic::default(), every_choice);
    frame::<_, Gray8>(Prep::Run, Dynamic::default(), every_choice);
    frame::<_, BinaryColor>(Prep::Run, Dynamic::default(), every_choice);
    loop {}
}
