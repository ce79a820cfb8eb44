//! Seeded random byte strings for the fuzz targets' decoders: the same properties as
//! `cargo fuzz`, over the same input domain, in `cargo test` on stable.
#![allow(dead_code)]

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::panic;
use std::sync::Once;

/// xorshift64* from `seed`: `n` byte strings of lengths `0..max_len`.
pub fn cases(seed: u64, n: usize, max_len: usize) -> impl Iterator<Item = Vec<u8>> {
    let mut s = seed | 1;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        s.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    (0..n).map(move |_| {
        let len = (next() % max_len as u64) as usize;
        (0..len).map(|_| (next() >> 56) as u8).collect()
    })
}

thread_local! {
    /// The last panic's site on this thread, while `run_all` collects them.
    static LAST: RefCell<Option<Option<String>>> = const { RefCell::new(None) };
}

/// Installs, once, a hook that records panics on threads inside `run_all` (tests run in
/// parallel threads) and leaves the others to the default hook.
fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            let collecting = LAST.with(|l| l.borrow().is_some());
            if !collecting {
                return default(info);
            }
            let at = info
                .location()
                .map(|l| format!("{}:{}", l.file(), l.line()))
                .unwrap_or_default();
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            LAST.with(|l| *l.borrow_mut() = Some(Some(format!("{at}: {msg}"))));
        }));
    });
}

/// Runs `check` on every case, and fails at the end if any panicked, listing each distinct
/// panic site once with its count and its first input (hex, for `cargo fuzz run … <file>` or
/// a regression test).
pub fn run_all(seed: u64, n: usize, max_len: usize, mut check: impl FnMut(&[u8])) {
    install_hook();
    LAST.with(|l| *l.borrow_mut() = Some(None));
    // One entry per source location: count, first case, its message, its input.
    let mut sites: BTreeMap<String, (usize, usize, String, Vec<u8>)> = BTreeMap::new();
    for (i, data) in cases(seed, n, max_len).enumerate() {
        if panic::catch_unwind(panic::AssertUnwindSafe(|| check(&data))).is_err() {
            let msg = LAST.with(|l| l.borrow_mut().replace(None).flatten());
            let msg = msg.unwrap_or_default();
            let msg: String = msg.lines().next().unwrap_or("").chars().take(200).collect();
            let at = msg.split(": ").next().unwrap_or("").to_string();
            sites.entry(at).or_insert((0, i, msg, data)).0 += 1;
        }
    }
    LAST.with(|l| *l.borrow_mut() = None);
    if !sites.is_empty() {
        let mut report = String::new();
        for (count, first, msg, data) in sites.values() {
            let hex: String = data.iter().map(|b| format!("{b:02x}")).collect();
            report += &format!("\n{count} × {msg}\n  first: case {first}, input {hex}");
        }
        panic!("{} sites panicked (seed {seed:#x}):{report}", sites.len());
    }
}
