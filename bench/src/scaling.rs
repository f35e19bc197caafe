//! `pickcube-bench scaling`: fresh picks (no coherence cache) on the bumpy torus at growing
//! sizes, three query streams, checked against the brute-force oracle, plus the paper's naive
//! `NearestPoint` scan as a baseline.
//!
//! Every pick goes through the stateless `pickcube::query::{pick, pick_ray}` with one
//! `QueryScratch`, so no cursor cache can leak into these numbers.

use std::hint::black_box;
use std::sync::Arc;

use glam::DAffine3;
use pickcube::query::{self, QueryScratch};
use pickcube::{EntityKind, Hit, MeshDesc, PickRequest, Positions, Scene, Snapshot, oracle};

use crate::cli::Options;
use crate::report::Record;
use crate::streams::{self, Queries, seeds};
use crate::timing::{self, LatencyStats};
use crate::torus::{BumpyTorus, TorusMesh};
use crate::verify;

/// Pick distance as a fraction of the bounding-box diagonal.
pub const PICK_DISTANCE_FRACTION: f64 = 0.005;

/// Run parameters.
#[derive(Clone, Debug)]
struct Plan {
    sizes: Vec<usize>,
    queries: usize,
    warm_up: usize,
    /// Sizes up to this many triangles also time the naive scan.
    naive_up_to: usize,
    /// Oracle checks per stream, when given on the command line.
    checks: Option<usize>,
}

impl Plan {
    fn new(options: &Options) -> Self {
        let (sizes, queries) = if options.quick {
            (vec![10_000, 100_000, 1_000_000], 2_000)
        } else {
            (vec![10_000, 100_000, 1_000_000, 4_000_000], 20_000)
        };
        Self {
            sizes: options.sizes.clone().unwrap_or(sizes),
            queries: options.queries.unwrap_or(queries),
            warm_up: 200,
            naive_up_to: 100_000,
            checks: options.checks,
        }
    }

    /// Queries per stream compared with the oracle at this size: all of them at 10k, a few
    /// hundred at 100k, a few dozen beyond (the oracle is linear in the scene size).
    fn oracle_checks(&self, triangles: usize, quick: bool) -> usize {
        if let Some(checks) = self.checks {
            return checks.min(self.queries);
        }
        let count = match (triangles, quick) {
            (0..=20_000, _) => usize::MAX,
            (0..=200_000, false) => 300,
            (0..=200_000, true) => 200,
            (0..=2_000_000, false) => 40,
            (0..=2_000_000, true) => 12,
            (_, false) => 24,
            (_, true) => 8,
        };
        count.min(self.queries)
    }
}

/// The three streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stream {
    NearSurface,
    CursorPath,
    Rays,
}

impl Stream {
    const ALL: [Stream; 3] = [Stream::NearSurface, Stream::CursorPath, Stream::Rays];

    fn name(self) -> &'static str {
        match self {
            Stream::NearSurface => "near_surface",
            Stream::CursorPath => "cursor_path",
            Stream::Rays => "ray",
        }
    }

    fn generate(self, torus: &BumpyTorus, count: usize, pd: f64, seed_offset: u64) -> Queries {
        match self {
            Stream::NearSurface => Queries::Points(streams::near_surface(
                torus,
                count,
                pd,
                seeds::NEAR_SURFACE + seed_offset,
            )),
            Stream::CursorPath => Queries::Points(streams::cursor_path(
                torus,
                count,
                pd,
                seeds::CURSOR_PATH + seed_offset,
            )),
            Stream::Rays => Queries::Rays(streams::surface_rays(
                torus,
                count,
                seeds::RAYS + seed_offset,
            )),
        }
    }
}

/// Result classes of a pick, for the details block.
const CLASSES: [&str; 5] = ["none", "vertex", "edge", "face", "interior"];

fn class_of(hit: &Option<Hit>) -> usize {
    match hit.map(|h| h.kind) {
        None => 0,
        Some(EntityKind::Vertex) => 1,
        Some(EntityKind::Edge) => 2,
        Some(EntityKind::Face) => 3,
        Some(EntityKind::Interior) => 4,
    }
}

/// What the picks of one batch returned and how much work they did.
#[derive(Clone, Debug, Default)]
struct Outcomes {
    by_class: Vec<LatencyStats>,
    nodes_visited: u64,
    exact_tests: u64,
}

impl Outcomes {
    fn describe(&self, stats: &LatencyStats) -> String {
        let n = stats.count.max(1) as f64;
        let mut text = format!(
            "{:.1} nodes, {:.1} exact tests per query; max {:.1} µs; by result:",
            self.nodes_visited as f64 / n,
            self.exact_tests as f64 / n,
            stats.max_us
        );
        for (name, class) in CLASSES.iter().zip(&self.by_class) {
            if class.count > 0 {
                text.push_str(&format!(
                    " {name} {:.1}% ({:.2} µs)",
                    100.0 * class.count as f64 / n,
                    class.mean_us
                ));
            }
        }
        text
    }
}

/// Times fresh picks over a stream with one scratch and no cache.
fn time_picks(
    snapshot: &Snapshot,
    request: &PickRequest,
    queries: &Queries,
    scratch: &mut QueryScratch,
) -> (LatencyStats, Outcomes) {
    scratch.counters = Default::default();
    let (stats, by_class) = match queries {
        Queries::Points(points) => timing::time_each_classified(points, CLASSES.len(), |&p| {
            let hit = query::pick(snapshot, request, black_box(p), scratch).expect("valid");
            class_of(&black_box(hit))
        }),
        Queries::Rays(rays) => timing::time_each_classified(rays, CLASSES.len(), |r| {
            let hit = query::pick_ray(snapshot, request, black_box(r), scratch).expect("valid");
            class_of(&black_box(hit))
        }),
    };
    let outcomes = Outcomes {
        by_class,
        nodes_visited: scratch.counters.nodes_visited,
        exact_tests: scratch.counters.exact_tests,
    };
    (stats, outcomes)
}

fn run_warm_up(
    snapshot: &Snapshot,
    request: &PickRequest,
    queries: &Queries,
    scratch: &mut QueryScratch,
) {
    match queries {
        Queries::Points(points) => {
            for &p in points {
                black_box(query::pick(snapshot, request, p, scratch).expect("valid"));
            }
        }
        Queries::Rays(rays) => {
            for r in rays {
                black_box(query::pick_ray(snapshot, request, r, scratch).expect("valid"));
            }
        }
    }
}

/// A built scene and its facts.
pub(crate) struct BuiltScene {
    pub(crate) snapshot: Arc<Snapshot>,
    pub(crate) build_ms: f64,
    pub(crate) bytes_per_triangle: f64,
    pub(crate) summary: String,
}

pub(crate) fn build_scene(mesh: &TorusMesh) -> BuiltScene {
    let desc = MeshDesc::new(Positions::packed_f32(&mesh.positions), &mesh.triangles);
    let ((scene, mesh_id, snapshot), build_ms) = timing::time_ms(|| {
        let mut scene = Scene::new();
        let mesh_id = scene.add_mesh(&desc).expect("the torus is a valid mesh");
        scene
            .add_object(mesh_id, DAffine3::IDENTITY, 0)
            .expect("identity transform");
        let snapshot = scene.commit();
        (scene, mesh_id, snapshot)
    });
    let built = scene.mesh(mesh_id).expect("mesh in scene");
    let bytes_per_triangle = built.memory_bytes() as f64 / built.triangle_count() as f64;
    let summary = format!(
        "{} positions, {} vertex entities, {} edge polylines, {} faces, closed: {}, {:.1} MB held",
        built.position_count(),
        built.vertex_count(),
        built.edge_count(),
        built.face_count(),
        built.is_closed(),
        built.memory_bytes() as f64 / 1e6
    );
    BuiltScene {
        snapshot,
        build_ms,
        bytes_per_triangle,
        summary,
    }
}

/// Runs the scenario; prints progress and details, returns the records.
pub fn run(options: &Options) -> Vec<Record> {
    let plan = Plan::new(options);
    let torus = BumpyTorus::BENCH;
    println!(
        "scaling: bumpy torus R=1 r=0.4, pick cube (axis-aligned), filter ALL, priority \
         TOPOLOGY, pick distance = {}% of the bbox diagonal",
        PICK_DISTANCE_FRACTION * 100.0
    );
    println!(
        "         {} queries per stream (+{} warm-up queries from other seeds), fresh picks via \
         query::pick / query::pick_ray (no cursor cache), one thread",
        plan.queries, plan.warm_up
    );
    println!();
    let mut records = Vec::new();
    let mut details = Vec::new();
    for &size in &plan.sizes {
        let (mesh, gen_ms) = timing::time_ms(|| TorusMesh::with_triangles(&torus, size));
        let triangles = mesh.triangle_count();
        let pd = PICK_DISTANCE_FRACTION * mesh.diagonal();
        let built = build_scene(&mesh);
        println!(
            "{triangles} triangles: grid {}x{}, generated in {gen_ms:.0} ms, built in {:.1} ms, \
             bbox diagonal {:.4}, pick distance {pd:.6}",
            mesh.nu,
            mesh.nv,
            built.build_ms,
            mesh.diagonal()
        );
        println!("    {}", built.summary);
        let request = PickRequest {
            pick_distance: pd,
            ..PickRequest::default()
        };
        let snapshot = &built.snapshot;
        let mut scratch = QueryScratch::default();
        let checks = plan.oracle_checks(triangles, options.quick);
        for stream in Stream::ALL {
            let queries = stream.generate(&torus, plan.queries, pd, 0);
            let (check, check_ms) =
                timing::time_ms(|| verify::check_stream(snapshot, &request, &queries, checks, pd));
            println!(
                "    {:<13} oracle check: {} mismatches in {} queries ({:.1} s)",
                stream.name(),
                check.mismatches,
                check.checked,
                check_ms / 1e3
            );
            for example in &check.examples {
                println!("        mismatch: {example}");
            }
            let warm = stream.generate(&torus, plan.warm_up, pd, seeds::WARM_UP);
            run_warm_up(snapshot, &request, &warm, &mut scratch);
            let (stats, outcomes) = time_picks(snapshot, &request, &queries, &mut scratch);
            details.push(format!(
                "{:<13} {:>8}: {}",
                stream.name(),
                triangles,
                outcomes.describe(&stats)
            ));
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
                mismatches: Some(check.mismatches),
                checked: Some(check.checked),
                extra: Vec::new(),
            });
            if stream == Stream::NearSurface && triangles <= plan.naive_up_to {
                let Queries::Points(points) = &queries else {
                    unreachable!("near-surface queries are points")
                };
                let stats = timing::time_each(points, |&p| {
                    black_box(oracle::naive_nearest_point(
                        snapshot,
                        black_box(p),
                        u32::MAX,
                    ));
                });
                records.push(Record {
                    scenario: stream.name().into(),
                    system: "naive".into(),
                    triangles,
                    pick_distance: pd,
                    mean_us: stats.mean_us,
                    p50_us: stats.p50_us,
                    p99_us: stats.p99_us,
                    // No structure to build; it scans the positions (12 bytes each).
                    build_ms: 0.0,
                    bytes_per_triangle: (mesh.positions.len() * 4) as f64 / triangles as f64,
                    mismatches: None,
                    checked: None,
                    extra: Vec::new(),
                });
            }
        }
        println!();
    }
    println!(
        "details (pickcube rows: tree nodes and exact primitive tests per query, and the share \
         and mean time of each kind of result):"
    );
    for line in &details {
        println!("  {line}");
    }
    println!();
    records
}
