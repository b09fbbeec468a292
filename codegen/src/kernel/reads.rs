//! Reading inputs where they are used: a rewrite of an emitted function's body.
//!
//! The emitter binds every input element it needs once, at the top of a part (`let m_3: f64 = m[3];`). In a
//! part of a few thousand statements the bound copies live across the whole body, and LLVM keeps them by
//! spilling each to the stack and reloading it: a load, a store and a reload where one load would do, since the
//! arrays are read-only arguments (`&[f64; n]`, never written while the part runs). The rewrite drops those
//! `let`s and writes the element at each use (`m[3]`), so the value is loaded where it is needed, often as a
//! memory operand of the arithmetic. The arithmetic is untouched: results are bit-identical.

use proc_macro2::{Delimiter, Group, TokenStream, TokenTree};
use std::collections::HashMap;

/// `function` (an item `… fn name(args) { body }`) with its read-only inputs read where they are used.
pub(super) fn inline_reads(function: &TokenStream) -> TokenStream {
    rewrite_function(
        function,
        |arguments| {
            let read_only = read_only_arguments(&arguments);
            (arguments, read_only)
        },
        |body, read_only| {
            let tokens: Vec<TokenTree> = body.into_iter().collect();
            let statements: Vec<&[TokenTree]> = tokens.split_inclusive(|tt| is_punct(tt, ';')).collect();
            inline_statements(&statements, read_only).into_iter().flatten().collect()
        },
    )
}

/// `function` (an item `… fn name(args) { body }`) with its argument list rewritten by `signature`, which also
/// returns what `body` needs to know of it, and its body rewritten by `body`; every other token as it is.
pub(super) fn rewrite_function<S>(
    function: &TokenStream,
    signature: impl FnOnce(TokenStream) -> (TokenStream, S),
    body: impl FnOnce(TokenStream, &S) -> TokenStream,
) -> TokenStream {
    let mut tokens: Vec<TokenTree> = function.clone().into_iter().collect();
    let group = |tt: &TokenTree, d: Delimiter| matches!(tt, TokenTree::Group(g) if g.delimiter() == d);
    // The argument list is the item's first parenthesised group (attributes are bracketed), the body the first
    // brace after it.
    let Some(at) = tokens.iter().position(|tt| group(tt, Delimiter::Parenthesis)) else { return function.clone() };
    let (arguments, state) = signature(group_stream(&tokens[at]));
    tokens[at] = Group::new(Delimiter::Parenthesis, arguments).into();
    if let Some(b) = tokens[at..].iter().position(|tt| group(tt, Delimiter::Brace)) {
        tokens[at + b] = Group::new(Delimiter::Brace, body(group_stream(&tokens[at + b]), &state)).into();
    }
    tokens.into_iter().collect()
}

/// The tokens inside a group (none for any other token).
fn group_stream(tt: &TokenTree) -> TokenStream {
    match tt {
        TokenTree::Group(g) => g.stream(),
        _ => TokenStream::new(),
    }
}

/// `statements` without the `let`s that copy an element of a `read_only` array, each use of such a copy
/// replaced by the element.
pub(super) fn inline_statements(statements: &[&[TokenTree]], read_only: &[String]) -> Vec<Vec<TokenTree>> {
    let mut reads = HashMap::new();
    for stmt in statements {
        if let Some((name, element)) = element_copy(stmt, read_only) {
            reads.insert(name, element);
        }
    }
    statements
        .iter()
        .filter(|stmt| element_copy(stmt, read_only).is_none())
        .map(|stmt| substitute(stmt, &reads))
        .collect()
}

/// The `let` statements of a function item's body (its top level), for the catalogue's size report.
pub(super) fn lets(function: &TokenStream) -> usize {
    let body = function.clone().into_iter().filter_map(|tt| match tt {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => Some(g.stream()),
        _ => None,
    });
    body.flat_map(|b| b.into_iter()).filter(|tt| matches!(tt, TokenTree::Ident(i) if i == "let")).count()
}

/// Whether `tt` is the punctuation `ch`.
pub(super) fn is_punct(tt: &TokenTree, ch: char) -> bool {
    matches!(tt, TokenTree::Punct(p) if p.as_char() == ch)
}

/// The names of a signature's shared-reference arguments (`name: &[f64; n]`, not `&mut`): arrays the function
/// only reads.
pub(super) fn read_only_arguments(signature: &TokenStream) -> Vec<String> {
    let tokens: Vec<TokenTree> = signature.clone().into_iter().collect();
    tokens
        .windows(4)
        .filter_map(|w| match w {
            [TokenTree::Ident(name), colon, amp, TokenTree::Group(_)] if is_punct(colon, ':') && is_punct(amp, '&') => {
                Some(name.to_string())
            }
            _ => None,
        })
        .collect()
}

/// `let NAME: T = ARR[I];` (T `f64` or `X4`) with `ARR` in `read_only`: NAME and the element `ARR[I]`, as one
/// invisible group (an operand wherever NAME was one).
fn element_copy(stmt: &[TokenTree], read_only: &[String]) -> Option<(String, TokenTree)> {
    match stmt {
        [
            TokenTree::Ident(l),
            TokenTree::Ident(name),
            colon,
            TokenTree::Ident(ty),
            eq,
            TokenTree::Ident(arr),
            TokenTree::Group(index),
            semi,
        ] if l == "let"
            && (ty == "X4" || ty == "f64")
            && is_punct(colon, ':')
            && is_punct(eq, '=')
            && is_punct(semi, ';')
            && index.delimiter() == Delimiter::Bracket
            && read_only.iter().any(|r| arr == r) =>
        {
            let element: TokenStream =
                [TokenTree::Ident(arr.clone()), TokenTree::Group(index.clone())].into_iter().collect();
            Some((name.to_string(), Group::new(Delimiter::None, element).into()))
        }
        _ => None,
    }
}

/// `tokens` with every identifier that `reads` names replaced by its element, at any depth.
fn substitute(tokens: &[TokenTree], reads: &HashMap<String, TokenTree>) -> Vec<TokenTree> {
    tokens
        .iter()
        .map(|tt| match tt {
            TokenTree::Ident(i) => reads.get(&i.to_string()).cloned().unwrap_or_else(|| tt.clone()),
            TokenTree::Group(g) => {
                let inner: TokenStream =
                    substitute(&g.stream().into_iter().collect::<Vec<_>>(), reads).into_iter().collect();
                let mut group = Group::new(g.delimiter(), inner);
                group.set_span(g.span());
                group.into()
            }
            other => other.clone(),
        })
        .collect()
}
