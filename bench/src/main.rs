//! `pickcube-bench`: benchmarks for the pickcube picking library.
//!
//! ```text
//! pickcube-bench <scenario> [--quick] [--json FILE] [--sizes 10k,100k,...] [--queries N]
//! ```
//!
//! Each scenario is a module that turns [`cli::Options`] into [`report::Record`]s; the shared
//! pieces are the mesh generators ([`torus`]), query streams ([`streams`], [`rng`]), timing and
//! statistics ([`timing`]), oracle checks ([`verify`]), table and JSON output ([`report`]) and
//! machine facts ([`machine`]).

mod anchors;
mod cad;
#[cfg(pickcube_cgal)]
mod cgal;
mod cli;
mod cursor;
#[cfg(pickcube_embree)]
mod embree;
mod ffi;
mod machine;
mod meshio;
mod profile;
mod report;
mod rng;
mod scaling;
mod snap;
mod streams;
mod timing;
mod torus;
mod verify;

use std::process::ExitCode;

use report::Record;

/// A benchmark scenario: a subcommand.
struct Scenario {
    name: &'static str,
    summary: &'static str,
    run: Option<fn(&cli::Options) -> Vec<Record>>,
    table: fn(&[Record]) -> String,
}

const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "scaling",
        summary: "fresh picks on the bumpy torus at 10k..4M triangles (near-surface, cursor path, rays) + naive scan",
        run: Some(scaling::run),
        table: report::table,
    },
    Scenario {
        name: "cursor",
        summary: "Cursor picks along coherent streams (path, two hands, haptic, teleports, hover, rays), cache on vs off",
        run: Some(cursor::run),
        table: cursor::table,
    },
    Scenario {
        name: "ffi",
        summary: "the same picks through the Rust API and the C ABI: the cost of the boundary",
        run: Some(ffi::run),
        table: report::table,
    },
    Scenario {
        name: "anchors",
        summary: "side by side with Embree, CGAL, parry3d, naive and box scans (writes anchors.md/.svg beside --json)",
        run: Some(anchors::run),
        table: anchors::table,
    },
    Scenario {
        name: "snap",
        summary: "snapping with every mode on along a path over a 1M-triangle CAD plate, against a plain pick",
        run: Some(snap::run),
        table: report::table,
    },
    Scenario {
        name: "profile",
        summary: "cursor streams picked once each, for callgrind (`--toggle-collect=pickcube_bench::profile::pick_steps`)",
        run: Some(profile::run),
        table: |_| String::new(),
    },
];

fn usage() -> String {
    let mut text = String::from("usage: pickcube-bench <scenario> [options]\n\nscenarios:\n");
    for s in SCENARIOS {
        text.push_str(&format!("  {:<9} {}\n", s.name, s.summary));
    }
    text.push_str("\noptions:\n");
    text.push_str(cli::OPTIONS_HELP);
    text.push('\n');
    text
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(name) = args.first() else {
        eprint!("{}", usage());
        return ExitCode::from(2);
    };
    if matches!(name.as_str(), "help" | "-h" | "--help") {
        print!("{}", usage());
        return ExitCode::SUCCESS;
    }
    let Some(scenario) = SCENARIOS.iter().find(|s| s.name == name) else {
        eprintln!("unknown scenario `{name}`\n");
        eprint!("{}", usage());
        return ExitCode::from(2);
    };
    let Some(run) = scenario.run else {
        eprintln!("scenario `{name}` is not implemented yet");
        return ExitCode::from(2);
    };
    let options = match cli::parse(&args[1..]) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{name}: {message}\n");
            eprint!("{}", usage());
            return ExitCode::from(2);
        }
    };
    print!("{}", machine::MachineFacts::collect().describe());
    println!();
    let records = run(&options);
    print!("{}", (scenario.table)(&records));
    if let Some(path) = &options.json {
        if let Err(e) = report::write_json(path, &records) {
            eprintln!("{name}: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("\nwrote {} records to {}", records.len(), path.display());
    }
    ExitCode::SUCCESS
}
