//! The `rpr` binary: see `rpr --help` and the rpr-cli library docs.

use std::process::ExitCode;

fn main() -> ExitCode {
    // A panic is caught inside `run`; keep the default hook from printing a backtrace banner.
    std::panic::set_hook(Box::new(|_| {}));
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut err = stderr.lock();
    let code = rpr_cli::run(std::env::args_os(), &mut out, &mut err);
    let code = match std::io::Write::flush(&mut out) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe && code == 0 => {
            let _ = std::io::Write::write_all(
                &mut err,
                format!("rpr: error: cannot write the output: {e}\n").as_bytes(),
            );
            1
        }
        _ => code,
    };
    ExitCode::from(code)
}
