//! The `painterly` binary: see [`painterly::app::cli`].

fn main() -> std::process::ExitCode {
    painterly::app::cli::main()
}
