//! The simulation loop of §2.4 for one scenario. Each fixed step runs the event list in its
//! deterministic order: `RunSElements` (the S-Net layer: in-loop formation and the robot
//! service channel, every radio period that starts within the step), `RunRobots` for every
//! robot whose task is not over (observe, decide, apply the primitives), then `Broadcast`
//! (the robot-to-robot channel, when a behaviour declares it); then the world steps and the
//! metrics and pose estimates are updated.
//!
//! Pose estimates: behaviours see a robot's odometry estimate, integrated from each step's true
//! motion with the robot's `odometry_noise` (0: the estimate is the true pose); sensors and
//! ranges ([`Senses`]) work from the true pose. The S-Net robot localises itself in clique
//! frames (§3.1.3) on top of its odometry.

use crate::assembly::SNetLayer;
use crate::behaviour::{Behaviour, Observation, Senses};
use crate::crew::CrewNet;
use crate::events::{Event, EventKind, EventList};
use crate::metrics::{RobotMetrics, RunMetrics};
use crate::rng::AgentRng;
use crate::sensors::{TemperatureSensor, onboard_positions};
use crate::world::World;
use snet_core::field::SourceField;
use snet_core::ids::{AgentId, RobotId, SElementId};
use snet_core::math::Point;

mod build;
mod take;

pub use crate::error::SimError;

pub(crate) struct RobotState {
    /// The true pose at the end of the last step.
    pub(crate) pose: crate::world::Place,
    /// The odometry estimate of it (what the behaviour sees).
    pub(crate) estimate: crate::world::Place,
    pub(crate) odometry_noise: f64,
    /// Created only for noisy odometry / noisy ranging: a stream is ~300 bytes, and the hot
    /// per-robot state should stay small for large crowds.
    pub(crate) odometry_rng: Option<Box<AgentRng>>,
    pub(crate) ranging_rng: Option<Box<AgentRng>>,
    pub(crate) behaviour: Box<dyn Behaviour>,
    /// Its name (registry) and the robot's disc radius, for snapshots.
    pub(crate) name: &'static str,
    pub(crate) radius: f64,
    pub(crate) sensor: TemperatureSensor,
    pub(crate) offset: f64,
    pub(crate) rng: AgentRng,
    pub(crate) metrics: RobotMetrics,
    pub(crate) last: Point,
    /// Its task, for the physical limit ([`crate::limit`]).
    pub(crate) plan: crate::limit::Plan,
}

/// A robot's state is its visits as well: each new one lowers the source it reached.
impl RobotState {
    /// New source visits its behaviour reported since the last call.
    fn new_visits(&mut self) -> u32 {
        let v = self.behaviour.visits();
        let new = v.saturating_sub(self.metrics.visits);
        self.metrics.visits = v;
        new
    }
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

/// A phase of one step, as [`Simulation::step_marked`] reports its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Phase {
    /// The events of one kind of the §2.4 list: `RunSElements` (the S-Net layers and the
    /// service channel), `RunRobots` (sensing, decisions, primitives), `Broadcast` (the
    /// robot-to-robot channel).
    Event(EventKind),
    /// The world's rapier step.
    Physics,
    /// Odometry estimates and distance metrics.
    Odometry,
}

/// One run of a scenario.
pub struct Simulation {
    pub(crate) world: World,
    pub(crate) field: SourceField,
    pub(crate) events: EventList,
    pub(crate) robots: Vec<RobotState>,
    pub(crate) step: u64,
    pub(crate) dt: f64,
    pub(crate) limit: f64,
    pub(crate) period: f64,
    /// The radio's bandwidth, bit/s (every channel's).
    pub(crate) bandwidth: f64,
    /// The s-element side: formation, the S-Net view and the service channel.
    pub(crate) snet: SNetLayer,
    /// The robot-to-robot channel, when a behaviour declares it.
    pub(crate) crew: Option<CrewNet>,
    pub(crate) crew_periods: u64,
    pub(crate) ranging_sigma: f64,
    /// The home beacon as a one-source field.
    pub(crate) home: Option<SourceField>,
    pub(crate) motion_per_metre: f64,
    /// The `[path]` target on a constrained-path run: final distances are measured to it.
    pub(crate) goal: Option<Point>,
    /// For snapshots.
    pub(crate) world_box: ([f64; 2], [f64; 2]),
    pub(crate) obstacles: Vec<crate::scenario::Obstacle>,
    /// Each source's `decay_per_visit`, in the field's order.
    pub(crate) decay_per_visit: Vec<f64>,
    /// The points the robots' tasks name, as they are (for the limits).
    pub(crate) known: crate::limit::Known,
}

/// A robot's [`Senses`]: ranges from its true position to the S-Net's s-elements, its
/// service link and its robot-to-robot link.
struct RobotSenses<'a> {
    at: Point,
    view: Option<&'a crate::view::SNetView>,
    sigma: f64,
    rng: Option<&'a mut AgentRng>,
    link: Option<&'a mut crate::link::RobotLink>,
    crew: Option<&'a mut crate::crew::CrewLink>,
}

impl Senses for RobotSenses<'_> {
    fn range_to(&mut self, id: SElementId, max_range: f64) -> Option<f64> {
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

    fn crew(&mut self) -> Option<&mut crate::crew::CrewLink> {
        self.crew.as_deref_mut()
    }
}

impl Simulation {
    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The in-loop s-clique formation (its programs and radio counters), if the scenario runs
    /// it (`selements.form_cliques_in_loop`).
    #[must_use]
    pub fn formation(&self) -> Option<&crate::programs::FormationNet> {
        self.snet.formation()
    }

    /// The robot service channel (robots' links, s-elements' services, its radio counters),
    /// when a robot uses the S-Net.
    #[must_use]
    pub fn service(&self) -> Option<&crate::link::ServiceNet> {
        self.snet.service()
    }

    /// The distributed Eikonal of a constrained-path run.
    #[must_use]
    pub fn eikonal(&self) -> Option<&crate::eikonal_net::EikonalNet> {
        self.snet.eikonal()
    }

    /// The robot-to-robot channel, when a behaviour uses it.
    #[must_use]
    pub fn crew(&self) -> Option<&CrewNet> {
        self.crew.as_ref()
    }

    /// The S-Net the S-Net robots use (s-element positions, readings and the reference
    /// cliques), if any robot uses one.
    #[must_use]
    pub fn snet_view(&self) -> Option<&crate::view::SNetView> {
        self.snet.view()
    }

    /// Home and the stripe pattern, on a run whose robots use the stripes layer.
    #[must_use]
    pub fn stripes(&self) -> Option<&crate::stripes::StripePattern> {
        self.snet.stripes()
    }

    /// Robot `i`'s true pose.
    pub fn pose(&self, i: usize) -> Result<crate::world::TruePose, SimError> {
        Ok(self.world.pose(i)?)
    }

    fn positions(&self) -> Vec<Point> {
        self.robots
            .iter()
            .map(|r| Point::new(r.pose.x, r.pose.y))
            .collect()
    }

    /// Replaces robot `i`'s behaviour from the next decision on with `behaviour`: a controller
    /// built outside its declaration's constructor (the Python package's controllers). The
    /// robot keeps its declaration's name, task and physical limit.
    pub fn set_behaviour(
        &mut self,
        i: usize,
        behaviour: Box<dyn Behaviour>,
    ) -> Result<(), SimError> {
        let robot = self
            .robots
            .get_mut(i)
            .ok_or(crate::world::WorldError::NoRobot(i))?;
        robot.behaviour = behaviour;
        Ok(())
    }

    /// Runs the S-Net layers' periods from now on on `threads` (`crate::threads`): the run's
    /// results are the same bytes for any count; the world, the robots and the service
    /// channel stay on the calling thread.
    pub fn set_threads(&mut self, threads: &crate::threads::Threads) {
        self.snet.set_threads(threads);
    }

    /// One fixed step of the §2.4 loop.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_marked(|_| {})
    }

    /// [`Simulation::step`], calling `mark(phase)` as each phase of it ends: the event
    /// list's kinds in turn (the s-elements' layers and service channel, the robots, the
    /// robot-to-robot channel), then the world's physics and the odometry and metrics. A
    /// profiler reads its clock in `mark` (`peers world`); the simulation reads none, and
    /// the run is the same whatever `mark` does.
    pub fn step_marked(&mut self, mut mark: impl FnMut(Phase)) -> Result<(), SimError> {
        let t = self.time();
        let end = (self.step + 1) as f64 * self.dt;
        let due: Vec<Event> = self.events.due().collect();
        let mut last: Option<EventKind> = None;
        for e in due {
            if let Some(k) = last
                && k != e.kind
            {
                mark(Phase::Event(k));
            }
            last = Some(e.kind);
            match e.kind {
                EventKind::RunSElements => {
                    let at = self.positions();
                    self.snet.run_until(end, &at);
                }
                EventKind::Broadcast => {
                    let at = self.positions();
                    if let Some(net) = &mut self.crew {
                        while (self.crew_periods as f64) * self.period < end - 1e-12 {
                            net.run_period(&at);
                            self.crew_periods += 1;
                        }
                    }
                }
                EventKind::RunRobots => {
                    if let AgentId::Robot(RobotId(i)) = e.agent {
                        self.run_robot(i as usize, t)?;
                    }
                }
            }
        }
        if let Some(k) = last {
            mark(Phase::Event(k));
        }
        self.world.step();
        mark(Phase::Physics);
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
        mark(Phase::Odometry);
        Ok(())
    }

    /// Robot `i` observes, decides and applies its primitives.
    fn run_robot(&mut self, i: usize, t: f64) -> Result<(), SimError> {
        let Some(r) = self.robots.get_mut(i) else {
            return Ok(());
        };
        if r.metrics.finished {
            return Ok(());
        }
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
        let (view, link) = self.snet.view_and_link(i);
        let mut senses = RobotSenses {
            at: centre,
            view,
            sigma: self.ranging_sigma,
            rng: r.ranging_rng.as_deref_mut(),
            link,
            crew: self.crew.as_mut().and_then(|n| n.link(i)),
        };
        let d = r.behaviour.decide(&obs, &mut senses);
        for p in d.primitives.iter() {
            self.world.apply(i, p)?;
        }
        if d.done {
            r.metrics.finished = true;
            r.metrics.time = t;
            // Decision: a robot whose task is over brakes; others cannot push it away.
            if r.behaviour.docks() {
                self.world.dock(i)?;
                if let Some(link) = self.crew.as_mut().and_then(|n| n.link(i)) {
                    link.silence();
                }
            } else {
                self.world.park(i)?;
            }
        }
        let trips = r.behaviour.trips();
        if trips > r.metrics.trips {
            r.metrics.trips = trips;
            let miss = (centre - self.known.home.unwrap_or(r.plan.start)).norm();
            r.metrics.home_miss = Some(r.metrics.home_miss.map_or(miss, |m| m.max(miss)));
        }
        for _ in 0..r.new_visits() {
            if let Some(src) = self.known.source {
                let miss = (centre - src).norm();
                r.metrics.visit_miss = Some(r.metrics.visit_miss.map_or(miss, |m| m.max(miss)));
            }
            // §4.2: each arrival lowers the source the robot reached.
            if let Some(k) = self.field.dominant(&centre) {
                let amount = self.decay_per_visit.get(k).copied().unwrap_or(0.0);
                if let Some(src) = self.field.sources_mut().get_mut(k) {
                    src.deplete(amount)?;
                }
            }
        }
        if !d.done {
            let (go, turn) = self.world.held(i)?;
            let motion = crate::metrics::Activity::of_motion(go, turn);
            r.metrics
                .split
                .add(r.behaviour.activity().unwrap_or(motion), self.dt);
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
                m.robot_contacts = self.world.robot_contacts(i).unwrap_or(0);
                m.trips = r.behaviour.trips();
                m.motion_energy = m.distance * self.motion_per_metre;
                let agent = AgentId::Robot(RobotId(u32::try_from(i).unwrap_or(u32::MAX)));
                let mut c = crate::radio::RadioCounters::default();
                if let Some(net) = self.snet.service() {
                    c.add(&net.radio().counters(agent));
                }
                if let Some(net) = &self.crew {
                    c.add(&net.radio().counters(agent));
                }
                (m.messages, m.bits, m.radio_energy) = (c.sent, c.bits, c.energy);
                if m.finished {
                    m.outcome = crate::metrics::Outcome::Done;
                } else {
                    m.time = self.limit;
                    m.outcome = r.behaviour.unfinished();
                }
                m.limit = r.plan.limit(&self.known, r.last);
                m.final_distance = match r.plan.clique_point.or(self.goal) {
                    Some(g) => (g - r.last).norm(),
                    None => self
                        .field
                        .sources()
                        .iter()
                        .map(|s| (s.position() - r.last).norm())
                        .fold(f64::INFINITY, f64::min),
                };
                m
            })
            .collect()
    }

    /// The metrics of the whole run so far.
    #[must_use]
    pub fn run_metrics(&self) -> RunMetrics {
        let robots = self.robot_metrics();
        let mut radio = self.snet.totals();
        let crew_radio = self
            .crew
            .as_ref()
            .map(|c| c.radio().totals())
            .unwrap_or_default();
        radio.add(&crew_radio);
        let channels = crate::metrics::ChannelTotals {
            crew: crew_radio,
            ..self.snet.channel_totals()
        };
        let selements = self.snet.selement_count();
        let devices = if selements > 0 || self.crew.is_some() {
            selements + self.robots.len()
        } else {
            0
        };
        let device =
            crate::radio::energy::CC2420.energy(devices, self.time(), radio.bits, self.bandwidth);
        let motion_energy: f64 = robots.iter().map(|m| m.motion_energy).sum();
        let at: Vec<Point> = self.robots.iter().map(|r| r.last).collect();
        let evenness = self
            .field
            .sources()
            .first()
            .and_then(|s| crate::metrics::evenness(&at, s.position()));
        let around_hottest = self
            .known
            .hottest
            .and_then(|h| crate::metrics::evenness(&at, h));
        let limit = robots
            .iter()
            .map(|m| m.limit)
            .try_fold(0.0f64, |a, l| l.map(|l| a.max(l)));
        RunMetrics {
            limit,
            robots: robots.len(),
            successes: robots.iter().filter(|m| m.success()).count(),
            time: self.time(),
            distance: robots.iter().map(|m| m.distance).sum(),
            motion_energy,
            energy: motion_energy + radio.energy,
            radio,
            crew_radio,
            channels,
            device,
            evenness,
            around_hottest,
        }
    }

    /// This step as plain data ([`crate::snapshot`]).
    #[must_use]
    pub fn snapshot(&self) -> crate::snapshot::Snapshot {
        take::take(self, true)
    }

    /// The parts of [`Simulation::snapshot`] that change every step: time, robots, radio
    /// counters and messages; `selements` and `cliques` empty. Costs O(robots + messages),
    /// not O(s-elements): what a viewer takes between the frames it draws.
    #[must_use]
    pub fn snapshot_moving(&self) -> crate::snapshot::Snapshot {
        take::take(self, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, stream};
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
