//! S1 as firmware of its kind would draw it: Gouraud, RGB565, depth test, directional lights, no clipper (S1 needs none).
#![no_std]
#![no_main]

use microshade::pipeline::config::{DepthLess, Directional, Fixed, Gouraud, Linear, NoClip};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    let c = Fixed::<Gouraud, Linear, DepthLess, Directional, NoClip>::NEW;
    microshade_sizes::frame::<_, microshade_sizes::S1Pixel>(
        microshade_sizes::Prep::Build,
        c,
        |_| {},
    );
    loop {}
}
