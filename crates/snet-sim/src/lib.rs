//! The S-Net simulator (thesis chapter 2 and §4.1): a rapier2d world of disc robots and square
//! obstacles, the fixed-step discrete-event loop of §2.4, noisy sensors, a lossy radio that
//! carries the real encoded messages of `snet_core::protocol`, s-element programs and robot
//! behaviours, and the metrics of chapter 5.
//!
//! This crate is still empty: the simulator arrives with its own issue. It will depend on
//! `snet-core` for every algorithm and be the only crate that knows rapier.
