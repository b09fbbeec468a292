//! Element formulations as the generator sees them: shape-function gradients at a quadrature point, with the
//! polynomial parts evaluated to numbers and the element sizes kept as symbols.

pub mod beam2d12;
