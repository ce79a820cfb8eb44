//! Target-independent firmware: static buffers, stack painting, the scene loop and printing.
//!
//! Shared by the two firmware binaries, which differ only in their suite: the crate root of
//! each defines `SUITE` (the names of its scenes, in order) and `run_scene(i, ...)`.

use core::fmt::{self, Write};
use core::mem::MaybeUninit;
use core::ptr::addr_of_mut;

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::math::Vec3;
use microshade::pipeline::CachedVertex;
use microshade_bench::{generate_sphere, Buffers, Clock, PIXELS, TRIANGLES, VERTICES};

#[cfg(target_arch = "arm")]
#[path = "arm.rs"]
mod plat;
#[cfg(target_arch = "riscv32")]
#[path = "riscv.rs"]
mod plat;

const TARGET: &str = env!("BENCH_TARGET");

// The frame's memory, in .bss (counted as static RAM).
static mut COLOR: [Rgb565; PIXELS] = [Rgb565::BLACK; PIXELS];
static mut DEPTH: [u16; PIXELS] = [0; PIXELS];
static mut CACHE: MaybeUninit<[CachedVertex; crate::CACHE_VERTICES]> = MaybeUninit::uninit();
static mut POSITIONS: [Vec3; VERTICES] = [Vec3::ZERO; VERTICES];
static mut TRIANGLE_LIST: [[u16; 3]; TRIANGLES] = [[0; 3]; TRIANGLES];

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
    ($($arg:tt)*) => {{
        let mut l = $crate::fw::Line::new();
        let _ = core::fmt::Write::write_fmt(&mut l, format_args!("{}\n", format_args!($($arg)*)));
        l.send();
    }};
}
pub(crate) use say;

struct Instructions;

impl Clock for Instructions {
    #[inline(always)]
    fn now(&mut self) -> u64 {
        #[cfg(feature = "profile")]
        bench_mark();
        plat::now()
    }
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

/// The firmware proper, entered from the target's start-up code with interrupts set up.
pub fn bench_main() -> ! {
    plat::init();
    // SAFETY: the only references to these statics, taken once, single-threaded.
    let (color, depth, cache, positions, triangles) = unsafe {
        // Element by element: a whole-array temporary would sit on the stack (21 KiB).
        let first = addr_of_mut!(CACHE) as *mut CachedVertex;
        for i in 0..crate::CACHE_VERTICES {
            first.add(i).write(CachedVertex::default());
        }
        let cache = (*addr_of_mut!(CACHE)).assume_init_mut();
        (
            &mut *addr_of_mut!(COLOR),
            &mut *addr_of_mut!(DEPTH),
            cache,
            &mut *addr_of_mut!(POSITIONS),
            &mut *addr_of_mut!(TRIANGLE_LIST),
        )
    };
    generate_sphere(positions, triangles);

    // Calibration: a loop of exactly 2·N instructions, against the counter.
    let mut clock = Instructions;
    let overhead = {
        let a = clock.now();
        let b = clock.now();
        b - a
    };
    const N: u32 = 10_000;
    let (r0, a) = (plat::raw(), clock.now());
    plat::count_down(N);
    let (b, r1) = (clock.now(), plat::raw());
    say!(
        "calib {} loop={} measured={} raw={} read_overhead={}",
        TARGET,
        2 * N,
        (b - a).saturating_sub(overhead),
        r1 - r0,
        overhead
    );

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
        };
        let result = crate::run_scene(i, &positions[..], &triangles[..], &mut buf, &mut clock);
        let low = deepest(lo, sp);
        let peak = stack_start - low;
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
                    "# {} {} setup={} stack_peak={} stack_at_call={} triangles={} rasterized={} culled={} rejected={} clipped={}",
                    name,
                    TARGET,
                    m.setup,
                    peak,
                    stack_start - sp,
                    m.stats.triangles,
                    m.stats.rasterized,
                    m.stats.culled,
                    m.stats.rejected,
                    m.stats.clipped
                );
            }
            Err(e) => {
                ok = false;
                say!("{} {} error={:?}", name, TARGET, e);
            }
        }
    }
    say!("done {}", TARGET);
    plat::exit(ok)
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    say!("panic {}: {}", TARGET, info);
    plat::exit(false)
}
