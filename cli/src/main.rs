//! `microshade`: render scene files to PNG, bake OBJ meshes into Rust source.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match microshade_cli::cli::run(&args) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("microshade: error: {e}");
            if matches!(e, microshade_cli::Error::Usage(_)) {
                eprintln!("(run `microshade --help` for usage)");
            }
            std::process::exit(e.exit_code());
        }
    }
}
