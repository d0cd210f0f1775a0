//! `nwt`, the numerical wave tank: command-line program.

mod cli;
mod compare;
mod packet_report;
mod plot;
mod report;
mod resume;
mod stability;
mod sweep;

fn main() -> std::process::ExitCode {
    cli::main()
}
