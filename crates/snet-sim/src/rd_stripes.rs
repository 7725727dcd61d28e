//! §5.3's stripes grown by reaction–diffusion over the radio (`[stripes] method = "rd"`,
//! the thesis's option (a), §3.2): every s-element runs snet-core's RD node program
//! ([`snet_core::rd::RdNode`], eq. 3.25 with Thomas kinetics) on its own radio channel (a
//! layer of the one node-program driver, [`NodeNet`]), broadcasting its `(u, v)` every
//! period (snet extension "morphogens", X1001101) and integrating one Euler step with what
//! it heard; its bit is `u > u₀` (the homogeneous steady state), white above.
//!
//! **Orientation.** Decision: a spatially periodic forcing that the Turing instability
//! locks onto (Dolnik, Berenstein, Zhabotinsky and Epstein, Phys. Rev. Lett. 87, 238301,
//! 2001: a forcing near the fastest-growing wavelength fixes the stripes' wavelength and
//! orientation). Each s-element adds `f_u = γ·κ·u₀·cos(2π·s/(2w))` to its activator, `s` its
//! offset from the Home → hottest line that the flood of extremes found ([`crate::home_net`];
//! the offset in the world frame, as the analytic stripes use it, [`crate::stripes`]), `w`
//! the stripe width, `κ` = [`FORCING`]. The pattern starts at the homogeneous steady state:
//! everything it becomes grows from the instability under that forcing.
//!
//! **Scale.** The Laplacian has uniform weights `1/R²` over the measured neighbours within
//! the broadcast range `R` (line of sight), so on a uniform layout of density `ρ` it is
//! `D_eff·∇²` with `D_eff = ρπR²/8` (the second moment of the disc: `ρ·(π/2)·∫₀ᴿ r³/R² dr`),
//! and `ρπR²` is estimated by the s-elements' mean neighbour count. With Thomas's
//! fastest-growing wavelength `λ₀` at `γ = 1` (continuum, [`Thomas::turing`]), `γ = D_eff·
//! (λ₀/(2w))²` puts that wavelength at one white and one black stripe, `2w`. The step is
//! 0.9 of the explicit-Euler bound ([`snet_core::rd::GraphSolver::stability_limit`]).
//!
//! **Stable.** The layer runs until no s-element's bit has changed for [`STABLE_PERIODS`]
//! periods (or [`MAX_PERIODS`]) before the robots start, like the flood of extremes.

use crate::node_net::{Heard, NodeNet, NodeProgram};
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use snet_core::ids::SElementId;
use snet_core::math::{Point, Vector};
use snet_core::protocol::{Message, Reading, SElementCommand};
use snet_core::rd::{GraphSolver, RdError, RdNode, Thomas};
use std::collections::BTreeMap;

/// The forcing's relative amplitude `κ` (of `γ·u₀` per unit time).
pub const FORCING: f64 = 0.5;
/// Periods without any bit change after which the pattern counts as stable.
pub const STABLE_PERIODS: u64 = 100;
/// The most periods the layer runs.
pub const MAX_PERIODS: u64 = 5_000;

/// One s-element's side: snet-core's RD node, the Euler step, and when its bit last changed.
pub struct MorphogenNode {
    /// The node program.
    pub node: RdNode,
    params: Thomas,
    dt: f64,
    u0: f64,
    white: bool,
    changed: u64,
}

impl MorphogenNode {
    /// Its bit: white when the activator is above the homogeneous steady state.
    #[must_use]
    pub fn white(&self) -> bool {
        self.white
    }
}

impl NodeProgram for MorphogenNode {
    const DILATE_ON_SHARED: bool = true;

    fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
        // One step with what the previous period brought (none before the first).
        if now > 0 {
            self.node.on_tick(&self.params, self.dt);
        }
        let white = self.node.u > self.u0;
        if white != self.white {
            self.white = white;
            self.changed = now;
        }
        Some(Message::SElement {
            new: true,
            sender: me,
            command: SElementCommand::Morphogens {
                u: Reading::saturating(self.node.u),
                v: Reading::saturating(self.node.v),
            },
        })
    }

    fn on_receive(&mut self, message: &Message, heard: Heard) {
        if let Message::SElement {
            command: SElementCommand::Morphogens { u, v },
            ..
        } = message
        {
            self.node.on_message(heard.from, (u.value(), v.value()));
        }
    }

    fn is_quiet(&self, now: u64) -> bool {
        now.saturating_sub(self.changed) >= STABLE_PERIODS
    }
}

/// The stripes' network of one run.
pub type RdNet = NodeNet<MorphogenNode>;

/// What the growth needs beside the layout: the line, the width and the radio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Growth {
    /// Home's position, m.
    pub home: Point,
    /// The hottest s-element's position, m.
    pub hottest: Point,
    /// Stripe width, m.
    pub width: f64,
    /// Broadcast range `R`, m (the Laplacian's neighbours and weights).
    pub range: f64,
}

/// The grown pattern: each s-element's bit and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Grown {
    /// Each s-element's bit: `true` white.
    pub bits: BTreeMap<SElementId, bool>,
    /// Periods run.
    pub periods: u64,
    /// No bit changed for [`STABLE_PERIODS`] periods at the end.
    pub stable: bool,
    /// The radio counters (messages, bits, energy).
    pub radio: crate::radio::RadioCounters,
    /// The Thomas scale `γ` used.
    pub gamma: f64,
    /// Everything the growth depended on ([`grow`]'s `reuse`).
    pub inputs: GrowthInputs,
}

/// Every input of one growth: the layout and its neighbour lists, the line, the radio, the
/// streams' seed and the energy per bit. Two growths with equal inputs grow the same bits with
/// the same counters (the growth is deterministic), so one may stand for the other
/// ([`grow`]'s `reuse`). Joules compare as numbers (`NaN` never reuses).
#[derive(Clone, Debug, PartialEq)]
pub struct GrowthInputs {
    /// The s-elements, their positions and neighbour lists, by ID.
    pub layout: Vec<(SElementId, Point, Vec<SElementId>)>,
    /// The line, width and range.
    pub growth: Growth,
    /// The radio.
    pub spec: RadioSpec,
    /// The streams' seed.
    pub seed: u64,
    /// Joules per bit.
    pub joules: f64,
}

/// Grows the stripes on the s-elements at `positions` with their measured `neighbours`
/// (line of sight), on a radio with `spec`, streams of `seed`, `joules` per bit — or copies
/// `reuse` when it was grown from the same inputs ([`GrowthInputs`]): the same bits and
/// counters without running the growth again (§5.3's grid grows each layout's stripes once,
/// not once per cell).
pub fn grow(
    positions: &BTreeMap<SElementId, Point>,
    neighbours: impl Fn(SElementId) -> Vec<SElementId>,
    g: Growth,
    spec: RadioSpec,
    seed: u64,
    joules: f64,
    reuse: Option<&Grown>,
) -> Result<Grown, RdError> {
    let layout: Vec<(SElementId, Point, Vec<SElementId>)> = positions
        .iter()
        .map(|(&id, &p)| (id, p, neighbours(id)))
        .collect();
    let inputs = GrowthInputs {
        layout,
        growth: g,
        spec,
        seed,
        joules,
    };
    if let Some(r) = reuse.filter(|r| r.inputs == inputs) {
        return Ok(r.clone());
    }
    let ids: Vec<SElementId> = positions.keys().copied().collect();
    let index = |id: SElementId| ids.binary_search(&id).ok();
    // Uniform weights: every neighbour at "distance" R.
    let lists: Vec<Vec<(usize, f64)>> = inputs
        .layout
        .iter()
        .map(|(_, _, list)| {
            list.iter()
                .copied()
                .filter_map(index)
                .map(|j| (j, g.range))
                .collect()
        })
        .collect();
    let degree = lists.iter().map(Vec::len).sum::<usize>() as f64 / ids.len().max(1) as f64;
    let d_eff = degree / 8.0;
    let lambda0 = Thomas::MURRAY
        .turing()?
        .fastest_wavelength()
        .unwrap_or(2.0 * g.width);
    let gamma = (d_eff * (lambda0 / (2.0 * g.width)).powi(2)).max(f64::MIN_POSITIVE);
    let params = Thomas::MURRAY.with_gamma(gamma)?;
    let (u0, _) = params.steady_state()?;
    let solver = GraphSolver::new(params, &lists)?;
    let dt = 0.9 * solver.stability_limit();
    let along = g.hottest - g.home;
    let along = if along.norm() > 0.0 {
        along / along.norm()
    } else {
        Vector::new(1.0, 0.0)
    };
    let normal = Vector::new(-along.y, along.x);
    let k = std::f64::consts::TAU / (2.0 * g.width);
    let nodes = solver
        .nodes()
        .into_iter()
        .zip(positions)
        .map(|(mut node, (id, p))| {
            let s = (p - g.home).dot(&normal);
            node.set_forcing(gamma * FORCING * u0 * (k * s).cos(), 0.0);
            let program = MorphogenNode {
                node,
                params,
                dt: if dt.is_finite() { dt } else { 0.0 },
                u0,
                white: false,
                changed: 0,
            };
            (*id, *p, program)
        })
        .collect();
    let mut net =
        RdNet::from_nodes(nodes, spec, seed, Purpose::RdRadio).with_energy_per_bit(joules);
    let mut stable = false;
    // In program periods (dilated on the shared medium, `crate::node_net::Dilation`).
    while net.program_periods() < MAX_PERIODS {
        net.run_period();
        let now = net.program_periods();
        if now > STABLE_PERIODS && net.nodes().iter().all(|n| n.is_quiet(now)) {
            stable = true;
            break;
        }
    }
    Ok(Grown {
        bits: net.programs_by_id().map(|(id, n)| (id, n.white)).collect(),
        periods: net.periods(),
        stable,
        radio: net.radio().totals(),
        gamma,
        inputs,
    })
}

/// The widths of the complete stripes of `bits` across the line `home → hottest`: the
/// s-elements binned by their offset from the line (bins `bin` m wide), each bin white when
/// most of its s-elements are; a stripe is a run of bins of one colour between two changes
/// (the runs cut by the layout's edge are left out), its width the run's length.
#[must_use]
pub fn stripe_widths(
    positions: &BTreeMap<SElementId, Point>,
    bits: &BTreeMap<SElementId, bool>,
    home: Point,
    hottest: Point,
    bin: f64,
) -> Vec<(bool, f64)> {
    let Some((_, normal, _)) = line_frame(home, hottest).filter(|_| bin > 0.0) else {
        return Vec::new();
    };
    let mut bins: BTreeMap<i64, (u32, u32)> = BTreeMap::new();
    for (id, p) in positions {
        if let Some(&white) = bits.get(id) {
            let b = ((p - home).dot(&normal) / bin).floor() as i64;
            let e = bins.entry(b).or_default();
            if white {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    // Runs of one colour over consecutive non-empty bins; an empty or tied bin splits nothing.
    let mut runs: Vec<(bool, i64, i64)> = Vec::new();
    for (&b, &(w, k)) in &bins {
        if w == k {
            continue;
        }
        let white = w > k;
        match runs.last_mut() {
            Some(r) if r.0 == white => r.2 = b,
            _ => runs.push((white, b, b)),
        }
    }
    if runs.len() < 3 {
        return Vec::new();
    }
    runs[1..runs.len() - 1]
        .iter()
        .map(|&(white, a, b)| (white, (b - a + 1) as f64 * bin))
        .collect()
}

/// The share of the s-elements within `half` m of the segment `home → hottest` that are
/// white (1 when none is that near).
#[must_use]
pub fn line_share(
    positions: &BTreeMap<SElementId, Point>,
    bits: &BTreeMap<SElementId, bool>,
    home: Point,
    hottest: Point,
    half: f64,
) -> f64 {
    let Some((along, normal, length)) = line_frame(home, hottest) else {
        return 1.0;
    };
    let (mut near, mut white) = (0u32, 0u32);
    for (id, p) in positions {
        let q = p - home;
        let a = q.dot(&along);
        if (0.0..=length).contains(&a) && q.dot(&normal).abs() <= half {
            near += 1;
            white += u32::from(bits.get(id).copied().unwrap_or(false));
        }
    }
    if near == 0 {
        1.0
    } else {
        f64::from(white) / f64::from(near)
    }
}

/// The unit vector along `home → hottest`, its left normal and the segment's length; `None`
/// when the two points coincide.
fn line_frame(home: Point, hottest: Point) -> Option<(Vector, Vector, f64)> {
    let along = hottest - home;
    let length = along.norm();
    (length > 0.0).then(|| {
        let u = along / length;
        (u, Vector::new(-u.y, u.x), length)
    })
}
