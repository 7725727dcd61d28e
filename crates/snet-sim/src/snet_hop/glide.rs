//! The S-Net way to the hottest s-element on one smooth path (§4.1 "go to the source", §3.1.3
//! localisation while moving): `to-source-snet`.
//!
//! The robot never stops to localise. It surveys once where it starts ("is anybody there"),
//! takes the s-clique whose hottest member reads highest, and from then on fixes its position
//! in that clique's local frame (talk to one, §3.1.3) while it drives. Each fix pairs a point
//! of the clique frame with the odometry point the ranges were measured at; the least-squares
//! rigid fit of the pairs ([`snet_core::frames::fit_either`], eq. 3.21 generalised) maps the
//! clique's hottest member into odometry, and the robot steers there, correcting as fixes
//! arrive. Until its fixes leave a line (their [`spread`](snet_core::frames::spread) reaches
//! [`SPREAD`], or the other handedness fits worse by [`DECIDE`]) the clique's handedness is
//! open (§3.1.2): the robot arcs towards the goal the better-fitting handedness gives, which
//! bends its path off the line, and the next fixes decide. Every [`SURVEY_EVERY`] of travel it surveys again; a clique whose hottest member
//! reads higher replaces the current one (the robot keeps driving to the old goal until the
//! new clique's fixes place the new one). At its goal it surveys once more (a checked survey,
//! [`RobotLink::survey_checked`], that asks again while answers are lost) and is done when no
//! clique in range knows a hotter s-element than the one it reached (a local maximum of the
//! s-elements' readings, as for the hop), unless an s-element in range reads hotter than that
//! (a local maximum of the s-clique graph: the hotter clique's origin is out of range): then
//! it spirals out to [`SEARCH_LIMIT`], surveying, for a clique that knows a hotter s-element,
//! and ends at the local maximum if none answers. A clique the search finds is localised in
//! on the way on to the s-element the search's ranges placed (arcing, so that the fixes leave
//! a line), not on the way back to the local maximum, where its anchors are out of range. A clique whose fixes fail [`FIX_TRIES`] times in a
//! row is passed over while others answer; when every clique that answers has failed, they are
//! tried again from where the robot is (under loss, a failed fix is bad luck more often than a
//! bad clique; before, the robot explored away and lost seconds).

use super::steer::{arc, track};
use super::{MAX_HOPS, SURVEYS};
use crate::behaviour::{Behaviour, Decision, Observation, Primitives, Senses};
use crate::link::{FrameInfo, Poll, RobotLink};
use crate::metrics::{Activity, Outcome};
use crate::world::Primitive;
use snet_core::frames::RigidFit;
use snet_core::ids::SElementId;
use snet_core::math::Point;

mod descent;
mod detour;
mod explore;
mod fit;
mod survey;

/// Fixes kept for the fit (the latest; older ones carry more odometry drift).
pub const FIXES: usize = 24;

/// A fix closer than this (odometry) to the last one kept replaces it, m.
pub const STEP: f64 = 0.02;

/// Odometry extent the fixes must span before their fit steers the robot, m.
pub const BASELINE: f64 = 0.12;

/// Spread of the fixes' odometry points off their line that decides the handedness whatever
/// the residuals say, m.
pub const SPREAD: f64 = 0.03;

/// The handedness is decided when the other fits the fixes worse by this RMS, or by three times
/// the better fit's own RMS when that is larger (ranging noise): a few times the fixes' scatter
/// without ranging noise (the anchors' coordinates travel in mm), m.
pub const DECIDE: f64 = 0.005;

/// A decided handedness is dropped when the other fits the fixes better by this RMS, m.
pub const RESIDUAL: f64 = 0.05;

/// The two handedness' goals closer than this need no decision, m.
pub const CLOSE: f64 = 0.04;

/// Travel between surveys once the robot is localised, m.
pub const SURVEY_EVERY: f64 = 0.4;

/// Travel between fixes once the robot is localised, m.
pub const FIX_EVERY: f64 = 0.1;

/// The robot is at its goal within this distance (odometry), m.
pub const ARRIVAL: f64 = 0.04;

/// Failed fixes in a row after which an unresolved clique is given up.
pub const FIX_TRIES: u32 = 3;

/// The longest exploration leg before the robot gives up, m.
pub const EXPLORE_LIMIT: f64 = 5.0;

/// A goal the robot came no closer to by 0.01 m in this long while it drove (turns on the
/// spot do not count) is blocked, by a teammate or an obstacle: the robot checks its arrival
/// where it is, s.
pub const STALL: f64 = 0.5;

/// The longest leg of the search spiral (legs grow by [`super::EXPLORE`]); after it the robot
/// returns to the local maximum and ends there, m.
pub const SEARCH_LIMIT: f64 = 1.0;

/// A reading counts as hotter than the clique's hottest member when it exceeds it by this
/// share (a tenth: the local maxima seen read 30–60 % below what was heard; readings a few
/// hundredths apart are the same spot, not worth a search).
pub const SEARCH_MARGIN: f64 = 0.1;

/// What is on the radio.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Request {
    Survey,
    Fix,
}

/// Where the robot stands in its task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Has no clique yet (surveying).
    Survey,
    /// Fixing in a clique whose map is not yet decided, driving on.
    Localise,
    /// Driving to the mapped goal.
    Go,
    /// At its goal, surveying for a hotter s-element.
    Check,
    /// At the hottest member of every clique it hears, while an s-element in range reads
    /// hotter (an s-clique-graph local maximum): spiralling out, surveying, for a clique that
    /// knows a hotter s-element ([`SEARCH_LIMIT`]).
    Search,
    /// Finished.
    Done,
    /// Nothing answers, or the hop budget is spent.
    Lost,
}

/// The smooth S-Net robot (`to-source-snet`; the approach of `surround-snet`).
#[derive(Clone, Debug)]
pub struct Glide {
    stage: Stage,
    request: Option<Request>,
    /// The clique whose hottest member is the target.
    frame: Option<FrameInfo>,
    /// `(clique frame, odometry)` pairs of the fixes in `frame`, the latest [`FIXES`].
    fixes: Vec<(Point, Point)>,
    /// The clique→odometry map, handedness decided.
    map: Option<RigidFit>,
    /// The handedness steered by while it is open (mirrored or not).
    guess: Option<bool>,
    /// Where the robot drives (odometry): the mapped target, the better handedness's guess,
    /// or the previous clique's target while the new one is placed.
    goal: Option<Point>,
    /// Odometry at the last survey and the last fix.
    surveyed: Option<Point>,
    fixed: Option<Point>,
    failures: u32,
    silent: u32,
    hops: u32,
    /// Origins whose fixes failed before their map was decided.
    excluded: Vec<SElementId>,
    /// The goal being tracked, the best distance to it, and since when.
    progress: Option<(Point, f64, f64)>,
    /// How far from the target the robot stops, m (0: at it).
    standoff: f64,
    /// The last survey's answers.
    heard: Vec<FrameInfo>,
    /// The last request answered was a survey (the next one is a fix when one is due).
    surveyed_last: bool,
    /// Exploring while nothing answers: the leg's start (odometry), its length and heading.
    explore: Option<(Point, f64, f64)>,
    /// Odometry at the last decision, and the distance of the last step, m.
    last_odo: Option<Point>,
    stride: f64,
    /// The search spiral ran out once: the next local maximum ends the task.
    searched: bool,
    /// The last survey that found nothing hotter than the target: the target's ID and the
    /// odometry it was made at ([`Glide::confirmed`]).
    confirmed: Option<(SElementId, Point)>,
    /// At a local maximum of the s-clique graph: the s-element that reads hotter, the
    /// ranges measured to it along the way, `(odometry, range)`, and where they place it
    /// ([`Glide::sample_hot`]).
    hot: Option<explore::HotTrack>,
    /// The map's handedness was taken because both handedness placed the target alike
    /// ([`CLOSE`]): right for the target, not yet for points off the fixes' line.
    by_target: bool,
    /// Localising in a clique given by [`Glide::adopt`]: the baseline leg arcs towards its
    /// goal (no turn on the spot; the bend decides the handedness sooner).
    adopted: bool,
    /// What the robot is after.
    aim: Aim,
    /// The detour in progress ([`Aim::Path`]), and the side detours take (+1 left of the
    /// goal's direction, −1 right).
    detour: Option<detour::Detour>,
    side: f64,
    /// The descent's state ([`Aim::Gradient`], [`Aim::Path`]: steering down the field's local
    /// gradient while the target is far).
    descent: descent::Descent,
}

/// What a glide is after: each constructor's one choice, read wherever the behaviours differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Aim {
    /// The hottest s-element, straight at it ([`Glide::new`]).
    Hottest,
    /// A point in the frame of the clique whose origin is given; the point stands in for the
    /// hottest member ([`Glide::to_clique_point`]).
    CliquePoint(SElementId, Point),
    /// Up the temperature's local gradient to the hottest s-element; a gradient that turns
    /// back marks the peak ([`Glide::down_gradient`]).
    Gradient,
    /// Down the arrival time's local gradient (the readings are `−T`), with detours round
    /// obstacles ([`Glide::on_path`]).
    Path,
}

impl Aim {
    /// Steers down a local gradient.
    #[must_use]
    pub fn descends(self) -> bool {
        matches!(self, Self::Gradient | Self::Path)
    }
}

impl Default for Glide {
    fn default() -> Self {
        Self::new()
    }
}

impl Glide {
    /// A robot at its start, knowing nothing.
    #[must_use]
    pub fn new() -> Self {
        Self {
            stage: Stage::Survey,
            request: None,
            frame: None,
            fixes: Vec::new(),
            map: None,
            guess: None,
            goal: None,
            surveyed: None,
            fixed: None,
            failures: 0,
            silent: 0,
            hops: 0,
            excluded: Vec::new(),
            progress: None,
            standoff: 0.0,
            heard: Vec::new(),
            surveyed_last: false,
            explore: None,
            last_odo: None,
            stride: 0.0,
            searched: false,
            confirmed: None,
            by_target: false,
            hot: None,
            adopted: false,
            aim: Aim::Hottest,
            detour: None,
            side: 1.0,
            descent: descent::Descent::default(),
        }
    }

    /// A robot descending the s-elements' arrival time `T` (their readings are `−T`, §3.3:
    /// `follow-path-snet`) on one smooth path: down `T`'s local gradient (`glide/descent.rs`)
    /// to the member of least `T`, with a detour (`glide/detour.rs`) wherever an obstacle
    /// blocks the way.
    #[must_use]
    pub fn on_path() -> Self {
        Self {
            aim: Aim::Path,
            ..Self::new()
        }
    }

    /// A robot walking up the temperature's local gradient to the hottest s-element on one
    /// smooth path (`to-source-snet-gradient`, §4.1; `glide/descent.rs`).
    #[must_use]
    pub fn down_gradient() -> Self {
        Self {
            aim: Aim::Gradient,
            ..Self::new()
        }
    }

    /// A robot going to `point` in the local frame of the s-clique whose origin is `origin`
    /// (§4.1 "go to a certain location", `go-to-clique-point`), on one smooth path as for the
    /// hottest s-element: every survey hears only that clique, its target is `point` (read as
    /// hotter than anything, so no other clique replaces it and no search starts), and the
    /// robot is done when a survey at the point still hears the clique.
    #[must_use]
    pub fn to_clique_point(origin: SElementId, point: Point) -> Self {
        Self {
            aim: Aim::CliquePoint(origin, point),
            ..Self::new()
        }
    }

    /// The same robot stopping `standoff` m short of the target on its way in.
    #[must_use]
    pub fn with_standoff(mut self, standoff: f64) -> Self {
        self.standoff = standoff.max(0.0);
        self
    }

    /// The clique it localises in, and its clique→odometry map once decided.
    #[must_use]
    pub fn frame(&self) -> Option<(FrameInfo, Option<RigidFit>)> {
        Some((self.frame?, self.map))
    }

    /// Driving to a mapped target that a survey made within `within` m of it (odometry)
    /// confirmed: no clique heard there knew a hotter s-element and no s-element read hotter
    /// by [`SEARCH_MARGIN`] — the arrival check, made on the way in.
    #[must_use]
    pub fn confirmed(&self, within: f64) -> bool {
        let (Some(f), Some(m), Some((id, at))) = (self.frame, self.map, self.confirmed) else {
            return false;
        };
        self.stage == Stage::Go && id == f.hottest.0 && (m.map(f.hottest.1) - at).norm() <= within
    }

    /// Goes on fixing in its clique while another controller steers (the surround's last
    /// leg): a fix every [`FIX_EVERY`] of travel, refitting the map, and nothing else — no
    /// survey, no change of clique or stage.
    pub fn keep_fixing(&mut self, obs: &Observation, senses: &mut dyn Senses) {
        let odo = obs.position;
        let (Some(link), Some(f)) = (senses.link(), self.frame) else {
            return;
        };
        if self.request != Some(Request::Fix) {
            if self.fixed.is_some_and(|p| (odo - p).norm() < FIX_EVERY) {
                return;
            }
            self.request = Some(Request::Fix);
        }
        if let Poll::Ready(fix) = link.fix(&f) {
            self.fix_answered(fix, odo);
        }
    }

    /// The fix in flight answered (`None`: it failed).
    fn fix_answered(&mut self, fix: Option<Point>, odo: Point) {
        self.request = None;
        self.surveyed_last = false;
        self.on_fix(fix, odo);
        if let (true, Some(c), Some(_)) = (self.aim.descends(), fix, self.map) {
            self.descent.owed = Some((c, odo));
        }
    }

    /// The last survey's answers.
    #[must_use]
    pub fn heard(&self) -> &[FrameInfo] {
        &self.heard
    }

    /// Localise afresh in `frame` (another clique heard here), driving towards `toward`
    /// (odometry) to build the fixes' baseline; [`Glide::frame`] gives the map once decided.
    /// The robot's target becomes that clique's hottest member.
    pub fn adopt(&mut self, frame: FrameInfo, toward: Point) {
        self.localise_in(frame, true);
        self.goal = Some(toward);
        self.request = None;
    }

    /// Starts localising in `frame`: its fixes and map afresh (`adopted`: by [`Glide::adopt`]).
    fn localise_in(&mut self, frame: FrameInfo, adopted: bool) {
        self.frame = Some(frame);
        self.fixes.clear();
        self.map = None;
        self.by_target = false;
        self.guess = None;
        self.failures = 0;
        self.stage = Stage::Localise;
        self.adopted = adopted;
        // The last gradient steers on (odometry) while the new clique is placed; a new clique,
        // a new stretch of the field: the descent may steer again.
        self.descent.owed = None;
        self.descent.peak = None;
    }

    /// Searches on from where it stands: the spiral of [`Stage::Search`], surveying, the
    /// next clique that knows a hotter s-element localised in; back to the goal, where the
    /// task ends again, when none answers. For a behaviour whose task waits on something the
    /// place reached does not give (the surround's teammates, never heard there).
    pub fn search_on(&mut self) {
        self.stage = Stage::Search;
        self.explore = None;
        self.hot = None;
        self.searched = false;
    }

    /// Where it stands.
    #[must_use]
    pub fn stage(&self) -> Stage {
        self.stage
    }

    /// The s-element it is going to and that s-element's odometry position, once mapped.
    #[must_use]
    pub fn target(&self) -> Option<(SElementId, Point)> {
        let f = self.frame?;
        let m = self.map?;
        Some((f.hottest.0, m.map(f.hottest.1)))
    }

    /// The next request, when none is in flight.
    fn next_request(&self, odo: Point) -> Option<Request> {
        let since = |p: Option<Point>| p.map_or(f64::INFINITY, |p| (odo - p).norm());
        match self.stage {
            Stage::Survey | Stage::Check | Stage::Search => Some(Request::Survey),
            Stage::Localise => Some(Request::Fix),
            // A fast robot would survey without pause: a fix that is due goes first after a
            // survey.
            Stage::Go if since(self.fixed) >= FIX_EVERY && self.surveyed_last => Some(Request::Fix),
            Stage::Go if since(self.surveyed) >= SURVEY_EVERY => Some(Request::Survey),
            Stage::Go if since(self.fixed) >= FIX_EVERY => Some(Request::Fix),
            _ => None,
        }
    }

    /// Polls the request in flight, then starts the next one.
    fn talk(&mut self, link: &mut RobotLink, odo: Point) {
        for _ in 0..3 {
            match (self.request, self.frame) {
                (Some(Request::Survey), _) => {
                    // At the goal the survey decides the arrival: a checked one.
                    let answers = if self.stage == Stage::Check {
                        link.survey_checked()
                    } else {
                        link.survey()
                    };
                    let Poll::Ready(heard) = answers else { return };
                    self.request = None;
                    self.surveyed_last = true;
                    let hot = link.survey_hottest_at();
                    self.on_survey(&heard, hot.map(|h| h.1), odo);
                    if self.stage == Stage::Search {
                        self.sample_hot(hot, odo);
                    }
                }
                (Some(Request::Fix), Some(f)) => match link.fix(&f) {
                    Poll::Pending => return,
                    Poll::Ready(fix) => self.fix_answered(fix, odo),
                },
                (Some(Request::Fix), None) => self.request = None,
                (None, _) => {
                    if matches!(self.stage, Stage::Done | Stage::Lost) || self.ask_gradient(link) {
                        return;
                    }
                    self.request = self.next_request(odo);
                    if self.request.is_none() {
                        return;
                    }
                }
            }
        }
    }

    /// Whether the robot has been no closer to `goal` by 0.01 m for [`STALL`].
    fn stalled(&mut self, goal: Point, distance: f64, time: f64) -> bool {
        match self.progress {
            Some((g, best, since)) if (g - goal).norm() < 0.05 && distance > best - 0.01 => {
                time - since >= STALL
            }
            _ => {
                self.progress = Some((goal, distance, time));
                false
            }
        }
    }
}

impl Behaviour for Glide {
    fn task(&self) -> String {
        format!("{:?}", self.stage)
    }

    fn planned(&self) -> Vec<Point> {
        self.goal.into_iter().collect()
    }

    fn activity(&self) -> Option<Activity> {
        match self.stage {
            Stage::Survey if self.explore.is_some() => Some(Activity::Exploring),
            Stage::Survey if self.goal.is_none() => Some(Activity::Waiting),
            Stage::Check => Some(Activity::Waiting),
            Stage::Search => Some(Activity::Exploring),
            _ => None,
        }
    }

    fn unfinished(&self) -> Outcome {
        match self.stage {
            Stage::Lost => Outcome::Lost,
            Stage::Survey | Stage::Check => Outcome::LostContact,
            _ => Outcome::TimeLimit,
        }
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        let odo = obs.position;
        self.stride = self.last_odo.map_or(0.0, |p| (odo - p).norm());
        self.last_odo = Some(odo);
        let Some(link) = senses.link() else {
            return Decision::stop(false);
        };
        self.talk(link, odo);
        match self.stage {
            Stage::Done => return Decision::stop(true),
            Stage::Lost | Stage::Check => return Decision::stop(false),
            Stage::Search => return self.searching(obs),
            _ => {}
        }
        if self.aim == Aim::Path
            && let Some(step) = self.detour_step(obs)
        {
            return step;
        }
        let Some(goal) = self.goal else {
            if self.frame.is_none() && self.silent >= SURVEYS {
                return self.exploring(obs);
            }
            // Nothing placed yet: stand for the first survey, then drive straight on to build a
            // baseline. (Tried: a circle at full speed and turn rate, radius v/ω, bends the
            // baseline at once: §5.1 1.10 → 1.05 of the limit, but at §5.3's 10 m/s the fixes
            // taken on a 0.16 m circle never decided it and 3 of 12 robots were lost.)
            return if self.frame.is_some() || self.silent >= SURVEYS {
                Decision {
                    primitives: Primitives::of([Primitive::StopTurn, Primitive::GoForward]),
                    done: false,
                }
            } else {
                Decision::stop(false)
            };
        };
        let (steer, along_from) = self.descent_goal(odo, goal);
        // Not steering down a gradient, the robot drives to its target: the goal, or the
        // peak its gradient walk passed.
        let goal = if along_from.is_none() { steer } else { goal };
        let d = goal - odo;
        // Steering down the gradient the robot may draw away from the goal (round a wall):
        // blocked then means no travel from the fix the gradient came from.
        let blocked = match along_from {
            Some(at) => self.stalled(at, -(odo - at).norm(), obs.time),
            None => self.stalled(goal, d.norm(), obs.time),
        };
        // A fast robot moves more than ARRIVAL in a step: one step's travel counts as there.
        let arrival = ARRIVAL.max(self.stride);
        let reach = if self.stage == Stage::Go {
            arrival + self.standoff
        } else {
            arrival
        };
        if blocked && self.aim == Aim::Path && d.norm() > detour::NEAR {
            self.start_detour(odo, d);
            return Decision::stop(false);
        }
        if d.norm() <= reach || blocked {
            if self.stage == Stage::Go {
                self.stage = Stage::Check;
                self.request = None;
                self.talk(link, odo);
            } else {
                // At a guess whose handedness is open, or at the last clique's goal while
                // the new one is placed: keep fixing here.
                self.goal = None;
            }
            return Decision::stop(false);
        }
        let primitives = if self.stage == Stage::Localise
            && (self.guess.is_some() || self.hot.is_some() || self.adopted)
        {
            // A guess of open handedness, the s-element a search placed, or an adopted
            // clique's baseline leg: arc towards its side instead of turning to it on the
            // spot; the bend decides the handedness within a few fixes, and a wrong guess
            // costs the arc, not two turns. (Adopted legs: §5.2 five robots 1.480 → 1.453
            // of the limit, 12 seeds.)
            arc(obs.heading_unit, steer - odo)
        } else {
            track(obs.heading_unit, steer - odo)
        };
        if primitives.iter().any(|p| p == Primitive::StopGo) {
            // Turning on the spot makes no progress and is no sign of a block.
            self.progress = None;
        }
        Decision {
            primitives,
            done: false,
        }
    }
}
