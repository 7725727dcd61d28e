//! Workloads shared by the criterion benches and the `peers` binary, built to match the peer
//! scripts in `shared/peers/` (same geometry, same noise model), and a median timer.

pub mod fmm;
pub mod rd;
pub mod timing;
pub mod trilat;
pub mod viewer;
pub mod world;
