//! What the machine gives this process: the memory the default budgets
//! (`--max-inflight-bytes`, `--cache-bytes`) are shares of, so that a
//! service in a 2 GiB container does not admit 8 GiB of work.

/// Bytes of memory this process may use: the least of its cgroup's limit
/// (v2 `memory.max`, or v1 `memory.limit_in_bytes`) and the physical
/// memory (`MemTotal`); 8 GiB where none can be read.
pub fn memory_bytes() -> u64 {
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let limits = [
        read("/sys/fs/cgroup/memory.max").and_then(|s| cgroup_limit(&s)),
        read("/sys/fs/cgroup/memory/memory.limit_in_bytes").and_then(|s| cgroup_limit(&s)),
        read("/proc/meminfo").and_then(|s| mem_total(&s)),
    ];
    limits.into_iter().flatten().min().unwrap_or(8 << 30)
}

/// A cgroup's memory limit: `max` (v2) or a value near 2^63 (v1's
/// "unlimited") is none.
fn cgroup_limit(text: &str) -> Option<u64> {
    let t = text.trim();
    if t == "max" {
        return None;
    }
    t.parse::<u64>().ok().filter(|&b| b < 1 << 60)
}

/// `MemTotal` of /proc/meminfo, in bytes.
fn mem_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_read_from_cgroups_and_meminfo() {
        assert_eq!(cgroup_limit("max\n"), None);
        assert_eq!(cgroup_limit("2147483648\n"), Some(2 << 30));
        assert_eq!(cgroup_limit("9223372036854771712\n"), None);
        assert_eq!(
            mem_total("MemTotal:       24576000 kB\nMemFree: 1 kB\n"),
            Some(24_576_000 * 1024)
        );
        let here = memory_bytes();
        assert!(here >= 64 << 20, "{here}");
    }
}
