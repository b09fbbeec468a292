//! Hash-consed expression DAG with simplification on insertion.
//!
//! Every node is interned: structurally identical nodes get the same [`ExprId`] (value numbering), so common
//! subexpressions are shared by construction and the graph never expands into trees. Children are always
//! inserted before their parents, so ids are a topological order and every pass over the graph is a plain
//! loop over ascending (or descending) ids — no recursion, whatever the depth.
//!
//! The builder methods ([`Graph::sum`], [`Graph::product`], [`Graph::powi`], …) simplify before interning.
//! The rules, each chosen because it is exact (or exact wherever the expression is defined) and keeps the DAG
//! compact:
//!
//! * **Constant folding** of every operation whose operands are all constants.
//! * **Sums** ([`Graph::sum`]): nested sums are flattened; constants are added into one leading constant and a
//!   zero constant is dropped (`x + 0 → x`); like terms are combined (`c1·x + c2·x → (c1+c2)·x`, a term's
//!   coefficient being the leading constant of a product) and terms whose coefficient becomes 0 are dropped;
//!   a coefficient common to every term (up to sign) is factored out (`c·a − c·b → c·(a − b)`); the remaining
//!   terms are sorted by id; a single remaining term is returned as is. [`Graph::accumulate`] is the one
//!   exception to flattening: a running sum `acc + term` whose `acc` stays a nested operand.
//! * **Products** ([`Graph::product`]): constants are multiplied into one coefficient (`x·0 → 0`, `x·1 → x`);
//!   a product is a pure `Mul` of sorted non-constant factors, and a scaled product is `Mul[c, pure]`. A nested
//!   product stays one shared factor (flattening it into every user would destroy common subexpressions such
//!   as the quadrature weight times a stress) unless one of its bases also occurs among the other factors:
//!   then it is flattened so that equal bases combine into integer powers (`x·x → x²`, `x²·x⁻¹ → x`,
//!   `x·x⁻¹ → 1`). A single remaining factor is returned as is. A constant times a sum is **not** distributed,
//!   which keeps the DAG compact.
//! * **Integer powers** ([`Graph::powi`]): `x⁰ → 1`, `x¹ → x`, `(xᵃ)ᵇ → xᵃᵇ`, `(√x)²ᵏ → xᵏ`,
//!   `(x^c)ⁿ → x^(cn)` when `cn` is an integer, and a negative power of a product is distributed over its
//!   factors (`(2ab)⁻¹ → 0.5·a⁻¹·b⁻¹`) so that quotients cancel (`a/(ab) → 1/b`).
//! * **Real powers** ([`Graph::powf`]): integer exponents become [`Node::Pow`]; `x^(k/2) → (√x)ᵏ`;
//!   `x^(k/3) → (∛x)ᵏ` (cube root and a few multiplications are far cheaper than `powf`);
//!   `(x^a)^b → x^(ab)` and `(√x)^b → x^(b/2)` (these bases are non-negative wherever they are defined).
//! * **Square roots** ([`Graph::sqrt`]): `√(x^a) → x^(a/2)`, `√(x⁴ᵏ) → x²ᵏ`.
//! * **Logarithm / exponential**: `ln(exp x) → x`, `exp(ln x) → x`.
//!
//! Constants are finite by construction: a rule or a fold that would produce NaN or ±∞ (e.g. `ln 0`,
//! `√-1`, `1/0`, overflow) panics, because it can only come from a bug in the expression being built.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Index of a node in a [`Graph`]. Children always have smaller ids than their parents.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct ExprId(pub u32);

impl ExprId {
    /// The id as an index into per-node vectors.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node of the DAG. The invariants listed per variant hold for every node a [`Graph`] creates.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A finite constant, stored as its f64 bits (`-0.0` is normalised to `0.0`).
    Const(u64),
    /// Nodal coordinate `e[i]`: the variable that derivatives are taken with respect to.
    Input(u32),
    /// Runtime parameter `p[i]` (geometry, material constants): a symbol with zero derivative.
    Param(u32),
    /// n-ary sum: ≥ 2 operands; at most one constant, which comes first; the others in ascending id order.
    Add(Box<[ExprId]>),
    /// n-ary product: ≥ 2 operands; at most one constant (≠ 1), first; the others in ascending id order,
    /// with pairwise distinct bases (no two factors `x` and `x^n`).
    Mul(Box<[ExprId]>),
    /// Integer power, exponent not in {0, 1}; the base is neither a constant nor a power.
    Pow(ExprId, i32),
    /// Real power with a constant exponent (f64 bits) that is neither an integer, nor a half- or
    /// third-integer except exactly 1/3, which means the (real, sign-preserving) cube root.
    Powf(ExprId, u64),
    /// Square root.
    Sqrt(ExprId),
    /// Natural logarithm.
    Ln(ExprId),
    /// Exponential.
    Exp(ExprId),
}

/// Bits of the exponent `1/3` of [`Node::Powf`], evaluated and emitted as `cbrt`.
pub const ONE_THIRD_BITS: u64 = 0x3FD5_5555_5555_5555;

impl Node {
    /// The operands of the node (empty for leaves).
    pub fn children(&self) -> &[ExprId] {
        match self {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => &[],
            Node::Add(ops) | Node::Mul(ops) => ops,
            Node::Pow(x, _) | Node::Powf(x, _) | Node::Sqrt(x) | Node::Ln(x) | Node::Exp(x) => std::slice::from_ref(x),
        }
    }

    /// Constants, inputs and parameters: nodes that need no computation.
    pub fn is_leaf(&self) -> bool {
        matches!(self, Node::Const(_) | Node::Input(_) | Node::Param(_))
    }
}

/// `x^c` as the graph means it: `c = 1/3` is the real cube root (defined for negative `x`), else `powf`.
pub fn powf_value(x: f64, c: f64) -> f64 {
    if c.to_bits() == ONE_THIRD_BITS { x.cbrt() } else { x.powf(c) }
}

/// FxHash: the interning table is hit once per builder call, and SipHash would dominate generation time.
/// The table is only ever looked up, never iterated, so its hash function cannot affect the output.
#[derive(Default, Clone, Copy)]
struct FxHasher {
    hash: u64,
}

impl FxHasher {
    #[inline]
    fn mix(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.mix(u64::from_le_bytes(word));
        }
    }
    fn write_u8(&mut self, i: u8) {
        self.mix(u64::from(i));
    }
    fn write_u32(&mut self, i: u32) {
        self.mix(u64::from(i));
    }
    fn write_u64(&mut self, i: u64) {
        self.mix(i);
    }
    fn write_i32(&mut self, i: i32) {
        self.mix(i as u32 as u64);
    }
    fn write_isize(&mut self, i: isize) {
        self.mix(i as u64);
    }
    fn write_usize(&mut self, i: usize) {
        self.mix(i as u64);
    }
    fn finish(&self) -> u64 {
        // The multiply leaves the low bits (hashbrown's bucket index) weakly mixed: fold the high bits in.
        let h = self.hash;
        h ^ (h >> 29) ^ (h >> 47)
    }
}

/// The expression DAG: interned nodes plus the builder methods that simplify on insertion.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    lookup: HashMap<Node, ExprId, BuildHasherDefault<FxHasher>>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes (including dead ones left behind by simplification).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> &Node {
        &self.nodes[id.index()]
    }

    /// The value of a constant node, `None` for any other node.
    pub fn as_constant(&self, id: ExprId) -> Option<f64> {
        match self.nodes[id.index()] {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Interns a node that already satisfies the invariants of its variant.
    fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        let id = ExprId(u32::try_from(self.nodes.len()).expect("expression graph exceeds u32::MAX nodes"));
        self.nodes.push(node.clone());
        self.lookup.insert(node, id);
        id
    }

    /// A constant. Panics on NaN or ±∞ (only a bug in the expression being built can produce them).
    pub fn constant(&mut self, v: f64) -> ExprId {
        assert!(v.is_finite(), "non-finite constant {v} in an expression (division by zero, ln 0, overflow?)");
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> ExprId {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> ExprId {
        self.constant(1.0)
    }

    /// Nodal coordinate `e[i]`.
    pub fn input(&mut self, i: usize) -> ExprId {
        self.intern(Node::Input(u32::try_from(i).expect("input index exceeds u32::MAX")))
    }

    /// Runtime parameter `p[i]`.
    pub fn param(&mut self, i: usize) -> ExprId {
        self.intern(Node::Param(u32::try_from(i).expect("parameter index exceeds u32::MAX")))
    }

    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.sum(&[a, b])
    }

    /// `acc + term` as a two-operand sum that keeps `acc` as one operand instead of flattening it into the
    /// new node: a running sum (a quadrature sum accumulated point by point), so each term is consumed where
    /// it is computed and the emitted code keeps short live ranges. The value is exactly `acc + term`;
    /// constants and zeros go through [`Graph::sum`].
    pub fn accumulate(&mut self, acc: ExprId, term: ExprId) -> ExprId {
        if self.as_constant(acc).is_some() || self.as_constant(term).is_some() || acc == term {
            return self.sum(&[acc, term]);
        }
        let (a, b) = if acc < term { (acc, term) } else { (term, acc) };
        self.intern(Node::Add(vec![a, b].into_boxed_slice()))
    }

    /// `a - b`, i.e. `a + (-1)·b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.sum(&[a, nb])
    }

    /// `-a`, i.e. `(-1)·a`.
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        self.scale(-1.0, a)
    }

    /// `c·a`.
    pub fn scale(&mut self, c: f64, a: ExprId) -> ExprId {
        let c = self.constant(c);
        self.product(&[c, a])
    }

    /// `a·b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.product(&[a, b])
    }

    /// `a / b`, i.e. `a·b⁻¹` (so quotients take part in power combination).
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let inv = self.powi(b, -1);
        self.product(&[a, inv])
    }

    /// `Σ a_i b_i` over the common length.
    pub fn dot(&mut self, a: &[ExprId], b: &[ExprId]) -> ExprId {
        let terms: Vec<ExprId> = a.iter().zip(b).map(|(&x, &y)| self.mul(x, y)).collect();
        self.sum(&terms)
    }

    /// Splits a sum term into (coefficient, key): a scaled term is `Mul[c, x]` (see [`Graph::product`]), so
    /// `x`, `3·x` and `-x` share the key `[x]`.
    fn term_parts<'a>(nodes: &'a [Node], term: &'a ExprId) -> (f64, &'a [ExprId]) {
        if let Node::Mul(ops) = &nodes[term.index()]
            && let Node::Const(bits) = nodes[ops[0].index()]
        {
            return (f64::from_bits(bits), &ops[1..]);
        }
        (1.0, std::slice::from_ref(term))
    }

    /// Sum of any number of terms, simplified (see the module docs). Prefer one call with all terms over
    /// repeated [`Graph::add`]: flattening makes a chain of n binary additions cost O(n²).
    pub fn sum(&mut self, terms: &[ExprId]) -> ExprId {
        let mut constant = 0.0;
        let mut flat: Vec<ExprId> = Vec::with_capacity(terms.len() + 2);
        for &t in terms {
            match &self.nodes[t.index()] {
                Node::Const(bits) => constant += f64::from_bits(*bits),
                Node::Add(ops) => {
                    for &o in ops.iter() {
                        match self.nodes[o.index()] {
                            Node::Const(bits) => constant += f64::from_bits(bits),
                            _ => flat.push(o),
                        }
                    }
                }
                _ => flat.push(t),
            }
        }

        // Combine like terms: stable sort by key, then merge runs (coefficients added in input order).
        let mut result: Vec<ExprId> = Vec::with_capacity(flat.len());
        let mut rebuild: Vec<(f64, Vec<ExprId>)> = Vec::new();
        {
            let nodes = &self.nodes;
            let mut order: Vec<usize> = (0..flat.len()).collect();
            order.sort_by(|&i, &j| Self::term_parts(nodes, &flat[i]).1.cmp(Self::term_parts(nodes, &flat[j]).1));
            let mut start = 0;
            while start < order.len() {
                let key = Self::term_parts(nodes, &flat[order[start]]).1;
                let mut end = start + 1;
                while end < order.len() && Self::term_parts(nodes, &flat[order[end]]).1 == key {
                    end += 1;
                }
                if end - start == 1 {
                    result.push(flat[order[start]]);
                } else {
                    let coef: f64 = order[start..end].iter().map(|&i| Self::term_parts(nodes, &flat[i]).0).sum();
                    if coef != 0.0 {
                        rebuild.push((coef, key.to_vec()));
                    }
                }
                start = end;
            }
        }
        for (coef, key) in rebuild {
            // The key is a canonical factor list (sorted, no constant), so it can be interned directly.
            let term = if coef == 1.0 && key.len() == 1 {
                key[0]
            } else if coef == 1.0 {
                self.intern(Node::Mul(key.into_boxed_slice()))
            } else {
                let c = self.constant(coef);
                let mut ops = Vec::with_capacity(key.len() + 1);
                ops.push(c);
                ops.extend_from_slice(&key);
                self.intern(Node::Mul(ops.into_boxed_slice()))
            };
            result.push(term);
        }

        // A coefficient common (up to sign) to every term is factored out: c·a − c·b → c·(a − b), one
        // multiplication instead of one per term. The weight of a quadrature point meets this everywhere.
        if constant == 0.0 && result.len() > 1 {
            let nodes = &self.nodes;
            let first = Self::term_parts(nodes, &result[0]).0.abs();
            if first != 1.0 && result.iter().all(|t| Self::term_parts(nodes, t).0.abs() == first) {
                let signed: Vec<(f64, ExprId)> = result
                    .iter()
                    .map(|t| {
                        let (c, key) = Self::term_parts(nodes, t);
                        (c.signum(), key[0])
                    })
                    .collect();
                let inner: Vec<ExprId> =
                    signed.into_iter().map(|(sign, x)| if sign < 0.0 { self.scale(-1.0, x) } else { x }).collect();
                let s = self.sum(&inner);
                return self.scale(first, s);
            }
        }
        match (result.len(), constant != 0.0) {
            (0, _) => self.constant(constant),
            (1, false) => result[0],
            _ => {
                result.sort_unstable();
                let mut ops = Vec::with_capacity(result.len() + 1);
                if constant != 0.0 {
                    ops.push(self.constant(constant));
                }
                ops.extend_from_slice(&result);
                self.intern(Node::Add(ops.into_boxed_slice()))
            }
        }
    }

    /// A factor as (base, integer exponent): `x^n → (x, n)`, anything else `→ (f, 1)`.
    fn base_exp(&self, f: ExprId) -> (ExprId, i32) {
        match self.nodes[f.index()] {
            Node::Pow(x, n) => (x, n),
            _ => (f, 1),
        }
    }

    /// Product of any number of factors, simplified (see the module docs).
    ///
    /// Canonical form: a product of non-constant factors is a *pure* `Mul` (sorted, no constant); a scaled
    /// product is `Mul[c, pure]`. A nested pure product stays one factor — so `w·(a·b)` and `v·(a·b)` share
    /// `a·b` — unless one of its bases also occurs elsewhere in the product, where flattening lets powers
    /// combine and quotients cancel (`l·(l⁻¹·y) → y`).
    pub fn product(&mut self, factors: &[ExprId]) -> ExprId {
        let mut work: Vec<ExprId> = factors.to_vec();
        // Re-run when combining powers produced a factor that is not a plain power of its base
        // (`√x·√x → x` may meet another `x`); each round removes a square root, so this terminates.
        loop {
            let mut c = 1.0;
            let mut plain: Vec<ExprId> = Vec::with_capacity(work.len() + 2);
            let mut nested: Vec<ExprId> = Vec::new();
            for &f in &work {
                match &self.nodes[f.index()] {
                    Node::Const(bits) => c *= f64::from_bits(*bits),
                    Node::Mul(ops) => match self.nodes[ops[0].index()] {
                        // Scaled product `Mul[c, x]` (exactly two operands, see the canonical form above).
                        Node::Const(bits) => {
                            c *= f64::from_bits(bits);
                            let x = ops[1];
                            if matches!(self.nodes[x.index()], Node::Mul(_)) { nested.push(x) } else { plain.push(x) }
                        }
                        _ => nested.push(f),
                    },
                    _ => plain.push(f),
                }
            }
            assert!(c.is_finite(), "non-finite constant {c} from folding a product");
            if c == 0.0 {
                return self.zero();
            }
            // Flatten a nested product whose bases meet another factor's bases (so powers can combine).
            let mut bases: Vec<ExprId> = plain.iter().map(|&f| self.base_exp(f).0).collect();
            for &n in &nested {
                if let Node::Mul(ops) = &self.nodes[n.index()] {
                    bases.extend(ops.iter().map(|&o| self.base_exp(o).0));
                }
            }
            bases.sort_unstable();
            let repeated = |b: ExprId| {
                bases
                    .binary_search(&b)
                    .is_ok_and(|i| (i > 0 && bases[i - 1] == b) || (i + 1 < bases.len() && bases[i + 1] == b))
            };
            let mut parts: Vec<(ExprId, i32, ExprId)> = Vec::with_capacity(plain.len() + nested.len());
            for &f in &plain {
                let (b, n) = self.base_exp(f);
                parts.push((b, n, f));
            }
            for &m in &nested {
                let Node::Mul(ops) = &self.nodes[m.index()] else { continue };
                if ops.iter().any(|&o| repeated(self.base_exp(o).0)) {
                    for &o in ops.iter() {
                        let (b, n) = self.base_exp(o);
                        parts.push((b, n, o));
                    }
                } else {
                    parts.push((m, 1, m));
                }
            }
            parts.sort_by_key(|p| p.0);

            let mut result: Vec<ExprId> = Vec::with_capacity(parts.len());
            let mut again = false;
            let mut start = 0;
            while start < parts.len() {
                let base = parts[start].0;
                let mut end = start + 1;
                let mut exp = parts[start].1;
                while end < parts.len() && parts[end].0 == base {
                    exp = exp.checked_add(parts[end].1).expect("integer exponent overflow");
                    end += 1;
                }
                if end - start == 1 {
                    result.push(parts[start].2);
                } else if exp != 0 {
                    let r = self.powi(base, exp);
                    again |= self.base_exp(r) != (base, exp);
                    result.push(r);
                }
                start = end;
            }
            if again {
                work = result;
                work.push(self.constant(c));
                continue;
            }
            result.sort_unstable();
            let body = match result.len() {
                0 => return self.constant(c),
                1 => result[0],
                _ => self.intern(Node::Mul(result.into_boxed_slice())),
            };
            if c == 1.0 {
                return body;
            }
            // `c · body` where body may itself be a scaled product after power combination: fold again.
            if let Node::Mul(ops) = &self.nodes[body.index()]
                && let Node::Const(bits) = self.nodes[ops[0].index()]
            {
                let (k, rest) = (f64::from_bits(bits), ops[1]);
                let kc = self.constant(c * k);
                return self.intern(Node::Mul(vec![kc, rest].into_boxed_slice()));
            }
            let kc = self.constant(c);
            return self.intern(Node::Mul(vec![kc, body].into_boxed_slice()));
        }
    }

    /// `a^n` for an integer `n`, simplified (see the module docs).
    pub fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        if n == 0 {
            return self.one();
        }
        if n == 1 {
            return a;
        }
        match &self.nodes[a.index()] {
            Node::Const(bits) => {
                let v = f64::from_bits(*bits).powi(n);
                self.constant(v)
            }
            &Node::Pow(x, m) => match m.checked_mul(n) {
                Some(k) => self.powi(x, k),
                None => self.intern(Node::Pow(a, n)),
            },
            &Node::Sqrt(x) if n % 2 == 0 => self.powi(x, n / 2),
            &Node::Powf(x, c) => {
                let k = f64::from_bits(c) * f64::from(n);
                if k.fract() == 0.0 && k.abs() <= f64::from(1 << 30) {
                    self.powi(x, k as i32)
                } else {
                    self.intern(Node::Pow(a, n))
                }
            }
            Node::Mul(ops) if n < 0 => {
                let ops = ops.clone();
                let powers: Vec<ExprId> = ops.iter().map(|&o| self.powi(o, n)).collect();
                self.product(&powers)
            }
            _ => self.intern(Node::Pow(a, n)),
        }
    }

    /// `a^c` for a constant real exponent, simplified (see the module docs). Meant for non-negative `a`
    /// (the derivative rules assume it), except `c = 1/3`, the real cube root.
    pub fn powf(&mut self, a: ExprId, c: f64) -> ExprId {
        assert!(c.is_finite(), "non-finite exponent {c}");
        if c.fract() == 0.0 && c.abs() <= f64::from(1 << 30) {
            return self.powi(a, c as i32);
        }
        match self.nodes[a.index()] {
            Node::Const(bits) => return self.constant(powf_value(f64::from_bits(bits), c)),
            Node::Powf(x, b) => return self.powf(x, f64::from_bits(b) * c),
            Node::Sqrt(x) => return self.powf(x, 0.5 * c),
            _ => {}
        }
        let twice = 2.0 * c;
        if twice.fract() == 0.0 && twice.abs() <= f64::from(1 << 30) {
            let s = self.sqrt(a);
            return self.powi(s, twice as i32);
        }
        let thrice = (3.0 * c).round();
        if thrice.abs() <= f64::from(1 << 30) && (thrice / 3.0).to_bits() == c.to_bits() {
            let cbrt = self.intern(Node::Powf(a, ONE_THIRD_BITS));
            return self.powi(cbrt, thrice as i32);
        }
        self.intern(Node::Powf(a, c.to_bits()))
    }

    /// `√a`, simplified (see the module docs).
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        match self.nodes[a.index()] {
            Node::Const(bits) => self.constant(f64::from_bits(bits).sqrt()),
            Node::Powf(x, b) => self.powf(x, 0.5 * f64::from_bits(b)),
            Node::Pow(x, n) if n % 4 == 0 => self.powi(x, n / 2),
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// `ln a`, simplified (see the module docs).
    pub fn ln(&mut self, a: ExprId) -> ExprId {
        match self.nodes[a.index()] {
            Node::Const(bits) => self.constant(f64::from_bits(bits).ln()),
            Node::Exp(x) => x,
            _ => self.intern(Node::Ln(a)),
        }
    }

    /// `exp a`, simplified (see the module docs).
    pub fn exp(&mut self, a: ExprId) -> ExprId {
        match self.nodes[a.index()] {
            Node::Const(bits) => self.constant(f64::from_bits(bits).exp()),
            Node::Ln(x) => x,
            _ => self.intern(Node::Exp(a)),
        }
    }

    /// Marks the nodes reachable from `roots`: `result[i]` for every id `i ≤ max(roots)` (the vector is
    /// that long). One descending pass, O(nodes + edges).
    pub fn reachable(&self, roots: &[ExprId]) -> Vec<bool> {
        let top = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
        let mut reach = vec![false; top];
        for r in roots {
            reach[r.index()] = true;
        }
        for i in (0..top).rev() {
            if reach[i] {
                for c in self.nodes[i].children() {
                    reach[c.index()] = true;
                }
            }
        }
        reach
    }

    /// Copy `roots` of `other` into this graph with every `Input(i)` of `other` replaced by `inputs[i]`
    /// (params and constants are shared names), rebuilt through the simplifying builders in one pass over
    /// ascending ids. A law written in its own variables — a material's S(E) and ∂S/∂E — is built once in a
    /// small graph and imported at each quadrature point's strain. Panics if an input index is out of range.
    pub fn import(&mut self, other: &Graph, roots: &[ExprId], inputs: &[ExprId]) -> Vec<ExprId> {
        let reach = other.reachable(roots);
        let mut map: Vec<ExprId> = vec![ExprId(0); reach.len()];
        for i in 0..reach.len() {
            if !reach[i] {
                continue;
            }
            let m = |x: &ExprId| map[x.index()];
            map[i] = match &other.nodes[i] {
                Node::Input(k) => inputs[*k as usize],
                Node::Param(k) => self.param(*k as usize),
                Node::Const(bits) => self.constant(f64::from_bits(*bits)),
                Node::Add(ops) => {
                    let ops: Vec<ExprId> = ops.iter().map(m).collect();
                    self.sum(&ops)
                }
                Node::Mul(ops) => {
                    let ops: Vec<ExprId> = ops.iter().map(m).collect();
                    self.product(&ops)
                }
                Node::Pow(x, n) => self.powi(m(x), *n),
                Node::Powf(x, c) => self.powf(m(x), f64::from_bits(*c)),
                Node::Sqrt(x) => self.sqrt(m(x)),
                Node::Ln(x) => self.ln(m(x)),
                Node::Exp(x) => self.exp(m(x)),
            };
        }
        roots.iter().map(|r| map[r.index()]).collect()
    }

    /// Interpreter: the values of `roots` for the given inputs and parameters — the reference for every
    /// test of emitted code. Evaluates each reachable node once, in id order. Panics if an input or
    /// parameter index is out of range.
    pub fn eval(&self, roots: &[ExprId], inputs: &[f64], params: &[f64]) -> Vec<f64> {
        let reach = self.reachable(roots);
        let mut val = vec![0.0f64; reach.len()];
        for (i, node) in self.nodes[..reach.len()].iter().enumerate() {
            if !reach[i] {
                continue;
            }
            let v = |id: &ExprId| val[id.index()];
            val[i] = match node {
                Node::Const(bits) => f64::from_bits(*bits),
                Node::Input(k) => inputs[*k as usize],
                Node::Param(k) => params[*k as usize],
                // Left to right in operand order, as the emitter writes it.
                Node::Add(ops) => ops[1..].iter().fold(v(&ops[0]), |acc, x| acc + v(x)),
                Node::Mul(ops) => ops[1..].iter().fold(v(&ops[0]), |acc, x| acc * v(x)),
                Node::Pow(x, n) => v(x).powi(*n),
                Node::Powf(x, c) => powf_value(v(x), f64::from_bits(*c)),
                Node::Sqrt(x) => v(x).sqrt(),
                Node::Ln(x) => v(x).ln(),
                Node::Exp(x) => v(x).exp(),
            };
        }
        roots.iter().map(|r| val[r.index()]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Graph, ExprId, ExprId, ExprId) {
        let mut g = Graph::new();
        let x = g.input(0);
        let y = g.input(1);
        let p = g.param(0);
        (g, x, y, p)
    }

    #[test]
    fn constants_fold_and_normalise() {
        let mut g = Graph::new();
        let a = g.constant(2.0);
        let b = g.constant(3.0);
        let s = g.add(a, b);
        assert_eq!(g.as_constant(s), Some(5.0));
        let m = g.mul(a, b);
        assert_eq!(g.as_constant(m), Some(6.0));
        let d = g.div(a, b);
        assert_eq!(g.as_constant(d), Some(2.0 * (1.0 / 3.0)));
        let p = g.powi(a, 3);
        assert_eq!(g.as_constant(p), Some(8.0));
        let q = g.powf(a, 0.7);
        assert_eq!(g.as_constant(q), Some(2f64.powf(0.7)));
        let r = g.sqrt(a);
        assert_eq!(g.as_constant(r), Some(2f64.sqrt()));
        let l = g.ln(a);
        assert_eq!(g.as_constant(l), Some(2f64.ln()));
        let e = g.exp(a);
        assert_eq!(g.as_constant(e), Some(2f64.exp()));
        assert_eq!(g.constant(-0.0), g.zero());
        let z = g.zero();
        assert_eq!(g.node(z), &Node::Const(0));
    }

    #[test]
    #[should_panic(expected = "non-finite")]
    fn division_by_constant_zero_panics() {
        let mut g = Graph::new();
        let z = g.zero();
        g.powi(z, -1);
    }

    #[test]
    fn identities() {
        let (mut g, x, _, _) = setup();
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.powi(x, 1), x);
        assert_eq!(g.powi(x, 0), one);
        assert_eq!(g.powf(x, 1.0), x);
        assert_eq!(g.sum(&[]), zero);
        assert_eq!(g.product(&[]), one);
        assert_eq!(g.sum(&[x]), x);
        assert_eq!(g.product(&[x]), x);
        assert_eq!(g.sub(x, x), zero);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
    }

    #[test]
    fn sums_flatten_sort_and_fold_constants() {
        let (mut g, x, y, p) = setup();
        let c = g.constant(2.0);
        let a = g.sum(&[y, c, x]);
        let b = g.sum(&[a, p, c]);
        let Node::Add(ops) = g.node(b).clone() else { panic!("not a sum") };
        assert_eq!(ops.len(), 4);
        assert_eq!(g.as_constant(ops[0]), Some(4.0));
        assert!(ops[1..].windows(2).all(|w| w[0] < w[1]));
        // Order and grouping do not matter.
        let xy = g.add(x, y);
        let b2 = g.sum(&[p, c, c, xy]);
        assert_eq!(b, b2);
        // Constants cancelling leave no constant.
        let m = g.constant(-4.0);
        let b3 = g.add(b, m);
        let Node::Add(ops) = g.node(b3).clone() else { panic!("not a sum") };
        assert!(ops.iter().all(|&o| g.as_constant(o).is_none()));
    }

    #[test]
    fn like_terms_combine() {
        let (mut g, x, y, _) = setup();
        let two_x = g.scale(2.0, x);
        let three_x = g.scale(3.0, x);
        let s = g.add(two_x, three_x);
        assert_eq!(s, g.scale(5.0, x));
        let s2 = g.sum(&[x, x]);
        assert_eq!(s2, two_x);
        let xy = g.mul(x, y);
        let two_xy = g.scale(2.0, xy);
        let m = g.scale(-3.0, xy);
        assert_eq!(g.sum(&[xy, two_xy, m]), g.zero());
        let t = g.sum(&[x, y, three_x, m]);
        let four_x = g.scale(4.0, x);
        let want = g.sum(&[four_x, y, m]);
        assert_eq!(t, want);
        // A coefficient summing to one gives the bare term back.
        let half = g.scale(0.5, xy);
        assert_eq!(g.add(half, half), xy);
    }

    #[test]
    fn products_keep_shared_factors_and_combine_powers() {
        let (mut g, x, y, p) = setup();
        let xx = g.mul(x, x);
        assert_eq!(g.node(xx), &Node::Pow(x, 2));
        let inv = g.powi(x, -1);
        assert_eq!(g.mul(xx, inv), x);
        assert_eq!(g.mul(x, inv), g.one());
        let c = g.constant(3.0);
        // 3·x·y is the scaled pure product Mul[3, Mul[x, y]].
        let a = g.product(&[y, c, x]);
        let Node::Mul(ops) = g.node(a).clone() else { panic!("not a product") };
        assert_eq!(g.as_constant(ops[0]), Some(3.0));
        let xy = ops[1];
        assert_eq!(g.node(xy), &Node::Mul(vec![x, y].into_boxed_slice()));
        // (3xy)·p·3 keeps x·y as one shared factor: Mul[9, Mul[p, xy]] (sorted by id).
        let b = g.product(&[a, p, c]);
        let Node::Mul(ops) = g.node(b).clone() else { panic!("not a product") };
        assert_eq!(g.as_constant(ops[0]), Some(9.0));
        let mut inner = vec![p, xy];
        inner.sort();
        assert_eq!(g.node(ops[1]), &Node::Mul(inner.into_boxed_slice()));
        // A base shared with another factor flattens the nested product so the quotient cancels.
        let q = g.div(a, x);
        assert_eq!(q, g.mul(c, y));
    }

    #[test]
    fn scalar_times_sum_is_not_distributed() {
        let (mut g, x, y, _) = setup();
        let s = g.add(x, y);
        let m = g.scale(2.0, s);
        let two = g.constant(2.0);
        assert_eq!(g.node(m), &Node::Mul(vec![two, s].into_boxed_slice()));
    }

    #[test]
    fn powers_of_powers_and_roots() {
        let (mut g, x, y, _) = setup();
        let x2 = g.powi(x, 2);
        let x6 = g.powi(x2, 3);
        assert_eq!(g.node(x6), &Node::Pow(x, 6));
        let r = g.sqrt(x);
        assert_eq!(g.powi(r, 2), x);
        assert_eq!(g.powi(r, 4), x2);
        assert_eq!(g.mul(r, r), x);
        // √x·√x·x → x² even though the square appears only after combination.
        assert_eq!(g.product(&[r, x, r]), x2);
        assert_eq!(g.powf(x, 0.5), r);
        let r3 = g.powf(x, 1.5);
        assert_eq!(g.node(r3), &Node::Pow(r, 3));
        let inv_r = g.powf(x, -0.5);
        assert_eq!(g.node(inv_r), &Node::Pow(r, -1));
        assert_eq!(ONE_THIRD_BITS, (1.0f64 / 3.0).to_bits());
        let cb = g.powf(x, 1.0 / 3.0);
        assert_eq!(g.node(cb), &Node::Powf(x, ONE_THIRD_BITS));
        assert_eq!(g.eval(&[cb], &[-8.0, 0.0], &[0.0])[0], -2.0);
        let j23 = g.powf(x, -2.0 / 3.0);
        assert_eq!(g.node(j23), &Node::Pow(cb, -2));
        assert_eq!(g.powi(cb, 3), x);
        let q = g.powf(x, 0.3);
        let q2 = g.powf(q, 2.0);
        assert_eq!(g.node(q2), &Node::Pow(q, 2));
        let q3 = g.powf(q, 1.5);
        assert_eq!(g.node(q3), &Node::Powf(x, (0.3f64 * 1.5).to_bits()));
        let x4 = g.powi(x, 4);
        assert_eq!(g.sqrt(x4), x2);
        assert_eq!(g.sqrt(q), g.powf(x, 0.15));
        // Negative powers of products distribute, so quotients cancel.
        let xy = g.mul(x, y);
        let c = g.scale(2.0, xy);
        let d = g.div(x, c);
        let want = g.powi(y, -1);
        assert_eq!(d, g.scale(0.5, want));
    }

    #[test]
    fn ln_exp_cancel() {
        let (mut g, x, _, _) = setup();
        let e = g.exp(x);
        assert_eq!(g.ln(e), x);
        let l = g.ln(x);
        assert_eq!(g.exp(l), x);
    }

    #[test]
    fn hash_consing_shares_nodes() {
        let (mut g, x, y, p) = setup();
        let build = |g: &mut Graph| {
            let a = g.mul(x, y);
            let b = g.add(a, p);
            let c = g.sqrt(b);
            g.div(c, a)
        };
        let first = build(&mut g);
        let n = g.len();
        let second = build(&mut g);
        assert_eq!(first, second);
        assert_eq!(g.len(), n);
    }

    #[test]
    fn eval_matches_plain_arithmetic() {
        let (mut g, x, y, p) = setup();
        let s = g.sub(x, y);
        let m = g.mul(s, p);
        let d = g.div(m, y);
        let l = g.ln(y);
        let r = g.powf(x, 0.7);
        let root = g.sum(&[d, l, r]);
        let v = g.eval(&[root, s], &[2.0, 3.0], &[5.0]);
        let want = (2.0 - 3.0) * 5.0 / 3.0 + 3f64.ln() + 2f64.powf(0.7);
        assert!((v[0] - want).abs() < 1e-14 * want.abs());
        assert_eq!(v[1], -1.0);
    }
}
