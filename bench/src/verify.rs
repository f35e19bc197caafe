//! Checks accelerated results against the brute-force oracle before anything is timed.

use pickcube::{Hit, PickRequest, Ray, Snapshot, oracle, query};

use crate::streams::Queries;

/// Relative tolerance on distances.
pub const DISTANCE_TOLERANCE: f64 = 1e-5;

/// Outcome of a check.
#[derive(Clone, Debug, Default)]
pub struct Check {
    /// Queries compared.
    pub checked: usize,
    /// Queries whose results differ.
    pub mismatches: usize,
    /// Descriptions of the first few mismatches.
    pub examples: Vec<String>,
}

/// Whether two results agree: both empty, or the same kind, object and element with
/// distances equal within [`DISTANCE_TOLERANCE`] relative (to the larger distance, with an
/// absolute floor of `DISTANCE_TOLERANCE · scale` for distances near zero).
pub fn same(a: &Option<Hit>, b: &Option<Hit>, scale: f64) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            let tolerance = DISTANCE_TOLERANCE * a.distance.max(b.distance).max(scale);
            a.kind == b.kind
                && a.object == b.object
                && a.element == b.element
                && (a.distance - b.distance).abs() <= tolerance
        }
        _ => false,
    }
}

fn describe(hit: &Option<Hit>) -> String {
    match hit {
        None => "nothing".into(),
        Some(h) => format!(
            "{:?} element {} triangle {} distance {:.9}",
            h.kind, h.element, h.triangle, h.distance
        ),
    }
}

/// Compares `count` queries spread evenly over the stream (every query when `count` is at
/// least the stream length). `scale` sets the absolute distance floor (the pick distance).
pub fn check_stream(
    snapshot: &Snapshot,
    request: &PickRequest,
    queries: &Queries,
    count: usize,
    scale: f64,
) -> Check {
    let n = queries.len();
    let count = count.min(n);
    let mut scratch = query::QueryScratch::default();
    let mut check = Check::default();
    for k in 0..count {
        let i = k * n / count;
        let (ours, theirs, what) = match queries {
            Queries::Points(points) => {
                let p = points[i];
                (
                    query::pick(snapshot, request, p, &mut scratch).expect("valid query"),
                    oracle::pick(snapshot, request, p).expect("valid query"),
                    format!("point {i} ({:.9}, {:.9}, {:.9})", p.x, p.y, p.z),
                )
            }
            Queries::Rays(rays) => {
                let r: &Ray = &rays[i];
                (
                    query::pick_ray(snapshot, request, r, &mut scratch).expect("valid query"),
                    oracle::pick_ray(snapshot, request, r).expect("valid query"),
                    format!(
                        "ray {i} direction ({:.9}, {:.9}, {:.9})",
                        r.direction.x, r.direction.y, r.direction.z
                    ),
                )
            }
        };
        check.checked += 1;
        if !same(&ours, &theirs, scale) {
            check.mismatches += 1;
            if check.examples.len() < 5 {
                check.examples.push(format!(
                    "{what}: pickcube {} / oracle {}",
                    describe(&ours),
                    describe(&theirs)
                ));
            }
        }
    }
    check
}
