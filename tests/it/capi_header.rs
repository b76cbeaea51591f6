//! The committed C header `include/kinoplan.h` is what cbindgen generates from `src/capi/`
//! (the module `src/capi/mod.rs` and its submodules) with `cbindgen.toml`. CI fails here when
//! it is stale; regenerate it with
//! `KINOPLAN_BLESS_HEADER=1 cargo test --features capi --test it capi_header`.

use std::path::Path;

fn generate() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/capi/mod.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen failed on src/capi/mod.rs: {e}"));
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("cbindgen writes UTF-8")
}

#[test]
fn header_is_fresh() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/kinoplan.h");
    let fresh = generate();
    if std::env::var_os("KINOPLAN_BLESS_HEADER").is_some() {
        std::fs::write(&path, &fresh).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; generate it with KINOPLAN_BLESS_HEADER=1 cargo test --features capi --test it capi_header",
            path.display()
        )
    });
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| committed.lines().count().min(fresh.lines().count()));
        panic!(
            "include/kinoplan.h is stale (first difference at line {}); regenerate it with \
             KINOPLAN_BLESS_HEADER=1 cargo test --features capi --test it capi_header",
            line + 1
        );
    }
}

#[test]
fn header_declares_every_entry_point() {
    // Every `pub unsafe extern "C" fn` / `pub extern "C" fn` in src/capi/*.rs is in the header.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/capi");
    let mut src = String::new();
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .path();
        if path.extension().is_some_and(|x| x == "rs") {
            src += &std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
    let header = generate();
    let mut names = Vec::new();
    for line in src.lines() {
        let l = line.trim_start();
        if let Some(rest) = l
            .strip_prefix("pub unsafe extern \"C\" fn ")
            .or_else(|| l.strip_prefix("pub extern \"C\" fn "))
        {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            names.push(name);
        }
    }
    assert!(
        names.len() >= 20,
        "found only {} entry points: {names:?}",
        names.len()
    );
    for name in &names {
        assert!(
            header.contains(&format!("{name}(")),
            "{name} missing from the header"
        );
    }
}
