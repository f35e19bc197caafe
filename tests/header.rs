//! The committed C header `include/pickcube.h` must be exactly what cbindgen generates from
//! the crate (whose C interface is `src/ffi`) with `cbindgen.toml` now: a change to the C ABI without regenerating the header
//! fails this test.
//!
//! Regenerate with `cbindgen --config cbindgen.toml --crate pickcube --output include/pickcube.h`
//! (cbindgen 0.29.4), or run this test with `PICKCUBE_UPDATE_HEADER=1`.

use std::path::Path;

fn generated_header(root: &Path) -> Vec<u8> {
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml"))
        .expect("cbindgen.toml is a valid cbindgen configuration");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_crate(root)
        .generate()
        .expect("cbindgen generates the header from the crate");
    let mut out = Vec::new();
    bindings.write(&mut out);
    out
}

#[test]
fn committed_header_matches_cbindgen_output() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("include/pickcube.h");
    let generated = generated_header(root);
    let committed = std::fs::read(&path).unwrap_or_default();
    if generated == committed {
        return;
    }
    if std::env::var_os("PICKCUBE_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).expect("include/pickcube.h is writable");
        return;
    }
    let generated = String::from_utf8_lossy(&generated);
    let committed = String::from_utf8_lossy(&committed);
    let first_difference = generated
        .lines()
        .zip(committed.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(generated.lines().count().min(committed.lines().count()));
    panic!(
        "include/pickcube.h is out of date (first difference at line {}):\n  generated: {:?}\n  committed: {:?}\n\
         Regenerate with `cbindgen --config cbindgen.toml --crate pickcube --output include/pickcube.h` \
         or `PICKCUBE_UPDATE_HEADER=1 cargo test --test header`.",
        first_difference + 1,
        generated
            .lines()
            .nth(first_difference)
            .unwrap_or("<end of file>"),
        committed
            .lines()
            .nth(first_difference)
            .unwrap_or("<end of file>"),
    );
}

#[test]
fn header_declares_every_exported_function() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = String::from_utf8(generated_header(root)).expect("the header is UTF-8");
    let mut sources = String::new();
    for entry in std::fs::read_dir(root.join("src/ffi")).expect("src/ffi exists") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|e| e == "rs") {
            sources += &std::fs::read_to_string(&path).expect("a readable source file");
        }
    }
    let mut exported = 0;
    for (i, _) in sources.match_indices("#[unsafe(no_mangle)]") {
        let rest = &sources[i..];
        let name_start = rest
            .find("fn pickcube_")
            .expect("every export is named pickcube_*")
            + 3;
        let name: String = rest[name_start..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        assert!(
            header.contains(&format!(" {name}(")) || header.contains(&format!("*{name}(")),
            "{name} is exported but not declared in the header"
        );
        exported += 1;
    }
    assert!(exported >= 29, "found only {exported} exports");
}
