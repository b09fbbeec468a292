//! The one renderer of generated code: token streams to conventionally spaced, line-oriented Rust source.
//!
//! [`source`] lays out items: doc attributes `#[doc = "…"]` as `///` lines, other attributes on a line of
//! their own, a `mod` with its items unindented and each item followed by a blank line, any other braced
//! body (functions, loops) one statement per line indented by four spaces. Within a line [`line()`] spaces
//! tokens (`let t5: f64 = -2f64 * e_0 / (t3 * t3);`). Both cover the token shapes this crate generates
//! (items, `let`s, stores, calls, `for` loops), not arbitrary Rust: a braced expression inside a statement
//! (`S { .. }`, `if … else`) would be laid out as a block. Group nesting is shallow, so recursion depth is
//! trivial.

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};
use std::fmt::Write as _;

/// `tokens` as source text, laid out as described in the [module documentation](self).
pub fn source(tokens: &TokenStream) -> String {
    let tokens: Vec<TokenTree> = tokens.clone().into_iter().collect();
    let mut out = String::new();
    block(&tokens, "", false, &mut out);
    out
}

/// Lays out the statements or items `tokens` at `indent`; `module`: items of a module body (each followed
/// by a blank line).
fn block(tokens: &[TokenTree], indent: &str, module: bool, out: &mut String) {
    let mut start = 0;
    let mut i = 0;
    while i < tokens.len() {
        // An outer attribute at the start of an item.
        if i == start
            && let (TokenTree::Punct(p), Some(TokenTree::Group(g))) = (&tokens[i], tokens.get(i + 1))
            && p.as_char() == '#'
            && g.delimiter() == Delimiter::Bracket
        {
            out.push_str(indent);
            match doc_text(&g.stream()) {
                Some(text) => {
                    out.push_str("///");
                    out.push_str(&text);
                }
                None => line(&tokens[i..i + 2], out),
            }
            out.push('\n');
            i += 2;
            start = i;
            continue;
        }
        let end = match &tokens[i] {
            TokenTree::Punct(p) => p.as_char() == ';',
            TokenTree::Group(g) => g.delimiter() == Delimiter::Brace,
            _ => false,
        };
        i += 1;
        if !end {
            continue;
        }
        let stmt = &tokens[start..i];
        out.push_str(indent);
        match stmt.last() {
            Some(TokenTree::Group(body)) if body.delimiter() == Delimiter::Brace => {
                let head = &stmt[..stmt.len() - 1];
                line(head, out);
                out.push_str(" {\n");
                let inner: Vec<TokenTree> = body.stream().into_iter().collect();
                let is_mod = head.iter().any(|t| matches!(t, TokenTree::Ident(w) if w == "mod"));
                if is_mod {
                    block(&inner, indent, true, out);
                } else {
                    block(&inner, &format!("{indent}    "), false, out);
                }
                out.push_str(indent);
                out.push('}');
            }
            _ => line(stmt, out),
        }
        out.push('\n');
        if module {
            out.push('\n');
        }
        start = i;
    }
    if start < tokens.len() {
        // A trailing expression or item without `;` or body.
        out.push_str(indent);
        line(&tokens[start..], out);
        out.push('\n');
    }
}

/// The text of a one-line doc attribute's contents `doc = "…"`, as it follows `///`; `None` for other
/// attributes and for strings this unescaper does not know (those are written as attributes).
fn doc_text(attr: &TokenStream) -> Option<String> {
    let tokens: Vec<TokenTree> = attr.clone().into_iter().collect();
    let [TokenTree::Ident(name), TokenTree::Punct(eq), TokenTree::Literal(lit)] = &tokens[..] else {
        return None;
    };
    if name != "doc" || eq.as_char() != '=' {
        return None;
    }
    let lit = lit.to_string();
    let text = if let Some(raw) = lit.strip_prefix('r') {
        let hashes = raw.len() - raw.trim_start_matches('#').len();
        let fence = "#".repeat(hashes);
        raw.strip_prefix(&format!("{fence}\""))?.strip_suffix(&format!("\"{fence}"))?.to_string()
    } else {
        unescape(lit.strip_prefix('"')?.strip_suffix('"')?)?
    };
    (!text.contains(['\n', '\r'])).then_some(text)
}

/// The value of a string literal's body with the escapes `char::escape_debug` writes for printable text.
fn unescape(body: &str) -> Option<String> {
    let mut out = String::with_capacity(body.len());
    let mut chars = body.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        out.push(match chars.next()? {
            '\\' => '\\',
            '"' => '"',
            '\'' => '\'',
            't' => '\t',
            _ => return None,
        });
    }
    Some(out)
}

/// What the previous token was, for spacing decisions.
#[derive(Clone, Copy)]
enum Prev {
    Start,
    Word,
    /// A keyword a group does not hug (`for (a, b) in …`).
    Keyword,
    Mut,
    /// `tight`: nothing is spaced after it (joint, unary, `.`, `#`, the end of `::`).
    Punct {
        ch: char,
        joint: bool,
        tight: bool,
    },
    Close,
}

/// Renders `tokens` on one line, conventionally spaced: `let t5: f64 = -2f64 * e_0 / (t3 * t3);`,
/// `ps[..6].copy_from_slice(p);`, `for (s, row) in STATIONS.iter().enumerate() { … }`.
pub fn line(tokens: &[TokenTree], out: &mut String) {
    let mut prev = Prev::Start;
    line_into(tokens, out, &mut prev);
}

fn line_into(tokens: &[TokenTree], out: &mut String, prev: &mut Prev) {
    for tt in tokens {
        // No space after an opening delimiter or a tight punctuation.
        let after_tight = match *prev {
            Prev::Start => true,
            Prev::Punct { tight, .. } => tight,
            Prev::Word | Prev::Keyword | Prev::Mut | Prev::Close => false,
        };
        match tt {
            TokenTree::Group(group) => {
                let (open, close) = match group.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{ ", " }"),
                    Delimiter::None => ("", ""),
                };
                // Calls and indexing hug their callee: `x.sqrt()`, `e[3]`, `f(a)`.
                if !after_tight && !matches!(*prev, Prev::Word) {
                    out.push(' ');
                }
                out.push_str(open);
                let inner: Vec<TokenTree> = group.stream().into_iter().collect();
                line_into(&inner, out, &mut Prev::Start);
                out.push_str(close);
                *prev = Prev::Close;
            }
            TokenTree::Ident(_) | TokenTree::Literal(_) => {
                if !after_tight {
                    out.push(' ');
                }
                let start = out.len();
                // Writing into the String directly avoids one allocation per token.
                let _ = write!(out, "{tt}");
                *prev = match &out[start..] {
                    "mut" => Prev::Mut,
                    "for" | "in" | "if" | "while" | "match" | "return" => Prev::Keyword,
                    _ => Prev::Word,
                };
            }
            TokenTree::Punct(p) => {
                let ch = p.as_char();
                if !after_tight && !matches!(ch, ';' | ',' | ':' | '.') {
                    out.push(' ');
                }
                out.push(ch);
                let operand_next = matches!(*prev, Prev::Start | Prev::Punct { .. } | Prev::Keyword);
                let unary = matches!(ch, '-' | '&' | '!' | '*') && operand_next;
                let joint = p.spacing() == Spacing::Joint;
                let path = ch == ':' && matches!(*prev, Prev::Punct { ch: ':', joint: true, .. });
                *prev = Prev::Punct { ch, joint, tight: joint || unary || path || ch == '.' || ch == '#' };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn lines_are_conventionally_spaced() {
        let cases = [
            (quote! { let t5: f64 = -2f64 * e_0 / (t3 * t3); }, "let t5: f64 = -2f64 * e_0 / (t3 * t3);"),
            (quote! { k[3] += t1.sqrt() * -t2; }, "k[3] += t1.sqrt() * -t2;"),
            (quote! { *q = [0.0; 12usize]; }, "*q = [0.0; 12usize];"),
            (quote! { ps[..6usize].copy_from_slice(p); }, "ps[..6usize].copy_from_slice(p);"),
            (quote! { f(&m[s], &ps, q, &mut upper); }, "f(&m[s], &ps, q, &mut upper);"),
            (quote! { for (s, row) in X.iter().enumerate() }, "for (s, row) in X.iter().enumerate()"),
            (quote! { #[allow(clippy::all, unused_parens)] }, "#[allow(clippy::all, unused_parens)]"),
            (quote! { k: &mut [f64; 12usize * 12usize] }, "k: &mut [f64; 12usize * 12usize]"),
        ];
        for (tokens, want) in cases {
            let mut got = String::new();
            line(&tokens.into_iter().collect::<Vec<_>>(), &mut got);
            assert_eq!(got, want);
        }
    }

    #[test]
    fn items_and_blocks_are_laid_out() {
        let doc = " Quoted \"text\", a \\ and ξ.";
        let tokens = quote! {
            /// A module.
            #[allow(dead_code)]
            pub mod m {
                /// One constant.
                pub const N: usize = 2usize;
                #[doc = #doc]
                #[inline(never)]
                fn f(e: &[f64; 2], q: &mut [f64; 2]) {
                    let t1: f64 = e[0] * e[1];
                    for row in R.iter() {
                        g(row);
                    }
                    q[0] += t1;
                }
            }
        };
        let want = "/// A module.\n#[allow(dead_code)]\npub mod m {\n/// One constant.\npub const N: usize = 2usize;\n\n\
                    /// Quoted \"text\", a \\ and ξ.\n#[inline(never)]\nfn f(e: &[f64; 2], q: &mut [f64; 2]) {\n    \
                    let t1: f64 = e[0] * e[1];\n    for row in R.iter() {\n        g(row);\n    }\n    q[0] += t1;\n}\n\n}\n";
        let got = source(&tokens);
        assert_eq!(got, want);
        // Rendering changes the layout only, never the tokens (`///` parses to a doc attribute with a plain
        // string, quote! spells its doc comments as raw strings).
        let reparsed: TokenStream = got.parse().expect("rendered source parses");
        assert_eq!(reparsed.to_string(), tokens.to_string().replace("doc = r\"", "doc = \""));
    }

    #[test]
    fn unknown_escapes_stay_attributes() {
        let doc = "two\nlines";
        let got = source(&quote! { #[doc = #doc] const A: u8 = 1; });
        assert_eq!(got, "#[doc = \"two\\nlines\"]\nconst A: u8 = 1;\n");
    }
}
