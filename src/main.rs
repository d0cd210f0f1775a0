//! `nwt`, the numerical wave tank: command-line program.

mod cli;
mod compare;
mod plot;
mod report;
mod sweep;

fn main() -> std::process::ExitCode {
    cli::main()
}
