//! Facts about the machine and build, printed before any measurement so numbers can be
//! compared across machines.

use std::fmt::Write as _;
use std::time::{SystemTime, UNIX_EPOCH};

/// What was measured on.
#[derive(Clone, Debug)]
pub struct MachineFacts {
    /// CPU model name from `/proc/cpuinfo`.
    pub cpu_model: String,
    /// Logical processors listed in `/proc/cpuinfo`.
    pub logical_cpus: usize,
    /// Threads this process may use.
    pub available_parallelism: usize,
    /// `MemTotal` from `/proc/meminfo`.
    pub memory: String,
    /// Kernel release.
    pub kernel: String,
    /// UTC date and time of the run.
    pub date_utc: String,
    /// Release or debug build, and the SIMD level compiled for.
    pub build: String,
    /// `git describe` of the working tree, if available.
    pub git: String,
}

impl MachineFacts {
    /// Collects the facts (best effort: missing files give `unknown`).
    pub fn collect() -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let field = |text: &str, name: &str| {
            text.lines()
                .find(|l| l.starts_with(name))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        };
        let cpu_model = field(&cpuinfo, "model name").unwrap_or_else(|| "unknown".into());
        let logical_cpus = cpuinfo
            .lines()
            .filter(|l| l.starts_with("processor"))
            .count();
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
        let memory = field(&meminfo, "MemTotal").unwrap_or_else(|| "unknown".into());
        let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease")
            .map(|s| s.trim().to_string())
            .unwrap_or_else(|_| "unknown".into());
        let available_parallelism = std::thread::available_parallelism().map_or(1, |n| n.get());
        let profile = if cfg!(debug_assertions) {
            "DEBUG (numbers are meaningless; use --release)"
        } else {
            "release"
        };
        let simd = if cfg!(target_feature = "avx512f") {
            "avx512f"
        } else if cfg!(target_feature = "avx2") {
            "avx2"
        } else if cfg!(target_feature = "sse4.1") {
            "sse4.1"
        } else {
            "sse2 (default x86-64 target)"
        };
        let git = std::process::Command::new("git")
            .args(["describe", "--always", "--dirty"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_else(|| "unknown".into());
        Self {
            cpu_model,
            logical_cpus,
            available_parallelism,
            memory,
            kernel,
            date_utc: utc_now(),
            build: format!("{profile}, compiled for {simd}"),
            git,
        }
    }

    /// Lines for the report header.
    pub fn describe(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "date (UTC):  {}", self.date_utc);
        let _ = writeln!(out, "cpu:         {}", self.cpu_model);
        let _ = writeln!(
            out,
            "cores:       {} logical ({} available to this process); queries run on 1 thread",
            self.logical_cpus, self.available_parallelism
        );
        let _ = writeln!(out, "memory:      {}", self.memory);
        let _ = writeln!(out, "kernel:      {}", self.kernel);
        let _ = writeln!(out, "build:       {}", self.build);
        let _ = writeln!(out, "git:         {}", self.git);
        out
    }
}

/// Memory latency: nanoseconds per dependent load of a walk over a random cyclic permutation
/// (Sattolo's algorithm) of `bytes / 8` indices, `steps` loads.
pub fn pointer_chase_ns(bytes: usize, steps: usize) -> f64 {
    let n = (bytes / 8).max(2);
    let mut next: Vec<usize> = (0..n).collect();
    let mut rng = crate::rng::Rng::new(0x0063_6861_7365);
    for i in (1..n).rev() {
        let j = (rng.next_u64() % i as u64) as usize;
        next.swap(i, j);
    }
    let mut k = 0usize;
    for _ in 0..steps.min(n) / 4 {
        k = next[k]; // warm the TLB and caches a little
    }
    let start = std::time::Instant::now();
    for _ in 0..steps {
        k = next[k];
    }
    let elapsed = start.elapsed();
    std::hint::black_box(k);
    elapsed.as_secs_f64() * 1e9 / steps.max(1) as f64
}

/// `YYYY-MM-DD HH:MM:SS` in UTC from the system clock.
fn utc_now() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rest) = (secs / 86_400, secs % 86_400);
    let (y, m, d) = civil_from_days(days as i64);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}",
        rest / 3600,
        rest / 60 % 60,
        rest % 60
    )
}

/// Proleptic Gregorian date of a day count since 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::civil_from_days;

    #[test]
    fn dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(19_723), (2024, 1, 1));
        assert_eq!(civil_from_days(19_782), (2024, 2, 29));
    }
}
