//! Gouraud's depth-tested RGB565 span loop on ARMv6-M (the M0), in assembly.
//!
//! Why: the loop holds eleven values (two row bases, an index, depth, two colour words, their
//! three steps and two temporaries) and Thumb-1 code generation has seven low registers for
//! them (`r7` is the frame pointer): the compiled loop reloads the row base and the three
//! steps from the stack and rebuilds the red mask, which has no immediate, on every pixel (23
//! instructions a drawn pixel, 12 a hidden one). Here the steps sit in high registers, which
//! `add` reads directly, red is cut by two shifts, and `r6`, `r7` are saved for the
//! temporaries: 18 instructions a drawn pixel, 9 a hidden one, the same words written.
#![allow(unsafe_code)]

#[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
use core::cell::Cell;

/// What the spans of a batch share, and the one word that changes from span to span, in the
/// order the loop loads them: one pointer reaches them all (the loop's other inputs take
/// every other register it may be given).
#[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
#[repr(C)]
pub(super) struct Steps {
    /// The depth, red-blue and green steps per pixel, negated (the loop adds them).
    neg: [i32; 3],
    /// The span's last byte offset, `2·(n − 1)`: set per span ([`gouraud565`]).
    off: Cell<u32>,
}

/// Elsewhere: nothing (no loop reads it, and the batch that holds it stays as it was).
#[cfg(not(all(target_arch = "arm", not(target_has_atomic = "32"))))]
pub(super) struct Steps;

impl Steps {
    /// The steps `dz` of the depth plane and `d` of the packed colour words.
    #[inline(always)]
    pub(super) fn new(dz: i32, d: [i32; 2]) -> Steps {
        #[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
        return Steps {
            neg: [dz.wrapping_neg(), d[0].wrapping_neg(), d[1].wrapping_neg()],
            off: Cell::new(0),
        };
        #[cfg(not(all(target_arch = "arm", not(target_has_atomic = "32"))))]
        {
            let _ = (dz, d);
            Steps
        }
    }
}

/// A span from the values at its last pixel, `z` (depth, not negative anywhere on the span),
/// `rb` (red's level in bits 15–11, blue's in 31–27) and `g` (green's in 31–26), with the
/// steps `s`: for every pixel `i` from the last to the first, `zz = z as u32 >> (Z_FRAC + F)`; if `zz
/// < zrow[i]`, `zrow[i] = zz` and `words[i]` = the low 16 bits of `(rb & 0xF800) | (rb >>
/// 27) | (g >> 26) << 5`; then each value plus its negated step. Returns `false` (and writes
/// nothing) unless both slices have one length within `1..=2^15`, and off ARMv6-M.
#[inline(always)]
pub(super) fn gouraud565(
    words: &mut [u16],
    zrow: &mut [u16],
    (z, rb, g): (i32, i32, i32),
    s: &Steps,
) -> bool {
    let n = words.len();
    if n != zrow.len() || n == 0 || n > 1 << 15 {
        return false;
    }
    run(words, zrow, (z, rb, g), s, n)
}

#[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
#[inline(always)]
fn run(
    words: &mut [u16],
    zrow: &mut [u16],
    (z, rb, g): (i32, i32, i32),
    s: &Steps,
    n: usize,
) -> bool {
    s.off.set(2 * (n as u32 - 1));
    // Depth bits below the stored 16 (the depth plane's fraction).
    const ZS: u32 = crate::clip::Z_FRAC + super::F;
    // SAFETY: `words` and `zrow` are exclusive borrows of `n` u16s each, `1 ≤ n ≤ 2^15`
    // (checked by `gouraud565`; `s.off = 2·(n − 1)`, set above). The loop touches `base + off`
    // in each for the even offsets from `2·(n − 1)` down to 0 (it stops at the `bpl` once
    // `off` is negative; `off` stays below 2^16, far from overflow): within its slice and
    // 2-aligned, as `ldrh`/`strh` need. It reads `s` (four words, `repr(C)`: the steps at 0,
    // 4, 8, `off` at 12; `Cell<u32>` has `u32`'s layout; 4-aligned, as `ldm` needs) and nothing
    // else. `r6` and `r7`, which the compiler reserves (base and frame pointer), are pushed
    // first and popped last, so they hold their values again when the block ends; it uses the
    // stack only for them. Every other register it changes is an output or a clobber, and the
    // flags are not declared preserved.
    unsafe {
        core::arch::asm!(
            "push {{r6, r7}}",
            "ldm r1!, {{r6, r7}}",
            "mov r8, r6",
            "mov r10, r7",
            // The base is in the list: no writeback.
            "ldm r1, {{r1, r6}}",
            "mov r11, r1",
            "mov r1, r6",
            "2:",
            "ldrh r6, [r0, r1]",
            "lsrs r7, r2, #{zs}",
            "cmp r7, r6",
            "bhs 3f",
            "strh r7, [r0, r1]",
            "lsrs r6, r4, #26",
            "lsls r6, r6, #5",
            "lsrs r7, r3, #27",
            "adds r6, r6, r7",
            // Red in place, blue's bits above 15 (the store drops them).
            "lsrs r7, r3, #11",
            "lsls r7, r7, #11",
            "adds r6, r6, r7",
            "strh r6, [r5, r1]",
            "3:",
            "add r2, r8",
            "add r3, r10",
            "add r4, r11",
            "subs r1, #2",
            "bpl 2b",
            "pop {{r6, r7}}",
            zs = const ZS,
            inout("r0") zrow.as_mut_ptr() => _,
            inout("r1") s as *const Steps => _,
            inout("r2") z => _,
            inout("r3") rb => _,
            inout("r4") g => _,
            in("r5") words.as_mut_ptr(),
            out("r8") _,
            out("r10") _,
            out("r11") _,
        );
    }
    true
}

#[cfg(not(all(target_arch = "arm", not(target_has_atomic = "32"))))]
#[inline(always)]
fn run(_: &mut [u16], _: &mut [u16], _: (i32, i32, i32), _: &Steps, _: usize) -> bool {
    false
}
