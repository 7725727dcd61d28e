//! The live viewer of snet simulations: wgpu drawing of [`snet_sim::snapshot::Snapshot`]s, as a
//! desktop window, in a browser (WASM, the simulation stepping in the page) and offscreen
//! (`snet render`).
//!
//! | module | what |
//! |---|---|
//! | [`scene`] | a frame's instances (discs, strokes) built from a snapshot; the platform-free wgpu renderer |
//! | [`camera`] | pan, zoom about a point, fit; the shaders' uniform |
//! | [`palette`] | the s-element layers (reading, pattern bit, arrival time, s-clique) and fixed colours |
//! | [`trails`] | robots' fading trails |
//! | [`player`] | a running simulation for a viewer: steps by simulated time, trails, recent messages, errors |
//! | [`offscreen`] | drawing into a texture and reading it back (native), PNG frames and GIF movies |
//! | [`movie`] | a run drawn offscreen frame by frame (`snet render`) |
//! | [`scenarios`] | the shipped scenario files, compiled in (the web viewer's menu) |
//! | `app` | the interactive viewer (egui through eframe), feature `app` |
//! | `platform` | the native window and the browser canvas: the only platform-specific code |
//! | `cli` | the desktop viewer's command line |
//!
//! The viewer sees snapshots only: no rapier types, no simulation logic beyond calling
//! `Simulation::step`.

pub mod camera;
pub mod palette;
pub mod player;
pub mod scenarios;
pub mod scene;
pub mod trails;

#[cfg(not(target_arch = "wasm32"))]
pub mod movie;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;

#[cfg(feature = "app")]
pub mod app;
#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
pub mod cli;
#[cfg(feature = "app")]
pub mod platform;
