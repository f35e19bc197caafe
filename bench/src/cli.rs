//! Command-line options shared by the scenarios.

use std::path::PathBuf;

use pickcube::{EntityFilter, RegionShape};

use crate::cursor::Stream;

/// Options after the scenario name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// Fewer queries and sizes: a smoke run.
    pub quick: bool,
    /// Where to write the JSON records.
    pub json: Option<PathBuf>,
    /// Mesh sizes in triangles (overrides the scenario's default list).
    pub sizes: Option<Vec<usize>>,
    /// Queries per stream (overrides the scenario's default).
    pub queries: Option<usize>,
    /// Queries per stream compared with the oracle (overrides the scenario's default; 0
    /// skips the check, e.g. when profiling).
    pub checks: Option<usize>,
    /// Extra meshes (`--mesh FILE`, repeatable; OBJ, OFF, STL, PLY).
    pub meshes: Vec<PathBuf>,
    /// (anchors) Only these systems (plus the `pickcube` reference), e.g. for profiling.
    pub only: Option<Vec<String>>,
    /// (profile) Only these cursor streams, by name.
    pub streams: Option<Vec<String>>,
    /// (profile) Cursors with the coherence cache off.
    pub fresh: bool,
    /// (profile) Ray steps as raycasts: the first surface hit alone, no pick at it.
    pub raycast: bool,
    /// (profile) The request's entity filter instead of all kinds.
    pub filter: Option<EntityFilter>,
    /// (profile) The request's region shape instead of the cube.
    pub shape: Option<RegionShape>,
}

/// Options help text.
pub const OPTIONS_HELP: &str = "\
  --quick            fewer queries and sizes (a smoke run, well under a minute)
  --json FILE        also write the results as a JSON array of records to FILE
  --sizes LIST       comma-separated triangle counts, e.g. 10k,100k,1M,4M
  --queries N        queries per stream
  --checks N         queries per stream compared with the brute-force oracle
                     (default: all at 10k, hundreds at 100k, dozens beyond; 0 = skip)
  --mesh FILE        (anchors) also run on this OBJ/OFF/STL/PLY mesh; repeatable
  --only LIST        (anchors) only these systems, e.g. pickcube,embree (pickcube always runs)
  --streams LIST     (profile) only these cursor streams, e.g. cursor_path,haptic_1khz
  --fresh            (profile) cursors with the coherence cache off
  --raycast          (profile) ray steps find the first surface hit alone (no pick at it)
  --filter KIND      (profile) pick only vertex, edge or face (default: all kinds)
  --shape SHAPE      (profile) cube (default) or sphere";

/// Parses `10k`, `1M`, `4m`, `250000`, `1.5M` as a count.
pub fn parse_count(text: &str) -> Result<usize, String> {
    let t = text.trim();
    let (number, factor) = match t.chars().last() {
        Some('k' | 'K') => (&t[..t.len() - 1], 1e3),
        Some('m' | 'M') => (&t[..t.len() - 1], 1e6),
        _ => (t, 1.0),
    };
    let value: f64 = number
        .parse()
        .map_err(|_| format!("`{text}` is not a count (examples: 10k, 1M, 250000)"))?;
    let count = value * factor;
    if !(1.0..=1e10).contains(&count) {
        return Err(format!("`{text}` is out of range"));
    }
    Ok(count.round() as usize)
}

/// Parses the options that follow a scenario name.
pub fn parse(args: &[String]) -> Result<Options, String> {
    let mut options = Options::default();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match arg.as_str() {
            "--quick" => options.quick = true,
            "--json" => options.json = Some(PathBuf::from(value("--json")?)),
            "--sizes" => {
                let list = value("--sizes")?;
                let sizes = list
                    .split(',')
                    .filter(|s| !s.trim().is_empty())
                    .map(parse_count)
                    .collect::<Result<Vec<_>, _>>()?;
                if sizes.is_empty() {
                    return Err("--sizes needs at least one size".into());
                }
                options.sizes = Some(sizes);
            }
            "--only" => {
                options.only = Some(
                    value("--only")?
                        .split(',')
                        .map(|s| s.trim().to_string())
                        .collect(),
                )
            }
            "--mesh" => options.meshes.push(PathBuf::from(value("--mesh")?)),
            "--queries" => options.queries = Some(parse_count(&value("--queries")?)?),
            "--checks" => {
                let text = value("--checks")?;
                let checks = if text.trim() == "0" {
                    0
                } else {
                    parse_count(&text)?
                };
                options.checks = Some(checks);
            }
            "--streams" => {
                let list: Vec<String> = value("--streams")?
                    .split(',')
                    .map(|s| s.trim().to_string())
                    .collect();
                if let Some(bad) = list
                    .iter()
                    .find(|n| !Stream::ALL.iter().any(|s| s.name() == n.as_str()))
                {
                    let known: Vec<&str> = Stream::ALL.iter().map(|s| s.name()).collect();
                    return Err(format!(
                        "unknown stream `{bad}` (streams: {})",
                        known.join(", ")
                    ));
                }
                options.streams = Some(list);
            }
            "--fresh" => options.fresh = true,
            "--raycast" => options.raycast = true,
            "--filter" => {
                options.filter = Some(match value("--filter")?.as_str() {
                    "vertex" => EntityFilter::VERTEX,
                    "edge" => EntityFilter::EDGE,
                    "face" => EntityFilter::FACE,
                    other => {
                        return Err(format!("unknown filter `{other}` (vertex, edge or face)"));
                    }
                })
            }
            "--shape" => {
                options.shape = Some(match value("--shape")?.as_str() {
                    "cube" => RegionShape::Cube,
                    "sphere" => RegionShape::Sphere,
                    other => return Err(format!("unknown shape `{other}` (cube or sphere)")),
                })
            }
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    Ok(options)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn counts() {
        assert_eq!(parse_count("10k"), Ok(10_000));
        assert_eq!(parse_count("1M"), Ok(1_000_000));
        assert_eq!(parse_count("1.5m"), Ok(1_500_000));
        assert_eq!(parse_count("250000"), Ok(250_000));
        assert!(parse_count("x").is_err());
        assert!(parse_count("0").is_err());
    }

    #[test]
    fn options() {
        let o = parse(&strings(&[
            "--quick", "--json", "a.json", "--sizes", "10k,1M",
        ]))
        .unwrap();
        assert!(o.quick);
        assert_eq!(o.json, Some(PathBuf::from("a.json")));
        assert_eq!(o.sizes, Some(vec![10_000, 1_000_000]));
        assert!(parse(&strings(&["--json"])).is_err());
        let o = parse(&strings(&[
            "--streams",
            "cursor_path,haptic_1khz",
            "--fresh",
            "--raycast",
            "--filter",
            "face",
            "--shape",
            "sphere",
        ]))
        .unwrap();
        assert_eq!(
            o.streams,
            Some(vec!["cursor_path".to_string(), "haptic_1khz".to_string()])
        );
        assert!(o.fresh);
        assert!(o.raycast);
        assert_eq!(o.filter, Some(EntityFilter::FACE));
        assert_eq!(o.shape, Some(RegionShape::Sphere));
        assert!(parse(&strings(&["--streams", "jog"])).is_err());
        assert!(parse(&strings(&["--filter", "corner"])).is_err());
        assert!(parse(&strings(&["--shape", "cone"])).is_err());
        assert!(parse(&strings(&["--bogus"])).is_err());
    }
}
