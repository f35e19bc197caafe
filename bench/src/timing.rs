//! Per-query timing and its statistics.
//!
//! Each query is timed on its own with [`Instant`] (so p50 and p99 include the clock's own
//! overhead of a few tens of nanoseconds); the mean is the wall time of the whole batch divided
//! by the number of queries.

use std::time::{Duration, Instant};

/// Latency statistics of one batch, in microseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LatencyStats {
    /// Queries in the batch.
    pub count: usize,
    /// Batch wall time / count.
    pub mean_us: f64,
    /// Median of the per-query times.
    pub p50_us: f64,
    /// 99th percentile (nearest rank) of the per-query times.
    pub p99_us: f64,
    /// Slowest query.
    pub max_us: f64,
}

/// Runs `query` on every item, timing each one and the whole batch.
pub fn time_each<T>(items: &[T], mut query: impl FnMut(&T)) -> LatencyStats {
    let mut each = Vec::with_capacity(items.len());
    let batch = Instant::now();
    for item in items {
        let start = Instant::now();
        query(item);
        each.push(start.elapsed());
    }
    let total = batch.elapsed();
    summarize(total, &mut each)
}

/// Like [`time_each`], where `query` also returns a class `< classes` for each item (e.g. the
/// kind of entity picked); returns the batch statistics and statistics per class (whose mean
/// is the mean of the per-query times, since a class has no batch wall time of its own).
pub fn time_each_classified<T>(
    items: &[T],
    classes: usize,
    mut query: impl FnMut(&T) -> usize,
) -> (LatencyStats, Vec<LatencyStats>) {
    let mut each = Vec::with_capacity(items.len());
    let mut by_class: Vec<Vec<Duration>> = vec![Vec::new(); classes];
    let batch = Instant::now();
    for item in items {
        let start = Instant::now();
        let class = query(item);
        let elapsed = start.elapsed();
        each.push(elapsed);
        by_class[class].push(elapsed);
    }
    let total = batch.elapsed();
    let per_class = by_class
        .iter_mut()
        .map(|times| {
            let sum: Duration = times.iter().sum();
            summarize(sum, times)
        })
        .collect();
    (summarize(total, &mut each), per_class)
}

/// Statistics from a batch's wall time and its per-query times (sorted in place).
pub fn summarize(total: Duration, each: &mut [Duration]) -> LatencyStats {
    if each.is_empty() {
        return LatencyStats::default();
    }
    each.sort_unstable();
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    LatencyStats {
        count: each.len(),
        mean_us: us(total) / each.len() as f64,
        p50_us: us(percentile(each, 0.50)),
        p99_us: us(percentile(each, 0.99)),
        max_us: us(*each.last().expect("non-empty")),
    }
}

/// Nearest-rank percentile of sorted values.
pub fn percentile<T: Copy>(sorted: &[T], p: f64) -> T {
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// Runs `f` once and returns its result and wall time in milliseconds.
pub fn time_ms<R>(f: impl FnOnce() -> R) -> (R, f64) {
    let start = Instant::now();
    let result = f();
    (result, start.elapsed().as_secs_f64() * 1e3)
}

/// Builds timed for a build-time figure: one build varies by several percent on this host.
pub const BUILDS: usize = 3;

/// Runs `build` `builds` times (at least once) and returns the last result with the median
/// time in ms. Each earlier result is dropped before the next build starts, outside the
/// timing, so every build starts from the same heap.
pub fn median_build_ms<R>(builds: usize, mut build: impl FnMut() -> R) -> (R, f64) {
    let mut times = Vec::with_capacity(builds.max(1));
    let mut last = None;
    for _ in 0..builds.max(1) {
        drop(last.take());
        let (result, ms) = time_ms(&mut build);
        times.push(ms);
        last = Some(result);
    }
    times.sort_by(f64::total_cmp);
    (last.expect("at least one build"), times[times.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_build_returns_the_last_result_and_the_middle_time() {
        let mut n = 0;
        let (last, ms) = median_build_ms(3, || {
            n += 1;
            std::thread::sleep(std::time::Duration::from_millis(if n == 2 {
                30
            } else {
                1
            }));
            n
        });
        assert_eq!(last, 3);
        // The times are about 1, 30 and 1 ms: the median is one of the short ones.
        assert!(ms < 25.0, "{ms}");
        assert_eq!(median_build_ms(0, || 7).0, 7);
    }

    #[test]
    fn nearest_rank() {
        let v: Vec<u32> = (1..=100).collect();
        assert_eq!(percentile(&v, 0.5), 50);
        assert_eq!(percentile(&v, 0.99), 99);
        assert_eq!(percentile(&v, 1.0), 100);
        assert_eq!(percentile(&[7], 0.99), 7);
    }
}
