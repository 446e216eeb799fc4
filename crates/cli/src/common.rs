//! What the subcommands share: case folders, error exits, the core count, the
//! signals that stop a run, thread-count checks, quiet output into a closed pipe
//! and the default list of schemes.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The case folder: a path, or a name under `validation/` of the working directory
/// or of the source tree.
pub fn case_folder(case: &str) -> Option<PathBuf> {
    let p = Path::new(case);
    if p.join("scene.ron").is_file() {
        return Some(p.to_path_buf());
    }
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation");
    [PathBuf::from("validation"), source]
        .into_iter()
        .map(|v| v.join(case))
        .find(|d| d.join("scene.ron").is_file())
}

/// Prints `error: msg` and returns exit code 2 (bad input).
pub fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

/// Prints each configuration error (file:line:col, field, what was expected) and
/// returns exit code 2.
pub fn config_errors(errs: Vec<sph_scene::ConfigError>) -> ExitCode {
    for e in errs {
        eprintln!("error: {e}");
    }
    ExitCode::from(2)
}

/// Cores of the machine (1 if unknown).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |c| c.get())
}

/// What stops the runs cleanly: SIGINT (Ctrl-C), SIGTERM (`timeout`, SLURM,
/// `docker stop`) and SIGHUP set [`Stop::flag`], which every run watches; the runs
/// end with status `interrupted` and keep their outputs.
#[derive(Clone)]
pub struct Stop {
    /// Set by the first signal.
    pub flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

/// The signals that stop a run, with their names.
#[cfg(unix)]
const SIGNALS: [(i32, &str); 3] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
    (signal_hook::consts::SIGHUP, "SIGHUP"),
];
#[cfg(not(unix))]
const SIGNALS: [(i32, &str); 2] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
];

impl Stop {
    /// Registers the handlers.
    pub fn on_signals() -> Stop {
        let stop = Stop {
            flag: Arc::new(AtomicBool::new(false)),
            signal: Arc::new(AtomicUsize::new(0)),
        };
        for (sig, _) in SIGNALS {
            let _ = signal_hook::flag::register_usize(sig, stop.signal.clone(), sig as usize);
            let _ = signal_hook::flag::register(sig, stop.flag.clone());
        }
        stop
    }

    /// Whether a signal arrived.
    pub fn stopped(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    /// The name of the signal that arrived (`SIGTERM`).
    pub fn signal_name(&self) -> Option<&'static str> {
        let s = self.signal.load(Ordering::Relaxed);
        SIGNALS
            .iter()
            .find(|(sig, _)| *sig as usize == s)
            .map(|(_, n)| *n)
    }

    /// The exit code of a run the signal stopped: 128 + its number (130 for
    /// SIGINT, 143 for SIGTERM, 129 for SIGHUP).
    pub fn exit_code(&self) -> ExitCode {
        let s = self.signal.load(Ordering::Relaxed);
        ExitCode::from(if s > 0 && s < 128 { 128 + s as u8 } else { 130 })
    }

    /// Exit code of a batch command: [`Stop::exit_code`] when stopped, 0 otherwise.
    pub fn finished(&self) -> ExitCode {
        if self.stopped() {
            self.exit_code()
        } else {
            ExitCode::SUCCESS
        }
    }
}

/// A thread count given on the command line: 0 is an error, more than the
/// machine's cores a warning (the threads then share cores and run slower).
pub fn check_threads(flag: &str, n: Option<usize>) -> Result<(), String> {
    match n {
        Some(0) => Err(format!("{flag} 0: expected at least 1 thread")),
        Some(n) if n > cores() => {
            eprintln!(
                "warning: {flag} {n} is more than the {} cores of this machine: the threads share cores and the run is slower",
                cores()
            );
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Writes a line to standard output; a reader that has gone away (`sph schemes |
/// head -1`) ends the program quietly with 141 (128 + SIGPIPE), as a Unix tool does.
pub fn say(line: std::fmt::Arguments) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(line).and_then(|_| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
    }
}

/// `println!` through [`say`].
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => { $crate::common::say(format_args!($($t)*)) };
}

/// The schemes asked for, or every preset; and whether they were asked for (a
/// named scheme that does not apply is an error, a default one is skipped).
pub fn scheme_names(asked: &[String]) -> (Vec<String>, bool) {
    if asked.is_empty() {
        let all = crate::presets::PRESETS
            .iter()
            .map(|(n, _)| n.to_string())
            .collect();
        (all, false)
    } else {
        (asked.to_vec(), true)
    }
}
