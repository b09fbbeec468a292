//! The scene fuzz target's seed corpus (`fuzz/corpus/scene/`, plus any crash input added there as a regression
//! case) through the same path the target takes: parse, lower and validate, then build the body for the kernel
//! it needs. Every input must give a problem or an error, never a panic; the valid scenes of `scenes/` must load.

use std::panic::{AssertUnwindSafe, catch_unwind};

use laminate_ancf::{kernels_needed, scene};

#[test]
fn every_corpus_input_loads_or_fails_with_an_error() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/scene");
    let mut entries: Vec<_> =
        std::fs::read_dir(dir).expect("fuzz/corpus/scene").map(|e| e.expect("entry").path()).collect();
    entries.sort();
    assert!(entries.len() >= 10, "the corpus has its seeds");
    let mut loaded = 0;
    for path in &entries {
        let bytes = std::fs::read(path).expect("read corpus input");
        let text = String::from_utf8_lossy(&bytes);
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            scene::load_str(&text, "corpus.toml").and_then(|problem| kernels_needed(&problem, "corpus.toml"))
        }));
        match outcome {
            Ok(Ok(needs)) => {
                assert_eq!(needs.len(), 1, "{}", path.display());
                loaded += 1;
            }
            Ok(Err(e)) => assert!(!e.to_string().is_empty(), "{}", path.display()),
            Err(_) => panic!("{} panicked", path.display()),
        }
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes")).join(name).exists() {
            assert!(scene::load_str(&text, name).is_ok(), "scenes/{name} loads");
        }
    }
    assert!(loaded >= 7, "the valid seeds load ({loaded} did)");
}
