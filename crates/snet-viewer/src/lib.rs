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
//! | [`session`] | a viewer's state between frames (player, seed, play and speed, options, camera, metrics' lines), driven by the window and the page alike |
//! | [`offscreen`] | drawing into a texture and reading it back (native), PNG frames and GIF movies |
//! | [`movie`] | a run drawn offscreen frame by frame (`snet render`) |
//! | [`scenarios`] | the shipped scenario files, compiled in (the web viewer's menu) |
//! | `app` | the desktop viewer (egui through eframe), feature `app`, native only |
//! | `platform` | the desktop window and its files (open, drop, save PNG, record) |
//! | `cli` | the desktop viewer's command line |
//! | `web` | the browser page (wasm32 only): wgpu on a canvas, HTML controls, no egui |
//!
//! The viewer sees snapshots only: no rapier types, no simulation logic beyond calling
//! `Simulation::step`.

pub mod camera;
pub mod palette;
pub mod player;
pub mod scenarios;
pub mod scene;
pub mod session;
pub mod trails;

#[cfg(not(target_arch = "wasm32"))]
pub mod movie;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;

#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
pub mod app;
#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
pub mod cli;
#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
pub mod platform;
#[cfg(target_arch = "wasm32")]
pub mod web;
