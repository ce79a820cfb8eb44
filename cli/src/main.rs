//! `microshade`: render scene files to PNG, bake OBJ meshes into Rust source.

fn main() {
    // OS strings: a file name need not be UTF-8.
    match microshade_cli::cli::run(std::env::args_os().skip(1)) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("microshade: error: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
