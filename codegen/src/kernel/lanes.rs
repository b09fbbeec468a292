//! The batched stage: the force + Jacobian, and the force alone, of four elements at once, in structure-of-arrays
//! form.
//!
//! A kernel generated with `batched = true` gets, next to its scalar entry points, `force_jacobian_x4` and
//! `force_x4`: the same parts (`super::partition`; the Jacobian parts for the first, the force parts for the
//! second) lowered to the lane type `X4` of the kernels crate (four doubles, one per element, in one AVX2
//! register; `runtime/kernels/src/lanes.rs`). The lowering is a rewrite of each scalar part's tokens, not a
//! second emission, so the two compute the same sums of the same products in the same order:
//!
//! - every `f64` type becomes `X4` (`let t5: X4 = …`, arguments `&[X4; n]`) except, in the parts of a split
//!   station, the station's numbers `s: &[f64; n]`, which are the same for the four elements ([`Numbers`]: a
//!   whole-station part reads them broadcast after its parameters instead); literals and station numbers stay
//!   `f64` and the lane type's operators take them on either side, so `-2f64 * e_0 / (t3 * s[2])` reads the same;
//! - a statement whose right-hand side is the same in every lane (no identifier in it but the station's numbers)
//!   is computed once and broadcast: `q[0] = X4::splat(…)`;
//! - a product added to or subtracted from a sum is fused into it (`fuse`): `t1 * t2 + p_3 * t4` becomes
//!   `X4::mul_add(p_3, t4, t1 * t2)`, one `vfmadd` instead of a multiply and an add;
//! - the part is renamed `<name>_x4` and compiled with `#[target_feature(enable = "avx2,fma")]`, where each
//!   operator is one packed instruction.
//!
//! An entry point loads the lanes, runs the parts in the scalar entry's order, each station function with its
//! station's numbers (the row of the table, or broadcast after the parameters), and stores the force (and the
//! packed upper triangle of K, which the caller mirrors).
//! The force-only entry serves the evaluations that want no tangent (modified Newton's reused-tangent
//! iterations, residual checks, explicit dynamics).
//! Every lane performs the scalar kernel's operations in its order except that a fused product is not rounded
//! before its addition, so the results equal the scalar kernel's to rounding (tests/batched.rs checks 1e-12
//! relative), and they do not depend on an element's position in the batch or on the other lanes. The fusion is
//! a function of the tokens alone, so generation stays deterministic. The lowered code costs about what the
//! scalar parts cost to compile, so batching is a catalogue option for the kernels where it pays, not the default.

use super::partition::{Call, Part, STATION_NUMBERS};
use super::reads::{self, is_punct};
use proc_macro2::{Delimiter, Group, Ident, Punct, Spacing, Span, TokenStream, TokenTree};
use quote::quote;
use std::collections::{HashMap, HashSet};

/// Lanes of a batch (the `X4` type).
pub const LANES: usize = 4;

/// The name of a part's lane form.
pub(super) fn lane_name(name: &str) -> String {
    format!("{name}_x4")
}

/// Where a lane part reads its station's numbers (a scalar part takes them by reference, `s: &[f64; n]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Numbers {
    /// As the scalar part: one `&[f64; n]` row that the four lanes share. For the parts of a split station,
    /// which would otherwise each broadcast the row into lanes at every station: Plate48 L1 force + Jacobian
    /// 3–4% faster than so with 5 parts, and with 17 parts 12% faster than with every station's numbers
    /// broadcast once per call into a table of lanes (one run each, alternating).
    Shared,
    /// Broadcast into lanes after the parameters, `p: &[X4; n_params + n]` (`s[j]` is `p[n_params + j]`), by
    /// the entry once per station. For whole-station parts, each the only part of its station: the BE24 split
    /// station runs 8% faster so than with the shared row (one run, alternating; the instructions are the same
    /// but for the broadcasts, so the cause is not in their count).
    AfterParams,
}

/// The lane form of one emitted function (an item `#[doc] #[inline(never)] fn name(args) { body }`): renamed
/// to `lane_name`, `f64` types as `X4` (but for station numbers read as [`Numbers::Shared`]), right-hand sides
/// the same in every lane broadcast, multiply–adds fused, compiled for AVX2 + FMA.
pub fn lower_function(tokens: &TokenStream, numbers: Numbers) -> TokenStream {
    let tokens = match numbers {
        Numbers::Shared => tokens.clone(),
        Numbers::AfterParams => numbers_after_params(tokens),
    };
    let mut out: Vec<TokenTree> = Vec::new();
    let mut renamed = false;
    let mut after_fn = false;
    let mut read_only = Vec::new();
    for tt in tokens {
        match tt {
            TokenTree::Ident(ref i) if after_fn && !renamed => {
                out.push(Ident::new(&lane_name(&i.to_string()), i.span()).into());
                renamed = true;
                after_fn = false;
            }
            TokenTree::Ident(ref i) if i == "fn" => {
                // `#[target_feature]` goes right before the signature (after the docs and `#[inline]`).
                out.extend(quote! { #[cfg(target_arch = "x86_64")] #[target_feature(enable = "avx2,fma")] });
                out.push(tt);
                after_fn = true;
            }
            TokenTree::Ident(ref i) if i == "pub" => {} // parts are private to their module
            TokenTree::Group(g) if g.delimiter() == Delimiter::Parenthesis && renamed => {
                read_only = reads::read_only_arguments(&g.stream());
                out.push(Group::new(Delimiter::Parenthesis, retype_arguments(g.stream())).into());
            }
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace && renamed => {
                out.push(Group::new(Delimiter::Brace, lower_body(g.stream(), &read_only)).into());
            }
            other => out.push(other),
        }
    }
    assert!(renamed, "lanes: not a function item");
    out.into_iter().collect()
}

/// `tokens` with every `f64` identifier (a type: literals are not identifiers) replaced by `X4`.
fn retype(tokens: TokenStream) -> TokenStream {
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Ident(i) if i == "f64" => Ident::new("X4", i.span()).into(),
            TokenTree::Group(g) => {
                let mut group = Group::new(g.delimiter(), retype(g.stream()));
                group.set_span(g.span());
                group.into()
            }
            other => other,
        })
        .collect()
}

/// `function` (a scalar part) reading its station's numbers after its parameters: the arguments
/// `p: &[f64; np], s: &[f64; ns]` become `p: &[f64; np + ns]`, and each read `let s_j: f64 = s[j];` reads
/// `p[np + j]` (the reads are then inlined as any other). A part without station numbers is returned as it is.
fn numbers_after_params(function: &TokenStream) -> TokenStream {
    reads::rewrite_function(function, merge_numbers_into_params, |body, np| match *np {
        Some(np) => read_numbers_from_params(body, np),
        None => body,
    })
}

/// The array length of an argument `name: &[f64; len]`.
fn argument_length(argument: &[TokenTree]) -> Option<usize> {
    let [TokenTree::Ident(_), colon, amp, TokenTree::Group(array), ..] = argument else { return None };
    if !is_punct(colon, ':') || !is_punct(amp, '&') || array.delimiter() != Delimiter::Bracket {
        return None;
    }
    match array.stream().into_iter().collect::<Vec<_>>().as_slice() {
        [TokenTree::Ident(ty), semi, TokenTree::Literal(len)] if ty == "f64" && is_punct(semi, ';') => {
            len.to_string().parse().ok()
        }
        _ => None,
    }
}

/// The arguments with the station's numbers merged into the parameters' array, and the parameters' length
/// (`None`: the part reads no station numbers).
fn merge_numbers_into_params(arguments: TokenStream) -> (TokenStream, Option<usize>) {
    let tokens: Vec<TokenTree> = arguments.clone().into_iter().collect();
    let arguments_list: Vec<&[TokenTree]> = tokens.split_inclusive(|tt| is_punct(tt, ',')).collect();
    // An argument the part does not read is emitted as `_name`.
    let named = |a: &[TokenTree], name: &str| matches!(a.first(), Some(TokenTree::Ident(i)) if *i == name || *i == format!("_{name}"));
    let used = |a: &[TokenTree]| matches!(a.first(), Some(TokenTree::Ident(i)) if !i.to_string().starts_with('_'));
    let params = arguments_list.iter().find(|a| named(a, "p"));
    let numbers = arguments_list.iter().find(|a| named(a, STATION_NUMBERS));
    let (Some(params), Some(numbers)) = (params, numbers) else { return (arguments, None) };
    let (Some(np), Some(ns)) = (argument_length(params), argument_length(numbers)) else { return (arguments, None) };
    let name = Ident::new(if used(params) || used(numbers) { "p" } else { "_p" }, Span::call_site());
    let merged = arguments_list.iter().filter(|a| !named(a, STATION_NUMBERS)).flat_map(|a| {
        if named(a, "p") {
            let len = proc_macro2::Literal::usize_unsuffixed(np + ns);
            let comma = a.last().filter(|tt| is_punct(tt, ',')).cloned();
            let mut p: Vec<TokenTree> = quote! { #name: &[f64; #len] }.into_iter().collect();
            p.extend(comma);
            p
        } else {
            a.to_vec()
        }
    });
    (merged.collect(), Some(np))
}

/// A body whose reads `let s_j: f64 = s[j];` read `p[np + j]` instead.
fn read_numbers_from_params(body: TokenStream, np: usize) -> TokenStream {
    let tokens: Vec<TokenTree> = body.into_iter().collect();
    let mut out = Vec::with_capacity(tokens.len());
    for stmt in tokens.split_inclusive(|tt| is_punct(tt, ';')) {
        match stmt {
            [l, name, colon, ty, eq, TokenTree::Ident(array), TokenTree::Group(index), semi]
                if array == STATION_NUMBERS && index.delimiter() == Delimiter::Bracket =>
            {
                let j: usize = index.stream().to_string().parse().expect("a station number read has a literal index");
                let at = proc_macro2::Literal::usize_unsuffixed(np + j);
                out.extend([l, name, colon, ty, eq].into_iter().cloned());
                out.extend(quote! { p[#at] });
                out.push(semi.clone());
            }
            _ => out.extend_from_slice(stmt),
        }
    }
    out.into_iter().collect()
}

/// The arguments `name: &[f64; n], …` retyped as [`retype`] does, except the station's numbers
/// ([`STATION_NUMBERS`]), which every lane shares and which stay `&[f64; n]`.
fn retype_arguments(arguments: TokenStream) -> TokenStream {
    let tokens: Vec<TokenTree> = arguments.into_iter().collect();
    let mut out = Vec::with_capacity(tokens.len());
    for argument in tokens.split_inclusive(|tt| is_punct(tt, ',')) {
        let numbers = matches!(argument.first(), Some(TokenTree::Ident(name)) if name == STATION_NUMBERS);
        match numbers {
            true => out.extend_from_slice(argument),
            false => out.extend(retype(argument.iter().cloned().collect())),
        }
    }
    out.into_iter().collect()
}

/// Whether `tokens` are the same in every lane: no identifier at any depth but the station's numbers
/// ([`STATION_NUMBERS`]) and the methods called on them (`s[3].sqrt()`), so a literal expression or one of
/// station numbers, computed in `f64` as the scalar part computes it.
fn is_lane_invariant(tokens: &[TokenTree]) -> bool {
    tokens.iter().enumerate().all(|(i, tt)| match tt {
        TokenTree::Ident(name) => name == STATION_NUMBERS || i > 0 && is_punct(&tokens[i - 1], '.'),
        TokenTree::Group(g) => is_lane_invariant(&g.stream().into_iter().collect::<Vec<_>>()),
        _ => true,
    })
}

/// A function body's statements (`let`s and stores, each ending in `;`) retyped, right-hand sides the same in
/// every lane broadcast with `X4::splat`, products fused into the sums that take them ([`fuse`]), and three rewrites against
/// the lane code's memory traffic, all exact up to the rounding of the fused products:
///
/// - each element of a read-only argument is read where it is used ([`reads`]; `read_only` names the arrays);
/// - a sum accumulated into an output once (`let t9: X4 = a * b + c * d; k[5] += t9;`, `t9` used nowhere else)
///   becomes one chain of fused multiply–adds on the output (`k[5] = X4::mul_add(c, d, X4::mul_add(a, b, k[5]))`):
///   the output enters as the first term, so the add that took the sum is fused away;
/// - a product used once, as a whole term of a sum, is written into that sum and fused there
///   ([`inline_single_use_products`]).
fn lower_body(body: TokenStream, read_only: &[String]) -> TokenStream {
    let tokens: Vec<TokenTree> = retype(body).into_iter().collect();
    let statements: Vec<&[TokenTree]> =
        tokens.split_inclusive(|tt| matches!(tt, TokenTree::Punct(p) if p.as_char() == ';')).collect();
    let statements = reads::inline_statements(&statements, read_only);
    let mut uses = HashMap::new();
    for stmt in &statements {
        count_identifiers(stmt, &mut uses);
    }
    let mut merged: Vec<Vec<TokenTree>> = Vec::with_capacity(statements.len());
    let mut i = 0;
    while i < statements.len() {
        if let Some(next) = statements.get(i + 1)
            && let Some(folded) = accumulate_once(&statements[i], next, &uses)
        {
            merged.push(folded);
            i += 2;
            continue;
        }
        merged.push(statements[i].clone());
        i += 1;
    }
    let mut out: Vec<TokenTree> = Vec::with_capacity(tokens.len());
    for stmt in inline_single_use_products(merged, &uses) {
        lower_statement(&stmt, &mut out);
    }
    out.into_iter().collect()
}

/// `let NAME: X4 = RHS;`: NAME and RHS.
fn lane_let(stmt: &[TokenTree]) -> Option<(&Ident, &[TokenTree])> {
    match stmt {
        [TokenTree::Ident(l), TokenTree::Ident(name), colon, TokenTree::Ident(ty), eq, rhs @ .., semi]
            if l == "let" && ty == "X4" && is_punct(colon, ':') && is_punct(eq, '=') && is_punct(semi, ';') =>
        {
            Some((name, rhs))
        }
        _ => None,
    }
}

/// The right-hand side of a statement `… = RHS;`: the index of its `=` and the end of RHS (before the `;`).
fn rhs_range(stmt: &[TokenTree]) -> Option<(usize, usize)> {
    let eq = stmt
        .iter()
        .position(|tt| matches!(tt, TokenTree::Punct(p) if p.as_char() == '=' && p.spacing() == Spacing::Alone))?;
    let end = if stmt.last().is_some_and(|tt| is_punct(tt, ';')) { stmt.len() - 1 } else { stmt.len() };
    Some((eq + 1, end))
}

/// Whether `rhs[i]` is a whole term of the sum `rhs`: preceded by nothing or a binary (or leading) sign, followed
/// by nothing or a sign.
fn is_lone_term(rhs: &[TokenTree], i: usize) -> bool {
    let before = i == 0
        || (is_punct(&rhs[i - 1], '+') || is_punct(&rhs[i - 1], '-'))
            && (i == 1 || !matches!(rhs[i - 2], TokenTree::Punct(_)));
    let after = i + 1 == rhs.len() || is_punct(&rhs[i + 1], '+') || is_punct(&rhs[i + 1], '-');
    before && after
}

/// How many statements after a single-use product its use may be for [`inline_single_use_products`] to write
/// the product into it.
const PRODUCT_REACH: usize = 8;

/// `statements` with each `let t: X4 = a * b;` (a plain [`product`]) whose one use is a whole term of a sum
/// written into that term (`x + t` becomes `x + a * b`), so [`fuse`] takes the product into the sum (one fused
/// multiply–add instead of a multiply, a spilled temporary and an add). The product is rounded with the addition
/// that takes it, like every fused product; the other operations and their order are the scalar part's.
fn inline_single_use_products(statements: Vec<Vec<TokenTree>>, uses: &HashMap<String, usize>) -> Vec<Vec<TokenTree>> {
    let mut products: HashMap<String, (usize, Vec<TokenTree>)> = HashMap::new();
    for (at, stmt) in statements.iter().enumerate() {
        if let Some((name, rhs)) = lane_let(stmt)
            && product(rhs).is_some()
            && uses.get(&name.to_string()) == Some(&2)
        {
            products.insert(name.to_string(), (at, rhs.to_vec()));
        }
    }
    // The products whose one use is a whole term of a sum of at least two terms, at most
    // `PRODUCT_REACH` statements after the product: further away, carrying both factors instead of the product
    // lengthens two live ranges to shorten one, and the spills that costs outweigh the fused add.
    let mut inlined = HashSet::new();
    for (at, stmt) in statements.iter().enumerate() {
        let Some((start, end)) = rhs_range(stmt) else { continue };
        let rhs = &stmt[start..end];
        if terms(rhs).len() < 2 {
            continue;
        }
        for (i, tt) in rhs.iter().enumerate() {
            if let TokenTree::Ident(id) = tt
                && products.get(&id.to_string()).is_some_and(|(def, _)| at - def <= PRODUCT_REACH)
                && is_lone_term(rhs, i)
            {
                inlined.insert(id.to_string());
            }
        }
    }
    let defines = |stmt: &[TokenTree]| lane_let(stmt).is_some_and(|(name, _)| inlined.contains(&name.to_string()));
    statements
        .iter()
        .filter(|stmt| !defines(stmt))
        .map(|stmt| {
            let Some((start, end)) = rhs_range(stmt) else { return stmt.clone() };
            let mut out = stmt[..start].to_vec();
            let rhs = &stmt[start..end];
            for (i, tt) in rhs.iter().enumerate() {
                match tt {
                    TokenTree::Ident(id) if inlined.contains(&id.to_string()) && is_lone_term(rhs, i) => {
                        out.extend_from_slice(&products[&id.to_string()].1);
                    }
                    other => out.push(other.clone()),
                }
            }
            out.extend_from_slice(&stmt[end..]);
            out
        })
        .collect()
}

/// One statement retyped as [`lower_body`] says: a right-hand side the same in every lane broadcast, products
/// fused.
fn lower_statement(stmt: &[TokenTree], out: &mut Vec<TokenTree>) {
    let Some((start, end)) = rhs_range(stmt) else {
        out.extend_from_slice(stmt);
        return;
    };
    let (head, rhs, semi) = (&stmt[..start], &stmt[start..end], &stmt[end..]);
    out.extend_from_slice(head);
    if !rhs.is_empty() && is_lane_invariant(rhs) {
        let value: TokenStream = rhs.iter().cloned().collect();
        out.extend(quote! { X4::splat(#value) });
    } else if let Some(fused) = fuse(rhs) {
        out.extend(fused);
    } else {
        out.extend_from_slice(rhs);
    }
    out.extend_from_slice(semi);
}

/// Adds each identifier's occurrences in `tokens` (at any depth) to `uses`.
fn count_identifiers(tokens: &[TokenTree], uses: &mut HashMap<String, usize>) {
    for tt in tokens {
        match tt {
            TokenTree::Ident(i) => *uses.entry(i.to_string()).or_default() += 1,
            TokenTree::Group(g) => count_identifiers(&g.stream().into_iter().collect::<Vec<_>>(), uses),
            _ => {}
        }
    }
}

/// `let t: X4 = RHS;` followed by `OUT[I] += t;`, `t` used nowhere else: the one statement `OUT[I] = OUT[I] + RHS;`
/// (`OUT[I] - …` when RHS leads with a minus), whose terms [`fuse`] then folds onto the output.
fn accumulate_once(stmt: &[TokenTree], next: &[TokenTree], uses: &HashMap<String, usize>) -> Option<Vec<TokenTree>> {
    let (name, rhs) = lane_let(stmt)?;
    let [TokenTree::Ident(out), TokenTree::Group(index), plus, assign, TokenTree::Ident(value), semi2] = next else {
        return None;
    };
    let ok = !rhs.is_empty()
        && index.delimiter() == Delimiter::Bracket
        && is_punct(plus, '+')
        && is_punct(assign, '=')
        && value == name
        && is_punct(semi2, ';')
        && uses.get(&name.to_string()) == Some(&2);
    if !ok {
        return None;
    }
    let target = [TokenTree::Ident(out.clone()), TokenTree::Group(index.clone())];
    let mut merged: Vec<TokenTree> = target.to_vec();
    merged.push(Punct::new('=', Spacing::Alone).into());
    merged.extend_from_slice(&target);
    if !is_punct(&rhs[0], '-') {
        merged.push(Punct::new('+', Spacing::Alone).into());
    }
    merged.extend_from_slice(rhs);
    merged.push(semi2.clone());
    Some(merged)
}

/// One term of a right-hand side `t₀ ± t₁ ± …`: its sign and its tokens (without the sign).
struct Term<'a> {
    negative: bool,
    tokens: &'a [TokenTree],
}

/// The top-level terms of `rhs`: split at every binary `+`/`-` (one that follows an operand, not an operator), a
/// leading `-` taken as the first term's sign. Rust's `-a * b` is `(-a) * b`, which equals `-(a * b)` exactly.
fn terms(rhs: &[TokenTree]) -> Vec<Term<'_>> {
    let (mut negative, mut start) = match rhs.first() {
        Some(tt) if is_punct(tt, '-') => (true, 1),
        _ => (false, 0),
    };
    let mut out = Vec::new();
    for i in start..rhs.len() {
        let binary = (is_punct(&rhs[i], '+') || is_punct(&rhs[i], '-'))
            && i > start
            && !matches!(rhs[i - 1], TokenTree::Punct(_));
        if binary {
            out.push(Term { negative, tokens: &rhs[start..i] });
            negative = is_punct(&rhs[i], '-');
            start = i + 1;
        }
    }
    out.push(Term { negative, tokens: &rhs[start..] });
    out
}

/// A term that is a plain product `f₁ * f₂ * … * fₖ` (k ≥ 2, each factor one identifier, literal or parenthesised
/// literal), split into the product of all but the last factor and the last one: the scalar code rounds
/// `(f₁ ⋯ fₖ₋₁) · fₖ` and then adds it, so these are the operands a fused multiply–add takes. Quotients and
/// method calls are not products.
fn product(tokens: &[TokenTree]) -> Option<(&[TokenTree], &TokenTree)> {
    let operand = |tt: &TokenTree| match tt {
        TokenTree::Ident(_) | TokenTree::Literal(_) => true,
        TokenTree::Group(g) => matches!(g.delimiter(), Delimiter::Parenthesis | Delimiter::None),
        TokenTree::Punct(_) => false,
    };
    let ok = tokens.len() >= 3
        && tokens.len() % 2 == 1
        && tokens.iter().enumerate().all(|(i, tt)| if i % 2 == 0 { operand(tt) } else { is_punct(tt, '*') });
    ok.then(|| (&tokens[..tokens.len() - 2], &tokens[tokens.len() - 1]))
}

/// `X4::<name>(a, b, c)`.
fn fused_call(name: &str, a: &[TokenTree], b: &TokenTree, c: &[TokenTree]) -> Vec<TokenTree> {
    let name = Ident::new(name, Span::call_site());
    let (a, c): (TokenStream, TokenStream) = (a.iter().cloned().collect(), c.iter().cloned().collect());
    quote! { X4::#name(#a, #b, #c) }.into_iter().collect()
}

/// The right-hand side `t₀ ± t₁ ± …` with each product that is added or subtracted fused into the sum so far:
/// `acc ± P · f` becomes `X4::mul_add(P, f, acc)` / `X4::neg_mul_add(P, f, acc)` (one `vfmadd`/`vfnmadd`), and
/// a leading product whose second term is not one takes that term as its addend (`mul_add`, `mul_sub`,
/// `neg_mul_add`, `neg_mul_sub` by the two signs). The terms keep their order, so the sum is the scalar one but
/// for the rounding of each fused product; `None` when nothing fuses. The choice depends on the tokens alone.
fn fuse(rhs: &[TokenTree]) -> Option<Vec<TokenTree>> {
    let terms = terms(rhs);
    if terms.len() < 2 || !terms.iter().any(|t| product(t.tokens).is_some()) {
        return None;
    }
    let signed = |acc: &mut Vec<TokenTree>, t: &Term, first: bool| {
        if t.negative || !first {
            acc.push(Punct::new(if t.negative { '-' } else { '+' }, Spacing::Alone).into());
        }
        acc.extend_from_slice(t.tokens);
    };
    let mut acc = Vec::new();
    let rest = match (product(terms[0].tokens), product(terms[1].tokens)) {
        (Some((a, b)), None) => {
            let name = match (terms[0].negative, terms[1].negative) {
                (false, false) => "mul_add",
                (false, true) => "mul_sub",
                (true, false) => "neg_mul_add",
                (true, true) => "neg_mul_sub",
            };
            acc = fused_call(name, a, b, terms[1].tokens);
            &terms[2..]
        }
        _ => {
            signed(&mut acc, &terms[0], true);
            &terms[1..]
        }
    };
    for t in rest {
        match product(t.tokens) {
            Some((a, b)) => acc = fused_call(if t.negative { "neg_mul_add" } else { "mul_add" }, a, b, &acc),
            None => signed(&mut acc, t, false),
        }
    }
    Some(acc)
}

/// The name of a family's station table and moments array (as [`super::module`] names them).
fn family_idents(family: usize) -> (Ident, Ident) {
    let suffix = if family == 0 { String::new() } else { format!("_{family}") };
    (Ident::new(&format!("STATIONS{suffix}"), Span::call_site()), Ident::new(&format!("m{suffix}"), Span::call_site()))
}

/// The sizes of a kernel the lane entry needs.
pub(super) struct Sizes<'a> {
    /// Element coordinates.
    pub n: usize,
    /// Runtime parameters.
    pub np: usize,
    /// Numbers of one station.
    pub ns: usize,
    /// Entries of the packed upper triangle of K.
    pub n_upper: usize,
    /// Per family: its moments per station (`None`: no moments parts) and its station count.
    pub moments: &'a [(Option<usize>, usize)],
}

/// How a lane entry's part reads its station's numbers ([`Numbers`]): whole-station parts after the parameters,
/// the parts of a split station by reference.
pub(super) fn numbers_of(call: Call) -> Numbers {
    match call {
        Call::Station => Numbers::AfterParams,
        Call::Once | Call::Moments | Call::Rows => Numbers::Shared,
    }
}

/// The statements that declare `ps`, the parameters followed by a station's numbers in lanes, when one of
/// `parts` reads its numbers after the parameters ([`Numbers::AfterParams`]).
fn station_array(parts: &[Part], np: usize, ns: usize) -> TokenStream {
    if !parts.iter().any(|p| numbers_of(p.call) == Numbers::AfterParams) {
        return TokenStream::new();
    }
    let np_station = np + ns;
    quote! {
        let mut ps = [X4::splat(0.0); #np_station];
        ps[..#np].copy_from_slice(p);
    }
}

/// `force_x4`, the lane entry running the lane forms of `parts` (the force parts, in order): what
/// [`entry`] is to the scalar `force_jacobian`, this is to the scalar `force` (the same calls). Emitted after
/// [`entry`], which brings `X4` into scope.
pub(super) fn force_entry(parts: &[Part], sizes: &Sizes) -> TokenStream {
    let Sizes { n, np, ns, .. } = *sizes;
    let calls = parts.iter().map(|part| {
        let ident = Ident::new(&lane_name(&part.name), Span::call_site());
        let (stations, _) = family_idents(part.family);
        match part.call {
            Call::Once => quote! { #ident(e, p, q); },
            Call::Station => quote! {
                for row in #stations.iter() {
                    crate::lanes::splat_into(&mut ps[#np..], row);
                    #ident(e, &ps, q);
                }
            },
            Call::Moments | Call::Rows => panic!("lanes: the force parts are whole elements or stations"),
        }
    });
    let station_array = station_array(parts, np, ns);
    let lanes = LANES;
    quote! {
        /// Elastic force of four elements at once: `e[i][l]`, `p[i][l]` are coordinate and parameter `i` of lane
        /// `l`'s element; writes `q[i][l]`. Each lane's result equals [`force`]'s to rounding (the products are
        /// fused into the sums that take them) and does not depend on the other lanes.
        ///
        /// # Safety
        /// The CPU must have AVX2 and FMA (`crate::lanes::available()`).
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn force_x4(e: &[[f64; #lanes]; #n], p: &[[f64; #lanes]; #np], q_out: &mut [[f64; #lanes]; #n]) {
            use crate::lanes::{load_all, store_all};
            let e = &load_all(e);
            let p = &load_all(p);
            let q = &mut [X4::splat(0.0); #n];
            #station_array
            #(#calls)*
            store_all(q, q_out);
        }
    }
}

/// `force_jacobian_x4`, the lane entry running the lane forms of `parts` (the Jacobian parts, in order).
pub(super) fn entry(parts: &[Part], sizes: &Sizes) -> TokenStream {
    let Sizes { n, np, ns, n_upper, .. } = *sizes;
    let moment_arrays = sizes.moments.iter().enumerate().filter_map(|(family, &(n_moments, n_rows))| {
        let n_moments = n_moments?;
        let (_, m) = family_idents(family);
        Some(quote! { let mut #m = [[X4::splat(0.0); #n_moments]; #n_rows]; })
    });
    let calls = parts.iter().map(|part| {
        let ident = Ident::new(&lane_name(&part.name), Span::call_site());
        let (stations, m) = family_idents(part.family);
        match part.call {
            Call::Once => panic!("lanes: the Jacobian parts run per station"),
            Call::Station => quote! {
                for row in #stations.iter() {
                    crate::lanes::splat_into(&mut ps[#np..], row);
                    #ident(e, &ps, q, &mut upper);
                }
            },
            Call::Moments => quote! {
                for (s, row) in #stations.iter().enumerate() {
                    #ident(e, p, row, &mut #m[s]);
                }
            },
            Call::Rows => quote! {
                for (s, row) in #stations.iter().enumerate() {
                    #ident(&#m[s], p, row, q, &mut upper);
                }
            },
        }
    });
    let station_array = station_array(parts, np, ns);
    let lanes = LANES;
    quote! {
        #[cfg(target_arch = "x86_64")]
        use crate::lanes::X4;
        /// Force and Jacobian of four elements at once: `e[i][l]`, `p[i][l]` are coordinate and parameter `i`
        /// of lane `l`'s element; writes `q[i][l]` and the packed upper triangle of K, row-major
        /// (`upper[packed(i, j)][l]`, j ≥ i). Each lane's results equal [`force_jacobian`]'s to rounding (the
        /// products are fused into the sums that take them) and do not depend on the other lanes.
        ///
        /// # Safety
        /// The CPU must have AVX2 and FMA (`crate::lanes::available()`).
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        pub unsafe fn force_jacobian_x4(
            e: &[[f64; #lanes]; #n],
            p: &[[f64; #lanes]; #np],
            q_out: &mut [[f64; #lanes]; #n],
            upper_out: &mut [[f64; #lanes]; #n_upper],
        ) {
            use crate::lanes::{load_all, store_all};
            let e = &load_all(e);
            let p = &load_all(p);
            let q = &mut [X4::splat(0.0); #n];
            let mut upper = [X4::splat(0.0); #n_upper];
            #station_array
            #(#moment_arrays)*
            #(#calls)*
            store_all(q, q_out);
            store_all(&upper, upper_out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::{FunctionSpec, OutputArray, Store, StoreMode, emit_function};
    use crate::expr::Graph;

    fn lowered(stores: impl Fn(&mut Graph) -> Vec<Store>) -> String {
        let mut g = Graph::new();
        let stores = stores(&mut g);
        let f = FunctionSpec {
            name: "station_rows_0".into(),
            public: false,
            inline_never: true,
            doc: Some("A part.".into()),
            inputs: ("m".into(), 3),
            params: ("ps".into(), 2),
            numbers: None,
            outputs: vec![OutputArray { name: "q".into(), len: 2 }, OutputArray { name: "upper".into(), len: 3 }],
            stores,
        };
        crate::render::source(&lower_function(&emit_function(&g, &f).tokens, Numbers::Shared))
    }

    /// Types become lanes, literals stay scalars, the name and the target feature change, nothing else.
    #[test]
    fn lowers_types_names_and_attributes_only() {
        let src = lowered(|g| {
            let (a, b, p) = (g.input(0), g.input(1), g.param(1));
            let two_b = g.scale(-2.0, b);
            let s = g.add(a, two_b);
            let r = g.sqrt(s);
            let d = g.div(r, p);
            vec![
                Store { output: 0, index: 0, value: s, mode: StoreMode::Assign },
                Store { output: 1, index: 2, value: d, mode: StoreMode::Accumulate },
            ]
        });
        assert!(src.contains("/// A part.\n#[inline(never)]\n#[cfg(target_arch = \"x86_64\")]\n"), "{src}");
        assert!(src.contains("#[target_feature(enable = \"avx2,fma\")]\nfn station_rows_0_x4("), "{src}");
        assert!(src.contains("(m: &[X4; 3], ps: &[X4; 2], q: &mut [X4; 2], upper: &mut [X4; 3])"), "{src}");
        assert!(!src.contains("let m_"), "{src}");
        assert!(src.contains(" = X4::neg_mul_add(2f64, m[1], m[0]);\n"), "{src}");
        assert!(src.contains(".sqrt();\n"), "{src}");
        assert!(src.contains("    upper[2] = upper[2] + t"), "{src}");
        assert!(!src.contains("f64;") && !src.contains(": f64"), "{src}");
    }

    /// The station's numbers stay one `&[f64; n]` for the four lanes, read where they are used; a value of
    /// station numbers and literals alone is computed in `f64`, as the scalar part computes it, and broadcast,
    /// while a product of one with a lane value fuses as any other.
    #[test]
    fn station_numbers_stay_scalars_shared_by_the_lanes() {
        let mut g = Graph::new();
        let (m0, p0, s0, s1) = (g.input(0), g.param(0), g.param(2), g.param(3));
        let numbers_only = g.mul(s0, s1);
        let w = g.sqrt(numbers_only);
        let lane = g.mul(m0, p0);
        let scaled = g.mul(w, lane);
        let sum = g.add(scaled, s0);
        let f = FunctionSpec {
            name: "station_rows_0".into(),
            public: false,
            inline_never: true,
            doc: Some("A part.".into()),
            inputs: ("m".into(), 1),
            params: ("p".into(), 2),
            numbers: Some((STATION_NUMBERS.into(), 2)),
            outputs: vec![OutputArray { name: "q".into(), len: 2 }],
            stores: vec![
                Store { output: 0, index: 0, value: w, mode: StoreMode::Assign },
                Store { output: 0, index: 1, value: sum, mode: StoreMode::Accumulate },
            ],
        };
        let scalar = emit_function(&g, &f);
        assert!(
            scalar.source.contains("(m: &[f64; 1], p: &[f64; 2], s: &[f64; 2], q: &mut [f64; 2])"),
            "{}",
            scalar.source
        );
        assert!(scalar.source.contains("let s_1: f64 = s[1];"), "{}", scalar.source);
        let src = crate::render::source(&lower_function(&scalar.tokens, Numbers::Shared));
        assert!(src.contains("(m: &[X4; 1], p: &[X4; 2], s: &[f64; 2], q: &mut [X4; 2])"), "{src}");
        assert!(!src.contains("let s_"), "{src}");
        // s0 s1 once in f64, broadcast: the lanes share it.
        assert!(src.contains(" = X4::splat(s[0] * s[1]);\n"), "{src}");
        assert!(src.contains("X4::mul_add("), "{src}");
    }

    /// A whole-station part reads its station's numbers after its parameters: one `p: &[X4; np + ns]`, `s[j]`
    /// read as `p[np + j]`; a part that reads no numbers keeps its arguments.
    #[test]
    fn numbers_after_params_join_the_parameters() {
        let mut g = Graph::new();
        let (e0, p1, s1) = (g.input(0), g.param(1), g.param(3));
        let a = g.mul(e0, p1);
        let b = g.mul(a, s1);
        let spec = |numbers| FunctionSpec {
            name: "jacobian_station".into(),
            public: false,
            inline_never: true,
            doc: Some("A part.".into()),
            inputs: ("e".into(), 1),
            params: ("p".into(), 2),
            numbers,
            outputs: vec![OutputArray { name: "q".into(), len: 1 }],
            stores: vec![Store { output: 0, index: 0, value: b, mode: StoreMode::Accumulate }],
        };
        let scalar = emit_function(&g, &spec(Some((STATION_NUMBERS.into(), 2))));
        let src = crate::render::source(&lower_function(&scalar.tokens, Numbers::AfterParams));
        assert!(src.contains("fn jacobian_station_x4(e: &[X4; 1], p: &[X4; 4], q: &mut [X4; 1])"), "{src}");
        assert!(src.contains("e[0] * p[1]") && src.contains("X4::mul_add(p[3], t"), "{src}");
        assert!(!src.contains("s[") && !src.contains("let p_"), "{src}");
        // Without station numbers the lowering is the shared one.
        let plain = emit_function(&g, &FunctionSpec { params: ("p".into(), 4), ..spec(None) });
        assert_eq!(
            crate::render::source(&lower_function(&plain.tokens, Numbers::AfterParams)),
            crate::render::source(&lower_function(&plain.tokens, Numbers::Shared))
        );
    }

    /// The lowered right-hand side of `text` (a scalar statement `let t1: f64 = text;`).
    fn fused(text: &str) -> String {
        let stmt: TokenStream = format!("let t1: f64 = {text};").parse().unwrap();
        crate::render::source(&lower_body(stmt, &[]))
            .trim()
            .trim_start_matches("let t1: X4 = ")
            .trim_end_matches(';')
            .into()
    }

    /// Each product added to a sum is fused into the sum so far, in the terms' order, with its sign; a leading
    /// product takes a second term that is no product as its addend; quotients, method calls and lone
    /// products stay as they are.
    #[test]
    fn products_fuse_into_the_sums_that_take_them() {
        // (written, lowered): the fused forms round each product together with the addition that takes it.
        let cases = [
            ("a * b + c * d", "X4::mul_add(c, d, a * b)"),
            ("a * b - c * d", "X4::neg_mul_add(c, d, a * b)"),
            ("-a * b + c * d * e", "X4::mul_add(c * d, e, -a * b)"),
            ("a * b + c", "X4::mul_add(a, b, c)"),
            ("a * b - c", "X4::mul_sub(a, b, c)"),
            ("-a * b + c", "X4::neg_mul_add(a, b, c)"),
            ("-a * b - c", "X4::neg_mul_sub(a, b, c)"),
            ("1f64 + 2f64 * a", "X4::mul_add(2f64, a, 1f64)"),
            ("-2.5f64 - (-3f64) * a", "X4::neg_mul_add((-3f64), a, -2.5f64)"),
            ("a + b * c + d / e - f * g", "X4::neg_mul_add(f, g, X4::mul_add(b, c, a) + d / e)"),
            ("a / b + c * d", "X4::mul_add(c, d, a / b)"),
            ("a * b / c + d", "a * b / c + d"),
            ("a + b", "a + b"),
            ("a * b * c", "a * b * c"),
            ("-a * b", "-a * b"),
            ("a.sqrt()", "a.sqrt()"),
            ("1f64 / (a * a)", "1f64 / (a * a)"),
        ];
        for (written, want) in cases {
            assert_eq!(fused(written), want, "{written}");
        }
    }

    /// Sums of products in an emitted part are fused (every `let` stays one statement), and the part still parses.
    #[test]
    fn emitted_sums_of_products_fuse() {
        let src = lowered(|g| {
            let (a, b, c, p) = (g.input(0), g.input(1), g.input(2), g.param(0));
            let ab = g.mul(a, b);
            let cp = g.mul(c, p);
            let s = g.sub(ab, cp);
            vec![Store { output: 1, index: 0, value: s, mode: StoreMode::Accumulate }]
        });
        assert!(
            src.contains("    upper[0] = X4::neg_mul_add(m[2], ps[0], X4::mul_add(m[0], m[1], upper[0]));"),
            "{src}"
        );
        assert!(syn::parse_file(&src).is_ok(), "{src}");
    }

    /// A sum accumulated into an output once folds onto the output as one chain of fused multiply–adds; a sum
    /// that is also used elsewhere is kept and added as before. Elements of read-only arguments are read where
    /// they are used; the outputs (mutable) are not substituted.
    #[test]
    fn single_use_sums_fold_onto_their_output() {
        let body: TokenStream =
            "let t1: f64 = a * b + c * d; k[5] += t1; let t2: f64 = m[1]; let t3: f64 = t2 * c + e; \
                                 q[0] += t3; q[1] += t3; let t4: f64 = -a * b + c; k[6] += t4;"
                .parse()
                .unwrap();
        let src = crate::render::source(&lower_body(body, &["m".into()]));
        assert!(src.contains("k[5] = X4::mul_add(c, d, X4::mul_add(a, b, k[5]));"), "{src}");
        assert!(src.contains("let t3: X4 = X4::mul_add(m[1], c, e);"), "{src}");
        assert!(src.contains("q[0] += t3;") && src.contains("q[1] += t3;"), "{src}");
        assert!(src.contains("k[6] = X4::neg_mul_add(a, b, k[6]) + c;"), "{src}");
        assert!(!src.contains("t1") && !src.contains("t2") && !src.contains("t4"), "{src}");
    }

    /// A product used once as a whole term of a sum is fused there; used elsewhere (a factor, a call argument,
    /// twice, after a unary minus inside a product) it stays a `let`.
    #[test]
    fn single_use_products_fuse_into_the_sum_that_takes_them() {
        let body: TokenStream =
            "let t1: f64 = a * b; let t2: f64 = c - t1; let t3: f64 = a * c; let t4: f64 = t3 * d + e; \
                                 let t5: f64 = b * d; let t6: f64 = t5 + e; let t7: f64 = t5 + f; \
                                 let t8: f64 = c * e; let t9: f64 = a * -t8 + f; q[0] = t2 + t4 + t6 + t7 + t9;"
                .parse()
                .unwrap();
        let src = crate::render::source(&lower_body(body, &[]));
        assert!(src.contains("let t2: X4 = X4::neg_mul_add(a, b, c);"), "{src}");
        assert!(!src.contains("let t1"), "{src}");
        assert!(src.contains("let t3: X4 = a * c;") && src.contains("X4::mul_add(t3, d, e)"), "{src}");
        assert!(src.contains("let t5: X4 = b * d;") && src.contains("let t6: X4 = t5 + e;"), "{src}");
        assert!(src.contains("let t8: X4 = c * e;"), "{src}");
        assert!(syn::parse_file(&format!("fn f() {{ {src} }}")).is_ok(), "{src}");
    }

    /// A constant right-hand side is broadcast (a lane store cannot take a scalar).
    #[test]
    fn constant_stores_are_broadcast() {
        let src = lowered(|g| {
            let c = g.constant(-2.5);
            let x = g.input(2);
            vec![
                Store { output: 0, index: 1, value: c, mode: StoreMode::Assign },
                Store { output: 0, index: 0, value: x, mode: StoreMode::Assign },
            ]
        });
        assert!(src.contains("    q[1] = X4::splat(-2.5f64);\n"), "{src}");
        assert!(src.contains("    q[0] = m[2];\n"), "{src}");
    }

    /// The lowering is a function of the tokens: the same part lowers to the same text.
    #[test]
    fn lowering_is_deterministic() {
        let make = || {
            lowered(|g| {
                let (a, b) = (g.input(0), g.input(1));
                let ab = g.mul(a, b);
                vec![Store { output: 0, index: 0, value: ab, mode: StoreMode::Assign }]
            })
        };
        assert_eq!(make(), make());
    }
}
