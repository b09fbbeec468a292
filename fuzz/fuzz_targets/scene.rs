//! cargo-fuzz target: scene text through the reader, validation and body building ([`check_scene`]).
#![no_main]

use laminate_ancf_fuzz::check_scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| check_scene(data));
