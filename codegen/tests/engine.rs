//! End-to-end tests of the symbolic engine: derivatives against finite differences and dual numbers on
//! random DAGs, hash-consing, deterministic emission, emitted code compiled with rustc and compared with the
//! interpreter, honest op counts, and generation speed on a large DAG.

use ancf_codegen::diff::{derivative, jacobian, jacobian_upper};
use ancf_codegen::emit::{EmittedFunction, FunctionSpec, OutputArray, Store, StoreMode, emit_function};
use ancf_codegen::expr::{ExprId, Graph, Node, powf_value};
use ancf_codegen::schedule::{OpCount, schedule};
use proc_macro2::{TokenStream, TokenTree};
use std::time::Instant;

/// xorshift64*: deterministic test randomness without the rand crate.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

const N_IN: usize = 4;
const N_PAR: usize = 2;

/// A random DAG mixing every operation. Arguments of sqrt, ln and powf are made positive (`a² + c`);
/// a candidate node is kept only if its value at `point` is moderate, so finite differences there are
/// well conditioned. Returns the graph and a few roots.
fn random_dag(seed: u64, size: usize, point: (&[f64], &[f64])) -> (Graph, Vec<ExprId>) {
    let mut rng = Rng(seed);
    let mut g = Graph::new();
    let mut pool: Vec<ExprId> = (0..N_IN).map(|i| g.input(i)).collect();
    pool.extend((0..N_PAR).map(|i| g.param(i)));
    for _ in 0..3 {
        let c = g.constant(rng.range(-2.0, 2.0));
        pool.push(c);
    }
    let exponents = [0.7, -2.0 / 3.0, 1.0 / 3.0, 1.5, -0.5, 2.3, 4.0 / 3.0];
    let mut attempts = 0;
    while pool.len() < size && attempts < 100 * size {
        attempts += 1;
        let a = pool[rng.below(pool.len())];
        let b = pool[rng.below(pool.len())];
        let positive = |g: &mut Graph, x: ExprId, rng: &mut Rng| {
            let x2 = g.mul(x, x);
            let c = g.constant(rng.range(0.5, 1.5));
            g.add(x2, c)
        };
        let node = match rng.below(13) {
            0 => g.add(a, b),
            1 => g.sub(a, b),
            2 => g.mul(a, b),
            3 => {
                let d = positive(&mut g, b, &mut rng);
                g.div(a, d)
            }
            4 => {
                let n = [-3, -2, -1, 2, 3, 4, 5][rng.below(7)];
                g.powi(a, n)
            }
            5 => {
                let p = positive(&mut g, a, &mut rng);
                g.sqrt(p)
            }
            6 => {
                let p = positive(&mut g, a, &mut rng);
                g.ln(p)
            }
            7 => {
                let p = positive(&mut g, a, &mut rng);
                g.powf(p, exponents[rng.below(exponents.len())])
            }
            8 => {
                let s = g.scale(0.3, a);
                g.exp(s)
            }
            9 => {
                let terms: Vec<ExprId> = (0..3 + rng.below(3))
                    .map(|_| {
                        let t = pool[rng.below(pool.len())];
                        g.scale(rng.range(-3.0, 3.0), t)
                    })
                    .collect();
                g.sum(&terms)
            }
            10 => g.product(&[a, b, a]),
            11 => {
                let ab = g.mul(a, b);
                let d = positive(&mut g, ab, &mut rng);
                g.powi(d, -2)
            }
            _ => {
                let c = g.constant(rng.range(-4.0, 4.0));
                g.sub(c, a)
            }
        };
        let v = g.eval(&[node], point.0, point.1)[0];
        if v.is_finite() && (1e-3..1e3).contains(&v.abs()) && !pool.contains(&node) {
            pool.push(node);
        }
    }
    let roots = pool[pool.len() - 6..].to_vec();
    (g, roots)
}

/// Forward-mode dual numbers over the graph: a reference derivative independent of the symbolic rules.
fn dual_eval(g: &Graph, roots: &[ExprId], x: &[f64], p: &[f64], wrt: usize) -> Vec<f64> {
    let top = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
    let mut val = vec![(0.0f64, 0.0f64); top];
    for i in 0..top {
        let at = |id: &ExprId| val[id.index()];
        val[i] = match g.node(ExprId(i as u32)) {
            Node::Const(b) => (f64::from_bits(*b), 0.0),
            Node::Input(k) => (x[*k as usize], if *k as usize == wrt { 1.0 } else { 0.0 }),
            Node::Param(k) => (p[*k as usize], 0.0),
            Node::Add(ops) => ops.iter().map(at).fold((0.0, 0.0), |(a, da), (b, db)| (a + b, da + db)),
            Node::Mul(ops) => ops.iter().map(at).fold((1.0, 0.0), |(a, da), (b, db)| (a * b, da * b + a * db)),
            Node::Pow(y, n) => {
                let (v, dv) = at(y);
                (v.powi(*n), f64::from(*n) * v.powi(n - 1) * dv)
            }
            Node::Powf(y, c) => {
                let (v, dv) = at(y);
                let c = f64::from_bits(*c);
                (powf_value(v, c), c * v.powf(c - 1.0) * dv)
            }
            Node::Sqrt(y) => {
                let (v, dv) = at(y);
                (v.sqrt(), 0.5 * dv / v.sqrt())
            }
            Node::Ln(y) => {
                let (v, dv) = at(y);
                (v.ln(), dv / v)
            }
            Node::Exp(y) => {
                let (v, dv) = at(y);
                (v.exp(), v.exp() * dv)
            }
        };
    }
    roots.iter().map(|r| val[r.index()].1).collect()
}

fn point(rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    ((0..N_IN).map(|_| rng.range(-1.5, 1.5)).collect(), (0..N_PAR).map(|_| rng.range(0.5, 2.0)).collect())
}

/// Derivatives of random DAGs against dual numbers (relative 1e-9) and central finite differences of
/// `Graph::eval` (h = 1e-5, relative 1e-5; both relative to max(1, |value|, |derivative|)).
#[test]
fn derivatives_match_dual_numbers_and_finite_differences() {
    let mut checked = 0;
    for seed in 1..=25u64 {
        let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let (x, p) = point(&mut rng);
        let (mut g, roots) = random_dag(seed, 60, (&x, &p));
        let jac = jacobian(&mut g, &roots, N_IN);
        let upper = jacobian_upper(&mut g, &roots, N_IN);
        let f0 = g.eval(&roots, &x, &p);
        for j in 0..N_IN {
            let col: Vec<ExprId> = jac.iter().map(|row| row[j]).collect();
            assert_eq!(col, derivative(&mut g, &roots, j), "jacobian column {j} differs from derivative()");
            let sym = g.eval(&col, &x, &p);
            let dual = dual_eval(&g, &roots, &x, &p, j);
            let h = 1e-5;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (g.eval(&roots, &xp, &p), g.eval(&roots, &xm, &p));
            for i in 0..roots.len() {
                let scale = 1f64.max(sym[i].abs()).max(f0[i].abs());
                assert!(
                    (sym[i] - dual[i]).abs() <= 1e-9 * scale,
                    "seed {seed} root {i} wrt {j}: symbolic {} vs dual {}",
                    sym[i],
                    dual[i]
                );
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    (sym[i] - fd).abs() <= 1e-5 * scale,
                    "seed {seed} root {i} wrt {j}: symbolic {} vs FD {fd}",
                    sym[i]
                );
                if j >= i {
                    assert_eq!(upper[i][j], Some(jac[i][j]));
                } else {
                    assert_eq!(upper[i][j], None);
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 25 * N_IN * 6);
}

#[test]
fn product_of_repeated_factors_differentiates() {
    let mut g = Graph::new();
    let (x, y) = (g.input(0), g.input(1));
    let s = g.add(x, y);
    let r = g.sqrt(s);
    // x·x·y·s·s·r·x⁻¹ = x y s^(5/2)
    let inv = g.powi(x, -1);
    let f = g.product(&[x, x, y, s, s, r, inv]);
    let d = derivative(&mut g, &[f], 0)[0];
    let (xv, yv) = (0.7, 1.3);
    let sv: f64 = xv + yv;
    let want = yv * sv.powf(2.5) + xv * yv * 2.5 * sv.powf(1.5);
    let got = g.eval(&[d], &[xv, yv], &[])[0];
    assert!((got - want).abs() < 1e-13 * want.abs(), "{got} vs {want}");
}

#[test]
fn hash_consing_keeps_polynomials_small() {
    let mut g = Graph::new();
    let build = |g: &mut Graph| {
        // (1 + x + y)^2 written out by hand as a sum of products.
        let (x, y) = (g.input(0), g.input(1));
        let one = g.one();
        let terms = [one, x, y];
        let mut products = Vec::new();
        for &a in &terms {
            for &b in &terms {
                products.push(g.mul(a, b));
            }
        }
        g.sum(&products)
    };
    let first = build(&mut g);
    let after_first = g.len();
    let second = build(&mut g);
    assert_eq!(first, second);
    assert_eq!(g.len(), after_first, "second build created nodes");
    // 1, e0, e1, x², xy, y², 2x, 2y, 2xy, constant 2 and the sum: nothing else.
    assert!(after_first <= 14, "{after_first} nodes");
    let v = g.eval(&[first], &[0.5, 0.25], &[])[0];
    assert_eq!(v, 1.75 * 1.75);
}

/// A kernel with several outputs, both store modes, negative constants, divisions, integer powers
/// (short and long, positive and negative), sqrt, cbrt, powf, ln, exp, plus a random DAG and its Jacobian.
fn test_kernel() -> (Graph, FunctionSpec) {
    let mut g = Graph::new();
    let e: Vec<ExprId> = (0..N_IN).map(|i| g.input(i)).collect();
    let p: Vec<ExprId> = (0..N_PAR).map(|i| g.param(i)).collect();
    let mut values = Vec::new();
    let two_e1 = g.scale(-2.5, e[1]);
    values.push(g.sum(&[e[0], two_e1, p[0]])); // e0 - 2.5 e1 + p0
    let c = g.constant(-3.0);
    values.push(g.sub(c, e[2]));
    values.push(g.div(e[0], e[3]));
    let e0e1 = g.mul(e[0], e[1]);
    let den = g.mul(p[1], e[2]);
    values.push(g.div(e0e1, den));
    for n in [2, 3, 5, 8, 13, -1, -2, -6] {
        values.push(g.powi(e[1], n));
    }
    let e3sq = g.mul(e[3], e[3]);
    let one = g.one();
    let pos = g.add(e3sq, one);
    values.push(g.sqrt(pos));
    values.push(g.ln(pos));
    values.push(g.powf(pos, 0.37));
    values.push(g.powf(pos, -2.0 / 3.0));
    values.push(g.powf(e[0], 1.0 / 3.0));
    let sc = g.scale(0.5, e[2]);
    values.push(g.exp(sc));
    let ne = g.neg(e[3]);
    values.push(ne);
    values.push(p[1]);
    values.push(g.constant(-0.125));

    let mut rng = Rng(7);
    let (x, pp) = point(&mut rng);
    let (rg, roots) = random_dag(42, 80, (&x, &pp));
    // Rebuild the random DAG's roots and Jacobian inside this graph by replaying it.
    let replayed = replay(&rg, &mut g, &roots);
    values.extend(&replayed);
    let jac = jacobian(&mut g, &replayed, N_IN);
    values.extend(jac.iter().flatten());

    let nq = values.len().div_ceil(2);
    let mut stores = Vec::new();
    for (i, &v) in values.iter().enumerate() {
        let (output, index) = if i < nq { (0, i) } else { (1, i - nq) };
        let mode = if i % 3 == 0 { StoreMode::Accumulate } else { StoreMode::Assign };
        stores.push(Store { output, index, value: v, mode });
    }
    // A second accumulation into an already written element.
    stores.push(Store { output: 0, index: 1, value: values[2], mode: StoreMode::Accumulate });
    let spec = FunctionSpec {
        name: "kernel".into(),
        public: true,
        inline_never: true,
        doc: Some("Engine test kernel.".into()),
        inputs: ("e".into(), N_IN),
        params: ("p".into(), N_PAR),
        numbers: None,
        outputs: vec![
            OutputArray { name: "q".into(), len: nq },
            OutputArray { name: "k".into(), len: values.len() - nq },
        ],
        stores,
    };
    (g, spec)
}

/// Copies the cone of `roots` from one graph into another through the public builders.
fn replay(from: &Graph, to: &mut Graph, roots: &[ExprId]) -> Vec<ExprId> {
    let top = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
    let mut map = Vec::with_capacity(top);
    for i in 0..top {
        let m = |id: &ExprId| -> ExprId { map[id.index()] };
        let id = match from.node(ExprId(i as u32)) {
            Node::Const(b) => to.constant(f64::from_bits(*b)),
            Node::Input(k) => to.input(*k as usize),
            Node::Param(k) => to.param(*k as usize),
            Node::Add(ops) => {
                let ops: Vec<ExprId> = ops.iter().map(m).collect();
                to.sum(&ops)
            }
            Node::Mul(ops) => {
                let ops: Vec<ExprId> = ops.iter().map(m).collect();
                to.product(&ops)
            }
            Node::Pow(x, n) => to.powi(m(x), *n),
            Node::Powf(x, c) => to.powf(m(x), f64::from_bits(*c)),
            Node::Sqrt(x) => to.sqrt(m(x)),
            Node::Ln(x) => to.ln(m(x)),
            Node::Exp(x) => to.exp(m(x)),
        };
        map.push(id);
    }
    roots.iter().map(|r| map[r.index()]).collect()
}

/// Expected output arrays: the stores replayed on the interpreter's values.
fn expected_outputs(g: &Graph, spec: &FunctionSpec, x: &[f64], p: &[f64], init: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let roots: Vec<ExprId> = spec.stores.iter().map(|s| s.value).collect();
    let vals = g.eval(&roots, x, p);
    let mut out = init.to_vec();
    for (s, v) in spec.stores.iter().zip(vals) {
        match s.mode {
            StoreMode::Assign => out[s.output][s.index] = v,
            StoreMode::Accumulate => out[s.output][s.index] += v,
        }
    }
    out
}

fn initial_outputs(spec: &FunctionSpec) -> Vec<Vec<f64>> {
    spec.outputs.iter().map(|o| (0..o.len).map(|i| 0.25 * (i as f64 + 1.0)).collect()).collect()
}

#[test]
fn emitted_code_compiles_runs_and_matches_eval() {
    let (g, spec) = test_kernel();
    let emitted = emit_function(&g, &spec);
    syn::parse2::<syn::File>(emitted.tokens.clone()).expect("emitted tokens are valid Rust");
    if std::env::var_os("ANCF_CODEGEN_DUMP").is_some() {
        println!("{}", emitted.source);
    }

    let mut rng = Rng(99);
    let cases: Vec<(Vec<f64>, Vec<f64>)> =
        (0..4).map(|k| if k == 0 { point(&mut Rng(7)) } else { point(&mut rng) }).collect();
    let init = initial_outputs(&spec);
    let mut main = String::new();
    main.push_str(&emitted.source);
    main.push_str("\nfn main() {\n");
    for (k, (x, p)) in cases.iter().enumerate() {
        let bits = |v: &[f64]| {
            v.iter().map(|x| format!("f64::from_bits(0x{:016x})", x.to_bits())).collect::<Vec<_>>().join(", ")
        };
        main.push_str(&format!("    let e{k} = [{}];\n    let p{k} = [{}];\n", bits(x), bits(p)));
        for (o, vals) in spec.outputs.iter().zip(&init) {
            main.push_str(&format!("    let mut {}{k} = [{}];\n", o.name, bits(vals)));
        }
        main.push_str(&format!("    kernel(&e{k}, &p{k}, &mut q{k}, &mut k{k});\n"));
        main.push_str(&format!(
            "    for v in q{k}.iter().chain(k{k}.iter()) {{ println!(\"{{:016x}}\", v.to_bits()); }}\n"
        ));
    }
    main.push_str("}\n");

    let dir = std::env::temp_dir().join(format!(
        "ancf-codegen-engine-{}-{}",
        std::process::id(),
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0)
    ));
    std::fs::create_dir_all(&dir).expect("create temp dir");
    let src = dir.join("kernel.rs");
    let exe = dir.join("kernel");
    std::fs::write(&src, &main).expect("write kernel source");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let compile = std::process::Command::new(&rustc)
        .args(["-O", "--edition", "2024", "-D", "warnings", "-o"])
        .arg(&exe)
        .arg(&src)
        .output()
        .expect("run rustc");
    assert!(compile.status.success(), "rustc failed:\n{}", String::from_utf8_lossy(&compile.stderr));
    let run = std::process::Command::new(&exe).output().expect("run compiled kernel");
    assert!(run.status.success());
    let stdout = String::from_utf8(run.stdout).expect("utf-8 output");
    let got: Vec<f64> = stdout.lines().map(|l| f64::from_bits(u64::from_str_radix(l, 16).expect("hex bits"))).collect();

    let mut want = Vec::new();
    for (x, p) in &cases {
        want.extend(expected_outputs(&g, &spec, x, p, &init).into_iter().flatten());
    }
    assert_eq!(got.len(), want.len());
    let mut worst = 0.0f64;
    for (i, (a, b)) in got.iter().zip(&want).enumerate() {
        let rel = (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
        worst = worst.max(if a == b { 0.0 } else { rel });
        assert!(a == b || rel <= 1e-13, "output {i}: compiled {a:e} vs eval {b:e} (relative {rel:e})");
    }
    println!("{} outputs, {} lets, {:?}, worst relative difference {worst:e}", got.len(), emitted.lets, emitted.ops);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn source_and_tokens_are_the_same_code() {
    let (g, spec) = test_kernel();
    let emitted = emit_function(&g, &spec);
    let from_tokens = syn::parse2::<syn::File>(emitted.tokens.clone()).expect("tokens parse");
    let from_source = syn::parse_file(&emitted.source).expect("source parses");
    let item = |f: &syn::File| match &f.items[..] {
        [syn::Item::Fn(func)] => func.clone(),
        _ => panic!("expected exactly one fn item"),
    };
    let (a, b) = (item(&from_tokens), item(&from_source));
    let s = |t: &dyn quote::ToTokens| t.to_token_stream().to_string();
    assert_eq!(s(&a.sig), s(&b.sig));
    assert_eq!(s(&a.block), s(&b.block));
    assert_eq!(a.attrs.len(), b.attrs.len());
    assert_eq!(emitted.lets, emitted.source.matches("let ").count());
    assert!(!emitted.source.contains("mul_add"));
}

/// Counts the arithmetic actually written in the tokens: binary `+`/`-` (and `+=`), `*`, `/`, and calls
/// of the special functions.
fn written_ops(ts: &TokenStream) -> OpCount {
    let mut ops = OpCount::default();
    let mut prev_is_operand = false;
    let mut prev_special = false;
    for tt in ts.clone() {
        match &tt {
            TokenTree::Group(group) => {
                if prev_special {
                    ops.special += 1;
                }
                ops += written_ops(&group.stream());
                prev_is_operand = true;
            }
            TokenTree::Ident(i) => {
                prev_special = ["sqrt", "cbrt", "powf", "ln", "exp"].contains(&i.to_string().as_str());
                prev_is_operand = true;
                continue;
            }
            TokenTree::Literal(_) => prev_is_operand = true,
            TokenTree::Punct(p) => {
                match p.as_char() {
                    '+' => ops.adds += 1,
                    '-' if prev_is_operand => ops.adds += 1,
                    '*' => ops.muls += 1,
                    '/' => ops.divs += 1,
                    _ => {}
                }
                prev_is_operand = false;
            }
        }
        prev_special = false;
    }
    ops
}

#[test]
fn op_count_is_what_is_written() {
    let (g, spec) = test_kernel();
    let emitted = emit_function(&g, &spec);
    assert_eq!(written_ops(&emitted.tokens), emitted.ops);
    assert!(emitted.ops.divs > 0 && emitted.ops.special > 0 && emitted.ops.muls > 0 && emitted.ops.adds > 0);
}

#[test]
fn emission_is_deterministic() {
    let emit = || {
        let (g, spec) = test_kernel();
        emit_function(&g, &spec)
    };
    let (a, b): (EmittedFunction, EmittedFunction) = (emit(), emit());
    assert_eq!(a.source, b.source);
    assert_eq!(a.tokens.to_string(), b.tokens.to_string());
    assert_eq!(a.ops, b.ops);
    let (g, spec) = test_kernel();
    assert_eq!(emit_function(&g, &spec).source, emit_function(&g, &spec).source);
}

/// An ANCF-shaped workload: per quadrature point, four gradient components linear in 12 coordinates with
/// baked coefficients, a strain-like quadratic form and an energy with sqrt/ln/powf; Q = ∂W/∂e.
fn large_dag(points: usize) -> (Graph, Vec<ExprId>) {
    let mut rng = Rng(2024);
    let mut g = Graph::new();
    let e: Vec<ExprId> = (0..12).map(|i| g.input(i)).collect();
    let p: Vec<ExprId> = (0..4).map(|i| g.param(i)).collect();
    let mut energy = Vec::new();
    for _ in 0..points {
        let a: Vec<ExprId> = (0..4)
            .map(|_| {
                let terms: Vec<ExprId> = e
                    .iter()
                    .map(|&x| {
                        let c = if rng.below(4) == 0 { 0.0 } else { rng.range(-1.0, 1.0) };
                        g.scale(c, x)
                    })
                    .collect();
                g.sum(&terms)
            })
            .collect();
        let half = g.constant(0.5);
        let one = g.one();
        let aa = g.dot(&a[..2], &a[..2]);
        let e11 = g.sub(aa, one);
        let e11 = g.mul(half, e11);
        let bb = g.dot(&a[2..], &a[2..]);
        let e22 = g.sub(bb, one);
        let e22 = g.mul(half, e22);
        let e12 = g.dot(&a[..2], &a[2..]);
        let j = {
            let x = g.mul(a[0], a[3]);
            let y = g.mul(a[1], a[2]);
            let d = g.sub(x, y);
            let d2 = g.mul(d, d);
            g.add(d2, one)
        };
        let e11sq = g.mul(e11, e11);
        let e22sq = g.mul(e22, e22);
        let e12sq = g.mul(e12, e12);
        let s1 = g.sum(&[e11sq, e22sq]);
        let t1 = g.mul(p[0], s1);
        let t2 = g.mul(p[1], e12sq);
        let lj = g.ln(j);
        let t3 = g.mul(p[2], lj);
        let jp = g.powf(j, -2.0 / 3.0);
        let t4 = g.mul(p[3], jp);
        let w = rng.range(0.1, 1.0);
        let wsum = g.sum(&[t1, t2, t3, t4]);
        energy.push(g.scale(w, wsum));
    }
    let w = g.sum(&energy);
    let q = jacobian(&mut g, &[w], 12).remove(0);
    (g, q)
}

#[test]
fn large_dag_generates_quickly() {
    let start = Instant::now();
    let (mut g, q) = large_dag(90);
    let built = start.elapsed();
    let nodes_q = g.len();
    let t = Instant::now();
    let k = jacobian(&mut g, &q, 12);
    let jac_time = t.elapsed();
    let t = Instant::now();
    let roots: Vec<ExprId> = q.iter().copied().chain(k.iter().flatten().copied()).collect();
    let order = schedule(&g, &roots);
    let sched_time = t.elapsed();
    let t = Instant::now();
    let mut stores: Vec<Store> =
        q.iter().enumerate().map(|(i, &v)| Store { output: 0, index: i, value: v, mode: StoreMode::Assign }).collect();
    stores.extend(k.iter().flatten().enumerate().map(|(i, &v)| Store {
        output: 1,
        index: i,
        value: v,
        mode: StoreMode::Accumulate,
    }));
    let spec = FunctionSpec {
        name: "big".into(),
        public: false,
        inline_never: true,
        doc: None,
        inputs: ("e".into(), 12),
        params: ("p".into(), 4),
        numbers: None,
        outputs: vec![OutputArray { name: "q".into(), len: 12 }, OutputArray { name: "k".into(), len: 144 }],
        stores,
    };
    let emitted = emit_function(&g, &spec);
    let emit_time = t.elapsed();
    assert!(!emitted.source.is_empty());
    let total = start.elapsed();
    println!(
        "large DAG: {nodes_q} nodes with Q built in {built:?}; Jacobian (12 inputs) -> {} nodes in {jac_time:?}; \
         schedule {} nodes in {sched_time:?}; emit {} lets, {} flops, {} bytes in {emit_time:?}; total {total:?}",
        g.len(),
        order.len(),
        emitted.lets,
        emitted.ops.flops(),
        emitted.source.len()
    );
    assert!(nodes_q >= 40_000, "workload too small: {nodes_q} nodes");
    assert!(total.as_secs_f64() < 10.0, "generation took {total:?}");

    // The symmetric Jacobian's upper triangle is the same set of nodes.
    let upper = jacobian_upper(&mut g, &q, 12);
    for i in 0..12 {
        for j in i..12 {
            assert_eq!(upper[i][j], Some(k[i][j]));
        }
    }
    // Spot-check against finite differences of Q.
    let mut rng = Rng(5);
    let x: Vec<f64> = (0..12).map(|_| rng.range(-0.5, 0.5)).collect();
    let pv = [1.0, 0.7, 0.3, 0.2];
    let kv = g.eval(&k[3], &x, &pv);
    let h = 1e-6;
    let (mut xp, mut xm) = (x.clone(), x.clone());
    xp[5] += h;
    xm[5] -= h;
    let (qp, qm) = (g.eval(&q, &xp, &pv), g.eval(&q, &xm, &pv));
    let fd = (qp[3] - qm[3]) / (2.0 * h);
    assert!((kv[5] - fd).abs() <= 1e-5 * kv[5].abs().max(1.0), "K[3][5] {} vs FD {fd}", kv[5]);
}
