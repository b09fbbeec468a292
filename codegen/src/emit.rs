//! Rust emitter: one straight-line function per [`FunctionSpec`], as tokens (proc-macro2 + quote) and as
//! readable source text ([`crate::render`]).
//!
//! The function reads each used input and parameter once into a `let`, computes every planned node in its
//! own `let tN: f64 = …;` (the arithmetic form and the op count come from [`crate::schedule`]), and writes
//! each store right after its value is computed, stores keeping their given order. Node variables are `t<id>` (power temporaries `t<id>p<k>`); input and parameter locals are
//! `<array>_<index>`, so the two families never collide. Negative literals are written as a unary minus in
//! front of a positive literal, only where precedence makes that exact (`-2f64 * x` is `(-2)·x`). No
//! `mul_add`: without the `fma` target feature it is a libm call. The output depends only on the graph and
//! the spec, never on hash-map order, so it is bit-identical across runs.

use crate::expr::{ExprId, Graph, Node};
use crate::schedule::{Form, Monomial, OpCount, plan};
use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};
use quote::{format_ident, quote};

/// An output argument `name: &mut [f64; len]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputArray {
    /// Argument name.
    pub name: String,
    /// Array length.
    pub len: usize,
}

/// How a store writes its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StoreMode {
    /// `out[i] = v;`
    Assign,
    /// `out[i] += v;` (lets several kernels, e.g. quadrature points, add into one array).
    Accumulate,
}

/// One write of a graph value into an output array.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Store {
    /// Index into [`FunctionSpec::outputs`].
    pub output: usize,
    /// Element of that array.
    pub index: usize,
    /// The value written.
    pub value: ExprId,
    /// Assignment or accumulation.
    pub mode: StoreMode,
}

/// Everything about one generated function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionSpec {
    /// Function name.
    pub name: String,
    /// Emit `pub fn`.
    pub public: bool,
    /// Add `#[inline(never)]` (keeps large kernels out of their callers, and visible in profiles).
    pub inline_never: bool,
    /// Doc comment, one `///` line per line of text.
    pub doc: Option<String>,
    /// `(name, len)`: `Input(i)` reads `name[i]` from an argument `name: &[f64; len]`.
    pub inputs: (String, usize),
    /// `(name, len)`: `Param(i)` reads `name[i]` from an argument `name: &[f64; len]`.
    pub params: (String, usize),
    /// `(name, len)`: `Param(params.1 + j)` reads `name[j]` from an argument `name: &[f64; len]` after the
    /// params (a station's numbers, passed by reference instead of copied behind the parameters); `None`: every
    /// parameter index is below `params.1`.
    pub numbers: Option<(String, usize)>,
    /// Output arguments `name: &mut [f64; len]`, after inputs and params.
    pub outputs: Vec<OutputArray>,
    /// The writes, emitted in this order, each as soon as its value (and every earlier write) is computed.
    pub stores: Vec<Store>,
}

/// A generated function.
#[derive(Clone, Debug)]
pub struct EmittedFunction {
    /// The function item as tokens.
    pub tokens: proc_macro2::TokenStream,
    /// The same function as text, one statement per line.
    pub source: String,
    /// Operations the function performs, as written (see [`crate::schedule`]); accumulating stores
    /// count one add each.
    pub ops: OpCount,
    /// Number of `let` statements (what rustc's compile time and stack use scale with).
    pub lets: usize,
}

/// Emits `f` over the graph `g`.
///
/// # Panics
/// On an inconsistent spec — a store outside its output array, an input or parameter index beyond the
/// declared length, argument names that are not identifiers, are repeated, or look like node variables
/// (`t` followed by a digit) — since these are bugs in the generator's caller, not runtime conditions.
pub fn emit_function(g: &Graph, f: &FunctionSpec) -> EmittedFunction {
    check_names(f);
    for s in &f.stores {
        let out =
            f.outputs.get(s.output).unwrap_or_else(|| panic!("{}: store into missing output {}", f.name, s.output));
        assert!(s.index < out.len, "{}: store {}[{}] beyond length {}", f.name, out.name, s.index, out.len);
    }
    let roots: Vec<ExprId> = f.stores.iter().map(|s| s.value).collect();
    let plan = plan(g, &roots);
    if let Some(&i) = plan.inputs.last() {
        assert!((i as usize) < f.inputs.1, "{}: reads {}[{i}] beyond length {}", f.name, f.inputs.0, f.inputs.1);
    }
    if let Some(&i) = plan.params.last() {
        let len = f.params.1 + f.numbers.as_ref().map_or(0, |n| n.1);
        assert!((i as usize) < len, "{}: reads parameter {i} beyond length {len}", f.name);
    }

    // Statements are written into one token buffer for the whole body, so each token is built once and never
    // copied between intermediate streams; the text is rendered from the finished tokens ([`crate::render`]).
    let numbers = f.numbers.as_ref().map(|(name, _)| (name.as_str(), f.params.1 as u32));
    let w = Writer { g, input: &f.inputs.0, param: &f.params.0, numbers };
    let mut body = Body { tokens: Vec::new(), stmt_start: 0, statements: 0 };
    let leaves =
        plan.inputs.iter().map(|&i| (f.inputs.0.as_str(), i)).chain(plan.params.iter().map(|&i| w.param_leaf(i)));
    for (array, i) in leaves {
        let t = body.begin_let(leaf_var(array, i));
        t.push(ident(array).into());
        let index = Literal::usize_unsuffixed(i as usize);
        t.push(Group::new(Delimiter::Bracket, TokenTree::from(index).into()).into());
        body.end();
    }
    // Each store is written as soon as its value is computed (stores keep their relative order), so a value
    // does not stay live until the end of a long function just to be stored.
    let mut position = vec![0usize; g.len()];
    for (k, &id) in plan.lets.iter().enumerate() {
        position[id.index()] = k + 1;
    }
    let mut at = Vec::with_capacity(f.stores.len());
    let mut last = 0;
    for s in &f.stores {
        last = last.max(position[s.value.index()]);
        at.push(last);
    }
    let mut output_used = vec![false; f.outputs.len()];
    let mut next_store = 0;
    let mut ops = OpCount::default();
    let mut store = |body: &mut Body, ops: &mut OpCount, s: &Store| {
        let accumulate = s.mode == StoreMode::Accumulate;
        if accumulate && g.as_constant(s.value) == Some(0.0) {
            return; // `+= 0.0` does nothing
        }
        output_used[s.output] = true;
        ops.adds += u64::from(accumulate);
        let t = &mut body.tokens;
        t.push(ident(&f.outputs[s.output].name).into());
        let index = Literal::usize_unsuffixed(s.index);
        t.push(Group::new(Delimiter::Bracket, TokenTree::from(index).into()).into());
        if accumulate {
            t.push(Punct::new('+', Spacing::Joint).into());
        }
        t.push(Punct::new('=', Spacing::Alone).into());
        w.store_value(t, s.value);
        body.end();
    };
    for k in 0..=plan.lets.len() {
        if k > 0 {
            let id = plan.lets[k - 1];
            let form = plan.form(g, id);
            ops += form.ops();
            w.compute(&mut body, id, &form);
        }
        while next_store < f.stores.len() && at[next_store] == k {
            store(&mut body, &mut ops, &f.stores[next_store]);
            next_store += 1;
        }
    }
    let lets = body.statements;

    let arg = |name: &str, used: bool| if used { ident(name) } else { format_ident!("_{}", name) };
    let mut args = Vec::with_capacity(3 + f.outputs.len());
    let reads_params = plan.params.iter().any(|&i| (i as usize) < f.params.1);
    let reads_numbers = plan.params.iter().any(|&i| (i as usize) >= f.params.1);
    let mut read_arrays =
        vec![(&f.inputs.0, f.inputs.1, !plan.inputs.is_empty()), (&f.params.0, f.params.1, reads_params)];
    read_arrays.extend(f.numbers.iter().map(|(name, len)| (name, *len, reads_numbers)));
    for (name, len, used) in read_arrays {
        let (a, len) = (arg(name, used), Literal::usize_unsuffixed(len));
        args.push(quote!(#a: &[f64; #len]));
    }
    for (o, &used) in f.outputs.iter().zip(&output_used) {
        let (a, len) = (arg(&o.name, used), Literal::usize_unsuffixed(o.len));
        args.push(quote!(#a: &mut [f64; #len]));
    }
    let name = ident(&f.name);
    let vis = if f.public { quote!(pub) } else { TokenStream::new() };
    let signature = quote!(#vis fn #name(#(#args),*));

    let doc_lines: Vec<String> = f.doc.iter().flat_map(|d| d.lines()).map(|l| format!(" {l}")).collect();
    let inline = if f.inline_never { quote!(#[inline(never)]) } else { TokenStream::new() };
    let block = Group::new(Delimiter::Brace, body.tokens.into_iter().collect());
    let tokens = quote! {
        #(#[doc = #doc_lines])*
        #inline
        #signature #block
    };

    let source = crate::render::source(&tokens);

    EmittedFunction { tokens, source, ops, lets }
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// `t` followed by a digit: the shape of node variables, which an argument must not shadow.
fn looks_like_node_var(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next() == Some('t') && chars.next().is_some_and(|c| c.is_ascii_digit())
}

fn check_names(f: &FunctionSpec) {
    let mut names: Vec<&str> = vec![&f.inputs.0, &f.params.0];
    names.extend(f.numbers.iter().map(|n| n.0.as_str()));
    names.extend(f.outputs.iter().map(|o| o.name.as_str()));
    for (i, n) in names.iter().enumerate() {
        assert!(!looks_like_node_var(n), "{}: argument name `{n}` collides with node variables t<id>", f.name);
        assert!(!names[..i].contains(n), "{}: argument name `{n}` is used twice", f.name);
    }
}

/// The function body under construction: its tokens, and how many `let`s it has.
struct Body {
    tokens: Vec<TokenTree>,
    stmt_start: usize,
    statements: usize,
}

impl Body {
    /// Starts `let <var>: f64 =` and returns the buffer for the right-hand side.
    fn begin_let(&mut self, var: Ident) -> &mut Vec<TokenTree> {
        let t = &mut self.tokens;
        t.push(ident("let").into());
        t.push(var.into());
        t.push(Punct::new(':', Spacing::Alone).into());
        t.push(ident("f64").into());
        t.push(Punct::new('=', Spacing::Alone).into());
        &mut self.tokens
    }

    /// Ends the current statement with `;`, and counts it when it is a `let`.
    fn end(&mut self) {
        self.tokens.push(Punct::new(';', Spacing::Alone).into());
        let stmt = &self.tokens[self.stmt_start..];
        self.statements += usize::from(matches!(&stmt[0], TokenTree::Ident(i) if i == "let"));
        self.stmt_start = self.tokens.len();
    }
}

fn punct(t: &mut Vec<TokenTree>, ch: char) {
    t.push(Punct::new(ch, Spacing::Alone).into());
}

/// A positive literal (the emitter writes signs as operators).
fn literal(t: &mut Vec<TokenTree>, v: f64) {
    t.push(Literal::f64_suffixed(v).into());
}

fn paren(t: &mut Vec<TokenTree>, inner: Vec<TokenTree>) {
    t.push(Group::new(Delimiter::Parenthesis, inner.into_iter().collect()).into());
}

/// The local holding element `i` of the array whose locals are prefixed `prefix`: `e_3`.
fn leaf_var(prefix: &str, i: u32) -> Ident {
    format_ident!("{}_{}", prefix, i)
}

fn node_var(id: ExprId) -> Ident {
    format_ident!("t{}", id.0)
}

/// A factor of a power chain: the base, or a squaring temporary.
#[derive(Clone, Copy)]
enum ChainFactor {
    Base,
    Square(u32),
}

/// Spells forms as tokens.
struct Writer<'a> {
    g: &'a Graph,
    input: &'a str,
    param: &'a str,
    /// The numbers argument and the first parameter index it holds ([`FunctionSpec::numbers`]).
    numbers: Option<(&'a str, u32)>,
}

impl Writer<'_> {
    /// The array and index parameter `i` is read from.
    fn param_leaf(&self, i: u32) -> (&str, u32) {
        match self.numbers {
            Some((name, first)) if i >= first => (name, i - first),
            _ => (self.param, i),
        }
    }

    /// An already computed value: a local, a node variable, or a literal (negative ones parenthesised).
    fn value(&self, t: &mut Vec<TokenTree>, id: ExprId) {
        match *self.g.node(id) {
            Node::Const(bits) => {
                let v = f64::from_bits(bits);
                if v < 0.0 {
                    let mut inner = Vec::with_capacity(2);
                    punct(&mut inner, '-');
                    literal(&mut inner, -v);
                    paren(t, inner);
                } else {
                    literal(t, v);
                }
            }
            Node::Input(i) => t.push(leaf_var(self.input, i).into()),
            Node::Param(i) => {
                let (array, i) = self.param_leaf(i);
                t.push(leaf_var(array, i).into())
            }
            _ => t.push(node_var(id).into()),
        }
    }

    /// A stored value: like [`Writer::value`], but a whole expression, so negative literals need no parentheses.
    fn store_value(&self, t: &mut Vec<TokenTree>, id: ExprId) {
        match self.g.as_constant(id) {
            Some(v) if v < 0.0 => {
                punct(t, '-');
                literal(t, -v);
            }
            _ => self.value(t, id),
        }
    }

    /// Appends the `let` (or, for long powers, the `let`s) computing `id`.
    fn compute(&self, body: &mut Body, id: ExprId, form: &Form) {
        if let Form::Power { base, exp } = *form {
            let chain = self.power_chain(body, id, base, exp.unsigned_abs());
            let t = body.begin_let(node_var(id));
            if exp > 0 {
                self.chain_product(t, id, base, &chain);
            } else {
                literal(t, 1.0);
                punct(t, '/');
                if chain.len() == 1 {
                    self.chain_product(t, id, base, &chain);
                } else {
                    let mut inner = Vec::new();
                    self.chain_product(&mut inner, id, base, &chain);
                    paren(t, inner);
                }
            }
            body.end();
            return;
        }
        let t = body.begin_let(node_var(id));
        match *form {
            Form::Sum { constant, ref terms } => {
                let mut first = true;
                if let Some(c) = constant {
                    if c < 0.0 {
                        punct(t, '-');
                    }
                    literal(t, c.abs());
                    first = false;
                }
                for m in terms {
                    if m.negative {
                        punct(t, '-');
                    } else if !first {
                        punct(t, '+');
                    }
                    self.monomial(t, m);
                    first = false;
                }
            }
            Form::Product(ref m) => {
                if m.negative {
                    punct(t, '-');
                }
                self.monomial(t, m);
            }
            Form::Sqrt(x) => self.method(t, x, "sqrt", None),
            Form::Cbrt(x) => self.method(t, x, "cbrt", None),
            Form::Powf(x, c) => self.method(t, x, "powf", Some(c)),
            Form::Ln(x) => self.method(t, x, "ln", None),
            Form::Exp(x) => self.method(t, x, "exp", None),
            Form::Power { .. } => unreachable!("handled above"),
        }
        body.end();
    }

    /// `x.name()` or `x.name(c)`.
    fn method(&self, t: &mut Vec<TokenTree>, x: ExprId, name: &str, arg: Option<f64>) {
        self.value(t, x);
        punct(t, '.');
        t.push(ident(name).into());
        let mut inner = Vec::new();
        if let Some(c) = arg {
            if c < 0.0 {
                punct(&mut inner, '-');
            }
            literal(&mut inner, c.abs());
        }
        paren(t, inner);
    }

    /// `coef * n1 * n1 * n2 / (d1 * d2)`, without its sign.
    fn monomial(&self, t: &mut Vec<TokenTree>, m: &Monomial) {
        let mut first = true;
        if let Some(c) = m.coef {
            literal(t, c);
            first = false;
        }
        for &(x, k) in &m.num {
            for _ in 0..k {
                if !first {
                    punct(t, '*');
                }
                self.value(t, x);
                first = false;
            }
        }
        if first {
            literal(t, 1.0);
        }
        let nd: u32 = m.den.iter().map(|&(_, k)| k).sum();
        if nd == 0 {
            return;
        }
        punct(t, '/');
        let mut inner = Vec::new();
        let d = if nd == 1 { &mut *t } else { &mut inner };
        let mut first = true;
        for &(x, k) in &m.den {
            for _ in 0..k {
                if !first {
                    punct(d, '*');
                }
                self.value(d, x);
                first = false;
            }
        }
        if nd > 1 {
            paren(t, inner);
        }
    }

    /// Factors whose product is `baseⁿ` (n ≥ 1), emitting the squarings `t<id>p<2ᵏ>` they need; together
    /// they take exactly [`crate::schedule::power_muls`]`(n)` multiplications.
    fn power_chain(&self, body: &mut Body, id: ExprId, base: ExprId, n: u32) -> Vec<ChainFactor> {
        if n <= 3 {
            return vec![ChainFactor::Base; n as usize];
        }
        let top = 31 - n.leading_zeros(); // 2^top ≤ n < 2^(top+1), top ≥ 2
        let square = |k: u32| if k == 0 { ChainFactor::Base } else { ChainFactor::Square(1 << k) };
        for k in 1..top {
            let t = body.begin_let(format_ident!("t{}p{}", id.0, 1u32 << k));
            self.chain_product(t, id, base, &[square(k - 1), square(k - 1)]);
            body.end();
        }
        let mut factors = vec![square(top - 1), square(top - 1)];
        factors.extend((0..top).rev().filter(|k| n & (1 << k) != 0).map(square));
        factors
    }

    fn chain_product(&self, t: &mut Vec<TokenTree>, id: ExprId, base: ExprId, factors: &[ChainFactor]) {
        for (i, f) in factors.iter().enumerate() {
            if i > 0 {
                punct(t, '*');
            }
            match *f {
                ChainFactor::Base => self.value(t, base),
                ChainFactor::Square(p) => t.push(format_ident!("t{}p{}", id.0, p).into()),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(stores: Vec<Store>) -> FunctionSpec {
        FunctionSpec {
            name: "kernel".into(),
            public: true,
            inline_never: true,
            doc: Some("Test kernel.\nSecond line.".into()),
            inputs: ("e".into(), 3),
            params: ("p".into(), 2),
            numbers: None,
            outputs: vec![OutputArray { name: "q".into(), len: 3 }, OutputArray { name: "k".into(), len: 1 }],
            stores,
        }
    }

    #[test]
    fn readable_forms() {
        let mut g = Graph::new();
        let (a, b, c) = (g.input(0), g.input(1), g.input(2));
        let two_b = g.scale(2.0, b);
        let s = g.sub(a, two_b);
        let q = g.div(a, c);
        let r = g.sqrt(s);
        let r2 = g.powi(r, -1);
        let a13 = g.powi(a, 13);
        let cb = g.powf(c, 1.0 / 3.0);
        let na = g.neg(a);
        let f = spec(vec![
            Store { output: 0, index: 0, value: s, mode: StoreMode::Assign },
            Store { output: 0, index: 1, value: q, mode: StoreMode::Accumulate },
            Store { output: 0, index: 2, value: r2, mode: StoreMode::Assign },
            Store { output: 1, index: 0, value: a13, mode: StoreMode::Assign },
            Store { output: 1, index: 0, value: cb, mode: StoreMode::Accumulate },
            Store { output: 1, index: 0, value: na, mode: StoreMode::Accumulate },
        ]);
        let out = emit_function(&g, &f);
        let src = &out.source;
        assert!(src.starts_with("/// Test kernel.\n/// Second line.\n#[inline(never)]\n"), "{src}");
        assert!(
            src.contains("pub fn kernel(e: &[f64; 3], _p: &[f64; 2], q: &mut [f64; 3], k: &mut [f64; 1]) {"),
            "{src}"
        );
        assert!(src.contains("    let e_0: f64 = e[0];\n"), "{src}");
        assert!(src.contains(" = e_0 - 2f64 * e_1;\n"), "{src}");
        assert!(src.contains(" = e_0 / e_2;\n"), "{src}");
        assert!(src.contains(".sqrt();\n"), "{src}");
        assert!(src.contains(" = e_2.cbrt();\n"), "{src}");
        assert!(src.contains(" = -e_0;\n"), "{src}");
        assert!(src.contains("p4 * "), "{src}");
        assert!(src.contains("    q[1] += t"), "{src}");
        assert_eq!(out.lets, src.matches("let ").count());
    }

    #[test]
    fn constant_stores() {
        let mut g = Graph::new();
        let m = g.constant(-2.5);
        let z = g.zero();
        let f = spec(vec![
            Store { output: 0, index: 0, value: m, mode: StoreMode::Assign },
            Store { output: 1, index: 0, value: z, mode: StoreMode::Accumulate },
        ]);
        let out = emit_function(&g, &f);
        assert!(out.source.contains("    q[0] = -2.5f64;\n"), "{}", out.source);
        assert!(out.source.contains("_e: &[f64; 3], _p: &[f64; 2], q: &mut [f64; 3], _k: &mut [f64; 1]"));
        assert_eq!(out.ops, OpCount::default());
    }

    #[test]
    #[should_panic(expected = "beyond length")]
    fn store_out_of_range_panics() {
        let mut g = Graph::new();
        let x = g.input(0);
        emit_function(&g, &spec(vec![Store { output: 1, index: 1, value: x, mode: StoreMode::Assign }]));
    }
}
