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
            )?;
            pattern.bits.clone_from(&grown.bits);
            pattern.grown = Some(grown);
        }
        Ok(Some(pattern))
    }

    /// The analytic stripes along `home → hottest`: the normal `n` is the line's left normal
    /// and the white stripe spans offsets `[−w/2, w/2)` from the line.
    #[must_use]
    pub fn stripes(home: Point, hottest: Point, width: f64) -> Stripes {
        let u = hottest - home;
        let u = if u.norm() > 0.0 {
            u / u.norm()
        } else {
            Vector::new(1.0, 0.0)
        };
        let n = Vector::new(-u.y, u.x);
        Stripes {
            direction: n.y.atan2(n.x),
            width,
            phase: n.dot(&home.coords) - 0.5 * width,
        }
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
        inputs.stripes = self
            .bits
            .iter()
            .map(|(id, white)| {
                (
                    *id,
                    (*white, self.home_clique.contains(id), self.hottest == *id),
                )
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
