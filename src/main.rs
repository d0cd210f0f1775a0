//! `nwt`, the numerical wave tank: command-line program.

mod cli;
mod packet_report;
mod plot;
mod report;

fn main() -> std::process::ExitCode {
    cli::main()
}
