//! Campaign engine tests (docs/campaigns.md): the columnar table writer, campaign files,
//! dispersions and their statistics, and runs reproduced from their materialized scenario.

mod bodies;
mod distributions;
mod errors;
mod run;
mod stats;
mod table;
mod trust;
