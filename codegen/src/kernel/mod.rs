//! From a [`KernelSpec`](crate::spec::KernelSpec) to a generated Rust module: the force Q(e) and the
//! Jacobian K = ∂Q/∂e of one element (or one C0 column), unrolled per ξ station.
//!
//! The generator is a pipeline of four stages, one file each:
//!
//! 1. **Continuum lowering** (`continuum`). At a point with deformation gradient F: the Green strain
//!    E = ½(FᵀF − I), the second Piola–Kirchhoff stress S(E) and tangent C = ∂S/∂E from the law's own DAG,
//!    weighted by the point's dV0, the first Piola–Kirchhoff stress P = F S and its tangent
//!    Ã_(α,c),(δ,dd) = ∂P_cα/∂F_ddδ = Σ_vu M_v,αc C_vu M_u,δdd + δ_c,dd S_αδ with M = ∂ε/∂F; the contraction
//!    with the gradients ∂F/∂e gives Q_(a,c) = Σ_α ∇S_a,α P_cα and K_(a,c),(b,dd) = Σ_αδ ∇S_a,α Ã ∇S_b,δ.
//!    K is symmetric (Q is the gradient of the strain energy): only its upper triangle is formed and
//!    emitted, and the entry function mirrors it. On a general (curved) reference the response is formed
//!    in each point's local frame and pulled back ([`crate::reference`]).
//! 2. **Thickness moments** (`moments`). On a prismatic reference the gradients are affine in the thickness
//!    coordinates over a station, ∇S(p) = Σ_m t_m(p) Gm ([`crate::element::station_geometry`]), so the
//!    points' weighted stresses and tangents are summed into the moments P̂ = Σ_p t_m P(p) and
//!    Â = Σ_p t_m t_n Ã(p) first, and the element-sized contraction is done once per station over the
//!    extended gradient slots (m, α) instead of once per point (which took 1.2–2.3× the flops on every
//!    element).
//! 3. **C0 column transform** (`column`). A C0 column's layers are elements whose coordinates ê_k = T_k q
//!    are linear in the column's independent coordinates q ([`crate::column`]): each layer is summed in its
//!    own coordinates and mapped back once, Q = Σ_k T_kᵀ Q_k, K = Σ_k T_kᵀ K_k T_k.
//! 4. **Partitioning and assembly** (`partition`, `module`). Each station gets its own
//!    [`Graph`](crate::expr::Graph), so its DAG stays small; one station function serves every station, reading its
//!    ξ-dependent numbers from a table; stations too long for the instruction cache are split into parts
//!    (chunks of layers, moments then blocks of rows), each below rustc's `let` limit. The module is
//!    assembled behind a header naming the spec
//!    and its flop counts.
//! 5. **Batching** (`lanes`, for catalogue entries with `batched = true`). The Jacobian parts and the force parts
//!    lowered to a lane type holding four elements, behind two more entry points `force_jacobian_x4` and
//!    `force_x4`.
//!
//! Both forms of every part read their inputs where they are used (`reads`), not bound once at the top.

mod column;
mod continuum;
pub mod lanes;
mod module;
mod moments;
mod partition;
mod reads;

pub use module::{GeneratedKernel, generate, generate_batched};
