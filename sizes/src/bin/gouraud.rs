//! S1 as firmware of its kind would draw it: Gouraud, RGB565, depth test, directional lights.
#![no_std]
#![no_main]

use microshade::pipeline::config::{DepthLess, Directional, Fixed, Gouraud, Linear};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    let c = Fixed::<Gouraud, Linear, DepthLess, Directional>::NEW;
    microshade_sizes::frame::<_, microshade_sizes::S1Pixel>(
        microshade_sizes::Prep::Build,
        c,
        |_| {},
    );
    loop {}
}
