//! The benchmark firmware: renders every scene of `microshade_bench` once under QEMU, timing the
//! stages with the instruction counter, and prints one line per scene over semihosting.
//!
//! Build with `--release --target` one of `thumbv6m-none-eabi` (run on `mps2-an385`),
//! `thumbv7em-none-eabihf` (`mps2-an386`) or `riscv32imc-unknown-none-elf` (`virt`); see
//! `run.sh`. On the host this binary only explains that.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw is firmware: build it with --release --target thumbv6m-none-eabi, \
         thumbv7em-none-eabihf or riscv32imc-unknown-none-elf and run it under QEMU (run.sh); \
         the host renderer is the microshade-bench-host package"
    );
    std::process::exit(2);
}
