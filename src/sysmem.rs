//! The memory the machine has free, for refusing a case before allocating it: Linux's
//! `MemAvailable` (`/proc/meminfo`), or 64 GiB where that cannot be read.

/// Bytes of memory free for a new allocation.
pub fn memory_available_bytes() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| parse_mem_available(&s))
        .unwrap_or(64 << 30)
}

/// `MemAvailable:  123456 kB` of a `/proc/meminfo` text, in bytes.
fn parse_mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_mem_available() {
        let s = "MemTotal:       16000000 kB\nMemFree:  100 kB\nMemAvailable:   8000000 kB\n";
        assert_eq!(super::parse_mem_available(s), Some(8_192_000_000));
        assert_eq!(super::parse_mem_available("MemTotal: 1 kB\n"), None);
        assert!(super::memory_available_bytes() > 0);
    }
}
