//! Result records: a plain-text table for people and a JSON array for tools.
//!
//! Every record has exactly the keys `scenario`, `system`, `triangles`, `pick_distance`,
//! `mean_us`, `p50_us`, `p99_us`, `build_ms`, `bytes_per_triangle`, `mismatches`. A value that
//! does not apply (the naive scan has no exact results to check) is `null` in JSON and `-` in
//! the table.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// One measured (scenario, system, size) cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Query stream / workload, e.g. `near_surface`.
    pub scenario: String,
    /// `pickcube` or `naive`.
    pub system: String,
    /// Triangles in the scene.
    pub triangles: usize,
    /// Pick distance (world units).
    pub pick_distance: f64,
    /// Mean per query (batch wall time / count), µs.
    pub mean_us: f64,
    /// Median per query, µs.
    pub p50_us: f64,
    /// 99th percentile per query, µs.
    pub p99_us: f64,
    /// Scene build time (add_mesh + add_object + commit), ms.
    pub build_ms: f64,
    /// Bytes the library holds per triangle.
    pub bytes_per_triangle: f64,
    /// Results that differ from the brute-force oracle.
    pub mismatches: Option<usize>,
    /// Queries compared with the oracle (table only).
    pub checked: Option<usize>,
    /// Scenario-specific keys, written to JSON after the common ones (e.g. `cache`,
    /// `exact_per_pick` for the cursor scenario). Empty for `scaling`.
    pub extra: Vec<(String, Value)>,
}

/// A value of a scenario-specific JSON key.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// A number, written with at most 6 decimals.
    Number(f64),
    /// A string.
    Text(String),
    /// `null`.
    Null,
}

impl Value {
    fn json(&self) -> String {
        match self {
            Value::Bool(b) => b.to_string(),
            Value::Number(x) => json_fixed(*x, 6),
            Value::Text(t) => json_string(t),
            Value::Null => "null".to_string(),
        }
    }
}

/// The table, one line per record.
pub fn table(records: &[Record]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<13} {:<8} {:>10} {:>9} {:>9} {:>9} {:>10} {:>9} {:>11}",
        "scenario",
        "system",
        "triangles",
        "mean µs",
        "p50 µs",
        "p99 µs",
        "build ms",
        "bytes/tri",
        "mismatches"
    );
    for r in records {
        let mismatches = match (r.mismatches, r.checked) {
            (Some(m), Some(c)) => format!("{m}/{c}"),
            (Some(m), None) => m.to_string(),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            out,
            "{:<13} {:<8} {:>10} {:>9.3} {:>9.3} {:>9.3} {:>10.1} {:>9.1} {:>11}",
            r.scenario,
            r.system,
            r.triangles,
            r.mean_us,
            r.p50_us,
            r.p99_us,
            r.build_ms,
            r.bytes_per_triangle,
            mismatches
        );
    }
    out
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn json_number(x: f64) -> String {
    if x.is_finite() {
        // Shortest representation that reads back to the same f64.
        let s = format!("{x:?}");
        s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
    } else {
        "null".to_string()
    }
}

/// `x` with at most `decimals` decimals (times are whole nanoseconds, so 3 decimals of a
/// microsecond lose nothing), trailing zeros removed.
fn json_fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "null".to_string();
    }
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// The records as a JSON array, one record per line.
pub fn json(records: &[Record]) -> String {
    let mut out = String::from("[\n");
    for (i, r) in records.iter().enumerate() {
        let mismatches = r
            .mismatches
            .map_or_else(|| "null".to_string(), |m| m.to_string());
        let _ = write!(
            out,
            "  {{\"scenario\": {}, \"system\": {}, \"triangles\": {}, \"pick_distance\": {}, \
             \"mean_us\": {}, \"p50_us\": {}, \"p99_us\": {}, \"build_ms\": {}, \
             \"bytes_per_triangle\": {}, \"mismatches\": {}}}",
            json_string(&r.scenario),
            json_string(&r.system),
            r.triangles,
            json_number(r.pick_distance),
            json_fixed(r.mean_us, 3),
            json_fixed(r.p50_us, 3),
            json_fixed(r.p99_us, 3),
            json_fixed(r.build_ms, 3),
            json_fixed(r.bytes_per_triangle, 3),
            mismatches
        );
        if !r.extra.is_empty() {
            out.truncate(out.len() - 1);
            for (key, value) in &r.extra {
                let _ = write!(out, ", {}: {}", json_string(key), value.json());
            }
            out.push('}');
        }
        out.push_str(if i + 1 < records.len() { ",\n" } else { "\n" });
    }
    out.push_str("]\n");
    out
}

/// Writes [`json`] to `path`.
pub fn write_json(path: &Path, records: &[Record]) -> io::Result<()> {
    std::fs::write(path, json(records))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record() -> Record {
        Record {
            scenario: "near_surface".into(),
            system: "pickcube".into(),
            triangles: 10_000,
            pick_distance: 0.0204,
            mean_us: 1.5,
            p50_us: 1.25,
            p99_us: 4.0,
            build_ms: 3.0,
            bytes_per_triangle: 42.5,
            mismatches: Some(0),
            checked: Some(10),
            extra: Vec::new(),
        }
    }

    #[test]
    fn json_has_exactly_the_keys() {
        let mut naive = record();
        naive.system = "naive".into();
        naive.mismatches = None;
        let text = json(&[record(), naive]);
        assert_eq!(
            text,
            "[\n  {\"scenario\": \"near_surface\", \"system\": \"pickcube\", \"triangles\": 10000, \
             \"pick_distance\": 0.0204, \"mean_us\": 1.5, \"p50_us\": 1.25, \"p99_us\": 4, \
             \"build_ms\": 3, \"bytes_per_triangle\": 42.5, \"mismatches\": 0},\n  \
             {\"scenario\": \"near_surface\", \"system\": \"naive\", \"triangles\": 10000, \
             \"pick_distance\": 0.0204, \"mean_us\": 1.5, \"p50_us\": 1.25, \"p99_us\": 4, \
             \"build_ms\": 3, \"bytes_per_triangle\": 42.5, \"mismatches\": null}\n]\n"
        );
    }

    #[test]
    fn json_extra_keys_follow_the_common_ones() {
        let mut r = record();
        r.extra = vec![
            ("cache".into(), Value::Bool(true)),
            ("exact_per_pick".into(), Value::Number(0.25)),
        ];
        let text = json(&[r]);
        assert!(
            text.ends_with("\"mismatches\": 0, \"cache\": true, \"exact_per_pick\": 0.25}\n]\n"),
            "{text}"
        );
    }

    #[test]
    fn json_numbers() {
        assert_eq!(json_number(1e-7), "1e-7");
        assert_eq!(json_number(f64::NAN), "null");
        assert_eq!(json_fixed(0.6799999999999999, 3), "0.68");
        assert_eq!(json_fixed(94.0464, 3), "94.046");
        assert_eq!(json_fixed(3.0, 3), "3");
        assert_eq!(json_fixed(-0.0001, 3), "0");
        assert_eq!(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
    }
}
