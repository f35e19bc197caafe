//! `profile`: the cursor streams of the `cursor` scenario, picked once each with nothing else
//! in the process worth counting, for instruction counts that do not depend on the host's
//! noise:
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='pickcube_bench::profile::pick_steps' \
//!     target/release/pickcube-bench profile --sizes 1M --queries 5000 --streams cursor_path
//! ```
//!
//! (the binary's symbols carry its crate name, `pickcube_bench`). Per size and stream: a
//! warm-up over 200 steps from another seed on separate cursors, then [`pick_steps`] over the
//! stream on fresh cursors. Prints the mean time per pick (a rough figure: one loop, no
//! percentiles; use `cursor` for timings) and the cursors' statistics. No oracle checks: the
//! `cursor` scenario checks the same streams. `--fresh` turns the coherence cache off;
//! `--filter` and `--shape` change the request (`--filter face --shape sphere` is the
//! anchors' nearest-face question); `--raycast` makes the ray steps raycasts (the first
//! surface hit alone, Embree's `rtcIntersect1` question).

use std::hint::black_box;
use std::time::Instant;

use pickcube::{Cursor, EntityFilter, PickRequest, Snapshot};

use crate::cli::Options;
use crate::cursor::{
    PICK_DISTANCE_FRACTION, Step, Stream, cursors, total_stats, warm, warm_up_steps,
};
use crate::report::Record;
use crate::scaling::build_scene;
use crate::torus::{BumpyTorus, TorusMesh};

/// Picks every step with the cursors (one per hand): the loop to collect in a profiler.
#[inline(never)]
pub fn pick_steps(
    steps: &[Step],
    cursors: &mut [Cursor],
    snapshot: &Snapshot,
    raycast: bool,
) -> usize {
    let mut hits = 0;
    for s in steps {
        let hit = match s {
            Step::Ray(hand, ray) if raycast => {
                cursors[*hand].raycast(snapshot, ray).expect("valid ray")
            }
            _ => s.pick(cursors, snapshot),
        };
        if black_box(hit).is_some() {
            hits += 1;
        }
    }
    hits
}

/// Runs the scenario; prints one line per size and stream, returns no records.
pub fn run(options: &Options) -> Vec<Record> {
    let torus = BumpyTorus::BENCH;
    let sizes = options.sizes.clone().unwrap_or_else(|| vec![1_000_000]);
    let queries = options
        .queries
        .unwrap_or(if options.quick { 2_000 } else { 20_000 });
    let streams: Vec<Stream> = Stream::ALL
        .into_iter()
        .filter(|s| {
            options
                .streams
                .as_ref()
                .is_none_or(|names| names.iter().any(|n| n == s.name()))
        })
        .collect();
    println!(
        "profile: bumpy torus, pick distance {}% of the diagonal, {queries} picks per stream, \
         cache {}, filter {}, shape {:?}{}; collect `pickcube_bench::profile::pick_steps`",
        PICK_DISTANCE_FRACTION * 100.0,
        if options.fresh { "off" } else { "on" },
        match options.filter {
            None => "all kinds",
            Some(f) if f == EntityFilter::VERTEX => "vertex",
            Some(f) if f == EntityFilter::EDGE => "edge",
            Some(_) => "face",
        },
        options.shape.unwrap_or_default(),
        if options.raycast {
            ", rays as raycasts"
        } else {
            ""
        },
    );
    for &size in &sizes {
        let mesh = TorusMesh::with_triangles(&torus, size);
        let pd = PICK_DISTANCE_FRACTION * mesh.diagonal();
        let built = build_scene(&mesh);
        let snapshot = &*built.snapshot;
        let request = PickRequest {
            pick_distance: pd,
            filter: options.filter.unwrap_or(EntityFilter::ALL),
            shape: options.shape.unwrap_or_default(),
            ..PickRequest::default()
        };
        for &stream in &streams {
            let steps = stream.generate(&torus, queries, pd, 0);
            // Not through `pick_steps`, so a profiler collecting it skips the warm-up.
            let warm_up = warm_up_steps(stream, &torus, pd);
            warm(snapshot, &request, stream, &warm_up, !options.fresh);
            let mut cs = cursors(&request, stream.hands(), !options.fresh);
            let start = Instant::now();
            let hits = pick_steps(&steps, &mut cs, snapshot, options.raycast);
            let mean_us = start.elapsed().as_secs_f64() * 1e6 / steps.len().max(1) as f64;
            let stats = total_stats(&cs);
            let picks = stats.picks.max(1) as f64;
            println!(
                "{:<15} {:>8} triangles: {mean_us:.3} µs per pick, {hits} hits; per pick {:.1} \
                 nodes, {:.2} exact computations, {:.1}% cache hits",
                stream.name(),
                mesh.triangle_count(),
                stats.nodes_visited as f64 / picks,
                stats.exact_computations as f64 / picks,
                100.0 * stats.cache_hits as f64 / picks
            );
        }
    }
    Vec::new()
}
