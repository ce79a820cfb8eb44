//! Link arguments for the firmware, from the build script rather than `.cargo/config.toml`:
//! `cargo:rustc-link-arg-bins` survives a `RUSTFLAGS` in the environment, which would replace
//! the config's `rustflags` and silently drop `-Tlink.x` (the link then "succeeds" with an
//! empty image).
use std::{env, fs, path::PathBuf};

fn main() {
    let target = env::var("TARGET").unwrap_or_default();
    let out = PathBuf::from(env::var("OUT_DIR").unwrap());
    let here = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=memory-mps2.x");
    println!("cargo:rerun-if-changed=memory-microbit.x");
    println!("cargo:rerun-if-changed=riscv.x");
    // The short target name printed in the results (thumbv6m, thumbv7em, riscv32imc).
    let short = target.split('-').next().unwrap_or("");
    println!("cargo:rustc-env=BENCH_TARGET={short}");
    if target.starts_with("thumb") {
        // cortex-m-rt's link.x includes memory.x from the search path.
        // The micro:bit's memory map with the `microbit` feature, mps2's otherwise. Neither
        // file may be called memory.x in this folder: the linker runs here and would take it
        // before the search path's.
        let map = if env::var_os("CARGO_FEATURE_MICROBIT").is_some() {
            "memory-microbit.x"
        } else {
            "memory-mps2.x"
        };
        fs::copy(here.join(map), out.join("memory.x")).unwrap();
        println!("cargo:rustc-link-search={}", out.display());
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
        println!("cargo:rustc-link-arg-bins=--nmagic");
    } else if target.starts_with("riscv32") {
        fs::copy(here.join("riscv.x"), out.join("riscv.x")).unwrap();
        println!("cargo:rustc-link-search={}", out.display());
        println!("cargo:rustc-link-arg-bins=-Triscv.x");
    }
}
