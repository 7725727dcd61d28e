//! [`Snapshot`]: one plain-data view of a simulation step, taken on demand
//! ([`crate::sim::Simulation::snapshot`]). Everything a trace writer or a viewer draws is here,
//! in world coordinates (m, rad), with no simulator types: the CLI's trace writer and the
//! viewer read only this.

use crate::radio::RadioCounters;

/// A pose: position (m) and heading (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseSnap {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad, in (−π, π].
    pub heading: f64,
}

/// One robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotSnap {
    /// Robot ID.
    pub id: u32,
    /// Its behaviour's name.
    pub behaviour: String,
    /// Disc radius, m.
    pub radius: f64,
    /// The true pose.
    pub pose: PoseSnap,
    /// The pose estimate the behaviour sees (odometry, or the true pose without noise).
    pub estimate: PoseSnap,
    /// The trail point of this step (the true position), m.
    pub trail_point: [f64; 2],
    /// The behaviour's task state in words (e.g. its phase).
    pub task: String,
    /// The task is over.
    pub done: bool,
    /// The behaviour's planned path ahead (world frame estimate), possibly empty.
    pub planned: Vec<[f64; 2]>,
}

/// One s-element and its layers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SElementSnap {
    /// S-element ID.
    pub id: u32,
    /// Position, m.
    pub position: [f64; 2],
    /// Its temperature reading (eq. 2.2), when the run has sensed one.
    pub reading: Option<f64>,
    /// Its pattern bit (`true` white), when the run has a pattern (`[stripes]`).
    pub pattern: Option<bool>,
    /// Its arrival time T of the distributed Eikonal, when the run computes one.
    pub arrival: Option<f64>,
    /// The origin of the s-clique it belongs to (the first, by clique order), if any.
    pub clique: Option<u32>,
    /// It is an s-clique origin.
    pub origin: bool,
    /// On the shared medium: the channel-busy share of its s-clique — the airtime of the
    /// clique's members' frames on every channel so far over the run's time (0.1: a tenth
    /// of the time one of them was on the air, on average). `None` on the ideal medium.
    pub air: Option<f64>,
}

/// One s-clique: its origin and range.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CliqueSnap {
    /// Origin ID.
    pub origin: u32,
    /// Origin position, m.
    pub position: [f64; 2],
    /// Radio range of the origin (the clique's extent), m.
    pub range: f64,
    /// Members.
    pub members: usize,
}

/// A square obstacle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObstacleSnap {
    /// Centre, m.
    pub center: [f64; 2],
    /// Edge, m.
    pub edge: f64,
}

/// A source.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SourceSnap {
    /// Position, m.
    pub position: [f64; 2],
    /// Current intensity C.
    pub intensity: f64,
}

/// Radio counters per channel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RadioSnap {
    /// In-loop s-clique formation.
    pub formation: RadioCounters,
    /// Robot ↔ s-element service channel.
    pub service: RadioCounters,
    /// Robot ↔ robot channel.
    pub crew: RadioCounters,
    /// The distributed Eikonal's channel.
    pub eikonal: RadioCounters,
}

/// Which radio channel a message in flight is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Channel {
    /// In-loop s-clique formation.
    #[default]
    Formation,
    /// Robot ↔ s-element service.
    Service,
    /// Robot ↔ robot.
    Crew,
    /// The distributed Eikonal.
    Eikonal,
}

/// A message received in the last radio period: from the sender's to the receiver's position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MessageSnap {
    /// Its channel.
    pub channel: Channel,
    /// Sender position, m.
    pub from: [f64; 2],
    /// Receiver position, m.
    pub to: [f64; 2],
}

/// A reception lost to a collision in the last radio period (the shared medium): where its
/// receiver is.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CollisionSnap {
    /// Its channel.
    pub channel: Channel,
    /// Receiver position, m.
    pub at: [f64; 2],
}

/// One step of a run as plain data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// World corners, m.
    pub world: ([f64; 2], [f64; 2]),
    /// Robots, by ID.
    pub robots: Vec<RobotSnap>,
    /// S-elements, by ID.
    pub selements: Vec<SElementSnap>,
    /// S-clique origins and ranges.
    pub cliques: Vec<CliqueSnap>,
    /// Obstacles (explicit and random).
    pub obstacles: Vec<ObstacleSnap>,
    /// Sources with their current intensity.
    pub sources: Vec<SourceSnap>,
    /// Radio counters.
    pub radio: RadioSnap,
    /// Messages received in each channel's last radio period (at most
    /// [`crate::radio::AIR_LIMIT`] a channel).
    pub messages: Vec<MessageSnap>,
    /// Receptions lost to collisions in each channel's last radio period (at most
    /// [`crate::radio::AIR_LIMIT`] a channel; none on the ideal medium).
    pub collisions: Vec<CollisionSnap>,
}

/// The s-elements and s-clique origins of an assembled S-Net, without arrival times: what
/// does not change during a run, made once per view.
#[derive(Clone, Debug, Default)]
pub(crate) struct SElementBase {
    pub(crate) selements: Vec<SElementSnap>,
    pub(crate) cliques: Vec<CliqueSnap>,
}
