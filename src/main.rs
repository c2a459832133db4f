//! The `grasp4` command line: a thin shell over the library (parse, call, format).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(err) => {
            // Broken pipe (e.g. `grasp4 solve … | head`): exit quietly.
            if let Some(io) = err.downcast_ref::<std::io::Error>()
                && io.kind() == std::io::ErrorKind::BrokenPipe
            {
                return ExitCode::from(0);
            }
            eprintln!("grasp4: {err:#}");
            ExitCode::from(2)
        }
    }
}
