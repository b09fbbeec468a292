// TEMPORARY stub while the generator is being integrated: an empty catalogue.
fn main() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap());
    std::fs::write(out.join("generated_kernels.rs"), "pub static CATALOGUE: &[GeneratedEntry] = &[];\n").unwrap();
}
