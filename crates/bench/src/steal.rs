//! CPU time the host of a virtual machine took from it ("steal", the eighth
//! field of the `cpu` line of `/proc/stat`, Linux), for the benchmark: a
//! timing during which the host ran other guests on this machine's cores measures
//! the host's load as much as the code.

/// Clock ticks per second of `/proc/stat` (`USER_HZ`, 100 on Linux builds for
/// every architecture this workspace targets).
const TICKS_PER_SECOND: f64 = 100.0;

/// Seconds of CPU time stolen from all of this machine's CPUs since boot (`None`
/// where `/proc/stat` is absent or has no steal field).
pub fn stolen_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/stat").ok()?;
    parse_steal(&s).map(|t| t as f64 / TICKS_PER_SECOND)
}

/// The steal ticks of the aggregate `cpu` line of a `/proc/stat` text.
fn parse_steal(stat: &str) -> Option<u64> {
    let line = stat.lines().find(|l| l.starts_with("cpu "))?;
    line.split_whitespace().nth(8)?.parse().ok()
}

/// The share of `threads × seconds` of wall time that the host took, from the
/// stolen seconds before and after a timing: 0 on bare metal, clamped to [0, 1].
pub fn fraction(before: f64, after: f64, threads: usize, seconds: f64) -> f64 {
    let wall = threads.max(1) as f64 * seconds;
    if wall > 0.0 {
        ((after - before) / wall).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_steal_field_is_the_eighth_number_of_the_cpu_line() {
        let stat = "cpu  4669946 0 242588 1730671 4579 0 1016 161195 0 0\n\
                    cpu0 2290906 0 118323 913048 1321 0 157 81185 0 0\n";
        assert_eq!(parse_steal(stat), Some(161195));
        assert_eq!(parse_steal("cpu  1 2 3 4\n"), None);
        assert_eq!(parse_steal("intr 5\n"), None);
    }

    #[test]
    fn the_fraction_is_per_timed_thread() {
        // 1.5 s stolen during 1 s on two threads: three quarters of their time.
        approx::assert_relative_eq!(fraction(10.0, 11.5, 2, 1.0), 0.75);
        assert_eq!(fraction(10.0, 9.0, 1, 1.0), 0.0);
        assert_eq!(fraction(0.0, 5.0, 1, 1.0), 1.0);
        assert_eq!(fraction(0.0, 5.0, 1, 0.0), 0.0);
    }
}
