//! The S-Net simulator (thesis chapter 2 and §4.1): a rapier2d world of disc robots and square
//! obstacles, the fixed-step discrete-event loop of §2.4, noisy sensors, a lossy radio that
//! carries the real encoded messages of `snet_core::protocol`, s-element programs and robot
//! behaviours, and the metrics of chapter 5.
//!
//! Modules:
//! - [`scenario`]: the versioned TOML schema and its validation (`file: field: reason`).
//! - [`registry`]: the behaviour registry — one declaration per behaviour (parameters with
//!   units, defaults and ranges, requirements, constructor), open to library users.
//! - [`sim`]: the §2.4 loop ([`sim::Simulation`]); [`events`]: its event list.
//! - [`world`]: the rapier2d world of §2.1 (disc robots, square obstacles, walls, rays).
//! - [`sensors`]: eq. 2.2 readings and the on-board gradient; [`rng`]: per-agent streams.
//! - [`radio`]: one §2.2 radio channel on real encoded bytes (range, bandwidth, loss, bit
//!   errors, CRC, resends, counters).
//! - [`node_net`]: the one driver of node programs over the radio ([`node_net::NodeNet`]);
//!   [`programs`]: s-clique formation (snet-core's node program) as one of its instances.
//! - [`assembly`]: the S-Net of a run (layout, readings, cliques, formation, service channel).
//! - [`link`]: robots ↔ s-elements (survey, §3.1.3 fixes, the X1000100 gradient).
//! - [`crew`]: robots ↔ robots (the §2.2 cooperation message).
//! - [`behaviour`]: the [`behaviour::Behaviour`] trait and the on-board behaviours;
//!   [`snet_hop`]: the §5.1 S-Net robot; [`surround`]: §5.2 with and without the S-Net;
//!   [`shuttle`]: §5.3 back and forth; [`stripes`]: Home and its stripe pattern;
//!   [`home_net`]: the flood that finds Home over the radio; [`renewals`]: when the nodes of
//!   such floods send.
//! - [`terrain`]: obstacles and speed regions as a speed map, line of sight, the grid
//!   fast-marching reference path; [`eikonal_net`]: the distributed Eikonal over the radio.
//! - [`metrics`]: chapter 5's measures; [`snapshot`]: a plain-data view of a step.
//! - [`digest`]: the golden trajectory digest the native and the browser runs share.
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
pub mod crew;
pub mod digest;
pub mod eikonal_net;
pub mod events;
pub mod home_net;
pub mod limit;
pub mod link;
pub mod metrics;
pub mod node_net;
pub mod programs;
pub mod radio;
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
pub mod world;
