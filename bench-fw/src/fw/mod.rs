//! Target-independent firmware: static buffers, stack painting, the scene loop and printing.
//!
//! Shared by the firmware binaries, which differ only in their suite and buffer sizes: the
//! crate root of each defines `SUITE` (the names of its scenes, in order), `run_scene(i, ...)`,
//! `COLOR_PIXELS` and `DEPTH_PIXELS` (colour and depth values: a frame's, or a band's),
//! `CACHE_VERTICES`, and the prepared frames' `FRAME_VERTICES`, `FRAME_VERTICES_NODEPTH`,
//! `BIN_ENTRIES` and `ACTIVE_SLOTS`.
//!
//! The instruction counter is calibrated in every run, before any scene: the counter's ticks
//! per instruction come from two loops of known length (their difference cancels the cost of
//! the reads), as the simplest fraction that fits, and two further loops must then measure
//! their own length. A counter that cannot be calibrated stops the firmware with a failure, so
//! that no count of a wrong scale is ever printed.

use core::fmt::{self, Write};
use core::mem::MaybeUninit;
use core::ptr::addr_of_mut;

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::pipeline::{ActiveTriangle, CachedVertex, GouraudVertex, GouraudVertexNoDepth};
use microshade_bench::{BenchError, Buffers, Clock, Measure};

#[cfg(target_arch = "arm")]
#[path = "arm.rs"]
mod plat;
#[cfg(target_arch = "riscv32")]
#[path = "riscv.rs"]
mod plat;

const TARGET: &str = env!("BENCH_TARGET");

// The frame's memory, in .bss (counted as static RAM). The meshes are constants (flash).
static mut COLOR: [Rgb565; crate::COLOR_PIXELS] = [Rgb565::BLACK; crate::COLOR_PIXELS];
static mut DEPTH: [u16; crate::DEPTH_PIXELS] = [0; crate::DEPTH_PIXELS];
static mut CACHE: MaybeUninit<[CachedVertex; crate::CACHE_VERTICES]> = MaybeUninit::uninit();
// The prepared frames' memory (sizes 0 in the binaries that draw none).
static mut FRAME_CACHE: [GouraudVertex; crate::FRAME_VERTICES] =
    [GouraudVertex::ZERO; crate::FRAME_VERTICES];
static mut FRAME_CACHE_NODEPTH: [GouraudVertexNoDepth; crate::FRAME_VERTICES_NODEPTH] =
    [GouraudVertexNoDepth::ZERO; crate::FRAME_VERTICES_NODEPTH];
static mut BINS: [u16; crate::BIN_ENTRIES] = [0; crate::BIN_ENTRIES];
static mut ACTIVE: [ActiveTriangle; crate::ACTIVE_SLOTS] =
    [ActiveTriangle::EMPTY; crate::ACTIVE_SLOTS];

/// One output line, formatted into a buffer and sent in one semihosting call.
pub(crate) struct Line {
    buf: [u8; 256],
    len: usize,
}

impl Line {
    pub(crate) const fn new() -> Self {
        Line {
            buf: [0; 256],
            len: 0,
        }
    }
    pub(crate) fn send(&mut self) {
        plat::write(&self.buf[..self.len]);
        self.len = 0;
    }
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let b = s.as_bytes();
        let n = b.len().min(self.buf.len() - self.len);
        self.buf[self.len..self.len + n].copy_from_slice(&b[..n]);
        self.len += n;
        Ok(())
    }
}

macro_rules! say {
    ($($arg:tt)*) => {
        $crate::fw::say_line(format_args!($($arg)*))
    };
}
pub(crate) use say;

/// Sends one line. Out of line: its buffer is on the stack only while it prints, not in the
/// frame of every caller (below the scenes, in the firmware's main loop).
#[inline(never)]
pub(crate) fn say_line(args: fmt::Arguments<'_>) {
    let mut l = Line::new();
    let _ = writeln!(l, "{}", args);
    l.send();
}

/// The calibrated counter: instructions = ticks · `mul` / 2³².
struct Instructions {
    mul: u64,
}

/// `raw · mul / 2³²` without overflow for `mul < 2³²` and any `raw`.
#[inline(always)]
fn scale(raw: u64, mul: u64) -> u64 {
    (raw >> 32) * mul + (((raw & 0xFFFF_FFFF) * mul) >> 32)
}

impl Clock for Instructions {
    #[inline(always)]
    fn now(&mut self) -> u64 {
        #[cfg(feature = "profile")]
        bench_mark();
        scale(plat::raw(), self.mul)
    }
}

/// Counter ticks across `count_down(n)`.
#[inline(never)]
fn ticks_for(n: u32) -> u64 {
    let a = plat::raw();
    plat::count_down(n);
    let b = plat::raw();
    b.wrapping_sub(a)
}

/// Ticks per instruction as the fraction `p/q` (`q ≤ 1000`) with the smallest `q` that fits the
/// difference of two loops to 4 ticks, from up to three tries (a timer interrupt inside a loop
/// spoils one); `None` if none fits or a tick is longer than an instruction.
fn ticks_per_instruction() -> Option<(u64, u64)> {
    const N1: u32 = 10_000;
    const N2: u32 = 110_000;
    let i = 2 * u64::from(N2 - N1);
    for _ in 0..3 {
        let d = ticks_for(N2).wrapping_sub(ticks_for(N1));
        for q in 1..=1000u64 {
            let p = (d * q + i / 2) / i;
            if p >= q && (d * q).abs_diff(p * i) <= 4 * q {
                return Some((p, q));
            }
        }
    }
    None
}

/// Loops of these lengths (instructions: `2·n`) must measure their own length to within
/// [`CALIB_TOLERANCE`] once the counter is scaled.
const CALIB_LOOPS: [u32; 2] = [1_000, 1_000_000];
/// Instructions a calibration loop may be off by: its call and return.
const CALIB_TOLERANCE: u64 = 16;

/// Calibrates the counter (see the module's documentation), printing one `calib` line per check
/// loop; stops the firmware with a failure if the counter does not calibrate. Out of line, as
/// every printing function here is: their line buffers then take no stack below the scenes.
#[inline(never)]
fn calibrate() -> Instructions {
    let Some((p, q)) = ticks_per_instruction() else {
        say!(
            "calib {} error=no ticks-per-instruction fraction fits ({} ticks for 200000 instructions)",
            TARGET,
            ticks_for(110_000).wrapping_sub(ticks_for(10_000))
        );
        plat::exit(false)
    };
    // q/p·2³², rounded; below 2³² because p ≥ q.
    let mut clock = Instructions {
        mul: ((q << 32) + p / 2) / p,
    };
    let overhead = {
        let a = clock.now();
        let b = clock.now();
        b - a
    };
    let mut ok = true;
    for n in CALIB_LOOPS {
        let a = clock.now();
        plat::count_down(n);
        let b = clock.now();
        let measured = (b - a).saturating_sub(overhead);
        let good = measured.abs_diff(2 * u64::from(n)) <= CALIB_TOLERANCE;
        ok &= good;
        say!(
            "calib {} ticks_per_instruction={}/{} loop={} measured={} read_overhead={} ok={}",
            TARGET,
            p,
            q,
            2 * n,
            measured,
            overhead,
            u8::from(good)
        );
    }
    if !ok {
        plat::exit(false)
    }
    clock
}

/// With the `profile` feature every clock read first calls this, so that an execution trace
/// can be cut into the timed regions (see `profile.py`).
#[cfg(feature = "profile")]
#[no_mangle]
#[inline(never)]
pub extern "C" fn bench_mark() {
    core::sync::atomic::compiler_fence(core::sync::atomic::Ordering::SeqCst);
}

/// The most scenes one binary can hold (bits of the selection mask).
const MAX_SCENES: usize = 64;
const _: () = assert!(
    crate::SUITE.len() <= MAX_SCENES,
    "more scenes than the mask holds"
);

/// The scenes named on the semihosting command line (`-semihosting-config ...,arg=S1`), or
/// all of them, as a mask over `crate::SUITE`.
#[inline(never)]
fn selected() -> u64 {
    let mut buf = [0u8; 128];
    let n = plat::cmdline(&mut buf);
    let line = core::str::from_utf8(&buf[..n]).unwrap_or("");
    let mut sel = 0u64;
    for word in line.split_ascii_whitespace() {
        for (i, name) in crate::SUITE.iter().enumerate().take(MAX_SCENES) {
            if *name == word {
                sel |= 1 << i;
            }
        }
    }
    if sel != 0 {
        sel
    } else {
        u64::MAX
    }
}

const PAINT: u32 = 0xA5C3_5A3C;
/// Bytes of stack painted below the caller (the firmware's whole stack is larger).
const PAINT_BYTES: usize = 128 * 1024;

/// Paints the stack from `lo` up to a little below the current stack pointer.
#[inline(never)]
fn paint(lo: usize) {
    let top = plat::sp() - 64;
    let mut p = lo;
    while p < top {
        // SAFETY: [lo, sp − 64) is unused stack memory owned by nobody.
        unsafe { (p as *mut u32).write_volatile(PAINT) };
        p += 4;
    }
}

/// The lowest address (from `lo`) whose paint was overwritten.
#[inline(never)]
fn deepest(lo: usize, top: usize) -> usize {
    let mut p = lo;
    // SAFETY: reads within the stack region.
    while p < top && unsafe { (p as *const u32).read_volatile() } == PAINT {
        p += 4;
    }
    p
}

/// Says that a scene's stack reached the paint's bottom.
#[inline(never)]
fn overflow(name: &str, peak: usize) {
    say!(
        "{} {} error=stack overflow (peak {} bytes reached the paint's bottom)",
        name,
        TARGET,
        peak
    );
}

/// Prints the `suite` lines.
#[inline(never)]
fn print_suite() {
    // The scenes this binary runs, on as many `suite` lines as one line's buffer needs.
    let mut l = Line::new();
    for (i, name) in crate::SUITE.iter().enumerate() {
        if i % 8 == 0 {
            let _ = write!(l, "suite {}", TARGET);
        }
        let _ = write!(l, " {}", name);
        if i % 8 == 7 || i + 1 == crate::SUITE.len() {
            let _ = writeln!(l);
            l.send();
        }
    }
}

/// Prints a scene's result lines (`peak`: its stack, `at_call`: the stack in use when it was
/// called); whether it succeeded.
#[inline(never)]
fn report(name: &str, result: Result<Measure, BenchError>, peak: usize, at_call: usize) -> bool {
    match result {
        Ok(m) => {
            let pp = m.per_pixel_x100();
            say!(
                "{} {} frame={} clear={} vertex={} raster={} prepare={} pixels={} per_pixel={}.{:02} checksum=0x{:08x}",
                name,
                TARGET,
                m.frame,
                m.clear,
                m.vertex,
                m.raster,
                m.prepare,
                m.pixels,
                pp / 100,
                pp % 100,
                m.checksum
            );
            say!(
                "# {} {} setup={} stack_peak={} stack_at_call={} buffers={} active={} triangles={} rasterized={} culled={} rejected={} clipped={}",
                name,
                TARGET,
                m.setup,
                peak,
                at_call,
                m.buffer_bytes,
                m.active,
                m.stats.triangles,
                m.stats.rasterized,
                m.stats.culled,
                m.stats.rejected,
                m.stats.clipped
            );
        }
        Err(e) => {
            say!("{} {} error={:?}", name, TARGET, e);
            return false;
        }
    }
    true
}

/// The firmware proper, entered from the target's start-up code with interrupts set up.
pub fn bench_main() -> ! {
    plat::init();
    // SAFETY: the only references to these statics, taken once, single-threaded.
    let (color, depth, cache) = unsafe {
        // Element by element: a whole-array temporary would sit on the stack (21 KiB).
        let first = addr_of_mut!(CACHE) as *mut CachedVertex;
        // (Empty in the binaries without a general cache.)
        #[allow(clippy::reversed_empty_ranges)]
        for i in 0..crate::CACHE_VERTICES {
            first.add(i).write(CachedVertex::default());
        }
        let cache = (*addr_of_mut!(CACHE)).assume_init_mut();
        (&mut *addr_of_mut!(COLOR), &mut *addr_of_mut!(DEPTH), cache)
    };
    // SAFETY: as above.
    let (frame_cache, frame_cache_nodepth, bins, active) = unsafe {
        (
            &mut *addr_of_mut!(FRAME_CACHE),
            &mut *addr_of_mut!(FRAME_CACHE_NODEPTH),
            &mut *addr_of_mut!(BINS),
            &mut *addr_of_mut!(ACTIVE),
        )
    };
    let mut clock = calibrate();
    print_suite();

    let (stack_end, stack_start) = plat::stack_bounds();
    let mut ok = true;
    let sel = selected();
    for (i, &name) in crate::SUITE.iter().enumerate().take(MAX_SCENES) {
        if sel & (1 << i) == 0 {
            continue;
        }
        let sp = plat::sp();
        let lo = stack_end.max(sp.saturating_sub(PAINT_BYTES)) & !3;
        paint(lo);
        let mut buf = Buffers {
            color: &mut color[..],
            depth: &mut depth[..],
            cache: &mut cache[..],
            frame_cache: &mut frame_cache[..],
            frame_cache_nodepth: &mut frame_cache_nodepth[..],
            bins: &mut bins[..],
            active: &mut active[..],
        };
        let result = crate::run_scene(i, &mut buf, &mut clock);
        let low = deepest(lo, sp);
        let peak = stack_start - low;
        // Paint gone down to the bottom: the stack may have run into the statics below it,
        // so neither the frame nor the figure can be trusted.
        if low < lo + 64 {
            overflow(name, peak);
            ok = false;
            continue;
        }
        ok &= report(name, result, peak, stack_start - sp);
    }
    say!("done {}", TARGET);
    plat::exit(ok)
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    say!("panic {}: {}", TARGET, info);
    plat::exit(false)
}
