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

/// Builds timed per system: the first, what loading a model costs, and two rebuilds, what
/// an edit costs once the allocator has warmed up (Embree keeps its memory pooled between
/// scenes; a build through the system allocator gets fresh pages each time).
pub const BUILDS: usize = 3;

/// Build times in ms: the first build, and the median of the rebuilds after it.
#[derive(Clone, Copy, Debug)]
pub struct BuildTimes {
    pub first_ms: f64,
    pub rebuild_ms: Option<f64>,
}

/// Runs `build` `builds` times (at least once) and returns the last result with the times.
/// Each earlier result is dropped before the next build starts, outside the timing.
pub fn timed_builds<R>(builds: usize, mut build: impl FnMut() -> R) -> (R, BuildTimes) {
    let (mut last, first_ms) = time_ms(&mut build);
    let mut rebuilds = Vec::with_capacity(builds.saturating_sub(1));
    for _ in 1..builds {
        drop(last);
        let (result, ms) = time_ms(&mut build);
        rebuilds.push(ms);
        last = result;
    }
    rebuilds.sort_by(f64::total_cmp);
    let rebuild_ms = (!rebuilds.is_empty()).then(|| rebuilds[rebuilds.len() / 2]);
    (
        last,
        BuildTimes {
            first_ms,
            rebuild_ms,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timed_builds_keep_the_last_result_the_first_time_and_the_rebuilds_median() {
        let mut n = 0;
        let (last, times) = timed_builds(4, || {
            n += 1;
            let ms = [20, 1, 30, 1][n - 1];
            std::thread::sleep(std::time::Duration::from_millis(ms));
            n
        });
        assert_eq!(last, 4);
        assert!(times.first_ms >= 20.0, "{times:?}");
        // Rebuilds of about 1, 30 and 1 ms: the median is a short one.
        assert!(times.rebuild_ms.is_some_and(|ms| ms < 25.0), "{times:?}");
        let (one, times) = timed_builds(1, || 7);
        assert_eq!((one, times.rebuild_ms), (7, None));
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
