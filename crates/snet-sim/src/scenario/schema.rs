//! The serde types of scenario schema version 1.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The schema version this build reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// A whole scenario (see the module docs for the TOML layout).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Schema version; must be 1.
    pub version: u32,
    /// Short name, used in output file names.
    pub name: String,
    /// Free text: what the scenario reproduces and where its values come from.
    #[serde(default)]
    pub description: String,
    /// Run seed.
    #[serde(default)]
    pub seed: u64,
    /// Fixed time step of the §2.4 event loop, s.
    #[serde(default = "default_time_step")]
    pub time_step: f64,
    /// Time limit of a run, s.
    pub time_limit: f64,
    /// The world.
    pub world: WorldSpec,
    /// Sources of eq. (2.1).
    #[serde(default)]
    pub sources: Vec<SourceSpec>,
    /// The s-elements.
    #[serde(default)]
    pub selements: Option<SelementSpec>,
    /// The robots.
    #[serde(default)]
    pub robots: Vec<RobotSpec>,
    /// The radio.
    #[serde(default)]
    pub radio: RadioSpec,
    /// The robots' home beacon, sensed by their on-board home sensors (§5.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub home: Option<HomeSpec>,
    /// The energy model of the metrics.
    #[serde(default)]
    pub energy: EnergySpec,
    /// A constrained-path task (§3.3, §4.1): the s-elements compute the arrival time from
    /// its target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathSpec>,
    /// The §5.3 stripe pattern (§3.2, §4.2): Home is the origin of the s-clique that senses
    /// the lowest temperature, and the s-elements take stripes along the Home → hottest
    /// s-element line, the line in the middle of a white stripe.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stripes: Option<StripeSpec>,
}

/// The stripe pattern of a back-and-forth run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StripeSpec {
    /// Width of one stripe, m (§5.3: 5 m).
    pub width: f64,
    /// How the s-elements get their bit: `"analytic"` (the default; the thesis's option (b),
    /// from each s-element's offset from the Home → hottest line) or `"rd"` (grown by
    /// reaction–diffusion over the radio, option (a); `snet_sim::rd_stripes`).
    #[serde(default, skip_serializing_if = "StripeMethod::is_analytic")]
    pub method: StripeMethod,
}

/// How the stripe pattern is made ([`StripeSpec::method`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum StripeMethod {
    /// Each s-element's bit from its offset from the line (§3.2 option (b)).
    #[default]
    Analytic,
    /// Grown by reaction–diffusion over the radio (§3.2 option (a)).
    Rd,
}

impl StripeMethod {
    /// The default, left out when a scenario is written.
    #[must_use]
    pub fn is_analytic(&self) -> bool {
        *self == Self::Analytic
    }
}

/// The target of a constrained-path run and the speed the Eikonal gives obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// Target, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub target: [f64; 2],
    /// Speed factor inside obstacles, the thesis's `F = ε` (0 < ε ≤ 1).
    #[serde(default = "default_obstacle_speed")]
    pub obstacle_speed: f64,
}

fn default_obstacle_speed() -> f64 {
    1e-3
}

/// An axis-aligned region where robots move at `speed` times their maximum speed (fig. 3.9:
/// a faster road, slower mud). Where regions overlap, the last one listed counts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedRegion {
    /// Lower-left corner, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub min: [f64; 2],
    /// Upper-right corner, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub max: [f64; 2],
    /// Speed factor (> 0; 1 is the open floor).
    pub speed: f64,
}

/// Home: a beacon whose signal the robots' four on-board home sensors read like temperature,
/// `H/√(r² + 1)` (the form of eq. 2.1), with the robots' sensing noise.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HomeSpec {
    /// Position, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub position: [f64; 2],
    /// Beacon strength `H` at home.
    #[serde(default = "default_home_intensity")]
    pub intensity: f64,
}

fn default_home_intensity() -> f64 {
    100.0
}

/// Energy per unit of work (§2.3 names power requirements but gives no figures: the defaults
/// are nominal).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnergySpec {
    /// Motion, J per metre travelled.
    #[serde(default = "default_motion_energy")]
    pub motion_per_metre: f64,
    /// Radio, J per bit sent.
    #[serde(default = "default_radio_energy")]
    pub radio_per_bit: f64,
}

fn default_motion_energy() -> f64 {
    1.0
}
fn default_radio_energy() -> f64 {
    1e-7
}

impl Default for EnergySpec {
    fn default() -> Self {
        Self {
            motion_per_metre: default_motion_energy(),
            radio_per_bit: default_radio_energy(),
        }
    }
}

fn default_time_step() -> f64 {
    0.01
}

/// The rectangular world and its obstacles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// Lower-left corner, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub min: [f64; 2],
    /// Upper-right corner, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub max: [f64; 2],
    /// Explicit square obstacles (§2.1: they may overlap).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Squares placed uniformly at random, with the run seed.
    #[serde(default)]
    pub random_obstacles: Option<RandomObstacles>,
    /// Regions of other speeds (terrain).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<SpeedRegion>,
}

/// An axis-aligned square obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub center: [f64; 2],
    /// Edge length, m.
    pub edge: f64,
}

/// Randomly placed square obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomObstacles {
    /// How many.
    pub count: u32,
    /// Edge length of each, m.
    pub edge: f64,
}

/// A source of eq. (2.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    /// Position, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub position: [f64; 2],
    /// Intensity C (temperature units).
    pub intensity: f64,
    /// Intensity removed by each robot visit (§4.2), ≥ 0.
    #[serde(default)]
    pub decay_per_visit: f64,
}

/// The s-elements: a random layout of `count`, or explicit `positions`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SelementSpec {
    /// Number placed uniformly at random in the world, or in `area` (outside obstacles).
    #[serde(default)]
    pub count: Option<u32>,
    /// The rectangle `[min, max]` (m) the random layout covers (default: the whole world).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "super::exact::rectangle"
    )]
    pub area: Option<[[f64; 2]; 2]>,
    /// Explicit positions, m.
    #[serde(default, deserialize_with = "super::exact::points")]
    pub positions: Option<Vec<[f64; 2]>>,
    /// Broadcast range, m (§5: 1–2.5 m).
    pub broadcast_range: f64,
    /// Variance σ² of the temperature sensing noise, eq. (2.2) (§5: 0–25).
    #[serde(default)]
    pub noise_variance: f64,
    /// Standard deviation of the ranging noise between s-elements, m (§3.1: distances come
    /// from a noisy range measurement; 0 = exact).
    #[serde(default)]
    pub ranging_sigma: f64,
    /// Run s-clique formation as radio messages inside the simulation loop (the programs of
    /// `snet_sim::programs` on the scenario's radio, one `RunSElements` event per step).
    #[serde(default)]
    pub form_cliques_in_loop: bool,
}

/// One robot (or `count` identical ones side by side).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Start position, m.
    #[serde(deserialize_with = "super::exact::point")]
    pub start: [f64; 2],
    /// Start heading, rad.
    #[serde(default)]
    pub heading: f64,
    /// Disc radius, m.
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Maximum linear speed, m/s.
    #[serde(default = "default_speed")]
    pub max_speed: f64,
    /// Maximum rotational speed, rad/s.
    #[serde(default = "default_turn")]
    pub max_turn_rate: f64,
    /// Distance of the four on-board sensors from the centre, m.
    #[serde(default = "default_sensor_offset")]
    pub sensor_offset: f64,
    /// Behaviour name, one of the [`crate::registry::Registry`] the scenario is validated with.
    pub behaviour: String,
    /// Copies of this robot.
    #[serde(default = "default_count")]
    pub count: u32,
    /// Distance between the copies' centres, m: copy `k` starts at `start + (0, k·spacing)`
    /// (default: one diameter, side by side), or on a grid with `columns`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Copies per row of a grid: copy `k` starts at `start + ((k mod columns)·spacing,
    /// ⌊k / columns⌋·spacing)` (default 1: one column along +y). Large teams (the
    /// 100 000-robot `scale-100k` scenario) fit a square world this way. Robots queued at Home
    /// by the stripes layer keep their queue along the Home → source line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<u32>,
    /// Behaviour parameters by name: each behaviour declares its own, with unit, default and
    /// valid range, in the [`crate::registry`] (`snet behaviours` lists them).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub params: BTreeMap<String, f64>,
    /// Odometry noise σ: each step's measured translation and rotation are the true ones times
    /// `1 + σ·z`, `z ~ N(0, 1)`; the behaviour sees the pose integrated from them (0: exact).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub odometry_noise: f64,
}

impl RobotSpec {
    /// The distance between the copies' centres, m ([`Self::spacing`], else one diameter).
    #[must_use]
    pub fn copy_spacing(&self) -> f64 {
        self.spacing.unwrap_or(2.0 * self.radius)
    }

    /// Copies per row ([`Self::columns`], at least 1).
    #[must_use]
    pub fn copy_columns(&self) -> u32 {
        self.columns.unwrap_or(1).max(1)
    }

    /// Where copy `k` starts relative to `start`, m ([`Self::columns`]).
    #[must_use]
    pub fn copy_offset(&self, k: u32) -> [f64; 2] {
        let columns = self.copy_columns();
        let d = self.copy_spacing();
        [d * f64::from(k % columns), d * f64::from(k / columns)]
    }
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn default_radius() -> f64 {
    0.1
}
fn default_speed() -> f64 {
    1.0
}
fn default_turn() -> f64 {
    std::f64::consts::PI
}
fn default_sensor_offset() -> f64 {
    0.05
}
fn default_count() -> u32 {
    1
}

/// The radio medium of §2.2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadioSpec {
    /// Range, m.
    #[serde(default = "default_range")]
    pub range: f64,
    /// Bandwidth, bit/s.
    #[serde(default = "default_bandwidth")]
    pub bandwidth: f64,
    /// Probability that a message is lost.
    #[serde(default)]
    pub loss: f64,
    /// Bit error rate of delivered bits.
    #[serde(default)]
    pub bit_error_rate: f64,
    /// Message renewal period, s (§2.2: "every hundredth of second").
    #[serde(default = "default_period")]
    pub period: f64,
    /// How the agents share the air: `ideal` (default; each agent its own bandwidth, no
    /// interference: the thesis's model) or `shared` (transmissions occupy the air for
    /// their airtime, collide at receivers, and get on it by IEEE 802.15.4 CSMA/CA).
    #[serde(default, skip_serializing_if = "MediumKind::is_ideal")]
    pub medium: MediumKind,
    /// `shared`: the distance within which a transmission interferes with reception and is
    /// sensed by carrier sense, m (default 2 × `range`, as Cooja's unit-disk medium).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interference_range: Option<f64>,
    /// `shared`: acknowledged unicast with retries for messages addressed to one agent
    /// (IEEE 802.15.4-2006 §7.5.6.4; default on). Broadcasts are never acknowledged.
    #[serde(default = "default_acks", skip_serializing_if = "is_true")]
    pub acks: bool,
    /// `shared`: the MAC's parameters (IEEE 802.15.4-2006 Table 86 defaults).
    #[serde(default, skip_serializing_if = "MacSpec::is_default")]
    pub mac: MacSpec,
}

/// The radio medium's kind ([`RadioSpec::medium`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum MediumKind {
    /// Each agent its own bandwidth budget per period; simultaneous senders never interfere.
    #[default]
    Ideal,
    /// One shared channel: airtime, collisions, half-duplex, CSMA/CA, acknowledgements.
    Shared,
}

impl MediumKind {
    /// The default, not written out.
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        *self == Self::Ideal
    }
}

/// IEEE 802.15.4-2006 unslotted CSMA/CA and retry parameters (Table 86: the PIB attributes
/// and their defaults; the unit backoff period, CCA and turnaround times follow from the
/// bandwidth, a symbol being 4 bits as on the 2.4 GHz O-QPSK PHY).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MacSpec {
    /// `macMinBE`: the first backoff exponent (0 … `max_be`; default 3).
    #[serde(default = "default_min_be")]
    pub min_be: u8,
    /// `macMaxBE`: the largest backoff exponent (3 … 8; default 5).
    #[serde(default = "default_max_be")]
    pub max_be: u8,
    /// `macMaxCSMABackoffs`: busy assessments before the frame is dropped (0 … 5; default 4).
    #[serde(default = "default_max_csma_backoffs")]
    pub max_csma_backoffs: u8,
    /// `macMaxFrameRetries`: tries after a missing acknowledgement (0 … 7; default 3).
    #[serde(default = "default_max_frame_retries")]
    pub max_frame_retries: u8,
}

impl Default for MacSpec {
    fn default() -> Self {
        Self {
            min_be: default_min_be(),
            max_be: default_max_be(),
            max_csma_backoffs: default_max_csma_backoffs(),
            max_frame_retries: default_max_frame_retries(),
        }
    }
}

impl MacSpec {
    /// The standard's defaults, not written out.
    #[must_use]
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

fn default_min_be() -> u8 {
    3
}
fn default_max_be() -> u8 {
    5
}
fn default_max_csma_backoffs() -> u8 {
    4
}
fn default_max_frame_retries() -> u8 {
    3
}
fn default_acks() -> bool {
    true
}
#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_true(b: &bool) -> bool {
    *b
}

fn default_range() -> f64 {
    2.0
}
fn default_bandwidth() -> f64 {
    9600.0
}
fn default_period() -> f64 {
    0.01
}

impl Default for RadioSpec {
    fn default() -> Self {
        Self {
            range: default_range(),
            bandwidth: default_bandwidth(),
            loss: 0.0,
            bit_error_rate: 0.0,
            period: default_period(),
            medium: MediumKind::Ideal,
            interference_range: None,
            acks: true,
            mac: MacSpec::default(),
        }
    }
}

impl Scenario {
    /// A scenario with every optional field at its default: seed 0, time step 0.01 s, no
    /// sources, s-elements, robots or home, the default radio and energy model. Add what the
    /// run needs, then [`Scenario::validate_with`] it.
    #[must_use]
    pub fn new(name: &str, min: [f64; 2], max: [f64; 2], time_limit: f64) -> Self {
        Self {
            version: SCHEMA_VERSION,
            name: name.to_string(),
            description: String::new(),
            seed: 0,
            time_step: default_time_step(),
            time_limit,
            world: WorldSpec {
                min,
                max,
                obstacles: Vec::new(),
                random_obstacles: None,
                regions: Vec::new(),
            },
            sources: Vec::new(),
            selements: None,
            robots: Vec::new(),
            radio: RadioSpec::default(),
            home: None,
            energy: EnergySpec::default(),
            path: None,
            stripes: None,
        }
    }
}

impl SourceSpec {
    /// A source of intensity `intensity` at `position` that does not decay.
    #[must_use]
    pub fn new(position: [f64; 2], intensity: f64) -> Self {
        Self {
            position,
            intensity,
            decay_per_visit: 0.0,
        }
    }
}

impl SelementSpec {
    /// `count` s-elements laid out at random, broadcast range `broadcast_range` m, no noise.
    #[must_use]
    pub fn random(count: u32, broadcast_range: f64) -> Self {
        Self {
            count: Some(count),
            area: None,
            positions: None,
            broadcast_range,
            noise_variance: 0.0,
            ranging_sigma: 0.0,
            form_cliques_in_loop: false,
        }
    }
}

impl RobotSpec {
    /// One robot at `start` running `behaviour`, every other field at its default (heading
    /// 0, radius 0.1 m, 1 m/s, π rad/s, sensors 5 cm out, no parameters, exact odometry).
    #[must_use]
    pub fn new(start: [f64; 2], behaviour: &str) -> Self {
        Self {
            start,
            heading: 0.0,
            radius: default_radius(),
            max_speed: default_speed(),
            max_turn_rate: default_turn(),
            sensor_offset: default_sensor_offset(),
            behaviour: behaviour.to_string(),
            count: default_count(),
            params: BTreeMap::new(),
            odometry_noise: 0.0,
            spacing: None,
            columns: None,
        }
    }

    /// The same robot with behaviour parameter `name` set to `value`.
    #[must_use]
    pub fn with_param(mut self, name: &str, value: f64) -> Self {
        self.params.insert(name.to_string(), value);
        self
    }
}
