//! Resident memory of this process, read from `/proc/self` (Linux), for the
//! benchmark's bytes-per-particle figure.

/// The process's resident size in bytes.
pub fn resident() -> Option<u64> {
    status_bytes("VmRSS:")
}

/// Resets the process's resident high-water mark to its current resident size
/// (`/proc/self/clear_refs`, value 5). Where the reset is refused, the mark keeps
/// an earlier, larger peak, and a figure taken from it is an upper bound.
pub fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's anonymous resident memory in bytes (heap and stacks: the data,
/// without the pages of the executable and of shared libraries that `resident`
/// also counts).
pub fn anonymous() -> Option<u64> {
    status_bytes("RssAnon:")
}

/// The process's resident high-water mark in bytes.
pub fn peak() -> Option<u64> {
    status_bytes("VmHWM:")
}

/// A `kB` line of `/proc/self/status`, in bytes.
fn status_bytes(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line[key.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    #[test]
    fn peak_grows_with_a_touched_allocation() {
        super::reset_peak();
        let (Some(base), Some(_)) = (super::resident(), super::peak()) else {
            return; // not Linux
        };
        // black_box: the allocation and its writes must not be optimised away.
        let v = std::hint::black_box(vec![1u8; 64 << 20]);
        let p = super::peak().unwrap();
        assert!(p >= base + (60 << 20), "peak {p} base {base}");
        assert_eq!(std::hint::black_box(&v)[v.len() - 1], 1);
    }
}
