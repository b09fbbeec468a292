//! `ancf sweep`: the table's columns and rows verbatim on a small grid, a point the program refuses kept as a
//! failed row with its message, the `error` column against the hand-computed relative error, shards + merge
//! equal to the whole run, the charts parsed as XML with their markers counted, hourglass points flagged, bad
//! `[sweep]` values named, and `ancf run` ignoring the table. No timing assertions (`time_s` is only checked
//! to be present).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use laminate_ancf::sweep::pareto;
use quick_xml::events::Event;

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-sweep-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// A two-layer beam2d cantilever (aluminium under steel, ν = 0.3) under a tip load, swept over 2 and 3
/// elements and `poisson_split` / `sri` (`sri` is refused for SVK layers: a failed point); `reference` is the
/// `[sweep.reference]` body.
fn scene(reference: &str) -> String {
    format!(
        r#"
[analysis]
kind = "static"
load_steps = 2

[body]
element = "beam2d"
length = 1.0
width = 0.05
elements = 4

[[body.layers]]
thickness = 0.01
material = "al"
[[body.layers]]
thickness = 0.01
material = "steel"

[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0

[materials.al]
model = "svk"
youngs_modulus = 7.0e10
poisson_ratio = 0.3
density = 2700.0

[[supports]]
at = "x=0"
kind = "clamped"

[[loads]]
kind = "point"
at = [1.0, 0.0]
force = [0.0, -10.0]

[[probes]]
name = "tip"
at = [1.0, 0.0]

[sweep]
elements = [2, 3]
integration = ["poisson_split", "sri"]

[sweep.reference]
probe = "tip"
{reference}
"#
    )
}

const REFERENCE: [f64; 2] = [0.0, -1.0e-3];

fn ancf(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ancf")).args(args).current_dir(dir).output().expect("run ancf")
}

fn ok(out: &Output) {
    assert!(out.status.success(), "exit {:?}; stderr:\n{}", out.status.code(), String::from_utf8_lossy(&out.stderr));
}

/// The table as header + records of strings.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).expect("read csv");
    let header = r.headers().expect("header").iter().map(String::from).collect();
    let rows = r.records().map(|rec| rec.expect("record").iter().map(String::from).collect()).collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}: {header:?}"))
}

const HEADER: &str = "index,elements,sublayers,integration,continuity,connection,kernel,layers,status,\
                      zero_energy_modes,tangent_condition,tip.ux,tip.uy,error,dofs,newton_iterations,time_s,threads,\
                      kernel_used,message";

#[test]
fn small_grid_table_rows_errors_and_failed_point() {
    let dir = temp_dir("table");
    std::fs::write(dir.join("s.toml"), scene("displacement = [0.0, -1.0e-3]")).expect("write scene");
    let out = ancf(&["sweep", "s.toml", "--out", "out", "--repeats", "1"], &dir);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("4 points: 2 converged, 0 flagged, 2 failed"));
    let (header, rows) = table(&dir.join("out/sweep.csv"));
    assert_eq!(header.join(","), HEADER);
    // grid order: elements outer, integration inner; choices verbatim
    let choices: Vec<String> = rows.iter().map(|r| r[..8].join(",")).collect();
    assert_eq!(
        choices,
        [
            "0,2,1,poisson_split,C1,type1,auto,2",
            "1,2,1,sri,C1,type1,auto,2",
            "2,3,1,poisson_split,C1,type1,auto,2",
            "3,3,1,sri,C1,type1,auto,2"
        ]
    );
    let (status, message, error) = (col(&header, "status"), col(&header, "message"), col(&header, "error"));
    for r in &rows {
        let failed = r[3] == "sri";
        assert_eq!(r[status], if failed { "failed" } else { "converged" }, "{r:?}");
        if failed {
            // the validation's message, with its commas and quotes intact, naming the key and the file
            assert!(r[message].starts_with("s.toml: `body.integration`: \"sri\""), "{}", r[message]);
            assert!(r[message].contains(", which has no volumetric split"), "{}", r[message]);
            assert!(r[error].is_empty() && r[col(&header, "dofs")].is_empty());
            continue;
        }
        // 6 coordinates per node, one node clamped (C1, combined layers)
        let elements: usize = r[1].parse().expect("elements");
        assert_eq!(r[col(&header, "dofs")], (6 * elements).to_string());
        assert_eq!(r[col(&header, "zero_energy_modes")], "0");
        assert_eq!(r[col(&header, "threads")].parse::<usize>().map(|t| t >= 1), Ok(true));
        assert!(r[col(&header, "time_s")].parse::<f64>().is_ok_and(|t| t > 0.0));
        assert!(r[col(&header, "newton_iterations")].parse::<usize>().is_ok_and(|n| n >= 2));
        // error = |u − u_ref| / |u_ref| by hand from the probe columns (exactly what was written)
        let u = [col(&header, "tip.ux"), col(&header, "tip.uy")].map(|c| r[c].parse::<f64>().expect("probe"));
        let hand = ((u[0] - REFERENCE[0]).powi(2) + (u[1] - REFERENCE[1]).powi(2)).sqrt()
            / (REFERENCE[0].powi(2) + REFERENCE[1].powi(2)).sqrt();
        let written: f64 = r[error].parse().expect("error");
        assert!((written - hand).abs() <= 1e-14 * hand, "{written} vs {hand}");
        assert!(u[1] < 0.0 && hand > 0.0);
    }
}

/// The table without its `time_s` column (the only value that changes from run to run).
fn without_time(path: &Path) -> Vec<Vec<String>> {
    let (header, rows) = table(path);
    let t = col(&header, "time_s");
    std::iter::once(header)
        .chain(rows)
        .map(|mut r| {
            r.remove(t);
            r
        })
        .collect()
}

#[test]
fn shards_and_merge_equal_the_whole_run() {
    let dir = temp_dir("shards");
    std::fs::write(dir.join("s.toml"), scene("finest = true")).expect("write scene");
    ok(&ancf(&["sweep", "s.toml", "--out", "whole", "--repeats", "1"], &dir));
    for shard in ["0/3", "1/3", "2/3"] {
        ok(&ancf(&["sweep", "s.toml", "--out", "parts", "--repeats", "1", "--shard", shard], &dir));
    }
    // shard 1 of 3 holds points 1; with `finest` its error waits for the merge
    let (header, rows) = table(&dir.join("parts/sweep.shard-1-of-3.csv"));
    assert_eq!(rows.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["1"]);
    assert!(rows.iter().all(|r| r[col(&header, "error")].is_empty()));
    ok(&ancf(&["sweep", "--merge", "parts"], &dir));
    let whole = without_time(&dir.join("whole/sweep.csv"));
    assert_eq!(whole, without_time(&dir.join("parts/sweep.csv")));
    // finest = the converged point with the most DOFs (3 elements, poisson_split): error 0 there
    let e = col(&whole[0], "error");
    assert_eq!(whole[3][e], "0e0", "{:?}", whole[3]);
    assert!(whole[1][e].parse::<f64>().is_ok_and(|x| x > 0.0));
    for chart in ["stability.svg", "pareto.svg"] {
        assert!(dir.join("parts").join(chart).exists(), "{chart}");
    }
    // a missing shard is an error naming it
    std::fs::remove_file(dir.join("parts/sweep.shard-2-of-3.csv")).expect("remove");
    let out = ancf(&["sweep", "--merge", "parts"], &dir);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("shard 2 of 3 is missing"));
}

/// Elements named `tag` in an SVG, with their attributes.
fn elements(svg: &str, tag: &str) -> Vec<Vec<(String, String)>> {
    let mut reader = quick_xml::Reader::from_str(svg);
    let mut out = Vec::new();
    loop {
        match reader.read_event().expect("well-formed SVG") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == tag.as_bytes() => {
                out.push(
                    e.attributes()
                        .map(|a| {
                            let a = a.expect("attribute");
                            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
                            (key, String::from_utf8_lossy(&a.value).into_owned())
                        })
                        .collect(),
                );
            }
            _ => {}
        }
    }
    out
}

fn attr<'a>(e: &'a [(String, String)], key: &str) -> &'a str {
    e.iter().find(|(k, _)| k == key).map_or("", |(_, v)| v.as_str())
}

#[test]
fn charts_parse_as_xml_with_one_marker_per_point() {
    let dir = temp_dir("charts");
    std::fs::write(dir.join("s.toml"), scene("displacement = [0.0, -1.0e-3]")).expect("write scene");
    ok(&ancf(&["sweep", "s.toml", "--out", "out", "--repeats", "1"], &dir));
    let (header, rows) = table(&dir.join("out/sweep.csv"));
    let status = col(&header, "status");
    // stability map: one filled cell per grid point in its status colour
    let map = std::fs::read_to_string(dir.join("out/stability.svg")).expect("map");
    let rects = elements(&map, "rect");
    let fills = |colour: &str| rects.iter().filter(|r| attr(r, "fill") == colour).count();
    let count = |s: &str| rows.iter().filter(|r| r[status] == s).count();
    assert_eq!(fills("#A5D6A7"), count("converged"));
    assert_eq!(fills("#FFE082"), count("flagged"));
    assert_eq!(fills("#EF9A9A"), count("failed"));
    assert_eq!(count("failed"), 2);
    let texts = map.matches("failed").count();
    assert!(texts >= 2, "each failed cell is labelled");
    // Pareto chart: a filled dot per converged point, a ring per front point (the front computed here from
    // the table's time and error)
    let chart = std::fs::read_to_string(dir.join("out/pareto.svg")).expect("chart");
    let circles = elements(&chart, "circle");
    let dots = circles.iter().filter(|c| attr(c, "fill") == "#1F77B4").count();
    let rings = circles.iter().filter(|c| attr(c, "stroke") == "#D62728" && attr(c, "fill") == "none").count();
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r[status] == "converged")
        .map(|r| {
            let t = r[col(&header, "time_s")].parse().expect("time");
            (t, r[col(&header, "error")].parse().expect("error"))
        })
        .collect();
    assert_eq!(dots, points.len());
    assert_eq!(rings, pareto::front(&points).len());
    assert!(rings >= 1);
    // every drawn point is labelled by its model and refinement
    assert!(chart.contains("poisson_split, 2 el") && chart.contains("poisson_split, 3 el"));
}

#[test]
fn pareto_front_is_the_set_no_point_beats() {
    // (time, error): the third is beaten by the second in both; ties in time keep the smaller error
    let points = [(1.0, 1e-2), (2.0, 1e-3), (3.0, 2e-3), (4.0, 1e-4), (4.0, 1e-5)];
    assert_eq!(pareto::front(&points), [0, 1, 4]);
    // the same error up to round-off, slower: not on the front
    let points = [(1.0, 1e-2), (2.0, 1e-2 * (1.0 - 1e-13)), (3.0, 1e-3)];
    assert_eq!(pareto::front(&points), [0, 2]);
}

#[test]
fn bad_sweep_values_name_the_key() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "integration = [\"poisson_split\", \"sri\"]",
            "integration = [\"full\", \"sri\", \"bogus\"]",
            "sweep.integration[2]",
        ),
        ("elements = [2, 3]", "elements = [2, 0]", "sweep.elements[1]"),
        ("elements = [2, 3]", "elements = [2]\nsublayers = [0]", "sweep.sublayers[0]"),
        ("elements = [2, 3]", "elements = [2]\ncontinuity = [\"C2\"]", "sweep.continuity[0]"),
        ("probe = \"tip\"", "probe = \"nose\"", "sweep.reference.probe"),
        ("displacement = [0.0, -1.0e-3]", "displacement = [0.0, 0.0, -1.0e-3]", "sweep.reference.displacement"),
        (
            "[sweep.reference]",
            "[sweep.materials.steel]\nyoungs_modulus = [2e11, -1.0]\n[sweep.reference]",
            "sweep.materials.steel.youngs_modulus[1]",
        ),
        ("[sweep.reference]", "[sweep.materials.iron]\ndensity = [1.0]\n[sweep.reference]", "sweep.materials.iron"),
        (
            "[sweep.reference]",
            "[sweep.materials.steel]\nplane = [1.0]\n[sweep.reference]",
            "sweep.materials.steel.plane",
        ),
        ("elements = [2, 3]", "element = [2, 3]", "unknown field `element`"),
    ];
    let good = scene("displacement = [0.0, -1.0e-3]");
    for (from, to, key) in cases {
        assert!(good.contains(from), "{from}");
        std::fs::write(dir.join("s.toml"), good.replacen(from, to, 1)).expect("write scene");
        let out = ancf(&["sweep", "s.toml", "--out", "out"], &dir);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{to}: {stderr}");
        assert!(stderr.contains(key) && stderr.contains("s.toml"), "{to}: expected {key} in:\n{stderr}");
    }
    let out = ancf(&["sweep", "s.toml", "--out", "out", "--shard", "3/3"], &dir);
    assert_eq!(out.status.code(), Some(2), "a shard index must be below the count");
}

#[test]
fn run_accepts_and_ignores_the_sweep_table() {
    let dir = temp_dir("run");
    let with = scene("displacement = [0.0, -1.0e-3]");
    let without = with.split("[sweep]").next().expect("scene").to_owned();
    let mut probes = Vec::new();
    for (name, text) in [("with.toml", &with), ("without.toml", &without)] {
        std::fs::write(dir.join(name), text).expect("write scene");
        ok(&ancf(&["run", name, "--json", "out.json"], &dir));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("out.json")).expect("json")).expect("JSON");
        probes.push(j["probes"].clone());
    }
    assert_eq!(probes[0], probes[1]);
}

/// A BE24 bar on `reduced` integration (hourglass modes: zero-energy modes at the reference state) next to
/// `full`: the reduced points converge but are `flagged` with the UNRELIABLE notice in `message`, drawn amber on
/// the map and left off the Pareto chart.
#[test]
fn hourglass_points_are_flagged_and_kept_off_the_pareto_chart() {
    let dir = temp_dir("flagged");
    let scene = r#"
[analysis]
kind = "static"
load_steps = 1

[body]
element = "beam3d"
length = 1.0
width = 0.1
elements = 1

[[body.layers]]
thickness = 0.1
material = "steel"

[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 0.0

[[supports]]
at = "x=0"
kind = "clamped"

[[loads]]
kind = "point"
at = [1.0, 0.0, 0.0]
force = [1000.0, 0.0, 0.0]

[[probes]]
name = "tip"
at = [1.0, 0.0, 0.0]

[sweep]
elements = [1, 2]
integration = ["reduced", "full"]

[sweep.reference]
probe = "tip"
displacement = [5.0e-7, 0.0, 0.0]
"#;
    std::fs::write(dir.join("s.toml"), scene).expect("write scene");
    ok(&ancf(&["sweep", "s.toml", "--out", "out", "--repeats", "1"], &dir));
    let (header, rows) = table(&dir.join("out/sweep.csv"));
    let (status, zero, message) = (col(&header, "status"), col(&header, "zero_energy_modes"), col(&header, "message"));
    for r in &rows {
        if r[3] == "reduced" {
            assert_eq!(r[status], "flagged", "{r:?}");
            assert!(r[zero].parse::<usize>().is_ok_and(|z| z > 0), "{r:?}");
            assert!(r[message].starts_with("UNRELIABLE"), "{r:?}");
        } else {
            assert_eq!((r[status].as_str(), r[zero].as_str(), r[message].as_str()), ("converged", "0", ""));
        }
    }
    let map = std::fs::read_to_string(dir.join("out/stability.svg")).expect("map");
    let amber = elements(&map, "rect").iter().filter(|r| attr(r, "fill") == "#FFE082").count();
    assert_eq!(amber, 2);
    let chart = std::fs::read_to_string(dir.join("out/pareto.svg")).expect("chart");
    let dots = elements(&chart, "circle").iter().filter(|c| attr(c, "fill") == "#1F77B4").count();
    assert_eq!(dots, 2, "only the two converged points are drawn");
    assert!(!chart.contains("reduced"));
}
