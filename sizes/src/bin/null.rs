//! The baseline: a probe that draws nothing. Its entry point's size is subtracted from the
//! others' (what is inlined into their entry points is library code, but for this much).
#![no_std]
#![no_main]

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
pub extern "C" fn _start() -> ! {
    let _ = core::hint::black_box([0u16; 64]);
    loop {}
}
