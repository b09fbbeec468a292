//! Build-time generator of unrolled ANCF element kernels.
//!
//! The symbolic engine is a hash-consed expression DAG that simplifies on insertion ([`expr`]), symbolic
//! differentiation on it ([`diff`]), dead-code elimination, ordering and honest operation counts
//! ([`schedule`]), and a Rust emitter on proc-macro2 + quote ([`emit`], rendered to text by [`render`]). Elements, materials, quadrature
//! and kernel specifications are built on top of it.
#![warn(missing_docs)]

pub mod diff;
pub mod emit;
pub mod expr;
pub mod render;
pub mod schedule;

pub mod catalogue;
pub mod column;
pub mod element;
pub mod kernel;
pub mod material;
pub mod quadrature;
pub mod reference;
pub mod spec;
