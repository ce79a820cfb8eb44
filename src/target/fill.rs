//! Filling a buffer with one value by aligned 32-bit stores: the frame clear.
//!
//! One of the library's three `unsafe` places (see the crate's guarantees). Why it is needed: on the M0 and
//! RV32 a store of more than one pixel must be word-aligned, and safe code cannot show the
//! compiler that a `&mut [P]` (alignment 2 for RGB565 and depth) has an aligned middle: it
//! stores one halfword per pixel whatever the loop (checked in the disassembly). S1's clear
//! (240 × 240 RGB565 + 16-bit depth, 230 400 bytes), instructions, before this module
//! (halfword stores, or 64-byte copies from the stack through `memcpy`) → after (aligned
//! words; `stm` of four registers on ARM): M0 131 980 → 24 900, M4F 62 565 → 23 954,
//! RV32 125 002 → 67 614 (24 897, 23 944 and 67 608 at the commit that made it, before the
//! split moved to `plan`).
//!
//! How, without knowing the layout of `P`: the first elements are written as values, and the
//! bytes of the first aligned word after them are copied, as a `MaybeUninit<u32>`, to every
//! later word. The proof is at [`fill`].
#![allow(unsafe_code)]

use core::mem::{size_of, MaybeUninit};

/// A word of a buffer's memory, whatever its bytes (initialized or not, with or without
/// provenance): a copy of one preserves them all.
type Word = MaybeUninit<u32>;

/// Buffers shorter than this many bytes are filled element by element: the word path's set-up
/// (a head, a call, a tail) costs more than it saves below a few words.
const MIN_BYTES: usize = 32;

/// Fills `s` with `p`.
#[inline]
pub(super) fn fill<P: Copy>(s: &mut [P], p: P) {
    let p = core::hint::black_box(p);
    let Some(Plan { head, h, words, t }) =
        plan(s.as_ptr().addr(), core::mem::size_of_val(s), size_of::<P>())
    else {
        fill_elements(s, p);
        return;
    };
    if let Some(x) = s.get_mut(..h) {
        fill_elements(x, p);
    }
    // SAFETY: `base` is `s`'s start moved by `head` bytes, word-aligned by the choice of
    // `head`, and `base..base + words` lies within `s`: head + 4 · words ≤ total by the
    // definition of `words`; `Word` (MaybeUninit<u32>) is 4-aligned on every target. The
    // pointer comes from `s.as_mut_ptr()` and `s` is not used until `fill_words` returns, so
    // the writes through it alias nothing live. What they leave is valid `P`s equal to `p`:
    // - Bytes 0..head + 4 of `s` are `h` copies of `p` (written as values above), so byte j
    //   there is byte j mod sz of `p`'s representation, whatever those bytes are (padding
    //   included: `Word` copies preserve every byte, uninitialized or with provenance, and
    //   `p` itself is never read as an integer).
    // - `fill_words` gives byte head + 4k + i the value of byte head + i; as sz divides 4,
    //   (head + 4k + i) mod sz = (head + i) mod sz: every byte of 0..head + 4 · words is then
    //   byte j mod sz of `p`.
    // - Every element below `t` lies within those bytes ((i + 1) · sz ≤ t · sz ≤
    //   head + 4 · words), starting at a multiple of sz: its bytes are exactly `p`'s, so it is
    //   a valid `P` equal to `p` (validity is a property of the bytes). The elements from `t`
    //   on are written as values below, and none outside `s` is touched.
    unsafe {
        let base = s.as_mut_ptr().cast::<u8>().add(head).cast::<Word>();
        fill_words(base, words);
    }
    if let Some(x) = s.get_mut(t..) {
        fill_elements(x, p);
    }
}

/// How [`fill`] splits a slice (all in bytes or elements from its start).
#[derive(Debug, PartialEq, Eq)]
struct Plan {
    /// Bytes to the first word boundary (0..=3).
    head: usize,
    /// Elements written as values before the words.
    h: usize,
    /// Whole words from `head` on.
    words: usize,
    /// The first element written as a value after the words.
    t: usize,
}

/// The split of a slice at address `addr` of `total` bytes in elements of `sz` bytes, or
/// `None` where it goes element by element. Apart from [`fill`] so that a test can hold it to
/// its definition (`plan_is_the_largest_word_run`): a plan with fewer words than fit, or a
/// wider head or tail, fills the same values and only costs instructions.
#[inline(always)]
fn plan(addr: usize, total: usize, sz: usize) -> Option<Plan> {
    // Word copies repeat the bytes every 4, so the element size must divide 4. Every pixel
    // format of the library has 1, 2 or 4 bytes (Gray8, BinaryColor; Rgb565, u16 depth;
    // Rgb888, stored as u32); any other goes element by element.
    if !(sz == 1 || sz == 2 || sz == 4) || total < MIN_BYTES {
        return None;
    }
    // Bytes from the start to the first word boundary (0..=3).
    let head = addr.wrapping_neg() & 3;
    // The whole words from there (at least 28 / 4 = 7, as total ≥ 32 and head ≤ 3).
    let words = (total - head) / 4;
    Some(Plan {
        head,
        // Every element with a byte in the first word (byte offsets below head + 4), which
        // is the pattern the others copy.
        h: (head + 4).div_ceil(sz),
        words,
        // The first element with a byte past the last whole word: it and the rest are
        // written as values after the words.
        t: (head + 4 * words) / sz,
    })
}

/// Copies the word at `base` to the `n - 1` words after it.
///
/// # Safety
///
/// `base` is word-aligned, `base..base + n` is writable memory that nothing else accesses
/// meanwhile, and the word at `base` is readable (initialized or not).
// One copy for every pixel type (u16 depth and RGB565 colour share it): it is not generic.
#[inline(never)]
unsafe fn fill_words(base: *mut Word, n: usize) {
    let Some(rest) = n.checked_sub(1) else {
        return;
    };
    // Words already stored after `base` (by the multiple stores).
    #[cfg(not(target_arch = "arm"))]
    let done = 0;
    // ARM: the compiler stores one word an instruction (M0: `str` at offsets, 1.25
    // instructions a word with the loop; M4F: `strd` of one register twice, 0.6 a word),
    // never `stm` (its registers would all have to hold the same value). Four `stm` of four
    // registers store 64 bytes in 6 instructions a loop turn (0.19 a 16-bit pixel). Measured
    // on S1's clear (colour and depth, 230 400 bytes): M0 68 107 with `str` → 24 897, M4F
    // 33 852 with `strd` → 23 944. (Eight registers on the M4F would save about 11 k more,
    // 0.6 % of its frame, but Thumb-2 cannot be told from ARMv6-M or v8-M baseline by a
    // stable `cfg`.)
    #[cfg(target_arch = "arm")]
    let done = {
        let turns = rest / 16;
        if turns > 0 {
            // SAFETY: it reads the word at `base` and writes the 16 · turns words after it,
            // which lie within `base + 1 .. base + n` (16 · turns ≤ rest = n - 1), as the
            // caller allows; aligned as `stm` needs (the caller's promise). The word is read
            // and written by machine instructions, whatever its bytes. r0–r5 are declared
            // clobbered, flags too (no `preserves_flags`); it touches no stack.
            unsafe {
                core::arch::asm!(
                    "ldr r2, [r0]",
                    "adds r0, #4",
                    "mov r3, r2",
                    "mov r4, r2",
                    "mov r5, r2",
                    "2:",
                    "stm r0!, {{r2, r3, r4, r5}}",
                    "stm r0!, {{r2, r3, r4, r5}}",
                    "stm r0!, {{r2, r3, r4, r5}}",
                    "stm r0!, {{r2, r3, r4, r5}}",
                    "subs r1, #1",
                    "bne 2b",
                    inout("r0") base => _,
                    inout("r1") turns => _,
                    out("r2") _,
                    out("r3") _,
                    out("r4") _,
                    out("r5") _,
                    options(nostack),
                );
            }
        }
        16 * turns
    };
    // SAFETY: the caller's promise: `base` is readable, and `base + 1 + done .. base + n`
    // (done ≤ rest = n - 1) is writable and not otherwise accessed while the slice lives.
    let w = unsafe { base.read() };
    let d = unsafe { core::slice::from_raw_parts_mut(base.add(1 + done), rest - done) };
    store_words(d, w);
}

/// Stores `w` to every word of `d`: 16 stores a loop turn, which the compiler keeps as
/// stores at offsets from one pointer (RV32: 18 instructions a 64-byte turn, 0.56 a 16-bit
/// pixel). On ARM only the last 15 words or fewer come here: one store a turn.
#[inline(always)]
fn store_words(d: &mut [Word], w: Word) {
    #[cfg(not(target_arch = "arm"))]
    let d = {
        let mut it = d.chunks_exact_mut(16);
        for c in &mut it {
            for x in c {
                *x = w;
            }
        }
        it.into_remainder()
    };
    for x in d {
        *x = w;
    }
}

/// Fills `s` with `p` element by element: the few elements around the words, short slices,
/// and element sizes that do not divide a word.
#[inline]
fn fill_elements<P: Copy>(s: &mut [P], p: P) {
    for x in s {
        *x = p;
    }
}

#[cfg(test)]
mod tests {
    use super::{plan, Plan, MIN_BYTES};

    /// The plan from its definition, byte by byte: the longest run of aligned whole words
    /// inside the slice, the elements touching the run's first word or anything before it,
    /// and those touching anything after the run.
    fn by_bytes(addr: usize, len: usize, sz: usize) -> Option<Plan> {
        let total = len * sz;
        if ![1, 2, 4].contains(&sz) || total < MIN_BYTES {
            return None;
        }
        let head = (0..4).find(|k| (addr + k).is_multiple_of(4)).unwrap();
        let words = (0..).take_while(|n| head + 4 * (n + 1) <= total).count();
        let h = (0..len).filter(|i| i * sz < head + 4).count();
        let t = (0..len)
            .find(|i| (i + 1) * sz > head + 4 * words)
            .unwrap_or(len);
        Some(Plan { head, h, words, t })
    }

    #[test]
    fn plan_is_the_largest_word_run() {
        let mut words = 0;
        for sz in 1..=8 {
            for len in 0..=80 {
                for addr in 1000..1008 {
                    let got = plan(addr, len * sz, sz);
                    assert_eq!(
                        got,
                        by_bytes(addr, len, sz),
                        "addr {addr} len {len} sz {sz}"
                    );
                    if let Some(p) = got {
                        // What the proof in `fill` uses: the pattern word written by values
                        // first, the words inside the slice, the tail from within them.
                        assert!(p.h * sz >= p.head + 4 && p.h <= p.t && p.t <= len);
                        assert!(
                            p.head + 4 * p.words <= len * sz && p.t * sz <= p.head + 4 * p.words
                        );
                        words += p.words;
                    }
                }
            }
        }
        // The word path is taken (a plan of no words would pass the checks above).
        assert!(words > 10_000, "{words}");
    }
}
