//! `nwt`, the numerical wave tank: command-line program.

mod cli;
mod plot;
mod report;
mod resume;
mod stability;

fn main() -> std::process::ExitCode {
    cli::main()
}
