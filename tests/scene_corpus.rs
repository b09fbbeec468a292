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

/// The same entry point on mutated corpus inputs, on the stable toolchain (where cargo-fuzz's nightly is not at
/// hand): a seeded xorshift generator flips, deletes, duplicates and splices bytes and lines and inserts scene
/// keys and odd values, for `ANCF_SOAK_SECONDS` (default 60) seconds, and panics on the first input that panics
/// (saved to `target/soak-crash.toml`). Run: `ANCF_SOAK_SECONDS=1800 cargo test --release --test scene_corpus --
/// --ignored --nocapture`.
#[test]
#[ignore = "a bounded-time soak, run by hand"]
fn soak_mutated_corpus_inputs() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/scene");
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(dir)
        .expect("corpus")
        .map(|e| std::fs::read(e.expect("entry").path()).expect("read"))
        .collect();
    seeds.sort();
    let seconds: u64 = std::env::var("ANCF_SOAK_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(60);
    let tokens: Vec<&str> = include_str!("../fuzz/scene.dict")
        .lines()
        .filter(|l| l.starts_with('"'))
        .map(|l| l.trim_matches('"'))
        .chain(["\n", "[", "]", "=", ",", "\"", "-", "e", ".", "0", "1e-300", "nan", "[[body.layers]]\n"])
        .collect();
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move |n: usize| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng % n.max(1) as u64) as usize
    };
    let start = std::time::Instant::now();
    let (mut runs, mut loaded) = (0u64, 0u64);
    while start.elapsed().as_secs() < seconds {
        let mut input = seeds[next(seeds.len())].clone();
        for _ in 0..1 + next(4) {
            let at = next(input.len() + 1);
            match next(6) {
                0 if !input.is_empty() => {
                    let i = at.min(input.len() - 1);
                    input[i] ^= 1 << next(8);
                }
                1 => {
                    let end = (at + next(16)).min(input.len());
                    input.drain(at..end);
                }
                2 => {
                    let token = tokens[next(tokens.len())].as_bytes();
                    input.splice(at..at, token.iter().copied());
                }
                3 => {
                    let other = &seeds[next(seeds.len())];
                    let from = next(other.len() + 1);
                    let piece = other[from..(from + next(64)).min(other.len())].to_vec();
                    input.splice(at..at, piece);
                }
                4 => {
                    let end = (at + next(32)).min(input.len());
                    let piece = input[at..end].to_vec();
                    input.splice(at..at, piece);
                }
                _ => {
                    let digits = ["0", "-1", "1e308", "-0.0", "inf", "4294967296", "18446744073709551616", "0.5"];
                    input.splice(at..at, digits[next(digits.len())].bytes());
                }
            }
        }
        let text = String::from_utf8_lossy(&input).into_owned();
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            scene::load_str(&text, "soak.toml").and_then(|problem| {
                let columns = match problem.body.elements {
                    laminate_ancf::Elements::Count(n) => n,
                    laminate_ancf::Elements::Grid([nx, ny]) => nx.saturating_mul(ny),
                };
                if columns.saturating_mul(problem.body.layup.len()) > 256 {
                    return Ok(Vec::new());
                }
                kernels_needed(&problem, "soak.toml")
            })
        }));
        runs += 1;
        match outcome {
            Ok(Ok(_)) => loaded += 1,
            Ok(Err(e)) => drop(e.to_string()),
            Err(_) => {
                let path = concat!(env!("CARGO_MANIFEST_DIR"), "/target/soak-crash.toml");
                let _ = std::fs::write(path, &input);
                panic!("input saved to {path} panicked");
            }
        }
    }
    eprintln!("soak: {runs} inputs in {seconds} s, {loaded} loaded as problems, no panic");
}
