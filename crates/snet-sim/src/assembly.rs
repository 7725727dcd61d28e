//! The S-Net of a run, assembled from its scenario: the reference S-Net ([`SNetView`], built
//! in [`crate::view`]), the in-loop formation ([`FormationNet`]), the distributed Eikonal and
//! the robot service channel ([`ServiceNet`]), and the one event that advances them
//! ([`SNetLayer::run_until`]).

use crate::error::SimError;
use crate::layers::Layer;
use crate::link::ServiceNet;
use crate::programs::FormationNet;
use crate::scenario::{RadioSpec, Scenario};
use crate::view::snet_view;
pub use crate::view::{SNetView, home_point, selement_positions};
use snet_core::clique::CliqueFrame;
use snet_core::field::SourceField;
use snet_core::ids::SElementId;
use snet_core::math::Point;
use std::collections::{BTreeMap, BTreeSet};
use std::rc::Rc;

/// What the service channel needs of the scenario.
#[derive(Clone, Copy)]
struct ServiceSpec {
    radio: RadioSpec,
    ranging_sigma: f64,
    seed: u64,
    energy_per_bit: f64,
}

/// The service channel over `view`'s s-elements serving `values` (their readings, or `−T`
/// on a constrained-path run), origins with `frames` (by origin), started with the robots at
/// `robots`.
fn service_net(
    view: &SNetView,
    values: &BTreeMap<SElementId, f64>,
    frames: &BTreeMap<SElementId, CliqueFrame>,
    robots: &[Point],
    spec: ServiceSpec,
) -> ServiceNet {
    // Home's s-clique, on a `[stripes]` run.
    let home: BTreeSet<SElementId> = view
        .stripes
        .as_ref()
        .and_then(|st| {
            let c = view
                .cliques
                .cliques()
                .iter()
                .find(|c| c.origin == st.home)?;
            Some(c.members.iter().copied().chain([st.home]).collect())
        })
        .unwrap_or_default();
    let services = view
        .positions
        .iter()
        .map(|(id, p)| {
            let value = values.get(id).copied().unwrap_or(f64::NEG_INFINITY);
            let mut svc =
                crate::link::SElementService::new(*id, value, frames.get(id).cloned(), view.range);
            if let Some(st) = view.stripes.as_ref()
                && let Some(white) = st.bits.get(id)
            {
                svc = svc.with_stripe(*white, home.contains(id), st.hottest == *id);
            }
            (svc, *p)
        })
        .collect();
    let mut net = ServiceNet::new(robots, services, spec.radio, spec.ranging_sigma, spec.seed)
        .with_energy_per_bit(spec.energy_per_bit);
    net.start(robots);
    net
}

/// The s-element side of a run: what of the S-Net it needs, advanced by one `RunSElements`
/// event per step.
pub struct SNetLayer {
    /// S-clique formation over the radio, when the scenario runs it in the loop.
    formation: Option<FormationNet>,
    /// The reference S-Net (built when a behaviour uses the service or the stripes).
    view: Option<Rc<SNetView>>,
    /// Some behaviour uses the service channel.
    serve: bool,
    /// The robot service channel.
    service: Option<ServiceNet>,
    /// The distributed Eikonal from the `[path]` target, on a constrained-path run.
    eikonal: Option<crate::eikonal_net::EikonalNet>,
    spec: ServiceSpec,
    service_periods: u64,
    period: f64,
}

impl SNetLayer {
    /// The S-Net side of `s` for robots that use `layers` ([`crate::layers`]): the reference
    /// S-Net ([`crate::view`], with Home and the stripes on a `[stripes]` run) when they use
    /// the service or the stripes, the distributed Eikonal from `[path]` (for robots of
    /// `path_speed`) when they use it, and the in-loop formation when the scenario runs it.
    /// Built before the world and the robots; the service channel opens at [`Self::start`].
    pub fn build(
        s: &Scenario,
        field: &SourceField,
        layers: &BTreeSet<Layer>,
        path_speed: Option<f64>,
    ) -> Result<Self, SimError> {
        let wants_view = layers.contains(&Layer::Service) || layers.contains(&Layer::Stripes);
        let view = if wants_view {
            Some(Rc::new(snet_view(s, field).ok_or(SimError::NoLayout)?))
        } else {
            None
        };
        let eikonal = match (&view, s.path, path_speed, layers.contains(&Layer::Eikonal)) {
            (Some(v), Some(p), Some(speed), true) => Some(
                crate::eikonal_net::EikonalNet::new(
                    v,
                    &crate::terrain::Terrain::of(s),
                    Point::new(p.target[0], p.target[1]),
                    speed,
                    s.radio,
                    s.seed,
                )?
                .with_energy_per_bit(s.energy.radio_per_bit),
            ),
            _ => None,
        };
        let formation = match &s.selements {
            Some(spec) if spec.form_cliques_in_loop => {
                let positions = selement_positions(s).ok_or(SimError::NoLayout)?;
                Some(
                    FormationNet::new(&positions, s.radio, spec.ranging_sigma, s.seed)
                        .with_energy_per_bit(s.energy.radio_per_bit),
                )
            }
            _ => None,
        };
        let spec = ServiceSpec {
            radio: s.radio,
            ranging_sigma: s.selements.as_ref().map_or(0.0, |e| e.ranging_sigma),
            seed: s.seed,
            energy_per_bit: s.energy.radio_per_bit,
        };
        Ok(Self {
            formation,
            view,
            serve: layers.contains(&Layer::Service),
            service: None,
            eikonal,
            spec,
            service_periods: 0,
            period: s.radio.period,
        })
    }

    /// Home and the stripe pattern of the run, when it has them.
    #[must_use]
    pub fn stripes(&self) -> Option<&crate::stripes::StripePattern> {
        self.view.as_ref().and_then(|v| v.stripes.as_ref())
    }

    /// Opens the service channel with the robots at `robots`, unless it waits for the
    /// in-loop formation or the distributed Eikonal (then [`Self::run_until`] opens it once
    /// they are quiescent, from their results).
    pub fn start(&mut self, robots: &[Point]) {
        if let (true, Some(v), None, None, None) = (
            self.serve,
            &self.view,
            &self.formation,
            &self.eikonal,
            &self.service,
        ) {
            let frames = v
                .cliques
                .cliques()
                .iter()
                .filter_map(|c| Some((c.origin, c.frame.clone()?)))
                .collect();
            self.service = Some(service_net(v, &v.readings, &frames, robots, self.spec));
        }
    }

    /// The layer has something to run each step.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.formation.is_some() || self.view.is_some() || self.eikonal.is_some()
    }

    /// Runs every radio period that starts before `end` (s): the formation's, then the
    /// service channel's with the robots at `robots`.
    pub fn run_until(&mut self, end: f64, robots: &[Point]) {
        if let Some(net) = &mut self.formation {
            while (net.periods() as f64) * self.period < end - 1e-12 {
                net.run_period();
            }
        }
        if let Some(net) = &mut self.eikonal {
            while !net.quiescent() && (net.periods() as f64) * self.period < end - 1e-12 {
                net.run_period();
            }
        }
        let Some(view) = &self.view else {
            return;
        };
        // The service opens once the S-Net's own computations are over: the in-loop
        // formation and the distributed Eikonal, where the run has them.
        let formed = self.formation.as_ref().is_none_or(FormationNet::quiescent);
        let solved = self
            .eikonal
            .as_ref()
            .is_none_or(crate::eikonal_net::EikonalNet::quiescent);
        if self.serve && self.service.is_none() && formed && solved {
            let frames = match &self.formation {
                Some(f) => f
                    .programs()
                    .iter()
                    .filter_map(|p| Some((p.id(), p.frame()?)))
                    .collect(),
                None => view
                    .cliques
                    .cliques()
                    .iter()
                    .filter_map(|c| Some((c.origin, c.frame.clone()?)))
                    .collect(),
            };
            let values = match &self.eikonal {
                Some(e) => e.values().map(|(id, t)| (id, -t)).collect(),
                None => view.readings.clone(),
            };
            self.service = Some(service_net(view, &values, &frames, robots, self.spec));
            self.service_periods = self
                .formation
                .as_ref()
                .map_or(0, FormationNet::periods)
                .max(self.eikonal.as_ref().map_or(0, |e| e.periods()));
        }
        if let Some(net) = &mut self.service {
            while (self.service_periods as f64) * self.period < end - 1e-12 {
                net.run_period(robots);
                self.service_periods += 1;
            }
        }
    }

    /// The in-loop formation, if the scenario runs it.
    #[must_use]
    pub fn formation(&self) -> Option<&FormationNet> {
        self.formation.as_ref()
    }

    /// The service channel, once open.
    #[must_use]
    pub fn service(&self) -> Option<&ServiceNet> {
        self.service.as_ref()
    }

    /// The S-Net view and robot `i`'s service link, borrowed together.
    pub fn view_and_link(
        &mut self,
        i: usize,
    ) -> (Option<&SNetView>, Option<&mut crate::link::RobotLink>) {
        (
            self.view.as_deref(),
            self.service.as_mut().and_then(|n| n.link(i)),
        )
    }

    /// The distributed Eikonal, on a constrained-path run.
    #[must_use]
    pub fn eikonal(&self) -> Option<&crate::eikonal_net::EikonalNet> {
        self.eikonal.as_ref()
    }

    /// The S-Net the robots use.
    #[must_use]
    pub fn view(&self) -> Option<&SNetView> {
        self.view.as_deref()
    }
}
