//! Parsing and whole-scenario validation: every problem is reported, each with its field.

use super::schema::{MediumKind, Obstacle, RadioSpec, SCHEMA_VERSION, Scenario};
use std::fmt;
use thiserror::Error;

/// The most s-elements a scenario may ask for (refused before anything is allocated).
pub const MAX_SELEMENTS: u64 = 10_000_000;

/// The most random obstacles a scenario may ask for.
pub const MAX_RANDOM_OBSTACLES: u32 = 100_000;

/// The most robots a scenario may ask for (refused before anything is allocated; robot IDs
/// beyond 16 bits take the protocol's wide robot IDs, `snet_core::protocol`).
pub const MAX_ROBOTS: u64 = 10_000_000;

/// The most fixed steps of a run (`time_limit / time_step`).
pub const MAX_STEPS: f64 = 1e9;

/// The most radio neighbours an s-element may expect on average (`n·πr²/area`, at most
/// `n − 1`): formation, the Eikonal and RD work per neighbour pair, so a broadcast range
/// that links every s-element to every other makes a run quadratic or worse in `n`. The
/// shipped scenarios and the reproduce sweeps expect at most 140.
pub const MAX_NEIGHBOURS: f64 = 250.0;

/// World coordinates must stay within ±this (m): rapier's `f32` positions keep about 1 mm
/// resolution there (2¹³ m, a 2⁻¹⁰ m step), finer than a step's motion at 1 m/s and 0.01 s.
pub const MAX_COORDINATE: f64 = 8192.0;

/// One problem in a scenario: the dotted path of the field and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioIssue {
    /// Field path, e.g. `robots[1].radius`.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

/// A scenario that cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Not valid TOML for the schema (syntax, wrong type, unknown or missing key).
    #[error("{file}: {message}")]
    Parse {
        /// The file (or a label for in-memory text).
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// Parsed, but some values are impossible; all of them are listed.
    #[error("{}", IssueList { file, issues })]
    Invalid {
        /// The file.
        file: String,
        /// Every problem found.
        issues: Vec<ScenarioIssue>,
    },
}

struct IssueList<'a> {
    file: &'a str,
    issues: &'a [ScenarioIssue],
}

impl fmt::Display for IssueList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, i) in self.issues.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "{}: {}: {}", self.file, i.field, i.reason)?;
        }
        Ok(())
    }
}

/// What judges a scenario's robots beyond its own structure: their behaviours' names,
/// parameters and requirements. The behaviour registry ([`crate::registry::Registry`]) is the
/// implementation; the scenario model names only this trait, so that it sits below the
/// registry. `Scenario::from_toml` and `Scenario::validate` (snet's own behaviours) are in
/// [`crate::builtin`], above the behaviours.
pub trait RobotRules {
    /// Every problem of `s`'s robots.
    fn check(&self, s: &Scenario) -> Vec<ScenarioIssue>;
}

impl Scenario {
    /// Parses and validates `text`, its robots' behaviours against `registry`.
    pub fn from_toml_with(
        file: &str,
        text: &str,
        registry: &dyn RobotRules,
    ) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: file.to_string(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let issues = s.validate_with(registry);
        if issues.is_empty() {
            Ok(s)
        } else {
            Err(ScenarioError::Invalid {
                file: file.to_string(),
                issues,
            })
        }
    }

    /// The scenario as TOML (parses back to an equal scenario).
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Every problem of the scenario, its robots' behaviours checked against `registry`
    /// (names, parameters, requirements).
    #[must_use]
    pub fn validate_with(&self, registry: &dyn RobotRules) -> Vec<ScenarioIssue> {
        let mut issues = self.validate_world();
        issues.extend(registry.check(self));
        issues
    }

    /// Every problem of the scenario except its robots' behaviours (which only a
    /// [`crate::registry::Registry`] can judge): what a [`crate::world::World`] needs.
    #[must_use]
    pub fn validate_world(&self) -> Vec<ScenarioIssue> {
        let mut v = Checks::default();
        if self.version != SCHEMA_VERSION {
            v.push(
                "version",
                format!(
                    "is {}, this build reads version {SCHEMA_VERSION}",
                    self.version
                ),
            );
        }
        // The name becomes part of file names and CSV fields: a plain word only.
        let plain = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if self.name.is_empty()
            || self.name.len() > 100
            || self.name.starts_with('.')
            || !self.name.chars().all(plain)
        {
            v.push(
                "name",
                format!(
                    "{:?}: use 1–100 of A–Z a–z 0–9 - _ . (not starting with '.'): it names output files",
                    self.name
                ),
            );
        }
        v.positive("time_step", self.time_step);
        v.positive("time_limit", self.time_limit);
        if self.time_limit.is_finite()
            && self.time_step.is_finite()
            && self.time_limit < self.time_step
        {
            v.push(
                "time_limit",
                format!("{} s is shorter than one time step", self.time_limit),
            );
        }
        let w = &self.world;
        for (k, x) in w.min.iter().chain(&w.max).enumerate() {
            v.finite(
                &format!("world.{}[{}]", if k < 2 { "min" } else { "max" }, k % 2),
                *x,
            );
        }
        if !(w.max[0] > w.min[0] && w.max[1] > w.min[1]) {
            v.push("world", "max must exceed min on both axes".to_string());
        }
        for (k, x) in w.min.iter().chain(&w.max).enumerate() {
            if x.abs() > MAX_COORDINATE {
                v.push(
                    &format!("world.{}[{}]", if k < 2 { "min" } else { "max" }, k % 2),
                    format!(
                        "{x} m is beyond ±{MAX_COORDINATE} m, where the physics' f32 positions lose millimetre precision"
                    ),
                );
            }
        }
        if self.time_step > 0.0 && self.time_limit / self.time_step > MAX_STEPS {
            v.push(
                "time_limit",
                format!(
                    "{} s is more than {MAX_STEPS:e} steps of {} s",
                    self.time_limit, self.time_step
                ),
            );
        }
        let inside = |p: &[f64; 2]| {
            p[0] >= w.min[0] && p[0] <= w.max[0] && p[1] >= w.min[1] && p[1] <= w.max[1]
        };
        for (k, o) in w.obstacles.iter().enumerate() {
            v.positive(&format!("world.obstacles[{k}].edge"), o.edge);
            if !inside(&o.center) {
                v.push(
                    &format!("world.obstacles[{k}].center"),
                    "lies outside the world".to_string(),
                );
            }
        }
        if let Some(r) = &w.random_obstacles {
            v.positive("world.random_obstacles.edge", r.edge);
            let side = (w.max[0] - w.min[0]).min(w.max[1] - w.min[1]);
            if r.count > MAX_RANDOM_OBSTACLES {
                v.push(
                    "world.random_obstacles.count",
                    format!("{} is more than the limit {MAX_RANDOM_OBSTACLES}", r.count),
                );
            } else if r.edge.is_finite() && r.edge > 0.0 && r.edge < side {
                // Placement is seeded and bounded: try it, so a crowd that cannot be placed
                // is a named error, never a silent shortfall.
                let placed = crate::scenario::random_obstacles(self).len();
                if placed < r.count as usize {
                    v.push(
                        "world.random_obstacles.count",
                        format!(
                            "only {placed} of {} obstacles of edge {} m can be placed clear of the robots",
                            r.count, r.edge
                        ),
                    );
                }
            } else if r.edge >= side {
                v.push(
                    "world.random_obstacles.edge",
                    format!("{} m is as large as the world ({side} m)", r.edge),
                );
            }
        }
        for (k, r) in w.regions.iter().enumerate() {
            v.positive(&format!("world.regions[{k}].speed"), r.speed);
            if !(r.max[0] > r.min[0] && r.max[1] > r.min[1]) {
                v.push(
                    &format!("world.regions[{k}]"),
                    "max must exceed min on both axes".to_string(),
                );
            }
        }
        if let Some(p) = &self.path {
            if !(p.target.iter().all(|x| x.is_finite()) && inside(&p.target)) {
                v.push("path.target", "lies outside the world".to_string());
            } else if let Some(j) = w
                .obstacles
                .iter()
                .position(|o| disc_hits_square(p.target, 1e-9, o))
            {
                v.push("path.target", format!("lies in world.obstacles[{j}]"));
            }
            if !(p.obstacle_speed > 0.0 && p.obstacle_speed <= 1.0) {
                v.push(
                    "path.obstacle_speed",
                    format!("{} must be in (0, 1]", p.obstacle_speed),
                );
            }
        }
        if let Some(st) = &self.stripes {
            v.positive("stripes.width", st.width);
            if self.selements.is_none() {
                v.push(
                    "stripes",
                    "needs [selements]: the s-elements hold the pattern".to_string(),
                );
            }
        }
        for (k, s) in self.sources.iter().enumerate() {
            if !(s.position.iter().all(|x| x.is_finite()) && inside(&s.position)) {
                v.push(
                    &format!("sources[{k}].position"),
                    "lies outside the world".to_string(),
                );
            }
            v.non_negative(&format!("sources[{k}].intensity"), s.intensity);
            v.non_negative(&format!("sources[{k}].decay_per_visit"), s.decay_per_visit);
        }
        if let Some(e) = &self.selements {
            if let Some([lo, hi]) = e.area
                && !(lo.iter().chain(&hi).all(|x| x.is_finite())
                    && inside(&lo)
                    && inside(&hi)
                    && lo[0] < hi[0]
                    && lo[1] < hi[1])
            {
                v.push(
                    "selements.area",
                    "must be [min, max] with min < max, both inside the world".to_string(),
                );
            }
            match (&e.count, &e.positions) {
                (Some(_), Some(_)) => v.push(
                    "selements",
                    "give either count or positions, not both".to_string(),
                ),
                (None, None) => v.push("selements", "give count or positions".to_string()),
                (Some(0), None) => v.push("selements.count", "must be at least 1".to_string()),
                (None, Some(p)) => {
                    if p.is_empty() {
                        v.push("selements.positions", "is empty".to_string());
                    }
                    for (k, q) in p.iter().enumerate() {
                        if !(q.iter().all(|x| x.is_finite()) && inside(q)) {
                            v.push(
                                &format!("selements.positions[{k}]"),
                                "lies outside the world".to_string(),
                            );
                        }
                    }
                }
                (Some(n), None) if u64::from(*n) > MAX_SELEMENTS => v.push(
                    "selements.count",
                    format!("{n} is more than the limit {MAX_SELEMENTS}"),
                ),
                (Some(_), None) => {}
            }
            v.positive("selements.broadcast_range", e.broadcast_range);
            let n = e
                .positions
                .as_ref()
                .map_or(e.count.map_or(0.0, f64::from), |p| p.len() as f64);
            let [lo, hi] = e.area.unwrap_or([w.min, w.max]);
            let area = ((hi[0] - lo[0]) * (hi[1] - lo[1])).abs();
            let r = e.broadcast_range;
            if n > 1.0 && area.is_finite() && area > 0.0 && r.is_finite() && r > 0.0 {
                let expected = (n * std::f64::consts::PI * r * r / area).min(n - 1.0);
                if expected > MAX_NEIGHBOURS {
                    v.push(
                        "selements.broadcast_range",
                        format!(
                            "{} m gives each of the {n} s-elements about {expected:.0} radio neighbours, more than the limit {MAX_NEIGHBOURS}",
                            if r >= 1e6 { format!("{r:e}") } else { format!("{r}") }
                        ),
                    );
                }
            }
            v.non_negative("selements.noise_variance", e.noise_variance);
            v.non_negative("selements.ranging_sigma", e.ranging_sigma);
        }
        if let Some(h) = &self.home {
            if !(h.position.iter().all(|x| x.is_finite()) && inside(&h.position)) {
                v.push("home.position", "lies outside the world".to_string());
            }
            v.positive("home.intensity", h.intensity);
        }
        v.non_negative("energy.motion_per_metre", self.energy.motion_per_metre);
        v.non_negative("energy.radio_per_bit", self.energy.radio_per_bit);
        let robots: u64 = self.robots.iter().map(|r| u64::from(r.count)).sum();
        if robots > MAX_ROBOTS {
            v.push(
                "robots",
                format!("{robots} robots is more than the limit {MAX_ROBOTS}"),
            );
        }
        for (k, src) in self.sources.iter().enumerate() {
            if let Some(j) = w
                .obstacles
                .iter()
                .position(|o| disc_hits_square(src.position, 1e-9, o))
            {
                v.push(
                    &format!("sources[{k}].position"),
                    format!("lies inside world.obstacles[{j}]"),
                );
            }
        }
        for (k, r) in self.robots.iter().enumerate() {
            let f = |name: &str| format!("robots[{k}].{name}");
            // The disc and its copies (`copy_offset`: a column along +y, or a grid) inside
            // the walls: the last copy is the topmost, the last of the first row the rightmost.
            let last = r.count.saturating_sub(1);
            let top = r.start[1] + r.copy_offset(last)[1];
            let right = r.start[0] + r.copy_offset(last.min(r.copy_columns() - 1))[0];
            if r.columns == Some(0) {
                v.push(&f("columns"), "0 columns: at least one".to_string());
            }
            if let Some(d) = r.spacing
                && !(d.is_finite() && d >= 2.0 * r.radius)
            {
                v.push(
                    &f("spacing"),
                    format!(
                        "{d} m is less than one diameter ({} m): the copies would overlap",
                        2.0 * r.radius
                    ),
                );
            }
            if r.radius.is_finite()
                && r.radius > 0.0
                && r.start.iter().all(|x| x.is_finite())
                && (r.start[0] - r.radius < w.min[0]
                    || right + r.radius > w.max[0]
                    || r.start[1] - r.radius < w.min[1]
                    || top + r.radius > w.max[1])
            {
                v.push(
                    &f("start"),
                    format!(
                        "the robot (radius {} m, {} cop{}) does not fit inside the world's walls there",
                        r.radius,
                        r.count,
                        if r.count == 1 { "y" } else { "ies" }
                    ),
                );
            }
            v.non_negative(&f("odometry_noise"), r.odometry_noise);
            v.positive(&f("radius"), r.radius);
            v.positive(&f("max_speed"), r.max_speed);
            v.positive(&f("max_turn_rate"), r.max_turn_rate);
            v.non_negative(&f("sensor_offset"), r.sensor_offset);
            v.finite(&f("heading"), r.heading);
            if r.count == 0 {
                v.push(&f("count"), "must be at least 1".to_string());
            }
            if r.behaviour.trim().is_empty() {
                v.push(&f("behaviour"), "is empty".to_string());
            }
            if !(r.start.iter().all(|x| x.is_finite()) && inside(&r.start)) {
                v.push(&f("start"), "lies outside the world".to_string());
            } else if let Some((k, j)) = (0..r.count).find_map(|k| {
                let [dx, dy] = r.copy_offset(k);
                let at = [r.start[0] + dx, r.start[1] + dy];
                w.obstacles
                    .iter()
                    .position(|o| disc_hits_square(at, r.radius, o))
                    .map(|j| (k, j))
            }) {
                let who = if k == 0 {
                    "the robot".to_string()
                } else {
                    format!("its copy {k}")
                };
                v.push(&f("start"), format!("{who} overlaps world.obstacles[{j}]"));
            }
        }
        let radio = &self.radio;
        v.positive("radio.range", radio.range);
        v.positive("radio.bandwidth", radio.bandwidth);
        v.positive("radio.period", radio.period);
        v.probability("radio.loss", radio.loss);
        v.probability("radio.bit_error_rate", radio.bit_error_rate);
        v.medium(radio);
        v.issues
    }
}

/// Whether a disc of radius `r` at `c` overlaps the square obstacle `o`.
fn disc_hits_square(c: [f64; 2], r: f64, o: &Obstacle) -> bool {
    let h = 0.5 * o.edge;
    let dx = (c[0] - o.center[0]).abs() - h;
    let dy = (c[1] - o.center[1]).abs() - h;
    let (ox, oy) = (dx.max(0.0), dy.max(0.0));
    ox * ox + oy * oy < r * r
}

#[derive(Default)]
struct Checks {
    issues: Vec<ScenarioIssue>,
}

impl Checks {
    fn push(&mut self, field: &str, reason: String) {
        self.issues.push(ScenarioIssue {
            field: field.to_string(),
            reason,
        });
    }

    fn finite(&mut self, field: &str, x: f64) {
        if !x.is_finite() {
            self.push(field, format!("{x} is not a finite number"));
        }
    }

    /// The shared medium's options: only with `medium = "shared"`, in the standard's ranges.
    fn medium(&mut self, radio: &RadioSpec) {
        let shared = radio.medium == MediumKind::Shared;
        let only = "is used only with radio.medium = \"shared\"".to_string();
        if let Some(ir) = radio.interference_range {
            if !shared {
                self.push("radio.interference_range", only.clone());
            } else if !(ir.is_finite() && ir >= radio.range) {
                self.push(
                    "radio.interference_range",
                    format!("must be at least radio.range ({}), got {ir}", radio.range),
                );
            }
        }
        if !shared && !radio.acks {
            self.push("radio.acks", only.clone());
        }
        let m = radio.mac;
        if !shared && !m.is_default() {
            self.push("radio.mac", only);
        }
        if !(3..=8).contains(&m.max_be) {
            self.push(
                "radio.mac.max_be",
                format!("must be 3 … 8 (IEEE 802.15.4 macMaxBE), got {}", m.max_be),
            );
        }
        if m.min_be > m.max_be {
            self.push(
                "radio.mac.min_be",
                format!("must be 0 … max_be ({}), got {}", m.max_be, m.min_be),
            );
        }
        if m.max_csma_backoffs > 5 {
            self.push(
                "radio.mac.max_csma_backoffs",
                format!(
                    "must be 0 … 5 (macMaxCSMABackoffs), got {}",
                    m.max_csma_backoffs
                ),
            );
        }
        if m.max_frame_retries > 7 {
            self.push(
                "radio.mac.max_frame_retries",
                format!(
                    "must be 0 … 7 (macMaxFrameRetries), got {}",
                    m.max_frame_retries
                ),
            );
        }
    }

    fn positive(&mut self, field: &str, x: f64) {
        if !(x.is_finite() && x > 0.0) {
            self.push(field, format!("{x} must be finite and > 0"));
        }
    }

    fn non_negative(&mut self, field: &str, x: f64) {
        if !(x.is_finite() && x >= 0.0) {
            self.push(field, format!("{x} must be finite and ≥ 0"));
        }
    }

    fn probability(&mut self, field: &str, x: f64) {
        if !(0.0..=1.0).contains(&x) {
            self.push(field, format!("{x} is not a probability in [0, 1]"));
        }
    }
}
