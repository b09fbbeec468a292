//! Module assembly: the kernel's parts ([`super::partition`]) behind two entry functions, `force` and
//! `force_jacobian`, that run them over the `STATIONS` table and mirror the packed upper triangle of K into
//! the full matrix. The module is one token stream, rendered once ([`crate::render`]) after a header (comments)
//! naming the spec and its flop counts.

use super::continuum::packed_upper;
use super::lanes;
use super::partition::{Call, Part, partition};
use super::reads;
use crate::render;
use crate::schedule::OpCount;
use crate::spec::KernelSpec;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// The generated module of one kernel and what it costs.
#[derive(Clone, Debug)]
pub struct GeneratedKernel {
    /// The combination.
    pub spec: KernelSpec,
    /// Rust module name (`beam2d12_svk_full_l1_prismatic`).
    pub module: String,
    /// The module's source, starting with a header naming the spec and its flop counts.
    pub source: String,
    /// Floating-point operations of one force evaluation.
    pub flops_force: u64,
    /// Floating-point operations of one force + Jacobian evaluation.
    pub flops_jacobian: u64,
    /// Quadrature points (one function pair each).
    pub points: usize,
    /// `let` statements in the module (a proxy for its compile time), the lane forms included.
    pub lets: usize,
    /// Whether the module has the batched entries `force_jacobian_x4` and `force_x4` ([`super::lanes`]).
    pub batched: bool,
}

/// `ops` run `n` times.
fn times(ops: OpCount, n: u64) -> OpCount {
    OpCount { adds: ops.adds * n, muls: ops.muls * n, divs: ops.divs * n, special: ops.special * n }
}

/// What `parts` cost per element evaluation: a [`Call::Once`] part runs once, the others once per station of
/// their family (`stations[family]` stations).
fn cost(parts: &[Part], stations: &[u64]) -> OpCount {
    let mut ops = OpCount::default();
    for part in parts {
        ops +=
            if part.call == Call::Once { part.function.ops } else { times(part.function.ops, stations[part.family]) };
    }
    ops
}

/// The name of a family's station table (`STATIONS`, `STATIONS_1`, …) and of its moments array (`m`, `m_1`, …).
fn family_names(family: usize) -> (Ident, Ident) {
    let suffix = if family == 0 { String::new() } else { format!("_{family}") };
    (Ident::new(&format!("STATIONS{suffix}"), Span::call_site()), Ident::new(&format!("m{suffix}"), Span::call_site()))
}

/// The statements calling `parts` (`jacobian`: the force + Jacobian entry), each station function with its
/// station's row of the table.
fn calls(parts: &[Part], jacobian: bool) -> TokenStream {
    let calls = parts.iter().map(|part| {
        let ident = Ident::new(&part.name, Span::call_site());
        let (stations, m) = family_names(part.family);
        match (part.call, jacobian) {
            (Call::Once, _) => quote! { #ident(e, p, q); },
            (Call::Station, false) => quote! {
                for row in #stations.iter() {
                    #ident(e, p, row, q);
                }
            },
            (Call::Station, true) => quote! {
                for row in #stations.iter() {
                    #ident(e, p, row, q, &mut upper);
                }
            },
            (Call::Moments, _) => quote! {
                for (s, row) in #stations.iter().enumerate() {
                    #ident(e, p, row, &mut #m[s]);
                }
            },
            (Call::Rows, _) => quote! {
                for (s, row) in #stations.iter().enumerate() {
                    #ident(&#m[s], p, row, q, &mut upper);
                }
            },
        }
    });
    quote! { #(#calls)* }
}

/// Generate the module for `spec`.
pub fn generate(spec: &KernelSpec) -> GeneratedKernel {
    build(spec, false)
}

/// Generate the module for `spec` with its batched entries `force_jacobian_x4` and `force_x4`
/// ([`super::lanes`]).
pub fn generate_batched(spec: &KernelSpec) -> GeneratedKernel {
    build(spec, true)
}

fn build(spec: &KernelSpec, batched: bool) -> GeneratedKernel {
    let n = spec.n_coords();
    let np = spec.n_params();
    let n_upper = n * (n + 1) / 2;
    let parts = partition(spec);
    let n_rows = parts.stations.len();
    let points: usize = parts.stations.iter().map(Vec::len).sum();
    let slots = parts.tables[0][0].len();
    let family_stations: Vec<u64> = parts.families.iter().map(|f| f.len() as u64).collect();
    let tables: Vec<TokenStream> = parts
        .tables
        .iter()
        .enumerate()
        .map(|(family, table)| {
            let (name, _) = family_names(family);
            let n_rows = table.len();
            let rows = table.iter().map(|row| {
                let v = row.iter().map(|&x| quote! { #x });
                quote! { [#(#v),*] }
            });
            let docs: Vec<String> = if family == 0 {
                vec![
                    " The numbers of each station (ξ-polynomials of the shape functions, Gauss weight), one row per"
                        .into(),
                    " station, passed to the station functions.".into(),
                ]
            } else {
                vec![format!(
                    " The numbers of the stations of family {family} (their own thickness points), as `STATIONS`."
                )]
            };
            quote! {
                #(#[doc = #docs])*
                const #name: [[f64; #slots]; #n_rows] = [#(#rows),*];
            }
        })
        .collect();
    let ops_force = cost(&parts.force, &family_stations);
    let ops_jacobian = cost(&parts.jacobian, &family_stations);
    let force_body = calls(&parts.force, false);
    let jacobian_calls = calls(&parts.jacobian, true);
    let moment_arrays = parts.moments.iter().enumerate().filter_map(|(family, n_moments)| {
        let n_moments = (*n_moments)?;
        let (_, m) = family_names(family);
        let n_rows = parts.families[family].len();
        Some(quote! { let mut #m = [[0.0f64; #n_moments]; #n_rows]; })
    });
    let jacobian_body = quote! {
        #(#moment_arrays)*
        #jacobian_calls
    };
    // Mirroring the packed triangle into the full matrix costs no flops.
    let mut mirror = Vec::new();
    for i in 0..n {
        for j in i..n {
            let idx = packed_upper(n, i, j);
            let ij = i * n + j;
            let ji = j * n + i;
            if i == j {
                mirror.push(quote! { k[#ij] = upper[#idx]; });
            } else {
                mirror.push(quote! { k[#ij] = upper[#idx]; k[#ji] = upper[#idx]; });
            }
        }
    }
    let flops_force = ops_force.flops();
    let flops_jacobian = ops_jacobian.flops();
    let entry: TokenStream = quote! {
        /// Number of element coordinates.
        pub const N_COORDS: usize = #n;
        /// Number of runtime parameters.
        pub const N_PARAMS: usize = #np;
        /// Floating-point operations of [`force`].
        pub const FLOPS_FORCE: u64 = #flops_force;
        /// Floating-point operations of [`force_jacobian`].
        pub const FLOPS_JACOBIAN: u64 = #flops_jacobian;
        #(#tables)*
        /// Elastic force `q = Q(e)`.
        pub fn force(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n]) {
            *q = [0.0; #n];
            #force_body
        }
        /// Elastic force `q = Q(e)` and Jacobian `k = ∂Q/∂e` (row-major, symmetric).
        pub fn force_jacobian(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n], k: &mut [f64; #n * #n]) {
            *q = [0.0; #n];
            let mut upper = [0.0f64; #n_upper];
            #jacobian_body
            #(#mirror)*
        }
    };
    let module = spec.module_name();
    let ident = Ident::new(&module, Span::call_site());
    let doc = format!(" Generated kernel `{spec}`.");
    // The scalar parts as emitted, each input read where it is used (`reads`; bit-identical arithmetic).
    let functions: Vec<TokenStream> =
        parts.force.iter().chain(&parts.jacobian).map(|part| reads::inline_reads(&part.function.tokens)).collect();
    let (lane_entry, lane_functions) = if batched {
        let moments: Vec<(Option<usize>, usize)> =
            parts.moments.iter().zip(&parts.families).map(|(m, f)| (*m, f.len())).collect();
        let sizes = lanes::Sizes { n, np, ns: slots, n_upper, moments: &moments };
        let functions: Vec<TokenStream> = parts
            .force
            .iter()
            .chain(&parts.jacobian)
            .map(|part| lanes::lower_function(&part.function.tokens, lanes::numbers_of(part.call)))
            .collect();
        let (jacobian_entry, force_entry) =
            (lanes::entry(&parts.jacobian, &sizes), lanes::force_entry(&parts.force, &sizes));
        (quote! { #jacobian_entry #force_entry }, functions)
    } else {
        (TokenStream::new(), Vec::new())
    };
    let lets = functions.iter().chain(&lane_functions).map(reads::lets).sum::<usize>();
    let tokens = quote! {
        #[doc = #doc]
        #[allow(clippy::all, unused_parens, non_snake_case)]
        pub mod #ident {
            #entry
            #lane_entry
            #(#functions)*
            #(#lane_functions)*
        }
    };
    let mut source = format!(
        "// @generated by ancf-codegen — do not edit.\n// spec: {spec}\n// quadrature points: {points}\n\
         // flops per element evaluation: force {flops_force} ({ops_force:?}), force + Jacobian {flops_jacobian} ({ops_jacobian:?})\n\
         // let statements: {lets}\n// stations: {n_rows} (the station functions run once per station, its numbers from STATIONS)\n",
    );
    source.push_str(&render::source(&tokens));
    GeneratedKernel { spec: *spec, module, source, flops_force, flops_jacobian, points, lets, batched }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{Element, Geometry, Integration, Material};

    fn specs() -> [KernelSpec; 3] {
        let spec = |element, material, integration, layers| KernelSpec {
            element,
            material,
            integration,
            layers,
            geometry: Geometry::Prismatic,
            column: None,
        };
        [
            spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 1),
            KernelSpec { column: Some(1), ..spec(Element::Beam2D12, Material::SvkAnisotropic, Integration::Full, 3) },
            spec(Element::Beam3D24, Material::SvkAnisotropic, Integration::PoissonSplit, 3),
        ]
    }

    #[test]
    fn header_names_the_spec_and_its_flop_counts() {
        for spec in specs() {
            let k = generate(&spec);
            let p = partition(&spec);
            let stations = p.stations.len() as u64;
            let family_stations: Vec<u64> = p.families.iter().map(|f| f.len() as u64).collect();
            // The counts are the parts' own, each run once or once per station of its family.
            assert_eq!(k.flops_force, cost(&p.force, &family_stations).flops(), "{spec}");
            assert_eq!(k.flops_jacobian, cost(&p.jacobian, &family_stations).flops(), "{spec}");
            assert!(k.flops_jacobian > k.flops_force, "{spec}");
            let header: Vec<&str> = k.source.lines().take(6).collect();
            assert_eq!(header[0], "// @generated by ancf-codegen — do not edit.");
            assert_eq!(header[1], format!("// spec: {spec}"));
            assert_eq!(header[2], format!("// quadrature points: {}", k.points));
            assert!(header[3].starts_with(&format!("// flops per element evaluation: force {} (", k.flops_force)));
            assert!(header[3].contains(&format!("force + Jacobian {} (", k.flops_jacobian)), "{}", header[3]);
            assert_eq!(header[4], format!("// let statements: {}", k.lets));
            assert!(header[5].starts_with(&format!("// stations: {stations} ")), "{}", header[5]);
            assert!(k.source.contains(&format!("pub const FLOPS_FORCE: u64 = {}u64;", k.flops_force)));
            assert!(k.source.contains(&format!("pub const FLOPS_JACOBIAN: u64 = {}u64;", k.flops_jacobian)));
            assert_eq!(k.module, spec.module_name());
        }
    }

    /// A batched module adds the lane entries and one lane form per force and Jacobian part (the same statements,
    /// retyped), leaves the scalar items as they are, and counts the lane `let`s; generation stays deterministic.
    #[test]
    fn batched_module_adds_the_lane_entry_and_forms() {
        for spec in specs() {
            let scalar = generate(&spec);
            let batched = generate_batched(&spec);
            assert!(batched.batched && !scalar.batched);
            assert_eq!(batched.source, generate_batched(&spec).source, "{spec}: deterministic");
            let p = partition(&spec);
            let file = syn::parse_file(&batched.source).expect("batched source parses");
            let [syn::Item::Mod(module)] = &file.items[..] else { panic!("{spec}: not one module") };
            let names: Vec<String> = module
                .content
                .as_ref()
                .unwrap()
                .1
                .iter()
                .filter_map(|item| match item {
                    syn::Item::Fn(f) => Some(f.sig.ident.to_string()),
                    _ => None,
                })
                .collect();
            assert!(names.contains(&"force_jacobian_x4".to_string()), "{spec}");
            assert!(names.contains(&"force_x4".to_string()), "{spec}");
            for part in p.force.iter().chain(&p.jacobian) {
                let lane = lanes::lane_name(&part.name);
                assert!(names.contains(&lane), "{spec}: {lane} missing");
                assert!(batched.source.contains(&format!("    {lane}(")), "{spec}: {lane} is never called");
                // The lane form is the scalar part with f64 types as X4, less the `let`s that only copied an
                // input element (read where used) and the sums folded onto an output they were added to once.
                let lets = |src: &str| -> Vec<String> {
                    src.lines()
                        .filter_map(|l| l.strip_prefix("    let "))
                        .map(|l| l.split(':').next().unwrap_or_default().to_string())
                        .collect()
                };
                let scalar_part = &part.function.source;
                let start = batched.source.find(&format!("fn {lane}(")).unwrap();
                let end = start + batched.source[start..].find("\n}\n").unwrap();
                let lane_part = &batched.source[start..end];
                let (scalar_lets, lane_lets) = (lets(scalar_part), lets(lane_part));
                for name in &scalar_lets {
                    let copied = scalar_part.contains(&format!("    let {name}: f64 = ")) && !name.starts_with('t');
                    let folded = scalar_part.contains(&format!("] += {name};"));
                    // A plain product written into the one sum that used it.
                    let product = scalar_part
                        .lines()
                        .find_map(|l| l.strip_prefix(&format!("    let {name}: f64 = ")))
                        .is_some_and(|rhs| {
                            rhs.contains(" * ") && !rhs.contains(['+', '/', '(']) && !rhs.contains(" - ")
                        });
                    assert!(lane_lets.contains(name) || copied || folded || product, "{spec}: {lane} lost {name}");
                }
                assert!(lane_lets.iter().all(|name| scalar_lets.contains(name)), "{spec}: {lane}");
            }
            // The same header but for the `let` count.
            assert_eq!(
                batched.source.lines().take(4).collect::<Vec<_>>(),
                scalar.source.lines().take(4).collect::<Vec<_>>()
            );
        }
    }

    /// The source is one module holding the entry items and every part, in order, each part called by an
    /// entry function; its `let`s are the parts'.
    #[test]
    fn module_holds_the_entry_and_every_part() {
        for spec in specs() {
            let k = generate(&spec);
            let p = partition(&spec);
            let file = syn::parse_file(&k.source).expect("generated source parses");
            let [syn::Item::Mod(module)] = &file.items[..] else { panic!("{spec}: not one module") };
            assert_eq!(module.ident, k.module);
            let names: Vec<String> = module
                .content
                .as_ref()
                .unwrap()
                .1
                .iter()
                .map(|item| match item {
                    syn::Item::Const(c) => c.ident.to_string(),
                    syn::Item::Fn(f) => f.sig.ident.to_string(),
                    _ => panic!("{spec}: unexpected item"),
                })
                .collect();
            let mut want: Vec<String> =
                ["N_COORDS", "N_PARAMS", "FLOPS_FORCE", "FLOPS_JACOBIAN", "STATIONS", "force", "force_jacobian"]
                    .map(String::from)
                    .into();
            want.extend(p.force.iter().chain(&p.jacobian).map(|part| part.name.clone()));
            assert_eq!(names, want, "{spec}");
            let entry = &k.source[..k.source.find("#[inline(never)]").unwrap()];
            for part in p.force.iter().chain(&p.jacobian) {
                assert!(entry.contains(&format!("    {}(", part.name)), "{spec}: {} is never called", part.name);
            }
            let part_lets =
                k.source.lines().filter(|l| l.starts_with("    let ") && !l.starts_with("    let mut ")).count();
            assert_eq!(k.lets, part_lets, "{spec}");
        }
    }
}
