//! `pickcube-bench cursor`: picks along coherent cursor streams through `pickcube::Cursor`, with
//! the coherence cache on (`Cursor::new`) and off (`CursorOptions { coherence: false, .. }`) in
//! the same run, on the bumpy torus at growing sizes.
//!
//! Before anything is timed, every step of every stream is picked with the cache and without
//! it, and the two results must be identical (`Option<Hit>` equality: same entity, point,
//! normal, distance, bit for bit); a sample of steps is compared with `pickcube::oracle`.

use std::hint::black_box;

use glam::DVec3;
use pickcube::{Cursor, CursorOptions, CursorStats, Hit, PickRequest, Ray, Snapshot, oracle};

use crate::cli::Options;
use crate::report::{Record, Value};
use crate::scaling::build_scene;
use crate::streams;
use crate::timing::{self, LatencyStats};
use crate::torus::{BumpyTorus, TorusMesh};
use crate::verify;

/// Pick distance as a fraction of the bounding-box diagonal.
pub const PICK_DISTANCE_FRACTION: f64 = 0.005;
/// A teleport every this many steps in the `teleport` stream.
pub const TELEPORT_EVERY: usize = 30;
/// Step of each VR hand per 90 Hz frame, in pick distances (a hand moving 30 pick distances
/// per second, e.g. 30 cm/s with a 1 cm pick distance).
pub const HAND_STEP: f64 = 1.0 / 3.0;
/// Step of the 1 kHz haptic stylus, in pick distances (10 pick distances per second).
pub const HAPTIC_STEP: f64 = 0.01;

/// The streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stream {
    /// One cursor walking 0.25·pd per step along the surface.
    CursorPath,
    /// Two hands, each its own cursor and path, picks alternating.
    TwoHands,
    /// A 1 kHz haptic stylus: 0.01·pd per step.
    Haptic,
    /// The cursor path with a jump to a random surface point every 30 steps.
    Teleport,
    /// Hovering in empty space (inside the torus hole), moving 0.25·pd per step.
    Hover,
    /// Rays from a fixed eye along a coherent mouse path (`Cursor::pick_ray`).
    Rays,
}

impl Stream {
    pub(crate) const ALL: [Stream; 6] = [
        Stream::CursorPath,
        Stream::TwoHands,
        Stream::Haptic,
        Stream::Teleport,
        Stream::Hover,
        Stream::Rays,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            Stream::CursorPath => "cursor_path",
            Stream::TwoHands => "two_hands_90hz",
            Stream::Haptic => "haptic_1khz",
            Stream::Teleport => "teleport_30",
            Stream::Hover => "hover_empty",
            Stream::Rays => "ray_path",
        }
    }

    pub(crate) fn hands(self) -> usize {
        if self == Stream::TwoHands { 2 } else { 1 }
    }

    fn seed(self) -> u64 {
        0x6375_7273_0000
            + match self {
                Stream::CursorPath => 1,
                Stream::TwoHands => 2,
                Stream::Haptic => 3,
                Stream::Teleport => 4,
                Stream::Hover => 5,
                Stream::Rays => 6,
            }
    }

    pub(crate) fn generate(
        self,
        torus: &BumpyTorus,
        count: usize,
        pd: f64,
        seed_offset: u64,
    ) -> Vec<Step> {
        let seed = self.seed() + seed_offset;
        let points = |v: Vec<DVec3>| v.into_iter().map(|p| Step::Point(0, p)).collect();
        match self {
            Stream::CursorPath => points(streams::surface_walk(torus, count, pd, 0.25, None, seed)),
            Stream::Haptic => points(streams::surface_walk(
                torus,
                count,
                pd,
                HAPTIC_STEP,
                None,
                seed,
            )),
            Stream::Teleport => points(streams::surface_walk(
                torus,
                count,
                pd,
                0.25,
                Some(TELEPORT_EVERY),
                seed,
            )),
            Stream::Hover => points(streams::hover_in_hole(count, pd, seed)),
            Stream::TwoHands => {
                let half = count.div_ceil(2);
                let left = streams::surface_walk(torus, half, pd, HAND_STEP, None, seed);
                let right = streams::surface_walk(torus, half, pd, HAND_STEP, None, seed + 0x100);
                left.into_iter()
                    .zip(right)
                    .flat_map(|(l, r)| [Step::Point(0, l), Step::Point(1, r)])
                    .take(count)
                    .collect()
            }
            Stream::Rays => {
                let path = streams::surface_walk(torus, count, pd, 0.25, None, seed);
                streams::rays_through(&path)
                    .into_iter()
                    .map(|r| Step::Ray(0, r))
                    .collect()
            }
        }
    }

    /// Steps timed separately (the teleports).
    fn marked(self, i: usize) -> bool {
        self == Stream::Teleport && i > 0 && i.is_multiple_of(TELEPORT_EVERY)
    }
}

/// One pick of a stream: by which cursor (hand), at a point or along a ray.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Step {
    Point(usize, DVec3),
    Ray(usize, Ray),
}

impl Step {
    pub(crate) fn pick(&self, cursors: &mut [Cursor], snapshot: &Snapshot) -> Option<Hit> {
        match *self {
            Step::Point(hand, p) => cursors[hand].pick(snapshot, p).expect("valid pick"),
            Step::Ray(hand, ref r) => cursors[hand].pick_ray(snapshot, r).expect("valid ray"),
        }
    }

    fn oracle(&self, snapshot: &Snapshot, request: &PickRequest) -> Option<Hit> {
        match *self {
            Step::Point(_, p) => oracle::pick(snapshot, request, p).expect("valid pick"),
            Step::Ray(_, ref r) => oracle::pick_ray(snapshot, request, r).expect("valid ray"),
        }
    }
}

fn brief(hit: &Option<Hit>) -> String {
    match hit {
        None => "none".into(),
        Some(h) => format!(
            "{:?} {} (triangle {}) at {:.9}",
            h.kind, h.element, h.triangle as i64, h.distance
        ),
    }
}

pub(crate) fn cursors(request: &PickRequest, hands: usize, coherence: bool) -> Vec<Cursor> {
    (0..hands)
        .map(|_| {
            Cursor::with_options(
                *request,
                CursorOptions {
                    coherence,
                    ..CursorOptions::default()
                },
            )
            .expect("valid cursor settings")
        })
        .collect()
}

pub(crate) fn total_stats(cursors: &[Cursor]) -> CursorStats {
    cursors.iter().fold(CursorStats::default(), |a, c| {
        let s = c.stats();
        CursorStats {
            picks: a.picks + s.picks,
            cache_hits: a.cache_hits + s.cache_hits,
            exact_computations: a.exact_computations + s.exact_computations,
            nodes_visited: a.nodes_visited + s.nodes_visited,
        }
    })
}

/// Every step's result through fresh cursors.
fn results(
    snapshot: &Snapshot,
    request: &PickRequest,
    stream: Stream,
    steps: &[Step],
    coherence: bool,
) -> Vec<Option<Hit>> {
    let mut cs = cursors(request, stream.hands(), coherence);
    steps.iter().map(|s| s.pick(&mut cs, snapshot)).collect()
}

/// A stream's warm-up steps: 200 from the warm-up seed, not among the measured ones.
pub(crate) fn warm_up_steps(stream: Stream, torus: &BumpyTorus, pd: f64) -> Vec<Step> {
    stream.generate(torus, 200, pd, streams::seeds::WARM_UP)
}

/// Picks the warm-up steps with cursors of their own, then drops them: the mesh and the code
/// are in the CPU caches, and the measured cursors still start with empty coherence caches.
pub(crate) fn warm(
    snapshot: &Snapshot,
    request: &PickRequest,
    stream: Stream,
    steps: &[Step],
    coherence: bool,
) {
    let mut cs = cursors(request, stream.hands(), coherence);
    for s in steps {
        black_box(s.pick(&mut cs, snapshot));
    }
}

/// One timed run through fresh cursors: statistics of all steps, of the marked steps, and
/// the cursors' counters.
fn timed(
    snapshot: &Snapshot,
    request: &PickRequest,
    stream: Stream,
    steps: &[Step],
    warm_up: &[Step],
    coherence: bool,
) -> (LatencyStats, LatencyStats, CursorStats) {
    warm(snapshot, request, stream, warm_up, coherence);
    let mut cs = cursors(request, stream.hands(), coherence);
    let indexed: Vec<(usize, Step)> = steps.iter().copied().enumerate().collect();
    let (all, classes) = timing::time_each_classified(&indexed, 2, |(i, s)| {
        black_box(s.pick(&mut cs, snapshot));
        usize::from(stream.marked(*i))
    });
    (all, classes[1], total_stats(&cs))
}

/// Run parameters.
struct Plan {
    sizes: Vec<usize>,
    queries: usize,
    checks: Option<usize>,
}

impl Plan {
    fn new(options: &Options) -> Self {
        let (sizes, queries) = if options.quick {
            (vec![10_000, 100_000, 1_000_000, 4_000_000], 2_000)
        } else {
            (vec![10_000, 100_000, 1_000_000, 4_000_000], 20_000)
        };
        Self {
            sizes: options.sizes.clone().unwrap_or(sizes),
            queries: options.queries.unwrap_or(queries),
            checks: options.checks,
        }
    }

    /// Steps per stream compared with the oracle.
    fn oracle_checks(&self, triangles: usize, quick: bool) -> usize {
        if let Some(c) = self.checks {
            return c.min(self.queries);
        }
        let count = match (triangles, quick) {
            (0..=20_000, false) => 2_000,
            (0..=20_000, true) => 300,
            (0..=200_000, false) => 200,
            (0..=200_000, true) => 60,
            (0..=2_000_000, false) => 30,
            (0..=2_000_000, true) => 8,
            (_, false) => 12,
            (_, true) => 4,
        };
        count.min(self.queries)
    }
}

fn extra_number(record: &Record, key: &str) -> Option<f64> {
    record.extra.iter().find_map(|(k, v)| match v {
        Value::Number(x) if k == key => Some(*x),
        _ => None,
    })
}

fn extra_bool(record: &Record, key: &str) -> Option<bool> {
    record.extra.iter().find_map(|(k, v)| match v {
        Value::Bool(b) if k == key => Some(*b),
        _ => None,
    })
}

/// The table of this scenario: the common columns plus cache, exact computations per pick and
/// cache hit rate, then the large/small cost ratio per stream with the cache.
pub fn table(records: &[Record]) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<15} {:>9} {:<5} {:>8} {:>8} {:>8} {:>9} {:>8} {:>8} {:>9} {:>13}",
        "stream",
        "triangles",
        "cache",
        "mean µs",
        "p50 µs",
        "p99 µs",
        "exact/pick",
        "hit rate",
        "build ms",
        "bytes/tri",
        "mismatches"
    );
    for r in records {
        let mismatches = match (r.mismatches, r.checked) {
            (Some(m), Some(c)) => format!("{m}/{c}"),
            _ => "-".into(),
        };
        let cache = extra_bool(r, "cache").unwrap_or(false);
        let _ = writeln!(
            out,
            "{:<15} {:>9} {:<5} {:>8.3} {:>8.3} {:>8.3} {:>10.2} {:>7.1}% {:>8.1} {:>9.1} {:>13}",
            r.scenario,
            r.triangles,
            if cache { "on" } else { "off" },
            r.mean_us,
            r.p50_us,
            r.p99_us,
            extra_number(r, "exact_per_pick").unwrap_or(f64::NAN),
            100.0 * extra_number(r, "cache_hit_rate").unwrap_or(f64::NAN),
            r.build_ms,
            r.bytes_per_triangle,
            mismatches
        );
    }
    let (Some(small), Some(large)) = (
        records.iter().map(|r| r.triangles).min(),
        records.iter().map(|r| r.triangles).max(),
    ) else {
        return out;
    };
    if small == large {
        return out;
    }
    let _ = writeln!(
        out,
        "\ncost ratio {large}/{small} triangles (mean per pick), and exact computations with the \
         cache / without:"
    );
    for stream in Stream::ALL {
        let find = |size: usize, cache: bool| {
            records.iter().find(|r| {
                r.scenario == stream.name()
                    && r.triangles == size
                    && extra_bool(r, "cache") == Some(cache)
            })
        };
        let (Some(on_s), Some(on_l), Some(off_s), Some(off_l)) = (
            find(small, true),
            find(large, true),
            find(small, false),
            find(large, false),
        ) else {
            continue;
        };
        let exact = |on: &Record, off: &Record| {
            extra_number(on, "exact_per_pick").unwrap_or(f64::NAN)
                / extra_number(off, "exact_per_pick").unwrap_or(f64::NAN)
        };
        let _ = writeln!(
            out,
            "  {:<15} cache on {:>5.2}  cache off {:>5.2}   exact on/off: {:>5.1}% at {small}, {:>5.1}% at {large}",
            stream.name(),
            on_l.mean_us / on_s.mean_us,
            off_l.mean_us / off_s.mean_us,
            100.0 * exact(on_s, off_s),
            100.0 * exact(on_l, off_l),
        );
    }
    out
}

/// Runs the scenario; prints progress and details, returns the records.
pub fn run(options: &Options) -> Vec<Record> {
    let plan = Plan::new(options);
    let torus = BumpyTorus::BENCH;
    println!(
        "cursor: bumpy torus, pick cube (axis-aligned), filter ALL, priority TOPOLOGY, pick \
         distance pd = {}% of the bbox diagonal; pickcube::Cursor with the coherence cache on \
         and off",
        PICK_DISTANCE_FRACTION * 100.0
    );
    println!(
        "        {} picks per stream; streams: cursor_path (0.25·pd/step), two_hands_90hz (two \
         cursors, alternating, {:.2}·pd/step each), haptic_1khz ({}·pd/step), teleport_30 \
         (cursor path, jump every {TELEPORT_EVERY}), hover_empty (inside the hole, 0.25·pd/step), \
         ray_path (rays from the eye along a 0.25·pd/step path)",
        plan.queries, HAND_STEP, HAPTIC_STEP
    );
    println!();
    let mut records = Vec::new();
    let mut details = Vec::new();
    for &size in &plan.sizes {
        let mesh = TorusMesh::with_triangles(&torus, size);
        let triangles = mesh.triangle_count();
        let pd = PICK_DISTANCE_FRACTION * mesh.diagonal();
        let built = build_scene(&mesh);
        println!(
            "{triangles} triangles: built in {:.1} ms, pick distance {pd:.6}; {}",
            built.build_ms, built.summary
        );
        let request = PickRequest {
            pick_distance: pd,
            ..PickRequest::default()
        };
        let snapshot = &*built.snapshot;
        let checks = plan.oracle_checks(triangles, options.quick);
        for stream in Stream::ALL {
            let steps = stream.generate(&torus, plan.queries, pd, 0);
            let warm_up = warm_up_steps(stream, &torus, pd);
            // Verification: all steps cached vs uncached, a sample vs the oracle.
            let ((uncached, cached, differ, bitwise, oracle_mismatches, checked), check_ms) =
                timing::time_ms(|| {
                    let uncached = results(snapshot, &request, stream, &steps, false);
                    let cached = results(snapshot, &request, stream, &steps, true);
                    let mut differ = 0;
                    let mut bitwise = 0;
                    for (i, (a, b)) in uncached.iter().zip(&cached).enumerate() {
                        if a != b {
                            bitwise += 1;
                        }
                        if !verify::same(a, b, pd) {
                            differ += 1;
                            if differ <= 3 {
                                let reference = steps[i].oracle(snapshot, &request);
                                let agrees = |h: &Option<Hit>| verify::same(h, &reference, pd);
                                println!(
                                    "        step {i} ({:?}): cached {} / uncached {} / oracle \
                                     {}; oracle agrees with cached: {}, with uncached: {}",
                                    steps[i],
                                    brief(b),
                                    brief(a),
                                    brief(&reference),
                                    agrees(b),
                                    agrees(a)
                                );
                            }
                        }
                    }
                    let n = steps.len();
                    let count = checks.min(n);
                    let mut oracle_mismatches = 0;
                    for k in 0..count {
                        let i = k * n / count;
                        let reference = steps[i].oracle(snapshot, &request);
                        if !verify::same(&uncached[i], &reference, pd) {
                            oracle_mismatches += 1;
                            if oracle_mismatches <= 3 {
                                println!(
                                    "        step {i}: pickcube {:?} / oracle {reference:?}",
                                    uncached[i]
                                );
                            }
                        }
                    }
                    (
                        uncached.len(),
                        cached.len(),
                        differ,
                        bitwise,
                        oracle_mismatches,
                        count,
                    )
                });
            println!(
                "    {:<15} check: cached vs uncached differ at {differ} of {uncached} steps \
                 ({bitwise} not bit-identical); oracle mismatches {oracle_mismatches}/{checked} \
                 ({:.1} s)",
                stream.name(),
                check_ms / 1e3
            );
            for coherence in [false, true] {
                let (stats, marked, counters) =
                    timed(snapshot, &request, stream, &steps, &warm_up, coherence);
                let picks = counters.picks.max(1) as f64;
                let exact_per_pick = counters.exact_computations as f64 / picks;
                let hit_rate = counters.cache_hits as f64 / picks;
                let nodes_per_pick = counters.nodes_visited as f64 / picks;
                let mut line = format!(
                    "{:<15} {:>8} cache {:<3}: {nodes_per_pick:.1} nodes, {exact_per_pick:.2} \
                     exact computations per pick, {:.1}% cache hits, max {:.1} µs",
                    stream.name(),
                    triangles,
                    if coherence { "on" } else { "off" },
                    100.0 * hit_rate,
                    stats.max_us
                );
                let mut extra = vec![
                    ("cache".to_string(), Value::Bool(coherence)),
                    (
                        "cursor".to_string(),
                        Value::Text(
                            if coherence {
                                "Cursor::new"
                            } else {
                                "CursorOptions { coherence: false }"
                            }
                            .into(),
                        ),
                    ),
                    ("exact_per_pick".to_string(), Value::Number(exact_per_pick)),
                    ("cache_hit_rate".to_string(), Value::Number(hit_rate)),
                    ("nodes_per_pick".to_string(), Value::Number(nodes_per_pick)),
                    ("hands".to_string(), Value::Number(stream.hands() as f64)),
                ];
                if marked.count > 0 {
                    line.push_str(&format!(
                        "; {} teleport steps: mean {:.3} µs, p99 {:.3} µs",
                        marked.count, marked.mean_us, marked.p99_us
                    ));
                    extra.push(("teleport_mean_us".into(), Value::Number(marked.mean_us)));
                    extra.push(("teleport_p99_us".into(), Value::Number(marked.p99_us)));
                }
                details.push(line);
                let (mismatches, checked_total) = if coherence {
                    (differ + oracle_mismatches, cached + checked)
                } else {
                    (oracle_mismatches, checked)
                };
                extra.push((
                    "differs_from_uncached".into(),
                    if coherence {
                        Value::Number(differ as f64)
                    } else {
                        Value::Null
                    },
                ));
                extra.push((
                    "not_bit_identical".into(),
                    if coherence {
                        Value::Number(bitwise as f64)
                    } else {
                        Value::Null
                    },
                ));
                extra.push(("oracle_checked".into(), Value::Number(checked as f64)));
                records.push(Record {
                    scenario: stream.name().into(),
                    system: "pickcube".into(),
                    triangles,
                    pick_distance: pd,
                    mean_us: stats.mean_us,
                    p50_us: stats.p50_us,
                    p99_us: stats.p99_us,
                    build_ms: built.build_ms,
                    bytes_per_triangle: built.bytes_per_triangle,
                    mismatches: Some(mismatches),
                    checked: Some(checked_total),
                    extra,
                });
            }
        }
        println!();
    }
    println!("details (counters from Cursor::stats() of the timed runs):");
    for line in &details {
        println!("  {line}");
    }
    println!();
    println!(
        "mismatches: cache on = steps where the cached result differs from the uncached one \
         (all steps; other entity or distance beyond 1e-5 relative) + oracle mismatches in the \
         sample; cache off = oracle mismatches"
    );
    println!();
    records
}
