//! `ancf sweep`: a scene run over the grid of model choices of its `[sweep]` table (docs/sweep.md) — the
//! stability map of converged / flagged / failed points with their error against a reference, and the
//! speed–accuracy (Pareto) chart. One file per stage: `grid` (the axes and each point's problem), `run`
//! (one point solved and classified), `reference` (the `error` column), `table` (`sweep.csv`), the charts
//! `stability` and `pareto` (their labels: `layout`), and `command` (whole runs, shards, merging).

pub mod command;
pub mod grid;
pub mod layout;
pub mod pareto;
pub mod reference;
pub mod run;
pub mod stability;
pub mod table;

pub use command::{Shard, Summary, merge, run as run_sweep};
pub use grid::{Choices, Grid};
pub use reference::{Reference, Target};
pub use table::{Columns, Row, Status};
