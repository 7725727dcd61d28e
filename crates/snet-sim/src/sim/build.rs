//! Building a [`Simulation`] from its scenario: validation against the registry, the world,
//! the source field, each robot's behaviour, state and streams, the S-Net layer, the crew
//! channel and the event list.

use super::{RobotState, SimError, Simulation};
use crate::assembly::SNetLayer;
use crate::crew::CrewNet;
use crate::events::{Event, EventKind, EventList};
use crate::layers::Layer;
use crate::metrics::RobotMetrics;
use crate::registry::{BuildContext, Registry};
use crate::rng::{Purpose, stream};
use crate::scenario::Scenario;
use crate::sensors::TemperatureSensor;
use crate::world::World;
use snet_core::field::{Source, SourceField};
use snet_core::ids::{AgentId, RobotId, SElementId};
use snet_core::math::Point;

impl Simulation {
    /// Builds the run with snet's own behaviours ([`Registry::builtin`]).
    pub fn new(s: &Scenario) -> Result<Self, SimError> {
        Self::with_registry(s, &Registry::builtin())
    }

    /// Builds the run, taking each robot's behaviour from `registry` (its declaration's
    /// parameters, defaults and constructor).
    pub fn with_registry(s: &Scenario, registry: &Registry) -> Result<Self, SimError> {
        Self::with_registry_reusing(s, registry, None)
    }

    /// [`Self::new`], its reaction–diffusion stripes taken from `grown` when they were grown
    /// from the same inputs (another run of the same layout: [`crate::rd_stripes::grow`]);
    /// the run is the same either way, only faster.
    pub fn reusing(
        s: &Scenario,
        grown: Option<&crate::rd_stripes::Grown>,
    ) -> Result<Self, SimError> {
        Self::with_registry_reusing(s, &Registry::builtin(), grown)
    }

    /// [`Self::with_registry`] with [`Self::reusing`]'s `grown`.
    pub fn with_registry_reusing(
        s: &Scenario,
        registry: &Registry,
        grown: Option<&crate::rd_stripes::Grown>,
    ) -> Result<Self, SimError> {
        let issues = s.validate_with(registry);
        if !issues.is_empty() {
            let text: Vec<String> = issues
                .iter()
                .map(|i| format!("{}: {}", i.field, i.reason))
                .collect();
            return Err(SimError::Invalid(text.join("; ")));
        }
        let sources = s
            .sources
            .iter()
            .map(|x| Source::new(Point::new(x.position[0], x.position[1]), x.intensity))
            .collect::<Result<Vec<_>, _>>()?;
        let field = SourceField::new(sources);
        // One forward pass: what the robots ask for → the S-Net layers → where the robots
        // start → the world → the robots. The scenario is read, never rewritten.
        let mut layers = std::collections::BTreeSet::new();
        let mut path_speed: Option<f64> = None;
        for spec in &s.robots {
            if let Some(decl) = registry.get(&spec.behaviour) {
                layers.extend(decl.requires.layers.iter().copied());
                if decl.requires.uses(Layer::Eikonal) && path_speed.is_none() {
                    path_speed = Some(spec.max_speed);
                }
            }
        }
        let mut snet = SNetLayer::build(s, &field, &layers, path_speed, grown)?;
        let starts = robot_starts(s, registry, &field, snet.stripes())?;
        let world = World::with_starts(s, &starts)?;
        let variance = s.selements.as_ref().map_or(0.0, |e| e.noise_variance);
        let mut robots = Vec::new();
        let mut events = EventList::new();
        let teams = crate::registry::teams(s);
        for spec in &s.robots {
            // `check` above found every behaviour.
            let Some(decl) = registry.get(&spec.behaviour) else {
                continue;
            };
            let params = Registry::resolve(decl, s, spec);
            let trips = match decl.task {
                crate::limit::Task::RoundTrips { trips_param, .. } => {
                    params.get(trips_param).max(1.0) as u32
                }
                _ => 1,
            };
            let team = teams
                .get(spec.behaviour.as_str())
                .map_or(0, |&n| usize::try_from(n).unwrap_or(usize::MAX));
            for _ in 0..spec.count {
                let id = RobotId(u32::try_from(robots.len()).unwrap_or(u32::MAX));
                let behaviour = (decl.build)(&BuildContext {
                    scenario: s,
                    spec,
                    params: &params,
                    robot: id,
                    team,
                    field: &field,
                });
                events.add(Event {
                    agent: AgentId::Robot(id),
                    kind: EventKind::RunRobots,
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
                    name: decl.name,
                    radius: spec.radius,
                    sensor: TemperatureSensor {
                        mean: 0.0,
                        variance,
                    },
                    offset: spec.sensor_offset,
                    rng: stream(s.seed, agent, Purpose::Sensing),
                    metrics: RobotMetrics::default(),
                    last: Point::new(spec.start[0], spec.start[1]),
                    plan: crate::limit::Plan {
                        task: decl.task,
                        start: Point::new(spec.start[0], spec.start[1]),
                        heading: spec.heading,
                        motion: crate::limit::Motion {
                            speed: spec.max_speed,
                            turn_rate: spec.max_turn_rate,
                        },
                        trips,
                        path_time: None,
                        clique_point: match decl.task {
                            crate::limit::Task::CliquePoint {
                                origin_param,
                                x_param,
                                y_param,
                            } => clique_point(
                                snet.view(),
                                SElementId(params.get(origin_param) as u32),
                                Point::new(params.get(x_param), params.get(y_param)),
                            ),
                            _ => None,
                        },
                    },
                });
            }
        }
        for (i, r) in robots.iter_mut().enumerate() {
            let p = world.place(i)?;
            r.last = Point::new(p.x, p.y);
            r.pose = p;
            r.estimate = p;
            (r.plan.start, r.plan.heading) = (r.last, p.heading());
        }
        let at: Vec<Point> = robots.iter().map(|r| r.last).collect();
        snet.start(&at);
        if snet.is_active() {
            events.add(Event {
                agent: AgentId::SElement(SElementId(0)),
                kind: EventKind::RunSElements,
            });
        }
        let known = known_points(s, &field, snet.view(), snet.stripes());
        for (r, spec) in robots.iter_mut().zip(
            s.robots
                .iter()
                .flat_map(|spec| std::iter::repeat_n(spec, spec.count as usize)),
        ) {
            if r.plan.task == crate::limit::Task::PathTarget {
                r.plan.path_time = path_time(s, &r.plan, spec.radius);
            }
        }
        let ranging_sigma = s.selements.as_ref().map_or(0.0, |e| e.ranging_sigma);
        let crew = layers.contains(&Layer::Crew).then(|| {
            events.add(Event {
                agent: AgentId::Robot(RobotId(0)),
                kind: EventKind::Broadcast,
            });
            CrewNet::new(robots.len(), s.radio, ranging_sigma, s.seed)
                .with_energy_per_bit(s.energy.radio_per_bit)
        });
        Ok(Self {
            world,
            field,
            events,
            robots,
            step: 0,
            dt: s.time_step,
            limit: s.time_limit,
            period: s.radio.period,
            bandwidth: s.radio.bandwidth,
            snet,
            crew,
            crew_periods: 0,
            ranging_sigma,
            home: match s.home {
                Some(h) => Some(SourceField::new(vec![Source::new(
                    Point::new(h.position[0], h.position[1]),
                    h.intensity,
                )?])),
                None => None,
            },
            motion_per_metre: s.energy.motion_per_metre,
            goal: path_speed
                .and(s.path)
                .map(|p| Point::new(p.target[0], p.target[1])),
            world_box: (s.world.min, s.world.max),
            obstacles: crate::terrain::Terrain::of(s).obstacles().to_vec(),
            decay_per_visit: s.sources.iter().map(|x| x.decay_per_visit).collect(),
            known,
        })
    }
}

/// The points of the world the robots' tasks name ([`crate::limit::Known`]): the first
/// source, the hottest s-element (the flood's on a `[stripes]` run, else the highest reading;
/// the lowest ID among equals) and Home (the stripes' Home, else `[home]`).
fn known_points(
    s: &Scenario,
    field: &SourceField,
    view: Option<&crate::view::SNetView>,
    stripes: Option<&crate::stripes::StripePattern>,
) -> crate::limit::Known {
    let hottest = stripes.map(|p| p.hottest_at).or_else(|| {
        let v = view?;
        let mut best: Option<(f64, SElementId)> = None;
        for (&id, &t) in &v.readings {
            if best.is_none_or(|(b, _)| t > b) {
                best = Some((t, id));
            }
        }
        best.and_then(|(_, id)| v.positions.get(&id).copied())
    });
    crate::limit::Known {
        source: field.sources().first().map(Source::position),
        hottest,
        home: stripes
            .map(|p| p.home_at)
            .or_else(|| s.home.map(|h| Point::new(h.position[0], h.position[1]))),
    }
}

/// Where the point `local` of the s-clique of `origin`'s local frame lies in the world: the
/// rigid fit of the frame's located members (either handedness, the smaller residual) to
/// their true positions ([`crate::limit::Task::CliquePoint`]). `None` without the view, the
/// clique or its frame.
fn clique_point(
    view: Option<&crate::view::SNetView>,
    origin: SElementId,
    local: Point,
) -> Option<Point> {
    let view = view?;
    let clique = view.cliques.cliques().iter().find(|c| c.origin == origin)?;
    let frame = clique.frame.as_ref()?;
    let (world, coords): (Vec<Point>, Vec<Point>) = frame
        .coordinates
        .iter()
        .filter_map(|(id, c)| Some((*view.positions.get(id)?, *c)))
        .unzip();
    let (best, _) = snet_core::frames::fit_either(&world, &coords).ok()?;
    Some(best.map(local))
}

/// The [`crate::limit::Task::PathTarget`] limit of `plan`: the fast-marching reference time
/// from its start to the `[path]` target for a disc of `radius`, plus the turn onto the
/// reference path's first segment.
fn path_time(s: &Scenario, plan: &crate::limit::Plan, radius: f64) -> Option<f64> {
    let target = s.path.map(|p| Point::new(p.target[0], p.target[1]))?;
    let r = crate::terrain::grid_reference(
        s,
        plan.start,
        target,
        plan.motion.speed,
        radius,
        crate::limit::PATH_CELL,
    )
    .ok()?;
    let first = r.points.iter().find(|p| (**p - plan.start).norm() > 0.0)?;
    let turn = crate::limit::route_time(plan.start, plan.heading, &[*first], plan.motion)
        - (*first - plan.start).norm() / plan.motion.speed;
    r.time.is_finite().then_some(r.time + turn)
}

/// Where each robot starts (copies numbered consecutively, in spec order): as its spec says
/// ([`crate::world::declared_starts`]), except the robots whose behaviour uses the stripes
/// layer, which queue from Home one `spacing` apart towards the first source (on the white
/// stripe, inside the S-Net; the front of the queue, the highest index, leaves first).
/// Random obstacles are drawn clear of the declared starts (the scenario's), not of Home's
/// queue: the layout that finds Home comes after the obstacles.
fn robot_starts(
    s: &Scenario,
    registry: &Registry,
    field: &SourceField,
    stripes: Option<&crate::stripes::StripePattern>,
) -> Result<Vec<[f64; 2]>, SimError> {
    let mut starts = crate::world::declared_starts(s);
    let at_home = |r: &crate::scenario::RobotSpec| {
        registry
            .get(&r.behaviour)
            .is_some_and(|d| d.requires.uses(Layer::Stripes))
    };
    if !s.robots.iter().any(at_home) {
        return Ok(starts);
    }
    let home = stripes.ok_or(SimError::NoLayout)?.home_at;
    let toward = field
        .sources()
        .first()
        .map(|src| src.position() - home)
        .filter(|v| v.norm() > 0.0)
        .map_or(snet_core::math::Vector::new(0.0, 1.0), |v| v / v.norm());
    let mut i = 0;
    for r in &s.robots {
        for k in 0..r.count {
            if at_home(r) {
                let at = home + toward * (r.copy_spacing() * f64::from(k));
                starts[i] = [at.x, at.y];
            }
            i += 1;
        }
    }
    Ok(starts)
}
