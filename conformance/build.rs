//! Links Mesa's off-screen renderer when it is installed (`libosmesa6-dev` on Debian).
//!
//! libOSMesa exports the whole GL 1.x API itself; libGL (glvnd) is deliberately not linked: its
//! dispatch would route the `gl*` calls to GLX, which has no current context here.
//! Without the library the crate still builds and its tests report that Mesa is missing
//! (and fail when `MICROSHADE_REQUIRE_MESA` is set, as `.ci/run` does).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(have_osmesa)");
    println!("cargo:rerun-if-env-changed=OSMESA_LIB_DIR");
    let mut dirs: Vec<std::path::PathBuf> = std::env::var_os("OSMESA_LIB_DIR")
        .map(|d| vec![d.into()])
        .unwrap_or_default();
    dirs.extend(
        [
            "/usr/lib/x86_64-linux-gnu",
            "/usr/lib/aarch64-linux-gnu",
            "/usr/lib64",
            "/usr/lib",
            "/usr/local/lib",
        ]
        .map(std::path::PathBuf::from),
    );
    // A directory's time stamp changes when a library is installed into it.
    for d in dirs.iter().filter(|d| d.is_dir()) {
        println!("cargo:rerun-if-changed={}", d.display());
    }
    if let Some(dir) = dirs.iter().find(|d| d.join("libOSMesa.so").exists()) {
        println!("cargo:rustc-link-search=native={}", dir.display());
        println!("cargo:rustc-link-lib=dylib=OSMesa");
        println!("cargo:rustc-cfg=have_osmesa");
    }
}
