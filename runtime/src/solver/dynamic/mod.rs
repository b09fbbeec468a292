//! Time integration of the reduced equations of motion M_r q̈ + C q̇ + Q_r(q) = F_r(t) (ARCHITECTURE.md §12.2):
//! implicit generalized-α with Newton per step and step halving (`generalized_alpha`), explicit central
//! difference with its critical step checked before the run and blow-up detected during it
//! (`central_difference`), the stepping driver shared by both (`system`) and the energy balance
//! (`energy`).

mod central_difference;
mod energy;
mod generalized_alpha;
mod system;

pub use central_difference::{CriticalStep, critical_time_step};
pub use energy::{EnergyMeter, EnergySample, StrainEnergyRule};
pub use generalized_alpha::AlphaCoefficients;
pub use system::{
    DynamicObserver, DynamicOptions, DynamicState, DynamicStats, DynamicSystem, integrate_central_difference,
    integrate_generalized_alpha,
};
