//! What the generated code computes: dead-code elimination, evaluation order, the arithmetic form of each
//! node, and the honest operation count of that form.
//!
//! The DAG stores canonical n-ary nodes (`a + (-2)·b`, `a·b⁻¹`, `x⁵`); the emitted code should read
//! `a - 2.0 * b`, `a / b` and a short chain of squarings. This module decides that form once ([`Form`]), so
//! that the emitter only spells it and the flop count reported in a kernel's header counts exactly what is
//! written: a subtraction is one add, a negation is free (a sign flip, counted as no flop), a division is
//! one div, `x²` is one mul, `xⁿ` costs the multiplications of repeated squaring, and `sqrt`, `cbrt`,
//! `powf`, `ln`, `exp` are one "special" each.
//!
//! Inlining is deliberately shallow: a product used only once, by a sum, is written inside that sum (so
//! `a + (-2)·b` becomes `a - 2.0 * b` instead of a separate `let`), and a small power (`x²`, `x³`, `x⁻¹`,
//! `x⁻²`, `x⁻³`) used only once, by a sum or product, is written inside it (so `a·b⁻¹` becomes `a / b`).
//! Everything else gets its own `let`, which keeps expressions flat and compile times predictable.

use crate::expr::{ExprId, Graph, Node, ONE_THIRD_BITS};
use std::ops::{Add, AddAssign};

/// Non-leaf nodes (not Const/Input/Param) reachable from `roots`, in topological (ascending id) order.
pub fn schedule(g: &Graph, roots: &[ExprId]) -> Vec<ExprId> {
    let reach = g.reachable(roots);
    reachable_non_leaves(g, &reach)
}

fn reachable_non_leaves(g: &Graph, reach: &[bool]) -> Vec<ExprId> {
    (0..reach.len()).filter(|&i| reach[i]).map(|i| ExprId(i as u32)).filter(|&id| !g.node(id).is_leaf()).collect()
}

/// Floating-point operations of generated code, by kind.
#[derive(Clone, Copy, Default, Debug, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub adds: u64,
    /// Multiplications.
    pub muls: u64,
    /// Divisions.
    pub divs: u64,
    /// Calls of `sqrt`, `cbrt`, `powf`, `ln`, `exp`.
    pub special: u64,
}

impl OpCount {
    /// Total operations, each counted as one flop.
    pub fn flops(&self) -> u64 {
        self.adds + self.muls + self.divs + self.special
    }
}

impl Add for OpCount {
    type Output = OpCount;
    fn add(self, o: OpCount) -> OpCount {
        OpCount {
            adds: self.adds + o.adds,
            muls: self.muls + o.muls,
            divs: self.divs + o.divs,
            special: self.special + o.special,
        }
    }
}

impl AddAssign for OpCount {
    fn add_assign(&mut self, o: OpCount) {
        *self = *self + o;
    }
}

/// Multiplications of `xⁿ` (n ≥ 1) by repeated squaring: ⌊log₂ n⌋ squarings plus popcount(n) − 1 products.
pub fn power_muls(n: u32) -> u64 {
    if n == 0 {
        return 0;
    }
    u64::from(31 - n.leading_zeros()) + u64::from(n.count_ones()) - 1
}

/// `± coef · Π numᵢ^kᵢ / Π denⱼ^kⱼ` with every operand a value that is already computed (a leaf or a
/// `let`) and every multiplicity `k` in 1..=3, written as repeated factors.
#[derive(Clone, Debug, PartialEq)]
pub struct Monomial {
    /// Written with a leading `-` (or as a subtraction inside a sum).
    pub negative: bool,
    /// Magnitude of the constant coefficient, `None` when it is 1.
    pub coef: Option<f64>,
    /// Numerator factors with multiplicities, in operand order. Empty means a numerator of `1.0`.
    pub num: Vec<(ExprId, u32)>,
    /// Denominator factors with multiplicities, in operand order.
    pub den: Vec<(ExprId, u32)>,
}

impl Monomial {
    /// A value used as is.
    pub fn value(id: ExprId) -> Self {
        Monomial { negative: false, coef: None, num: vec![(id, 1)], den: Vec::new() }
    }

    /// Operations to evaluate the monomial (the sign is free).
    pub fn ops(&self) -> OpCount {
        let nf = u64::from(self.coef.is_some()) + self.num.iter().map(|&(_, k)| u64::from(k)).sum::<u64>();
        let nd: u64 = self.den.iter().map(|&(_, k)| u64::from(k)).sum();
        OpCount { adds: 0, muls: nf.saturating_sub(1) + nd.saturating_sub(1), divs: u64::from(nd > 0), special: 0 }
    }
}

/// The arithmetic form in which the emitter computes one scheduled node.
#[derive(Clone, Debug, PartialEq)]
pub enum Form {
    /// `[c] ± m₁ ± m₂ …` left to right in operand order; the constant (any sign) comes first.
    Sum {
        /// Leading constant, if any.
        constant: Option<f64>,
        /// The terms; a negative term is subtracted (or negated when it comes first).
        terms: Vec<Monomial>,
    },
    /// A product or quotient.
    Product(Monomial),
    /// `baseⁿ` by repeated squaring, `1.0 / base^|n|` for negative `n`.
    Power {
        /// The base (a computed value).
        base: ExprId,
        /// The exponent, not 0 or 1.
        exp: i32,
    },
    /// `x.sqrt()`.
    Sqrt(ExprId),
    /// `x.cbrt()` (the graph's `x^(1/3)`).
    Cbrt(ExprId),
    /// `x.powf(c)`.
    Powf(ExprId, f64),
    /// `x.ln()`.
    Ln(ExprId),
    /// `x.exp()`.
    Exp(ExprId),
}

impl Form {
    /// Operations of the form, as written by the emitter.
    pub fn ops(&self) -> OpCount {
        let special = OpCount { special: 1, ..OpCount::default() };
        match self {
            Form::Sum { constant, terms } => {
                let operands = terms.len() as u64 + u64::from(constant.is_some());
                let mut ops = OpCount { adds: operands.saturating_sub(1), ..OpCount::default() };
                for t in terms {
                    ops += t.ops();
                }
                ops
            }
            Form::Product(m) => m.ops(),
            Form::Power { exp, .. } => {
                OpCount { muls: power_muls(exp.unsigned_abs()), divs: u64::from(*exp < 0), ..OpCount::default() }
            }
            Form::Sqrt(_) | Form::Cbrt(_) | Form::Powf(..) | Form::Ln(_) | Form::Exp(_) => special,
        }
    }
}

/// A power small enough to be written inline as repeated factors: `x²`, `x³`, `x⁻¹`, `x⁻²`, `x⁻³`.
fn small_power(node: &Node) -> Option<(ExprId, i32)> {
    match *node {
        Node::Pow(x, n) if (-3..=3).contains(&n) => Some((x, n)),
        _ => None,
    }
}

/// The evaluation plan of a set of roots: which nodes get a `let` (in order) and the form of each.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Nodes that get their own `let`, in ascending id order (a valid evaluation order).
    pub lets: Vec<ExprId>,
    /// Inputs read by the code, ascending.
    pub inputs: Vec<u32>,
    /// Parameters read by the code, ascending.
    pub params: Vec<u32>,
    /// `inlined[i]`: node `i` is written inside its only user instead of getting a `let`.
    inlined: Vec<bool>,
}

/// Plans the computation of `roots`: dead-code elimination, order and shallow inlining (module docs).
/// O(reachable nodes + edges).
pub fn plan(g: &Graph, roots: &[ExprId]) -> Plan {
    let reach = g.reachable(roots);
    let order = reachable_non_leaves(g, &reach);
    let mut uses = vec![0u32; reach.len()];
    let mut is_root = vec![false; reach.len()];
    for &id in &order {
        for c in g.node(id).children() {
            uses[c.index()] += 1;
        }
    }
    for r in roots {
        is_root[r.index()] = true;
    }
    let single_use = |id: ExprId| uses[id.index()] == 1 && !is_root[id.index()];

    let mut inlined = vec![false; reach.len()];
    for &id in &order {
        match g.node(id) {
            Node::Add(ops) => {
                for &t in ops.iter() {
                    let node = g.node(t);
                    if single_use(t) && (matches!(node, Node::Mul(_)) || small_power(node).is_some()) {
                        inlined[t.index()] = true;
                    }
                }
            }
            Node::Mul(ops) => {
                for &f in ops.iter() {
                    if single_use(f) && small_power(g.node(f)).is_some() {
                        inlined[f.index()] = true;
                    }
                }
            }
            _ => {}
        }
    }

    let mut inputs = Vec::new();
    let mut params = Vec::new();
    for (i, &r) in reach.iter().enumerate() {
        if r {
            match *g.node(ExprId(i as u32)) {
                Node::Input(k) => inputs.push(k),
                Node::Param(k) => params.push(k),
                _ => {}
            }
        }
    }
    // Leaves are interned in arbitrary order; the code reads them by index.
    inputs.sort_unstable();
    params.sort_unstable();

    let lets = order.into_iter().filter(|id| !inlined[id.index()]).collect();
    Plan { lets, inputs, params, inlined }
}

impl Plan {
    /// The form of a node that gets a `let` (any non-leaf node reachable from the planned roots).
    ///
    /// Panics on a leaf: leaves are read, not computed.
    pub fn form(&self, g: &Graph, id: ExprId) -> Form {
        match g.node(id) {
            Node::Add(ops) => {
                let (constant, rest) = match g.as_constant(ops[0]) {
                    Some(c) => (Some(c), &ops[1..]),
                    None => (None, &ops[..]),
                };
                let terms = rest
                    .iter()
                    .map(|&t| if self.is_inlined(t) { self.monomial(g, t) } else { Monomial::value(t) })
                    .collect();
                Form::Sum { constant, terms }
            }
            Node::Mul(_) => Form::Product(self.monomial(g, id)),
            &Node::Pow(base, exp) => Form::Power { base, exp },
            &Node::Powf(x, bits) if bits == ONE_THIRD_BITS => Form::Cbrt(x),
            &Node::Powf(x, bits) => Form::Powf(x, f64::from_bits(bits)),
            &Node::Sqrt(x) => Form::Sqrt(x),
            &Node::Ln(x) => Form::Ln(x),
            &Node::Exp(x) => Form::Exp(x),
            Node::Const(_) | Node::Input(_) | Node::Param(_) => panic!("Plan::form called on leaf {id:?}"),
        }
    }

    /// Operations of all `let`s of the plan (stores not included).
    pub fn ops(&self, g: &Graph) -> OpCount {
        let mut ops = OpCount::default();
        for &id in &self.lets {
            ops += self.form(g, id).ops();
        }
        ops
    }

    fn is_inlined(&self, id: ExprId) -> bool {
        self.inlined.get(id.index()).copied().unwrap_or(false)
    }

    /// A product node, or an inlined small power, as a monomial (its inlined powers folded in).
    fn monomial(&self, g: &Graph, id: ExprId) -> Monomial {
        let mut m = Monomial { negative: false, coef: None, num: Vec::new(), den: Vec::new() };
        let push_power = |m: &mut Monomial, x: ExprId, n: i32| {
            if n > 0 { m.num.push((x, n.unsigned_abs())) } else { m.den.push((x, n.unsigned_abs())) }
        };
        match g.node(id) {
            Node::Mul(ops) => {
                let mut factors = &ops[..];
                if let Some(c) = g.as_constant(ops[0]) {
                    m.negative = c < 0.0;
                    m.coef = (c.abs() != 1.0).then_some(c.abs());
                    factors = &ops[1..];
                }
                for &f in factors {
                    match small_power(g.node(f)) {
                        Some((x, n)) if self.is_inlined(f) => push_power(&mut m, x, n),
                        _ => m.num.push((f, 1)),
                    }
                }
            }
            node => match small_power(node) {
                Some((x, n)) => push_power(&mut m, x, n),
                None => m.num.push((id, 1)),
            },
        }
        m
    }
}

/// Operations to compute `roots` as the emitter writes them (stores not included).
pub fn count_ops(g: &Graph, roots: &[ExprId]) -> OpCount {
    plan(g, roots).ops(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_chain_lengths() {
        let want = [(1, 0), (2, 1), (3, 2), (4, 2), (5, 3), (7, 4), (8, 3), (13, 5)];
        for (n, m) in want {
            assert_eq!(power_muls(n), m, "x^{n}");
        }
    }

    #[test]
    fn schedule_removes_dead_code_and_is_ordered() {
        let mut g = Graph::new();
        let x = g.input(0);
        let y = g.input(1);
        let dead = g.mul(x, y);
        let s = g.add(x, y);
        let r = g.sqrt(s);
        let out = g.mul(r, s);
        let order = schedule(&g, &[out]);
        assert_eq!(order, vec![s, r, out]);
        assert!(!order.contains(&dead));
    }

    #[test]
    fn forms_count_what_is_written() {
        let mut g = Graph::new();
        let a = g.input(0);
        let b = g.input(1);
        let c = g.input(2);
        // a - 2 b  → one add, one mul, product inlined into the sum.
        let two_b = g.scale(2.0, b);
        let s = g.sub(a, two_b);
        let p = plan(&g, &[s]);
        assert_eq!(p.lets, vec![s]);
        assert_eq!(p.ops(&g), OpCount { adds: 1, muls: 1, ..OpCount::default() });
        // a b / c²  → (a * b) / (c * c): two muls, one div; the product a·b stays its own (shareable) node.
        let ab = g.mul(a, b);
        let c2 = g.powi(c, 2);
        let q = g.div(ab, c2);
        let p = plan(&g, &[q]);
        assert_eq!(p.lets, vec![ab, q]);
        assert_eq!(p.ops(&g), OpCount { muls: 2, divs: 1, ..OpCount::default() });
        // -a is free; a⁵ is three muls; √a is special.
        let na = g.neg(a);
        assert_eq!(count_ops(&g, &[na]), OpCount::default());
        let a5 = g.powi(a, 5);
        assert_eq!(count_ops(&g, &[a5]), OpCount { muls: 3, ..OpCount::default() });
        let r = g.sqrt(a);
        assert_eq!(count_ops(&g, &[r]).flops(), 1);
        // A shared reciprocal is computed once and multiplied.
        let inv = g.powi(c, -1);
        let u = g.mul(a, inv);
        let v = g.mul(b, inv);
        let p = plan(&g, &[u, v]);
        assert_eq!(p.lets, vec![inv, u, v]);
        assert_eq!(p.ops(&g), OpCount { muls: 2, divs: 1, ..OpCount::default() });
    }
}
