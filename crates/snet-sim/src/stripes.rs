//! The §5.3 stripe pattern on the s-elements (§3.2, §4.2).
//!
//! *Home* is the origin of the s-clique that senses the lowest temperature (§5.3: "this
//! provides the longest path to the maximum temperature s-element"); the pattern is the
//! analytic stripe of §3.2 ([`snet_core::rd::patterns::Stripes`]) along the line from Home to
//! the hottest s-element, that line in the middle of a white stripe (bit 1), black stripes
//! (bit 0) alternating beside it, each `width` wide.
//!
//! The s-elements find Home and the hottest s-element by flooding extremes over the radio
//! ([`crate::home_net`]) before the robots start. Decision: the pattern is the thesis's
//! option (b), each s-element's bit from its position relative to Home and the line; snet
//! computes it from the s-elements' positions in the world frame, which is Home's frame up to
//! a rigid motion (the frame chaining over the clique graph is not simulated), and the
//! reaction–diffusion option (a) is not run.

use crate::net_layer::{NetLayer, ServiceInputs, for_each_matching};
use crate::snapshot::{Channel, SElementSnap};
use snet_core::clique::CliqueSet;
use snet_core::ids::SElementId;
use snet_core::math::{Point, Vector};
use snet_core::rd::patterns::{Pattern, Stripes};
use std::collections::{BTreeMap, BTreeSet};

/// The pattern of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct StripePattern {
    /// Home: the origin of the coldest s-clique.
    pub home: SElementId,
    /// Home's position (world frame), m.
    pub home_at: Point,
    /// The hottest s-element.
    pub hottest: SElementId,
    /// Its position (world frame), m.
    pub hottest_at: Point,
    /// Stripe width, m.
    pub width: f64,
    /// Each s-element's bit: `true` white (1), `false` black (0).
    pub bits: BTreeMap<SElementId, bool>,
    /// Each s-element's position (world frame), m: with Home and the hottest s-element, its
    /// position in Home's frame ([`Self::home_frame`]).
    pub positions: BTreeMap<SElementId, Point>,
    /// The flood's radio counters and the periods it ran.
    pub flood: (crate::radio::RadioCounters, u64),
    /// Home's s-clique: Home and its members.
    pub home_clique: BTreeSet<SElementId>,
    /// On `method = "rd"`: the reaction–diffusion growth that made `bits` (its periods,
    /// stability and radio counters; [`crate::rd_stripes`]).
    pub grown: Option<crate::rd_stripes::Grown>,
}

impl StripePattern {
    /// The pattern on the s-elements at `positions` (with their `readings` and s-`cliques`)
    /// with stripes `width` m wide, Home and the hottest s-element found by the flood over a
    /// radio with `spec` (streams of `seed`, `joules` per bit); `None` when no s-element learnt
    /// of an origin.
    #[must_use]
    pub fn of(
        positions: &BTreeMap<SElementId, Point>,
        readings: &BTreeMap<SElementId, f64>,
        cliques: &CliqueSet,
        width: f64,
        spec: crate::scenario::RadioSpec,
        seed: u64,
        joules: f64,
    ) -> Option<Self> {
        let mut net = crate::home_net::HomeNet::new(positions, readings, cliques, spec, seed)
            .with_energy_per_bit(joules);
        // Bounded: a flood over n s-elements settles within n periods plus its renewals.
        let bound = positions.len() as u64
            + crate::renewals::HOME.every * (crate::renewals::HOME.times + 2);
        net.run_to_quiescence(bound);
        let (home, hottest) = net.result()?;
        let home_at = *positions.get(&home)?;
        let home_clique = cliques
            .cliques()
            .iter()
            .find(|c| c.origin == home)
            .map(|c| c.members.iter().copied().chain([home]).collect())
            .unwrap_or_default();
        let hottest_at = *positions.get(&hottest)?;
        let stripes = Self::stripes(home_at, hottest_at, width);
        let bits = positions
            .iter()
            .map(|(id, p)| (*id, stripes.bit(p)))
            .collect();
        Some(Self {
            home,
            home_at,
            hottest,
            hottest_at,
            width,
            bits,
            positions: positions.clone(),
            flood: (net.radio().totals(), net.periods()),
            home_clique,
            grown: None,
        })
    }

    /// The pattern of `s`'s `[stripes]` on `view`'s s-elements, grown by reaction–diffusion
    /// on `method = "rd"` ([`crate::rd_stripes`]); `None` without `[stripes]` or when the
    /// flood found no Home.
    pub fn build(
        s: &crate::scenario::Scenario,
        view: &crate::view::SNetView,
    ) -> Result<Option<Self>, snet_core::rd::RdError> {
        Self::build_reusing(s, view, None)
    }

    /// [`Self::build`], taking the reaction–diffusion bits from `reuse` when it was grown from
    /// the same inputs ([`crate::rd_stripes::grow`]; the same pattern either way).
    pub fn build_reusing(
        s: &crate::scenario::Scenario,
        view: &crate::view::SNetView,
        reuse: Option<&crate::rd_stripes::Grown>,
    ) -> Result<Option<Self>, snet_core::rd::RdError> {
        let Some(st) = s.stripes else {
            return Ok(None);
        };
        let Some(mut pattern) = Self::of(
            &view.positions,
            &view.readings,
            &view.cliques,
            st.width,
            s.radio,
            s.seed,
            s.energy.radio_per_bit,
        ) else {
            return Ok(None);
        };
        if st.method == crate::scenario::StripeMethod::Rd {
            let growth = crate::rd_stripes::Growth {
                home: pattern.home_at,
                hottest: pattern.hottest_at,
                width: st.width,
                range: view.range,
            };
            let grown = crate::rd_stripes::grow(
                &view.positions,
                |id| view.ranges.neighbours(id).map(|(j, _)| j).collect(),
                growth,
                s.radio,
                s.seed,
                s.energy.radio_per_bit,
                reuse,
            )?;
            pattern.bits.clone_from(&grown.bits);
            pattern.grown = Some(grown);
        }
        Ok(Some(pattern))
    }

    /// Home's frame: origin Home, `x` along Home → hottest, `y` its left normal.
    #[must_use]
    pub fn home_frame(&self) -> HomeFrame {
        HomeFrame::new(self.home_at, self.hottest_at)
    }

    /// The analytic stripes along `home → hottest`: the normal `n` is the line's left normal
    /// and the white stripe spans offsets `[−w/2, w/2)` from the line.
    #[must_use]
    pub fn stripes(home: Point, hottest: Point, width: f64) -> Stripes {
        let n = HomeFrame::new(home, hottest).left;
        Stripes {
            direction: n.y.atan2(n.x),
            width,
            phase: n.dot(&home.coords) - 0.5 * width,
        }
    }
}

/// Home's frame, in which the pattern is laid out (§5.3: the Home → hottest line in the
/// middle of the white stripe). Decision: the s-elements know their position in it, as they
/// know their bit (the frame chaining over the clique graph that gives both is not simulated,
/// see the module doc); the robots' stripe answers carry it ([`crate::link::StripeState`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HomeFrame {
    /// Home, world frame.
    pub home: Point,
    /// Unit vector along Home → hottest ((1, 0) when they coincide).
    pub along: Vector,
    /// Its left normal.
    pub left: Vector,
}

impl HomeFrame {
    /// The frame of the line `home → hottest`.
    #[must_use]
    pub fn new(home: Point, hottest: Point) -> Self {
        let u = hottest - home;
        let along = if u.norm() > 0.0 {
            u / u.norm()
        } else {
            Vector::new(1.0, 0.0)
        };
        Self {
            home,
            along,
            left: Vector::new(-along.y, along.x),
        }
    }

    /// `p` (world frame) in Home's frame.
    #[must_use]
    pub fn to_home(&self, p: Point) -> Point {
        let d = p - self.home;
        Point::new(d.dot(&self.along), d.dot(&self.left))
    }
}

/// Home and the stripes as a layer: built (the flood run to quiescence) before the robots
/// start, so it has no period of its own in the loop; its counters are the flood's, a snapshot
/// shows each s-element's bit, and the service answers "is Home around" from it.
impl NetLayer for StripePattern {
    fn channel(&self) -> Option<Channel> {
        None
    }

    fn radio(&self) -> Option<&crate::radio::Radio> {
        None
    }

    /// The flood's, and the reaction–diffusion growth's on `method = "rd"`.
    fn totals(&self) -> crate::radio::RadioCounters {
        let mut t = self.flood.0;
        if let Some(g) = &self.grown {
            t.add(&g.radio);
        }
        t
    }

    fn run_until(&mut self, _end: f64, _period: f64) {}

    /// None of the loop's: the flood ran before the robots ([`Self::flood`] has its count).
    fn periods(&self) -> u64 {
        0
    }

    fn settled(&self) -> bool {
        true
    }

    fn annotate(&self, selements: &mut [SElementSnap]) {
        let bits = self.bits.iter().map(|(id, b)| (*id, *b));
        for_each_matching(selements, bits, |e, b| e.pattern = Some(b));
    }

    fn serve(&self, inputs: &mut ServiceInputs) {
        let frame = self.home_frame();
        let far = (self.hottest_at - self.home_at).norm();
        inputs.stripes = self
            .bits
            .iter()
            .filter_map(|(id, white)| {
                let p = self.positions.get(id)?;
                let state = crate::link::StripeState {
                    white: *white,
                    home: self.home_clique.contains(id),
                    hottest: self.hottest == *id,
                    at: frame.to_home(*p),
                    far,
                };
                Some((*id, state))
            })
            .collect();
    }
}

/// Home of a run with `[stripes]`: where its robots start.
#[must_use]
pub fn home_point(
    s: &crate::scenario::Scenario,
    field: &snet_core::field::SourceField,
) -> Option<Point> {
    let view = crate::view::snet_view(s, field)?;
    StripePattern::build(s, &view)
        .ok()
        .flatten()
        .map(|p| p.home_at)
}
