//! Gouraud's depth-tested RGB565 spans, a batch at a time, in assembly: on ARMv6-M (the M0)
//! and, in Thumb-2, on the M4F; on the M0 also without the depth test, for the 16 KiB
//! firmware's bands (12 instructions a pixel, 50 a span: the `microbit` S1 −4.0 %).
//!
//! Why, on the M0: the pixel loop holds eleven values (two row bases, an index, depth, two
//! colour words, their three steps and two temporaries) and Thumb-1 code generation has seven
//! low registers for them (`r7` is the frame pointer): the compiled loop reloaded the row base
//! and the three steps from the stack and rebuilt the red mask, which has no immediate, on
//! every pixel (23 instructions a drawn pixel, 12 a hidden one). Here the steps sit in high
//! registers, which `add` reads directly, red is cut by two shifts, and `r6`, `r7` are saved
//! for the temporaries: 18 instructions a drawn pixel, 9 a hidden one, the same words written.
//!
//! The spans' start values were the other half of the cost: compiled, a span's entry, its
//! ten products and the calls around the loop took about 90 instructions on the M0 and 80 on
//! the M4F, much of it stack traffic (S1 has about 4 500 spans of 7.3 pixels on average).
//! Here the loop over the batch's rows steps each plane's row value by one addition (six of
//! them by two `ldm`/`stm` pairs), keeps the pixel steps in their high registers for the whole
//! batch, and makes a span's values with six products: 61 instructions a span on the M0. The
//! M4F's loop is the same in Thumb-2 (multiply-accumulates, shifted operands, a post-indexed
//! load): 47 a span, 15 a drawn pixel. S1: M0 −6.5 %, M4F −6.0 %.
#![allow(unsafe_code)]

/// Whether the M4F's batch loop is built: Thumb-2, on the bare-metal targets with a hardware
/// float ABI and without 64-bit atomics, which are ARMv7E-M and ARMv8-M mainline (the A and R
/// profiles have `ldrexd`).
pub(super) const M4F: bool = cfg!(all(
    target_arch = "arm",
    target_os = "none",
    target_abi = "eabihf",
    not(target_has_atomic = "64")
));

/// A batch's rows as the batch loops ([`batch565`]) take them: the stepped values and
/// their steps in (value, step) pairs, then what every span of the batch shares, in the
/// order the loop loads them (each group by one `ldm`, or at a fixed offset from one
/// pointer: the loop's other values take every register it may be given).
///
/// The stepped values are one row behind the next row the loop draws: it adds each step at
/// a row's start, and when it stops at a row it leaves that row's values, so that it goes on
/// from the next row without a fresh start.
#[cfg(any(
    all(target_arch = "arm", not(target_has_atomic = "32")),
    all(
        target_arch = "arm",
        target_os = "none",
        target_abi = "eabihf",
        not(target_has_atomic = "64")
    )
))]
#[repr(C)]
pub(super) struct Rows {
    /// The colour row's address and the colour stride in bytes (set per call).
    cb: *mut u16,
    cs: usize,
    /// The depth row's, the same (set per call).
    zb: *mut u16,
    zs: usize,
    /// Depth, green (shifted), blue and red at pixel 0 of the row, and their row steps.
    zr: i32,
    dzy: i32,
    gr: i32,
    dgy: i32,
    br: i32,
    dby: i32,
    rr: i32,
    dry: i32,
    /// The x steps of green, blue, red, the packed red-blue word, and depth.
    gx: i32,
    bx: i32,
    rx: i32,
    d0: i32,
    zx: i32,
    /// The spans' width bound (set per call).
    w: u32,
    /// The depth, red-blue and green steps per pixel, negated (the pixel loop adds them).
    neg: [i32; 3],
}

#[cfg(any(
    all(target_arch = "arm", not(target_has_atomic = "32")),
    all(
        target_arch = "arm",
        target_os = "none",
        target_abi = "eabihf",
        not(target_has_atomic = "64")
    )
))]
const _: () = {
    use core::mem::offset_of;
    // The offsets the assembly below has as immediates.
    assert!(offset_of!(Rows, zs) == 12 && offset_of!(Rows, dry) == 44);
    assert!(offset_of!(Rows, gx) == 48 && offset_of!(Rows, zx) == 64);
    assert!(offset_of!(Rows, w) == 68 && offset_of!(Rows, neg) == 72);
    assert!(core::mem::size_of::<Rows>() == 84);
};

/// Elsewhere: nothing (no loop reads it, and the batch that holds it stays as it was).
#[cfg(not(any(
    all(target_arch = "arm", not(target_has_atomic = "32")),
    all(
        target_arch = "arm",
        target_os = "none",
        target_abi = "eabihf",
        not(target_has_atomic = "64")
    )
)))]
pub(super) struct Rows;

/// Where a batch's rows lie in its buffers, in pixels: the first row's offset and the
/// stride in the colour buffer and in the depth buffer, and the spans' width bound.
pub(super) struct Frame {
    pub(super) co: usize,
    pub(super) cw: usize,
    pub(super) zo: usize,
    pub(super) dw: usize,
    pub(super) w: usize,
}

impl Rows {
    /// The rows of a batch from row `y0` with the planes' coefficients `c`, `gx`, `gy` (depth,
    /// red, green shifted, blue: the value at pixel (0, 0) and the x and y steps) and the
    /// packed steps `d` (red-blue, green).
    #[inline(always)]
    pub(super) fn new(c: [i32; 4], gx: [i32; 4], gy: [i32; 4], d: [i32; 2], y0: i32) -> Rows {
        #[cfg(any(
            all(target_arch = "arm", not(target_has_atomic = "32")),
            all(
                target_arch = "arm",
                target_os = "none",
                target_abi = "eabihf",
                not(target_has_atomic = "64")
            )
        ))]
        {
            // One row before `y0` (see `Rows`), in the wrapping arithmetic of the spans' own
            // values: the loop's sums are then theirs, bit for bit.
            let y = y0.wrapping_sub(1);
            let at = |p: usize| c[p].wrapping_add(gy[p].wrapping_mul(y));
            Rows {
                cb: core::ptr::null_mut(),
                cs: 0,
                zb: core::ptr::null_mut(),
                zs: 0,
                zr: at(0),
                dzy: gy[0],
                gr: at(2),
                dgy: gy[2],
                br: at(3),
                dby: gy[3],
                rr: at(1),
                dry: gy[1],
                gx: gx[2],
                bx: gx[3],
                rx: gx[1],
                d0: d[0],
                zx: gx[0],
                w: 0,
                neg: [
                    gx[0].wrapping_neg(),
                    d[0].wrapping_neg(),
                    d[1].wrapping_neg(),
                ],
            }
        }
        #[cfg(not(any(
            all(target_arch = "arm", not(target_has_atomic = "32")),
            all(
                target_arch = "arm",
                target_os = "none",
                target_abi = "eabihf",
                not(target_has_atomic = "64")
            )
        )))]
        {
            let _ = (c, gx, gy, d, y0);
            Rows
        }
    }
}

/// Draws Gouraud's depth-tested RGB565 spans of a batch (`spans`, its entries as the walker
/// writes them) from entry `from` on, every span as `Gouraud::packed_span` draws it from
/// `rows`' planes, until one that it leaves to the caller: a span of more than
/// [`super::span::PACK_RUN`] pixels, or whose depth is below 0 at an end. Returns that
/// span's index (`rows` then holds its row's values, so that a call from the next entry goes
/// on), or `spans.len()` once every span is drawn; `None` where no batch loop is built (see
/// [`M4F`]; the M0's is built on every ARMv6-M target), drawing nothing.
///
/// A span is its entry's pixels `lo..min(hi, f.w)` of row `j`; for each pixel `i` from the
/// last to the first, with `z`, `rb`, `g` the span's values there: `zz = z as u32 >>
/// (Z_FRAC + F)`; if `zz < zrow[i]`, `zrow[i] = zz` and the colour word = the low 16 bits
/// of `(rb & 0xF800) | (rb >> 27) | (g >> 26) << 5`.
///
/// # Safety
///
/// Every row `j < spans.len()` lies within both buffers up to the width bound: `f.co + j·f.cw
/// + f.w ≤ words.len()` and `f.zo + j·f.dw + f.w ≤ zrow.len()` (what `Memory::batch_width`
/// checks, for its last row), and `f.w < 2^16`.
#[inline(always)]
pub(super) unsafe fn batch565(
    words: &mut [u16],
    depth: &mut [u16],
    f: &Frame,
    spans: &[u32],
    from: usize,
    rows: &mut Rows,
) -> Option<usize> {
    #[cfg(any(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        all(
            target_arch = "arm",
            target_os = "none",
            target_abi = "eabihf",
            not(target_has_atomic = "64")
        )
    ))]
    {
        if from >= spans.len() {
            return Some(spans.len());
        }
        // Row `from − 1`'s addresses (see `Rows`): wrapping, since that row need not exist;
        // the loop adds a stride before it reads one.
        let (cr, zr) = (f.co + from * f.cw, f.zo + from * f.dw);
        rows.cb = words.as_mut_ptr().wrapping_add(cr).wrapping_sub(f.cw);
        rows.zb = depth.as_mut_ptr().wrapping_add(zr).wrapping_sub(f.dw);
        (rows.cs, rows.zs, rows.w) = (2 * f.cw, 2 * f.dw, f.w as u32);
        let first = spans.as_ptr();
        let (stopped, at): (u32, *const u32);
        // Depth bits below the stored 16 (the depth plane's fraction).
        const ZS: u32 = crate::clip::Z_FRAC + super::F;
        // SAFETY: The loop reads the entries `spans[from..]` (from `first + from` while below
        // `first + len`, one word each) and `rows` (84 bytes, `repr(C)`, 4-aligned as `ldm`
        // needs; the offsets are asserted above), and writes `rows`' stepped values. Row `j`'s
        // addresses are `cb + 2·(f.co + j·f.cw)` and `zb + 2·(f.zo + j·f.dw)`: the first row
        // drawn, `from`, gets one stride added to row `from − 1`'s, and each later row one
        // more. Of row `j` it touches, in each buffer, the u16 at `lo + i` for `i` from `k =
        // hi′ − 1 − lo` down to 0 (`hi′ = min(hi, f.w)`), only if `0 ≤ k ≤ 255`: pixels `lo..hi′`,
        // and `hi′ ≤ f.w`, so within `f.co + j·f.cw + f.w ≤ words.len()` and the depth
        // buffer's like bound (the caller's contract): inside both exclusive borrows, 2-aligned
        // as `ldrh`/`strh` need. `r6`, `r7`, which the compiler reserves (base and frame
        // pointer), are pushed first and popped last; the block uses the stack only for them.
        // Every other register it changes is an output or a clobber; the flags are not declared
        // preserved.
        #[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
        unsafe {
            core::arch::asm!(
                "push {{r6, r7}}",
                "mov r9, r0",
                "mov r12, r2",
                "mov lr, r1",
                "adds r0, #72",
                "ldm r0!, {{r3, r4, r5}}",
                "mov r8, r3",
                "mov r10, r4",
                "mov r11, r5",
                // A row: its values from the previous row's, then its entry.
                "2:",
                "cmp lr, r12",
                "bhs 8f",
                "mov r7, r9",
                "ldm r7!, {{r0-r5}}",
                "adds r0, r0, r1",
                "adds r2, r2, r3",
                "adds r4, r4, r5",
                "subs r7, #24",
                "stm r7!, {{r0-r5}}",
                "ldm r7!, {{r0-r5}}",
                "adds r0, r0, r1",
                "adds r2, r2, r3",
                "adds r4, r4, r5",
                "subs r7, #24",
                "stm r7!, {{r0-r5}}",
                // r0 green, r2 blue, r4 red at pixel 0 of the row; r7 at `gx`.
                // The entry's halves by two loads: `uxth` is not in ARMv4T or ARMv5, whose
                // targets `cfg` does not tell from ARMv6-M.
                "mov r6, lr",
                "ldrh r1, [r6, #0]",
                "ldrh r3, [r6, #2]",
                "adds r6, #4",
                "mov lr, r6",
                "ldr r5, [r7, #20]",
                "cmp r3, r5",
                "bls 3f",
                "mov r3, r5",
                "3:",
                // r3 the last pixel, r5 `k` (negative: no pixel).
                "subs r3, r3, #1",
                "subs r5, r3, r1",
                "bmi 2b",
                "cmp r5, #255",
                "bhi 7f",
                "ldr r6, [r7, #0]",
                "muls r6, r3, r6",
                "adds r0, r0, r6",
                "ldr r6, [r7, #4]",
                "muls r6, r1, r6",
                "adds r2, r2, r6",
                "asrs r2, r2, #{sb}",
                "lsls r2, r2, #16",
                "ldr r6, [r7, #8]",
                "muls r6, r1, r6",
                "adds r4, r4, r6",
                "asrs r4, r4, #{sr}",
                "adds r2, r2, r4",
                "ldr r6, [r7, #12]",
                "muls r6, r5, r6",
                "adds r2, r2, r6",
                // Depth at the last pixel and at the first: below 0 at either, the caller's.
                "ldr r4, [r7, #16]",
                "muls r3, r4, r3",
                "mov r6, r9",
                "ldr r6, [r6, #16]",
                "adds r3, r3, r6",
                "muls r4, r5, r4",
                "subs r4, r3, r4",
                "orrs r4, r3",
                "bmi 7f",
                "mov r6, r9",
                "ldr r4, [r6, #0]",
                "ldr r6, [r6, #8]",
                "lsls r1, r1, #1",
                "adds r4, r4, r1",
                "adds r6, r6, r1",
                "lsls r1, r5, #1",
                // The pixels, from the last: r6 depths, r4 colours, r1 the byte offset.
                "4:",
                "ldrh r5, [r6, r1]",
                "lsrs r7, r3, #{zs}",
                "cmp r7, r5",
                "bhs 5f",
                "strh r7, [r6, r1]",
                "lsrs r5, r0, #26",
                "lsls r5, r5, #5",
                "lsrs r7, r2, #27",
                "adds r5, r5, r7",
                // Red in place, blue's bits above 15 (the store drops them).
                "lsrs r7, r2, #11",
                "lsls r7, r7, #11",
                "adds r5, r5, r7",
                "strh r5, [r4, r1]",
                "5:",
                "add r3, r8",
                "add r2, r10",
                "add r0, r11",
                "subs r1, #2",
                "bpl 4b",
                "b 2b",
                "7:",
                "movs r0, #1",
                "b 9f",
                "8:",
                "movs r0, #0",
                "9:",
                "mov r1, lr",
                "pop {{r6, r7}}",
                sb = const super::span::RB_SHIFTS[0],
                sr = const super::span::RB_SHIFTS[1],
                zs = const ZS,
                inout("r0") rows as *mut Rows => stopped,
                inout("r1") first.wrapping_add(from) => at,
                in("r2") first.wrapping_add(spans.len()),
                out("r3") _,
                out("r4") _,
                out("r5") _,
                out("r8") _,
                out("r9") _,
                out("r10") _,
                out("r11") _,
                out("r12") _,
                out("lr") _,
            );
        }
        // The M4F's: the same loop in Thumb-2, whose multiply-accumulates, shifted operands
        // and post-indexed load make a span's values in 47 instructions (the M0's 61) and a
        // drawn pixel in 15 (18). A hidden pixel takes 9: the compiled loop made the colour
        // first and predicated both stores, 15 whether drawn or not (measured on the bunny,
        // which hides pixels: M4F 13 998 542 compiled, 13 823 835 predicated, 13 697 253
        // so). The same proof.
        #[cfg(all(
            target_arch = "arm",
            target_os = "none",
            target_abi = "eabihf",
            not(target_has_atomic = "64")
        ))]
        unsafe {
            core::arch::asm!(
                "push {{r6, r7}}",
                "mov r9, r0",
                "mov r12, r2",
                "mov lr, r1",
                "ldr r8, [r0, #72]",
                "ldr r10, [r0, #76]",
                "ldr r11, [r0, #80]",
                "2:",
                "cmp lr, r12",
                "bhs 8f",
                "ldm r9, {{r0-r5}}",
                "add r0, r1",
                "add r2, r3",
                "add r4, r5",
                "stm r9, {{r0-r5}}",
                "add r7, r9, #24",
                "ldm r7, {{r0-r5}}",
                "add r0, r1",
                "add r2, r3",
                "add r4, r5",
                "stm r7, {{r0-r5}}",
                // r0 green, r2 blue, r4 red at pixel 0 of the row; r7 at `gr`.
                "ldr r3, [lr], #4",
                "uxth r1, r3",
                "lsrs r3, r3, #16",
                "ldr r5, [r7, #44]",
                "cmp r3, r5",
                "it hi",
                "movhi r3, r5",
                "subs r3, r3, #1",
                "subs r5, r3, r1",
                "bmi 2b",
                "cmp r5, #255",
                "bhi 7f",
                "ldr r6, [r7, #24]",
                "mla r0, r6, r3, r0",
                "ldr r6, [r7, #28]",
                "mla r2, r6, r1, r2",
                "ldr r6, [r7, #32]",
                "mla r4, r6, r1, r4",
                "asrs r2, r2, #{sb}",
                "asrs r4, r4, #{sr}",
                "add r2, r4, r2, lsl #16",
                "ldr r6, [r7, #36]",
                "mla r2, r6, r5, r2",
                "ldr r6, [r7, #40]",
                "ldr r4, [r9, #16]",
                "mla r3, r6, r3, r4",
                "mls r4, r6, r5, r3",
                "orrs r4, r3",
                "bmi 7f",
                "ldr r4, [r9]",
                "ldr r6, [r9, #8]",
                "add r4, r4, r1, lsl #1",
                "add r6, r6, r1, lsl #1",
                "lsls r1, r5, #1",
                "4:",
                "ldrh r5, [r6, r1]",
                "lsrs r7, r3, #{zs}",
                "cmp r7, r5",
                "bhs 5f",
                "strh r7, [r6, r1]",
                "and r5, r2, #0xF800",
                "orr r5, r5, r2, lsr #27",
                "lsrs r7, r0, #26",
                "orr r5, r5, r7, lsl #5",
                "strh r5, [r4, r1]",
                "5:",
                "add r3, r8",
                "add r2, r10",
                "add r0, r11",
                "subs r1, #2",
                "bpl 4b",
                "b 2b",
                "7:",
                "movs r0, #1",
                "b 9f",
                "8:",
                "movs r0, #0",
                "9:",
                "mov r1, lr",
                "pop {{r6, r7}}",
                sb = const super::span::RB_SHIFTS[0],
                sr = const super::span::RB_SHIFTS[1],
                zs = const ZS,
                inout("r0") rows as *mut Rows => stopped,
                inout("r1") first.wrapping_add(from) => at,
                in("r2") first.wrapping_add(spans.len()),
                out("r3") _,
                out("r4") _,
                out("r5") _,
                out("r8") _,
                out("r9") _,
                out("r10") _,
                out("r11") _,
                out("r12") _,
                out("lr") _,
            );
        }
        let next = (at as usize - first as usize) / 4;
        Some(if stopped != 0 { next - 1 } else { spans.len() })
    }
    #[cfg(not(any(
        all(target_arch = "arm", not(target_has_atomic = "32")),
        all(
            target_arch = "arm",
            target_os = "none",
            target_abi = "eabihf",
            not(target_has_atomic = "64")
        )
    )))]
    {
        let _ = (words, depth, spans, from, rows, super::span::RB_SHIFTS);
        let _ = (f.co, f.cw, f.zo, f.dw, f.w);
        None
    }
}

/// [`batch565`] without the depth test, on the M0 (the 16 KiB firmware's bands): each span
/// as `Gouraud::packed_span` draws it without depth, from its first pixel forwards, `rb` and
/// `g` made there and stepped by the packed steps; it leaves only the long spans. `None`
/// elsewhere, drawing nothing.
///
/// # Safety
///
/// Every row `j < spans.len()` lies within the colour buffer up to the width bound: `f.co +
/// j·f.cw + f.w ≤ words.len()`, and `f.w < 2^16`.
#[inline(always)]
pub(super) unsafe fn batch565_nodepth(
    words: &mut [u16],
    f: &Frame,
    spans: &[u32],
    from: usize,
    rows: &mut Rows,
) -> Option<usize> {
    #[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
    {
        if from >= spans.len() {
            return Some(spans.len());
        }
        // As in `batch565`; no depth row (the loop steps `zb` by a stride of 0, and reads
        // none of it).
        rows.cb = words
            .as_mut_ptr()
            .wrapping_add(f.co + from * f.cw)
            .wrapping_sub(f.cw);
        (rows.cs, rows.zb, rows.zs, rows.w) = (2 * f.cw, core::ptr::null_mut(), 0, f.w as u32);
        let first = spans.as_ptr();
        let (stopped, at): (u32, *const u32);
        // SAFETY: as in `batch565`, without the depth buffer: of row `j` the loop writes the
        // u16s at `cb + 2·(f.co + j·f.cw) + 2·(hi′ − n + i)` for `i` in `0..n`, `n = hi′ − lo`,
        // `1 ≤ n ≤ 256` (it indexes them from the span's end, `cb + 2·hi′`, by the negative
        // offsets `−2n..0`): pixels `lo..hi′`, within `f.co + j·f.cw + f.w ≤ words.len()`. It
        // reads the entries and `rows` and writes `rows`' stepped values, as there.
        unsafe {
            core::arch::asm!(
                "push {{r6, r7}}",
                "mov r9, r0",
                "mov r12, r2",
                "mov lr, r1",
                // The packed steps, forwards.
                "ldr r3, [r0, #76]",
                "rsbs r3, r3, #0",
                "mov r10, r3",
                "ldr r3, [r0, #80]",
                "rsbs r3, r3, #0",
                "mov r11, r3",
                "2:",
                "cmp lr, r12",
                "bhs 8f",
                "mov r7, r9",
                "ldm r7!, {{r0-r5}}",
                "adds r0, r0, r1",
                "adds r2, r2, r3",
                "adds r4, r4, r5",
                "subs r7, #24",
                "stm r7!, {{r0-r5}}",
                "ldm r7!, {{r0-r5}}",
                "adds r0, r0, r1",
                "adds r2, r2, r3",
                "adds r4, r4, r5",
                "subs r7, #24",
                "stm r7!, {{r0-r5}}",
                // The entry's halves by two loads: `uxth` is not in ARMv4T or ARMv5, whose
                // targets `cfg` does not tell from ARMv6-M.
                "mov r6, lr",
                "ldrh r1, [r6, #0]",
                "ldrh r3, [r6, #2]",
                "adds r6, #4",
                "mov lr, r6",
                "ldr r5, [r7, #20]",
                "cmp r3, r5",
                "bls 3f",
                "mov r3, r5",
                "3:",
                // r3 one past the last pixel, r5 `n − 1`.
                "subs r5, r3, r1",
                "subs r5, r5, #1",
                "bmi 2b",
                "cmp r5, #255",
                "bhi 7f",
                // Green, blue, red at the first pixel.
                "ldr r6, [r7, #0]",
                "muls r6, r1, r6",
                "adds r0, r0, r6",
                "ldr r6, [r7, #4]",
                "muls r6, r1, r6",
                "adds r2, r2, r6",
                "asrs r2, r2, #{sb}",
                "lsls r2, r2, #16",
                "ldr r6, [r7, #8]",
                "muls r6, r1, r6",
                "adds r4, r4, r6",
                "asrs r4, r4, #{sr}",
                "adds r2, r2, r4",
                "mov r6, r9",
                "ldr r4, [r6, #0]",
                "lsls r3, r3, #1",
                "adds r4, r4, r3",
                "adds r5, r5, #1",
                "lsls r5, r5, #1",
                "rsbs r1, r5, #0",
                // The pixels, from the first: r4 one past the colours, r1 the negative offset.
                "4:",
                "lsrs r5, r0, #26",
                "lsls r5, r5, #5",
                "lsrs r7, r2, #27",
                "adds r5, r5, r7",
                "lsrs r7, r2, #11",
                "lsls r7, r7, #11",
                "adds r5, r5, r7",
                "strh r5, [r4, r1]",
                "add r2, r10",
                "add r0, r11",
                "adds r1, #2",
                "bne 4b",
                "b 2b",
                "7:",
                "movs r0, #1",
                "b 9f",
                "8:",
                "movs r0, #0",
                "9:",
                "mov r1, lr",
                "pop {{r6, r7}}",
                sb = const super::span::RB_SHIFTS[0],
                sr = const super::span::RB_SHIFTS[1],
                inout("r0") rows as *mut Rows => stopped,
                inout("r1") first.wrapping_add(from) => at,
                in("r2") first.wrapping_add(spans.len()),
                out("r3") _,
                out("r4") _,
                out("r5") _,
                out("r8") _,
                out("r9") _,
                out("r10") _,
                out("r11") _,
                out("r12") _,
                out("lr") _,
            );
        }
        let next = (at as usize - first as usize) / 4;
        Some(if stopped != 0 { next - 1 } else { spans.len() })
    }
    #[cfg(not(all(target_arch = "arm", not(target_has_atomic = "32"))))]
    {
        let _ = (words, f, spans, from, rows);
        None
    }
}
