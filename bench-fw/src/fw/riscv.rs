//! RISC-V (QEMU `virt`, `-bios none`, machine mode): a hand-written `_start`, the `minstret`
//! counter, semihosting through the `slli/ebreak/srai` sequence.

use core::arch::{asm, global_asm};

global_asm!(
    r#"
    .section .text.init, "ax"
    .globl _start
_start:
    la sp, _stack_start
    la t0, _trap_entry
    csrw mtvec, t0
    la t0, __bss_start
    la t1, __bss_end
1:  bgeu t0, t1, 2f
    sw zero, 0(t0)
    addi t0, t0, 4
    j 1b
2:  call fw_main
3:  j 3b

    .balign 4
_trap_entry:
    la sp, _stack_start
    call fw_trap
4:  j 4b
"#
);

#[no_mangle]
extern "C" fn fw_main() -> ! {
    super::bench_main()
}

#[no_mangle]
extern "C" fn fw_trap() -> ! {
    let (cause, epc, tval): (usize, usize, usize);
    // SAFETY: reads machine-mode CSRs.
    unsafe {
        asm!("csrr {0}, mcause", "csrr {1}, mepc", "csrr {2}, mtval",
             out(reg) cause, out(reg) epc, out(reg) tval, options(nomem, nostack));
    }
    super::say!(
        "trap mcause=0x{:x} mepc=0x{:08x} mtval=0x{:08x}",
        cause,
        epc,
        tval
    );
    exit(false)
}

/// One semihosting call (`op` in a0, `arg` in a1); the three instructions must be
/// uncompressed and on one page.
#[inline(never)]
unsafe fn semihost(op: usize, arg: usize) -> usize {
    let mut a0 = op;
    asm!(
        ".option push",
        ".option norvc",
        ".balign 16",
        "slli zero, zero, 0x1f",
        "ebreak",
        "srai zero, zero, 0x7",
        ".option pop",
        inout("a0") a0,
        in("a1") arg,
        options(nostack)
    );
    a0
}

const SYS_OPEN: usize = 0x01;
const SYS_WRITE: usize = 0x05;
const SYS_EXIT: usize = 0x18;
const SYS_GET_CMDLINE: usize = 0x15;

static mut STDOUT: usize = usize::MAX;

pub fn init() {
    let name = b":tt\0";
    let args = [name.as_ptr() as usize, 4 /* "w" */, name.len() - 1];
    // SAFETY: the argument block and the name outlive the call.
    let fd = unsafe { semihost(SYS_OPEN, args.as_ptr() as usize) };
    // SAFETY: single-threaded start-up.
    unsafe { *core::ptr::addr_of_mut!(STDOUT) = fd };
}

/// `minstret`/`minstreth` (64 bits). Not retired instructions under QEMU 7.2's `-icount`: it
/// follows the virtual clock there (64 per instruction at `shift=6`), which the firmware's
/// calibration detects and scales.
#[inline(always)]
pub fn raw() -> u64 {
    loop {
        let (hi, lo, hi2): (u32, u32, u32);
        // SAFETY: reads counters.
        unsafe {
            asm!("csrr {0}, minstreth", "csrr {1}, minstret", "csrr {2}, minstreth",
                 out(reg) hi, out(reg) lo, out(reg) hi2, options(nomem, nostack));
        }
        if hi == hi2 {
            return (u64::from(hi) << 32) | u64::from(lo);
        }
    }
}

/// Runs exactly `2·n` instructions (`addi` + `bnez` per iteration).
#[inline(never)]
pub fn count_down(n: u32) {
    // SAFETY: register-only loop.
    unsafe {
        asm!("2:", "addi {0}, {0}, -1", "bnez {0}, 2b", inout(reg) n => _, options(nomem, nostack));
    }
}

#[inline(always)]
pub fn sp() -> usize {
    let sp: usize;
    // SAFETY: reads the stack pointer.
    unsafe { asm!("mv {}, sp", out(reg) sp, options(nomem, nostack)) };
    sp
}

/// The stack's lowest address and its top (riscv.x).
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
    // SAFETY: single-threaded.
    let fd = unsafe { *core::ptr::addr_of!(STDOUT) };
    if fd == usize::MAX {
        return;
    }
    let args = [fd, b.as_ptr() as usize, b.len()];
    // SAFETY: the argument block and the bytes outlive the call.
    unsafe { semihost(SYS_WRITE, args.as_ptr() as usize) };
}

/// The semihosting command line into `buf`; its length (0 if none).
pub fn cmdline(buf: &mut [u8]) -> usize {
    let mut args = [buf.as_mut_ptr() as usize, buf.len()];
    // SAFETY: the block and the buffer outlive the call; the host writes at most `len` bytes.
    let r = unsafe { semihost(SYS_GET_CMDLINE, args.as_mut_ptr() as usize) };
    if r == 0 {
        args[1].min(buf.len())
    } else {
        0
    }
}

pub fn exit(ok: bool) -> ! {
    // ADP_Stopped_ApplicationExit (status 0) or ADP_Stopped_RunTimeErrorUnknown (status 1).
    let reason = if ok { 0x20026 } else { 0x20023 };
    // SAFETY: does not return under QEMU.
    unsafe { semihost(SYS_EXIT, reason) };
    loop {
        // SAFETY: waits for an interrupt (none is enabled).
        unsafe { asm!("wfi", options(nomem, nostack)) };
    }
}
