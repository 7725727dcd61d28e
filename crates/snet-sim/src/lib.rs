//! The S-Net simulator (thesis chapter 2 and §4.1): a rapier2d world of disc robots and square
//! obstacles, the fixed-step discrete-event loop of §2.4, noisy sensors, a lossy radio that
//! carries the real encoded messages of `snet_core::protocol`, s-element programs and robot
//! behaviours, and the metrics of chapter 5.
//!
//! Modules, in layers: each imports only modules of its own layer or of the layers before it
//! in this list, and the import graph has no cycle (`tests/tidy_structure.rs`).
//! - model: [`scenario`] (the versioned TOML schema and its validation, `file: field: reason`;
//!   the scenario's random obstacles), [`rng`] (per-agent streams), [`limit`] (the physical
//!   limit), [`events`] (the §2.4 event list), [`renewals`] (when flooding nodes send),
//!   [`sensors`] (eq. 2.2 readings and the on-board gradient), [`layers`] (the S-Net services
//!   by name and the sections each needs), [`threads`] (a run's own thread pool).
//! - infrastructure: [`terrain`] (obstacles and speed regions, line of sight, the grid
//!   fast-marching reference path), [`world`] (the rapier2d world of §2.1), [`error`],
//!   [`radio`] (one §2.2 channel on real encoded bytes), [`metrics`] (chapter 5's measures),
//!   [`snapshot`] (the plain data of a step).
//! - S-Net layers: [`node_net`] (the one driver of node programs over a radio channel),
//!   [`net_layer`] (what the loop, the snapshot, the metrics and the service need of a layer,
//!   one trait), and the layers: [`programs`] (s-clique formation), [`eikonal_net`] (the
//!   distributed Eikonal), [`home_net`] (the flood that finds Home), [`rd_stripes`] (stripes
//!   grown by reaction–diffusion over the radio) and [`stripes`] (Home and its stripe
//!   pattern);
//!   [`view`] (the reference S-Net of a run: layout, readings, ranges, cliques), [`link`]
//!   (robots ↔ s-elements: survey, §3.1.3 fixes, the X1000100 gradient), [`crew`] (robots ↔
//!   robots), [`assembly`] (the S-Net side of a run, advanced by one event).
//! - behaviours: [`behaviour`] (the [`behaviour::Behaviour`] trait, what it sees and decides),
//!   [`registry`] (one declaration per behaviour: parameters with units, defaults and ranges,
//!   requirements, constructor), [`onboard`], [`snet_hop`] (the §5.1 S-Net robot),
//!   [`surround`] (§5.2), [`shuttle`] (§5.3), and [`builtin`], which lists them.
//! - loop: [`sim`] (the §2.4 loop, [`sim::Simulation`]; it also takes the snapshots).
//! - output: [`digest`] (the golden trajectory digest the native and the browser runs share),
//!   [`campaign`] (factorial designs, run ids and seeds, the reduction of a run to its row).
//!
//! ```
//! use snet_sim::scenario::Scenario;
//!
//! let text = r#"
//!     version = 1
//!     name = "demo"
//!     time_limit = 15.0
//!     world = { min = [-2.0, -2.0], max = [8.0, 6.0] }
//!     sources = [{ position = [3.0, 2.0], intensity = 100.0 }]
//!     robots = [{ start = [0.0, 0.0], behaviour = "to-source-onboard" }]
//! "#;
//! let s = Scenario::from_toml("demo.toml", text)?;
//! assert_eq!(s.robots[0].radius, 0.1); // the default disc radius, m
//! # Ok::<(), snet_sim::scenario::ScenarioError>(())
//! ```
//!
//! Building a scenario in code, running it and reading the metrics:
//!
//! ```
//! use snet_sim::scenario::{EnergySpec, RadioSpec, RobotSpec, Scenario, SourceSpec, WorldSpec};
//! use snet_sim::sim::Simulation;
//!
//! let scenario = Scenario {
//!     version: 1,
//!     name: "library-demo".into(),
//!     description: String::new(),
//!     seed: 42,
//!     time_step: 0.01,
//!     time_limit: 15.0,
//!     world: WorldSpec {
//!         min: [-2.0, -2.0],
//!         max: [5.0, 4.0],
//!         obstacles: vec![],
//!         random_obstacles: None,
//!         regions: vec![],
//!     },
//!     sources: vec![SourceSpec { position: [3.0, 2.0], intensity: 100.0, decay_per_visit: 0.0 }],
//!     selements: None,
//!     robots: vec![RobotSpec {
//!         start: [0.0, 0.0],
//!         heading: 0.0,
//!         radius: 0.1,
//!         max_speed: 1.0,
//!         max_turn_rate: std::f64::consts::PI,
//!         sensor_offset: 0.05,
//!         behaviour: "to-source-onboard".into(),
//!         count: 1,
//!         params: Default::default(),
//!         odometry_noise: 0.0,
//!         spacing: None,
//!         columns: None,
//!     }],
//!     radio: RadioSpec::default(),
//!     home: None,
//!     energy: EnergySpec::default(),
//!     path: None,
//!     stripes: None,
//! };
//! assert!(scenario.validate().is_empty());
//! let metrics = Simulation::new(&scenario)?.run()?;
//! let m = metrics[0];
//! assert!(m.success() && m.time < 5.0 && m.final_distance < 0.5, "{m:?}");
//! assert_eq!(m.motion_energy, m.distance * 1.0); // the nominal 1 J/m
//! # Ok::<(), snet_sim::sim::SimError>(())
//! ```
#![warn(missing_docs)]

pub mod assembly;
pub mod behaviour;
pub mod builtin;
pub mod campaign;
pub mod crew;
pub mod digest;
pub mod eikonal_net;
pub mod error;
pub mod events;
pub mod home_net;
pub mod layers;
pub mod limit;
pub mod link;
pub mod metrics;
pub mod net_layer;
pub mod node_net;
pub mod onboard;
pub mod programs;
pub mod radio;
pub mod rd_stripes;
pub mod registry;
pub mod renewals;
pub mod rng;
pub mod scenario;
pub mod sensors;
pub mod shuttle;
pub mod sim;
pub mod snapshot;
pub mod snet_hop;
pub mod stripes;
pub mod surround;
pub mod terrain;
pub mod threads;
pub mod view;
pub mod world;
