//! esp-hal ships the link scripts (`linkall.x`); passed here rather than in
//! `.cargo/config.toml`, which cargo reads from the current directory only (CI builds with
//! `--manifest-path` from the repository root).

fn main() {
    println!("cargo:rustc-link-arg-bins=-Tlinkall.x");
    println!("cargo:rerun-if-changed=build.rs");
}
