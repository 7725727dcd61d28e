//! The scenario: everything a run needs, as a versioned TOML schema (thesis ch. 2 and §5).
//!
//! A scenario file is parsed with serde (`deny_unknown_fields`: a misspelt key is an error,
//! never silently ignored) and then validated as a whole: [`Scenario::from_toml`] reports every
//! problem at once, each as `file: field: reason`. Units are SI (m, s, rad, bit/s); points are
//! in the world frame. The shipped files in `scenarios/` document the source of every value.
//!
//! Schema version 1 (the `version` key must be 1):
//!
//! ```toml
//! version = 1
//! name = "example"
//! seed = 7              # run seed; per-agent streams derive from it
//! time_step = 0.01      # s
//! time_limit = 15.0     # s
//!
//! [world]
//! min = [-2.0, -2.0]    # lower-left corner, m
//! max = [8.0, 6.0]      # upper-right corner, m
//! obstacles = [{ center = [5.0, 0.0], edge = 0.5 }]   # squares, may overlap
//! random_obstacles = { count = 0, edge = 0.5 }
//! regions = [{ min = [1.0, 2.0], max = [6.0, 3.0], speed = 3.0 }]   # road (> 1), mud (< 1)
//!
//! [[sources]]
//! position = [3.0, 2.0]
//! intensity = 100.0     # C of eq. (2.1)
//! decay_per_visit = 0.0
//!
//! [selements]
//! count = 200           # placed uniformly at random (or give `positions = [[x, y], …]`)
//! broadcast_range = 2.0 # m
//! noise_variance = 0.0  # σ² of eq. (2.2); each reading averages 10 samples
//! ranging_sigma = 0.0   # m, noise of s-element ranging
//! form_cliques_in_loop = false   # true: s-clique formation over the radio, in the loop
//!
//! [[robots]]
//! start = [0.0, 0.0]
//! heading = 0.0         # rad
//! behaviour = "to-source-onboard"
//! params = { stop_temperature = 95.0 }   # per behaviour: see `snet behaviours`
//! odometry_noise = 0.0  # σ: each step's measured motion is the true one × (1 + σ·z)
//!
//! [home]                # optional: the beacon the on-board home sensors read
//! position = [0.0, 0.0]
//! intensity = 100.0
//!
//! [path]                # optional: a constrained-path task (§3.3, §4.1)
//! target = [6.0, 0.0]
//! obstacle_speed = 0.001   # the thesis's F = ε inside obstacles
//!
//! [energy]              # nominal: §2.3 gives no figures
//! motion_per_metre = 1.0   # J/m
//! radio_per_bit = 1e-7     # J/bit
//!
//! [radio]
//! range = 2.0
//! bandwidth = 9600.0    # bit/s
//! ```

mod exact;
mod fields;
mod obstacles;
mod schema;
mod validate;

pub use fields::COUPLED;
pub use obstacles::{PLACEMENT_BUDGET, random_obstacles};
pub use schema::{
    EnergySpec, HomeSpec, MacSpec, MediumKind, Obstacle, PathSpec, RadioSpec, RandomObstacles,
    RobotSpec, Scenario, SelementSpec, SourceSpec, SpeedRegion, StripeMethod, StripeSpec,
    WorldSpec,
};
pub use validate::{
    MAX_COORDINATE, MAX_NEIGHBOURS, MAX_RANDOM_OBSTACLES, MAX_ROBOTS, MAX_SELEMENTS, MAX_STEPS,
    RobotRules, ScenarioError, ScenarioIssue,
};

/// The JSON Schema (draft 2020-12) of the scenario format, from the serde types: TOML editors
/// (taplo, Even Better TOML) complete and check scenario files with it. It says the shape
/// (keys, types, defaults, which keys are unknown); [`Scenario::validate`] says the rest
/// (ranges, geometry, behaviours).
#[must_use]
pub fn json_schema() -> schemars::Schema {
    schemars::schema_for!(Scenario)
}

#[cfg(test)]
mod tests;
