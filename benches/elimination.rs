//! Constraint elimination cost for chain-like laminates: a two-layer, connection-type-1 beam with C1 layer ties
//! (24 raw coordinates and 18 rows per element column), for 10², 10³ and 10⁴ element columns.
//! Needs `[[bench]] name = "elimination" harness = false` in Cargo.toml.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use laminate_ancf::runtime::constraints::{ConstraintRow, DEFAULT_TOLERANCE, LinearConstraints, eliminate};

fn laminate_type1(columns: usize) -> (usize, LinearConstraints) {
    let h2 = 0.05;
    let idx = |j: usize, layer: usize, end: usize, comp: usize| ((j * 2 + layer) * 2 + end) * 6 + comp;
    let (r, rx, ry) = (0, 2, 4);
    let mut c = LinearConstraints::default();
    let push = |c: &mut LinearConstraints, terms: &[(usize, f64)], label: &str| {
        c.push(ConstraintRow { terms: terms.to_vec(), rhs: 0.0, label: label.to_string() })
    };
    push(&mut c, &[(idx(0, 0, 0, r), 1.0), (idx(0, 0, 0, ry), h2)], "support r.x");
    push(&mut c, &[(idx(0, 0, 0, r + 1), 1.0), (idx(0, 0, 0, ry + 1), h2)], "support r.y");
    c.fix(idx(0, 0, 0, rx + 1), 0.0, "support r_x.y");
    c.fix(idx(0, 0, 0, ry), 0.0, "support r_y.x");
    for j in 0..columns {
        for end in 0..2 {
            for d in 0..2 {
                push(
                    &mut c,
                    &[
                        (idx(j, 0, end, r + d), 1.0),
                        (idx(j, 0, end, ry + d), h2),
                        (idx(j, 1, end, r + d), -1.0),
                        (idx(j, 1, end, ry + d), h2),
                    ],
                    "tie r",
                );
                push(&mut c, &[(idx(j, 0, end, rx + d), 1.0), (idx(j, 1, end, rx + d), -1.0)], "tie r_x");
                push(&mut c, &[(idx(j, 0, end, ry + d), 1.0), (idx(j, 1, end, ry + d), -1.0)], "tie r_y");
            }
        }
        if j + 1 < columns {
            for d in 0..2 {
                push(
                    &mut c,
                    &[
                        (idx(j, 0, 1, r + d), 1.0),
                        (idx(j, 0, 1, ry + d), h2),
                        (idx(j + 1, 0, 0, r + d), -1.0),
                        (idx(j + 1, 0, 0, ry + d), -h2),
                    ],
                    "assembly r",
                );
                push(&mut c, &[(idx(j, 0, 1, rx + d), 1.0), (idx(j + 1, 0, 0, rx + d), -1.0)], "assembly r_x");
                push(&mut c, &[(idx(j, 0, 1, ry + d), 1.0), (idx(j + 1, 0, 0, ry + d), -1.0)], "assembly r_y");
            }
        }
    }
    (columns * 24, c)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("elimination");
    for &columns in &[100usize, 1_000, 10_000] {
        let (n, rows) = laminate_type1(columns);
        group.bench_with_input(BenchmarkId::new("laminate_type1_c1", columns), &columns, |b, _| {
            b.iter(|| eliminate(n, &rows, DEFAULT_TOLERANCE).map(|r| r.n_reduced()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
