//! The simulation loop of §2.4 for one scenario: each fixed step runs the event list
//! (RunRobots for every robot with a behaviour), applies the primitives, steps the world and
//! updates the metrics.
//!
//! Pose estimates: behaviours see a robot's odometry estimate, integrated from each step's true
//! motion with the robot's `odometry_noise` (0: the estimate is the true pose); sensors and
//! ranges ([`Senses`]) work from the true pose. The S-Net robot localises itself in clique
//! frames (§3.1.3) on top of its odometry.

use crate::behaviour::{Behaviour, GoTo, Observation, OnboardGradient, Senses};
use crate::events::{Event, EventKind, EventList, TimeCode};
use crate::rng::AgentRng;
use crate::rng::{Purpose, stream};
use crate::scenario::Scenario;
use crate::sensors::{TemperatureSensor, onboard_positions};
use crate::world::{World, WorldError};
use snet_core::field::{Source, SourceField};
use snet_core::ids::{AgentId, RobotId};
use snet_core::math::Point;
use thiserror::Error;

/// A simulation that cannot be built.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// The world could not be built.
    #[error(transparent)]
    World(#[from] WorldError),
    /// A robot names a behaviour this build does not know.
    #[error(
        "robots[{index}].behaviour: unknown behaviour {name:?} (known: to-source-onboard, to-source-snet, to-source-snet-gradient, go-to-source, to-home-onboard, go-to-clique-point)"
    )]
    UnknownBehaviour {
        /// Index of the robot spec.
        index: usize,
        /// The name given.
        name: String,
    },
    /// `to-source-snet` needs s-elements.
    #[error("robots[{0}].behaviour: to-source-snet needs a [selements] section")]
    NoSElements(usize),
    /// The s-elements could not be laid out (no free room).
    #[error("selements: cannot lay out the s-elements (no free room)")]
    NoLayout,
    /// A source of the scenario is invalid.
    #[error("sources: {0}")]
    Source(#[from] snet_core::field::FieldError),
}

/// Metrics of one robot (chapter 5).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotMetrics {
    /// The behaviour finished before the time limit.
    pub finished: bool,
    /// Time used, s (the time limit if unfinished).
    pub time: f64,
    /// Distance travelled, m.
    pub distance: f64,
    /// Final distance to the nearest source, m.
    pub final_distance: f64,
    /// Contact onsets with obstacles, walls or robots.
    pub collisions: u64,
    /// Energy of motion, J: distance travelled × the scenario's `energy.motion_per_metre`.
    pub motion_energy: f64,
    /// Messages the robot put on the air (service channel, [`crate::link`]).
    pub messages: u64,
    /// Bits the robot put on the air.
    pub bits: u64,
    /// Radio energy, J: bits × the scenario's `energy.radio_per_bit`.
    pub radio_energy: f64,
}

/// Success radius of the go-to-source tasks, m: a robot that ends within it of the source
/// succeeded (§5.1: it goes "to a place close to the temperature source").
pub const SUCCESS_RADIUS: f64 = 0.5;

impl RobotMetrics {
    /// Finished within [`SUCCESS_RADIUS`] of the source.
    #[must_use]
    pub fn success(&self) -> bool {
        self.finished && self.final_distance <= SUCCESS_RADIUS
    }
}

struct RobotState {
    /// The true pose at the end of the last step.
    pose: crate::world::Place,
    /// The odometry estimate of it (what the behaviour sees).
    estimate: crate::world::Place,
    odometry_noise: f64,
    /// Created only for noisy odometry / noisy ranging: a stream is ~300 bytes, and the hot
    /// per-robot state should stay small for large crowds.
    odometry_rng: Option<Box<AgentRng>>,
    ranging_rng: Option<Box<AgentRng>>,
    behaviour: Box<dyn Behaviour>,
    sensor: TemperatureSensor,
    offset: f64,
    rng: AgentRng,
    metrics: RobotMetrics,
    last: Point,
}

/// Lays out the scenario's s-elements: explicit positions, or `count` uniform in the world
/// outside every obstacle, from the run's s-element layout stream. `None` without s-elements
/// (or with more than 2³² of them).
pub fn selement_positions(s: &Scenario) -> Option<Vec<(snet_core::ids::SElementId, Point)>> {
    use rand::RngExt;
    use snet_core::ids::SElementId;
    let spec = s.selements.as_ref()?;
    let obstacles: Vec<crate::scenario::Obstacle> = s
        .world
        .obstacles
        .iter()
        .copied()
        .chain(crate::world::random_obstacles(s))
        .collect();
    let free = |p: &Point| {
        obstacles.iter().all(|o| {
            (p.x - o.center[0]).abs() > 0.5 * o.edge || (p.y - o.center[1]).abs() > 0.5 * o.edge
        })
    };
    let mut positions: Vec<(SElementId, Point)> = Vec::new();
    match (&spec.positions, spec.count) {
        (Some(list), _) => {
            for (i, q) in list.iter().enumerate() {
                positions.push((SElementId(u32::try_from(i).ok()?), Point::new(q[0], q[1])));
            }
        }
        (None, Some(n)) => {
            let mut rng = stream(s.seed, None, Purpose::SElementLayout);
            let (min, max) = (s.world.min, s.world.max);
            let mut tries = 0u64;
            while positions.len() < n as usize && tries < 1000 * u64::from(n) {
                tries += 1;
                let p = Point::new(
                    min[0] + (max[0] - min[0]) * rng.random::<f64>(),
                    min[1] + (max[1] - min[1]) * rng.random::<f64>(),
                );
                if free(&p) {
                    positions.push((SElementId(u32::try_from(positions.len()).ok()?), p));
                }
            }
        }
        (None, None) => return None,
    }
    Some(positions)
}

/// The s-elements of [`selement_positions`], each reading the temperature once (eq. 2.2 with
/// the scenario's noise), their ranges measured (with `ranging_sigma`) and the s-cliques
/// formed by the core reference.
fn snet_view(s: &Scenario, field: &SourceField) -> Option<crate::snet_hop::SNetView> {
    use snet_core::clique::{RangeTable, form_cliques};
    let spec = s.selements.as_ref()?;
    let positions = selement_positions(s)?;
    let sensor = TemperatureSensor {
        mean: 0.0,
        variance: spec.noise_variance,
    };
    let readings = positions
        .iter()
        .map(|&(id, p)| {
            let mut rng = stream(s.seed, Some(AgentId::SElement(id)), Purpose::Sensing);
            (id, sensor.read(field, &p, &mut rng))
        })
        .collect();
    let mut rng = stream(s.seed, None, Purpose::Ranging);
    let table = RangeTable::measure(
        &positions,
        spec.broadcast_range,
        spec.ranging_sigma,
        &mut rng,
    )
    .ok()?;
    Some(crate::snet_hop::SNetView {
        cliques: form_cliques(&table),
        positions: positions.into_iter().collect(),
        readings,
        range: spec.broadcast_range,
    })
}

/// What the service channel needs of the scenario.
#[derive(Clone, Copy)]
struct ServiceSpec {
    radio: crate::scenario::RadioSpec,
    ranging_sigma: f64,
    seed: u64,
    energy_per_bit: f64,
}

/// The service channel over `view`'s s-elements and readings, origins with `frames` (by
/// origin), started with the robots at `robots`.
fn service_net(
    view: &crate::snet_hop::SNetView,
    frames: &std::collections::BTreeMap<snet_core::ids::SElementId, snet_core::clique::CliqueFrame>,
    robots: &[Point],
    spec: ServiceSpec,
) -> crate::link::ServiceNet {
    let services = view
        .positions
        .iter()
        .map(|(id, p)| {
            let value = view.readings.get(id).copied().unwrap_or(0.0);
            let svc =
                crate::link::SElementService::new(*id, value, frames.get(id).cloned(), view.range);
            (svc, *p)
        })
        .collect();
    let mut net =
        crate::link::ServiceNet::new(robots, services, spec.radio, spec.ranging_sigma, spec.seed)
            .with_energy_per_bit(spec.energy_per_bit);
    net.start(robots);
    net
}

/// The odometry estimate after a step from true pose `a` to `b`: exact without noise; else
/// the step's translation (in the robot frame at `a`) and rotation, each times `1 + σ·z`,
/// integrated onto `est`.
fn odometry(
    est: crate::world::Place,
    a: &crate::world::Place,
    b: &crate::world::Place,
    sigma: f64,
    rng: &mut AgentRng,
) -> crate::world::Place {
    if sigma == 0.0 {
        return *b;
    }
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (c, s) = (a.unit.x, a.unit.y);
    let (fx, fy) = (c * dx + s * dy, -s * dx + c * dy);
    // The step's rotation from the two unit vectors: atan2(a × b, a · b).
    let dtheta = (c * b.unit.y - s * b.unit.x).atan2(c * b.unit.x + s * b.unit.y);
    let mut z = || -> f64 { rand::RngExt::sample(&mut *rng, rand_distr::StandardNormal) };
    let k = 1.0 + sigma * z();
    let (fx, fy) = (fx * k, fy * k);
    let heading = est.heading() + dtheta * (1.0 + sigma * z());
    let (ec, es) = (est.unit.x, est.unit.y);
    crate::world::Place {
        x: est.x + ec * fx - es * fy,
        y: est.y + es * fx + ec * fy,
        unit: snet_core::math::Vector::new(heading.cos(), heading.sin()),
    }
}

/// One run of a scenario.
pub struct Simulation {
    world: World,
    field: SourceField,
    events: EventList,
    robots: Vec<RobotState>,
    step: u64,
    dt: f64,
    limit: f64,
    /// S-clique formation over the radio, when the scenario runs it in the loop.
    formation: Option<crate::programs::FormationNet>,
    period: f64,
    /// The S-Net the S-Net robots use (and whose s-elements they range to).
    view: Option<std::rc::Rc<crate::snet_hop::SNetView>>,
    /// The robot service channel, when a robot uses the S-Net.
    service: Option<crate::link::ServiceNet>,
    service_spec: ServiceSpec,
    service_periods: u64,
    ranging_sigma: f64,
    /// The home beacon as a one-source field.
    home: Option<SourceField>,
    motion_per_metre: f64,
}

/// A robot's [`Senses`]: ranges from its true position to the S-Net's s-elements.
struct RobotSenses<'a> {
    at: Point,
    view: Option<&'a crate::snet_hop::SNetView>,
    sigma: f64,
    rng: Option<&'a mut AgentRng>,
    link: Option<&'a mut crate::link::RobotLink>,
}

impl Senses for RobotSenses<'_> {
    fn range_to(&mut self, id: snet_core::ids::SElementId, max_range: f64) -> Option<f64> {
        let q = self.view?.positions.get(&id)?;
        let d = (q - self.at).norm();
        if d >= max_range {
            return None;
        }
        match self.rng.as_deref_mut() {
            Some(rng) if self.sigma > 0.0 => {
                let z: f64 = rand::RngExt::sample(rng, rand_distr::StandardNormal);
                Some((d + self.sigma * z).max(0.0))
            }
            _ => Some(d),
        }
    }

    fn link(&mut self) -> Option<&mut crate::link::RobotLink> {
        self.link.as_deref_mut()
    }
}

impl Simulation {
    /// Builds the run. Behaviours: `to-source-onboard` ([`OnboardGradient`]; parameter
    /// `stop_temperature`, default 95 % of the strongest source's C, reached 0.33 m from a lone
    /// source), `to-source-snet`, `to-source-snet-gradient` and `go-to-clique-point`
    /// ([`crate::snet_hop::SNetHop`] with [`crate::snet_hop::Goal`]), `to-home-onboard`
    /// ([`crate::behaviour::ToHome`]) and `go-to-source` ([`GoTo`] the first source; parameter
    /// `tolerance`, default 0.1 m).
    pub fn new(s: &Scenario) -> Result<Self, SimError> {
        let world = World::new(s)?;
        let sources = s
            .sources
            .iter()
            .map(|x| Source::new(Point::new(x.position[0], x.position[1]), x.intensity))
            .collect::<Result<Vec<_>, _>>()?;
        let field = SourceField::new(sources);
        let variance = s.selements.as_ref().map_or(0.0, |e| e.noise_variance);
        let mut view: Option<std::rc::Rc<crate::snet_hop::SNetView>> = None;
        let mut robots = Vec::new();
        let mut events = EventList::new();
        for (index, spec) in s.robots.iter().enumerate() {
            for _ in 0..spec.count {
                let param =
                    |name: &str, default: f64| spec.params.get(name).copied().unwrap_or(default);
                let behaviour: Box<dyn Behaviour> = match spec.behaviour.as_str() {
                    "to-source-onboard" => {
                        let c = field
                            .sources()
                            .iter()
                            .map(Source::intensity)
                            .fold(0.0, f64::max);
                        Box::new(OnboardGradient {
                            stop_temperature: param("stop_temperature", 0.95 * c),
                        })
                    }
                    "to-home-onboard" => {
                        let h = s.home.map_or(0.0, |h| h.intensity);
                        Box::new(crate::behaviour::ToHome {
                            stop_level: param("stop_level", 0.95 * h),
                        })
                    }
                    "to-source-snet" | "go-to-clique-point" | "to-source-snet-gradient" => {
                        if view.is_none() {
                            view = Some(std::rc::Rc::new(
                                snet_view(s, &field).ok_or(SimError::NoSElements(index))?,
                            ));
                        }
                        let goal = if spec.behaviour == "to-source-snet" {
                            crate::snet_hop::Goal::HottestSElement
                        } else if spec.behaviour == "to-source-snet-gradient" {
                            crate::snet_hop::Goal::Gradient
                        } else {
                            crate::snet_hop::Goal::CliquePoint {
                                origin: snet_core::ids::SElementId(param("origin", 0.0) as u32),
                                point: Point::new(param("x", 0.0), param("y", 0.0)),
                            }
                        };
                        Box::new(crate::snet_hop::SNetHop::with_goal(goal))
                    }
                    "go-to-source" => {
                        let target = field
                            .sources()
                            .first()
                            .map_or(Point::origin(), Source::position);
                        Box::new(GoTo {
                            target,
                            tolerance: param("tolerance", 0.1),
                        })
                    }
                    other => {
                        return Err(SimError::UnknownBehaviour {
                            index,
                            name: other.to_string(),
                        });
                    }
                };
                let id = RobotId(robots.len() as u16);
                events.add(Event {
                    agent: AgentId::Robot(id),
                    kind: EventKind::RunRobots,
                    time: TimeCode::EveryStep,
                });
                let origin = crate::world::Place {
                    x: 0.0,
                    y: 0.0,
                    unit: snet_core::math::Vector::new(1.0, 0.0),
                };
                let agent = Some(AgentId::Robot(id));
                robots.push(RobotState {
                    pose: origin,
                    estimate: origin,
                    odometry_noise: spec.odometry_noise,
                    odometry_rng: (spec.odometry_noise > 0.0)
                        .then(|| Box::new(stream(s.seed, agent, Purpose::Odometry))),
                    ranging_rng: s
                        .selements
                        .as_ref()
                        .is_some_and(|e| e.ranging_sigma > 0.0)
                        .then(|| Box::new(stream(s.seed, agent, Purpose::Ranging))),
                    behaviour,
                    sensor: TemperatureSensor {
                        mean: 0.0,
                        variance,
                    },
                    offset: spec.sensor_offset,
                    rng: stream(s.seed, Some(AgentId::Robot(id)), Purpose::Sensing),
                    metrics: RobotMetrics::default(),
                    last: Point::new(spec.start[0], spec.start[1]),
                });
            }
        }
        for (i, r) in robots.iter_mut().enumerate() {
            let p = world.place(i)?;
            r.last = Point::new(p.x, p.y);
            r.pose = p;
            r.estimate = p;
        }
        let formation = match &s.selements {
            Some(spec) if spec.form_cliques_in_loop => {
                let positions = selement_positions(s).ok_or(SimError::NoLayout)?;
                events.add(Event {
                    agent: AgentId::SElement(snet_core::ids::SElementId(0)),
                    kind: EventKind::RunSElements,
                    time: TimeCode::EveryStep,
                });
                Some(
                    crate::programs::FormationNet::new(
                        &positions,
                        s.radio,
                        spec.ranging_sigma,
                        s.seed,
                    )
                    .with_energy_per_bit(s.energy.radio_per_bit),
                )
            }
            _ => None,
        };
        let service_spec = ServiceSpec {
            radio: s.radio,
            ranging_sigma: s.selements.as_ref().map_or(0.0, |e| e.ranging_sigma),
            seed: s.seed,
            energy_per_bit: s.energy.radio_per_bit,
        };
        // With in-loop formation the services start once the formation is quiescent, from its
        // frames; otherwise now, from the reference cliques.
        let service = match (&view, &formation) {
            (Some(v), None) => {
                events.add(Event {
                    agent: AgentId::SElement(snet_core::ids::SElementId(0)),
                    kind: EventKind::RunSElements,
                    time: TimeCode::EveryStep,
                });
                let frames = v
                    .cliques
                    .cliques()
                    .iter()
                    .filter_map(|c| Some((c.origin, c.frame.clone()?)))
                    .collect();
                let at: Vec<Point> = robots.iter().map(|r| r.last).collect();
                Some(service_net(v, &frames, &at, service_spec))
            }
            _ => None,
        };
        Ok(Self {
            world,
            field,
            events,
            robots,
            service,
            service_spec,
            step: 0,
            dt: s.time_step,
            limit: s.time_limit,
            formation,
            period: s.radio.period,
            view,
            service_periods: 0,
            ranging_sigma: s.selements.as_ref().map_or(0.0, |e| e.ranging_sigma),
            home: match s.home {
                Some(h) => Some(SourceField::new(vec![Source::new(
                    Point::new(h.position[0], h.position[1]),
                    h.intensity,
                )?])),
                None => None,
            },
            motion_per_metre: s.energy.motion_per_metre,
        })
    }

    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The in-loop s-clique formation (its programs and radio counters), if the scenario runs
    /// it (`selements.form_cliques_in_loop`).
    #[must_use]
    pub fn formation(&self) -> Option<&crate::programs::FormationNet> {
        self.formation.as_ref()
    }

    /// The robot service channel (robots' links, s-elements' services, its radio counters),
    /// when a robot uses the S-Net.
    #[must_use]
    pub fn service(&self) -> Option<&crate::link::ServiceNet> {
        self.service.as_ref()
    }

    /// The S-Net the S-Net robots use (s-element positions, readings and the reference
    /// cliques), if any robot uses one.
    #[must_use]
    pub fn snet_view(&self) -> Option<&crate::snet_hop::SNetView> {
        self.view.as_deref()
    }

    /// Robot `i`'s true pose.
    pub fn pose(&self, i: usize) -> Result<crate::world::TruePose, SimError> {
        Ok(self.world.pose(i)?)
    }

    /// One fixed step of the §2.4 loop.
    pub fn step(&mut self) -> Result<(), SimError> {
        let t = self.time();
        for e in self.events.due(self.step) {
            if e.kind == EventKind::RunSElements {
                // One event runs every s-element program: each radio period that starts
                // within this step, in ID order.
                let end = (self.step + 1) as f64 * self.dt;
                if let Some(net) = &mut self.formation {
                    while (net.periods() as f64) * self.period < end - 1e-12 {
                        net.run_period();
                    }
                }
                // The service channel exists only when a robot uses the S-Net.
                if self.view.is_none() {
                    continue;
                }
                let at: Vec<Point> = self
                    .robots
                    .iter()
                    .map(|r| Point::new(r.pose.x, r.pose.y))
                    .collect();
                if let (None, Some(view), Some(f)) = (&self.service, &self.view, &self.formation)
                    && f.quiescent()
                {
                    let frames = f
                        .programs()
                        .iter()
                        .filter_map(|p| Some((p.id(), p.frame()?)))
                        .collect();
                    self.service = Some(service_net(view, &frames, &at, self.service_spec));
                    self.service_periods = f.periods();
                }
                if let Some(net) = &mut self.service {
                    while (self.service_periods as f64) * self.period < end - 1e-12 {
                        net.run_period(&at);
                        self.service_periods += 1;
                    }
                }
                continue;
            }
            let AgentId::Robot(RobotId(i)) = e.agent else {
                continue;
            };
            let i = usize::from(i);
            if e.kind != EventKind::RunRobots || self.robots[i].metrics.finished {
                continue;
            }
            let r = &mut self.robots[i];
            let pose = r.pose;
            let centre = Point::new(pose.x, pose.y);
            let sensors = onboard_positions(&centre, pose.unit, r.offset);
            let onboard = sensors.map(|p| r.sensor.read(&self.field, &p, &mut r.rng));
            let home = self
                .home
                .as_ref()
                .map(|beacon| sensors.map(|p| r.sensor.read(beacon, &p, &mut r.rng)));
            let est = r.estimate;
            let obs = Observation {
                position: Point::new(est.x, est.y),
                heading_unit: est.unit,
                onboard,
                home,
                sensor_offset: r.offset,
                time: t,
            };
            let mut senses = RobotSenses {
                at: centre,
                view: self.view.as_deref(),
                sigma: self.ranging_sigma,
                rng: r.ranging_rng.as_deref_mut(),
                link: self.service.as_mut().and_then(|n| n.link(i)),
            };
            let d = r.behaviour.decide(&obs, &mut senses);
            for p in d.primitives.iter() {
                self.world.apply(i, p)?;
            }
            if d.done {
                r.metrics.finished = true;
                r.metrics.time = t;
            }
        }
        self.world.step();
        self.step += 1;
        for (i, r) in self.robots.iter_mut().enumerate() {
            let p = self.world.place(i)?;
            let now = Point::new(p.x, p.y);
            r.metrics.distance += (now - r.last).norm();
            r.last = now;
            if let Some(rng) = r.odometry_rng.as_deref_mut() {
                r.estimate = odometry(r.estimate, &r.pose, &p, r.odometry_noise, rng);
            } else {
                r.estimate = p;
            }
            r.pose = p;
        }
        Ok(())
    }

    /// The run is over: the time limit is reached or every robot is done.
    #[must_use]
    pub fn over(&self) -> bool {
        self.time() >= self.limit || self.robots.iter().all(|r| r.metrics.finished)
    }

    /// Runs until every robot is done or the time limit; returns the metrics per robot.
    pub fn run(&mut self) -> Result<Vec<RobotMetrics>, SimError> {
        while !self.over() {
            self.step()?;
        }
        Ok(self.robot_metrics())
    }

    /// The metrics of every robot so far (an unfinished robot's time is the time limit).
    #[must_use]
    pub fn robot_metrics(&self) -> Vec<RobotMetrics> {
        self.robots
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let mut m = r.metrics;
                m.collisions = self.world.collisions(i).unwrap_or(0);
                m.motion_energy = m.distance * self.motion_per_metre;
                if let Some(net) = &self.service {
                    let id = RobotId(u16::try_from(i).unwrap_or(u16::MAX));
                    let c = net.counters(AgentId::Robot(id));
                    (m.messages, m.bits, m.radio_energy) = (c.sent, c.bits, c.energy);
                }
                if !m.finished {
                    m.time = self.limit;
                }
                m.final_distance = self
                    .field
                    .sources()
                    .iter()
                    .map(|s| (s.position() - r.last).norm())
                    .fold(f64::INFINITY, f64::min);
                m
            })
            .collect()
    }

    /// The metrics of the whole run so far.
    #[must_use]
    pub fn run_metrics(&self) -> RunMetrics {
        let robots = self.robot_metrics();
        let mut radio = self
            .formation
            .as_ref()
            .map(|f| f.radio().totals())
            .unwrap_or_default();
        if let Some(net) = &self.service {
            radio.add(&net.totals());
        }
        let motion_energy: f64 = robots.iter().map(|m| m.motion_energy).sum();
        RunMetrics {
            robots: robots.len(),
            successes: robots.iter().filter(|m| m.success()).count(),
            time: self.time(),
            distance: robots.iter().map(|m| m.distance).sum(),
            motion_energy,
            energy: motion_energy + radio.energy,
            radio,
        }
    }
}

/// Metrics of a whole run: the robots' totals and the s-elements' radio (chapter 5's measures
/// plus the cost side of §5.3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunMetrics {
    /// Robots in the run.
    pub robots: usize,
    /// Robots that succeeded ([`RobotMetrics::success`]).
    pub successes: usize,
    /// Simulated time so far, s.
    pub time: f64,
    /// Distance travelled by all robots, m.
    pub distance: f64,
    /// Energy of motion of all robots, J.
    pub motion_energy: f64,
    /// Radio counters (messages, receptions, bits, energy) of the in-loop formation channel
    /// (`selements.form_cliques_in_loop`) and the robot service channel ([`crate::link`])
    /// together; zero when the run has neither.
    pub radio: crate::radio::RadioCounters,
    /// Motion plus radio energy, J.
    pub energy: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Place;

    fn pose(x: f64, heading: f64) -> Place {
        Place {
            x,
            y: 0.0,
            unit: snet_core::math::Vector::new(heading.cos(), heading.sin()),
        }
    }

    /// Noisy odometry of 1000 straight 1 cm steps: unbiased, with the spread of
    /// `σ · 1 cm · √1000`; without noise it is the true pose.
    #[test]
    fn odometry_noise_is_unbiased_with_the_expected_spread() {
        let sigma = 0.05;
        let mut rng = stream(4, None, Purpose::Odometry);
        let trials = 400;
        let xs: Vec<f64> = (0..trials)
            .map(|_| {
                let mut est = pose(0.0, 0.0);
                for k in 0..1000 {
                    let (a, b) = (
                        pose(0.01 * f64::from(k), 0.0),
                        pose(0.01 * f64::from(k + 1), 0.0),
                    );
                    est = odometry(est, &a, &b, sigma, &mut rng);
                }
                est.x
            })
            .collect();
        let mean = xs.iter().sum::<f64>() / f64::from(trials);
        let sd =
            (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / f64::from(trials - 1)).sqrt();
        let expected = sigma * 0.01 * 1000f64.sqrt();
        assert!(
            (mean - 10.0).abs() < 4.0 * expected / f64::from(trials).sqrt(),
            "{mean}"
        );
        assert!((sd / expected - 1.0).abs() < 0.15, "{sd} vs {expected}");
        let b = pose(0.3, 0.2);
        assert_eq!(
            odometry(pose(5.0, 1.0), &pose(0.0, 0.0), &b, 0.0, &mut rng),
            b
        );
    }
}
