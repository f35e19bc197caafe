//! Finds the optional anchor libraries of `pickcube-bench anchors`:
//!
//! * Embree 3 (`embree3/rtcore.h` and `libembree3.so`): sets `cfg(pickcube_embree)` and links
//!   `embree3`;
//! * CGAL 5 (header-only, with GMP and MPFR): sets `cfg(pickcube_cgal)` and compiles the C++
//!   bridge `cpp/cgal_bridge.cpp` with `cxx-build`.
//!
//! A library that is not found is left out (the benchmark says so at run time), unless the
//! crate feature of the same name asks for it, in which case the build fails here.

use std::path::{Path, PathBuf};

const INCLUDE_DIRS: &[&str] = &[
    "/usr/include",
    "/usr/local/include",
    "/opt/homebrew/include",
];
const LIB_DIRS: &[&str] = &[
    "/usr/lib/x86_64-linux-gnu",
    "/usr/lib/aarch64-linux-gnu",
    "/usr/lib64",
    "/usr/lib",
    "/usr/local/lib",
    "/opt/homebrew/lib",
];

fn find(dirs: &[&str], names: &[&str]) -> Option<PathBuf> {
    dirs.iter().find_map(|d| {
        names
            .iter()
            .map(|n| Path::new(d).join(n))
            .find(|p| p.exists())
    })
}

fn wanted(feature: &str, opt_out: &str) -> (bool, bool) {
    println!("cargo::rerun-if-env-changed={opt_out}");
    let forced = std::env::var_os(format!("CARGO_FEATURE_{}", feature.to_uppercase())).is_some();
    let disabled = std::env::var_os(opt_out).is_some_and(|v| !v.is_empty() && v != "0");
    (forced, disabled)
}

fn main() {
    println!("cargo::rustc-check-cfg=cfg(pickcube_embree)");
    println!("cargo::rustc-check-cfg=cfg(pickcube_cgal)");
    println!("cargo::rerun-if-changed=build.rs");

    let (forced, disabled) = wanted("embree", "PICKCUBE_BENCH_NO_EMBREE");
    let header = find(INCLUDE_DIRS, &["embree3/rtcore.h"]);
    let lib = find(
        LIB_DIRS,
        &["libembree3.so", "libembree3.dylib", "libembree3.a"],
    );
    match (&header, &lib) {
        (Some(_), Some(lib)) if !disabled => {
            println!("cargo::rustc-cfg=pickcube_embree");
            if let Some(dir) = lib.parent() {
                println!("cargo::rustc-link-search=native={}", dir.display());
            }
            println!("cargo::rustc-link-lib=embree3");
        }
        _ if forced => panic!(
            "feature `embree` needs Embree 3 (embree3/rtcore.h and libembree3): on Debian, \
             `apt-get install -y libembree-dev` (found header {header:?}, library {lib:?})"
        ),
        _ => println!(
            "cargo::warning=Embree 3 not found (or PICKCUBE_BENCH_NO_EMBREE set): the anchors \
             benchmark runs without it"
        ),
    }

    let (forced, disabled) = wanted("cgal", "PICKCUBE_BENCH_NO_CGAL");
    let cgal = find(INCLUDE_DIRS, &["CGAL/AABB_tree.h"]);
    let boost = find(INCLUDE_DIRS, &["boost/version.hpp"]);
    let gmp = find(
        INCLUDE_DIRS,
        &["gmp.h", "x86_64-linux-gnu/gmp.h", "aarch64-linux-gnu/gmp.h"],
    );
    let mpfr = find(INCLUDE_DIRS, &["mpfr.h"]);
    let libs = find(LIB_DIRS, &["libgmp.so", "libgmp.dylib"])
        .zip(find(LIB_DIRS, &["libmpfr.so", "libmpfr.dylib"]));
    let all =
        cgal.is_some() && boost.is_some() && gmp.is_some() && mpfr.is_some() && libs.is_some();
    if all && !disabled {
        println!("cargo::rustc-cfg=pickcube_cgal");
        println!("cargo::rerun-if-changed=cpp/cgal_bridge.cpp");
        println!("cargo::rerun-if-changed=cpp/cgal_bridge.h");
        println!("cargo::rerun-if-changed=src/cgal.rs");
        cxx_build::bridge("src/cgal.rs")
            .file("cpp/cgal_bridge.cpp")
            .std("c++17")
            .opt_level(2)
            .define("NDEBUG", None)
            .define("CGAL_NDEBUG", None)
            .flag_if_supported("-Wno-unused-parameter")
            .flag_if_supported("-frounding-math")
            .compile("pickcube_bench_cgal");
        println!("cargo::rustc-link-lib=mpfr");
        println!("cargo::rustc-link-lib=gmp");
    } else if forced {
        panic!(
            "feature `cgal` needs CGAL 5 headers with Boost, GMP and MPFR: on Debian, \
             `apt-get install -y libcgal-dev libgmp-dev libmpfr-dev` (found CGAL {cgal:?}, \
             Boost {boost:?}, gmp.h {gmp:?}, mpfr.h {mpfr:?}, libraries {libs:?})"
        );
    } else {
        println!(
            "cargo::warning=CGAL (with Boost, GMP, MPFR) not found (or PICKCUBE_BENCH_NO_CGAL \
             set): the anchors benchmark runs without it"
        );
    }
}
