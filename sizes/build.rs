//! Puts the probes' linker script on the link path: only what `_start` reaches is kept.
fn main() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    std::fs::write(out.join("probe.x"), include_bytes!("probe.x")).expect("write probe.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tprobe.x");
    println!("cargo:rerun-if-changed=probe.x");
}
