//! The live viewer of snet simulations: wgpu drawing of plain snapshot structs, as a desktop
//! window and as WASM in a browser.
//!
//! This crate is still empty: the viewer arrives with its own issue. It will see only
//! snapshot structs, never rapier types or simulation internals.
