//! Cortex-M (mps2-an385 / mps2-an386): cortex-m-rt start-up, SysTick extended to 64 bits by
//! its interrupt, semihosting through cortex-m-semihosting.

use core::sync::atomic::{compiler_fence, AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, hio};

/// SysTick wraps since start.
static WRAPS: AtomicU32 = AtomicU32::new(0);
/// The semihosting file handle of the console (0 until opened).
static mut STDOUT: Option<hio::HostStream> = None;

const RELOAD: u32 = 0x00FF_FFFF;

#[entry]
fn start() -> ! {
    super::bench_main()
}

#[exception]
fn SysTick() {
    WRAPS.store(
        WRAPS.load(Ordering::Relaxed).wrapping_add(1),
        Ordering::Relaxed,
    );
}

#[exception]
unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
    super::say!("hardfault pc=0x{:08x} lr=0x{:08x}", ef.pc(), ef.lr());
    exit(false)
}

pub fn init() {
    // SAFETY: called once at start, before any other use of the peripherals.
    let mut p = unsafe { cortex_m::Peripherals::steal() };
    p.SYST.set_clock_source(SystClkSource::Core);
    p.SYST.set_reload(RELOAD);
    p.SYST.clear_current();
    p.SYST.enable_interrupt();
    p.SYST.enable_counter();
    // SAFETY: single-threaded start-up.
    unsafe { *core::ptr::addr_of_mut!(STDOUT) = hio::hstdout().ok() };
}

/// SysTick ticks since `init`, extended by the wrap count. With `-icount shift=6` an
/// instruction takes 64 ns of virtual time; SysTick runs on the processor clock (25 MHz on
/// mps2: 1.6 ticks per instruction; 16 MHz on the micro:bit: 1.024). The firmware calibrates
/// the scale in every run rather than trusting these figures.
#[inline(always)]
pub fn raw() -> u64 {
    loop {
        let h = WRAPS.load(Ordering::Relaxed);
        compiler_fence(Ordering::SeqCst);
        let v = SYST::get_current();
        compiler_fence(Ordering::SeqCst);
        if WRAPS.load(Ordering::Relaxed) == h {
            return (u64::from(h) << 24) | u64::from(RELOAD - v);
        }
    }
}

/// Runs exactly `2·n` instructions (`subs` + `bne` per iteration).
#[inline(never)]
pub fn count_down(n: u32) {
    // SAFETY: register-only loop.
    unsafe {
        core::arch::asm!("2:", "subs {0}, #1", "bne 2b", inout(reg) n => _, options(nomem, nostack));
    }
}

#[inline(always)]
pub fn sp() -> usize {
    let sp: usize;
    // SAFETY: reads the stack pointer.
    unsafe { core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack)) };
    sp
}

/// The stack's lowest usable address and its top (cortex-m-rt's symbols).
pub fn stack_bounds() -> (usize, usize) {
    extern "C" {
        static _stack_end: u32;
        static _stack_start: u32;
    }
    // Only the addresses of the linker symbols are taken.
    (
        core::ptr::addr_of!(_stack_end) as usize,
        core::ptr::addr_of!(_stack_start) as usize,
    )
}

pub fn write(b: &[u8]) {
    // SAFETY: single-threaded; the stream is a plain handle.
    if let Some(s) = unsafe { (*core::ptr::addr_of_mut!(STDOUT)).as_mut() } {
        let _ = s.write_all(b);
    }
}

/// The semihosting command line into `buf`; its length (0 if none).
pub fn cmdline(buf: &mut [u8]) -> usize {
    let mut args = [buf.as_mut_ptr() as usize, buf.len()];
    // SAFETY: the block and the buffer outlive the call; the host writes at most `len` bytes.
    let r = unsafe {
        cortex_m_semihosting::syscall1(
            cortex_m_semihosting::nr::GET_CMDLINE,
            args.as_mut_ptr() as usize,
        )
    };
    if r == 0 {
        args[1].min(buf.len())
    } else {
        0
    }
}

pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}
