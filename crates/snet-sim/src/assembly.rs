//! The S-Net of a run, assembled from its scenario: the reference S-Net ([`SNetView`], built
//! in [`crate::view`]), the in-loop formation ([`FormationNet`]), the distributed Eikonal and
//! the robot service channel ([`ServiceNet`]), and the one event that advances them
//! ([`SNetLayer::run_until`]).

use crate::eikonal_net::EikonalNet;
use crate::error::SimError;
use crate::layers::Layer;
use crate::link::ServiceNet;
use crate::net_layer::{NetLayer, ServiceInputs};
use crate::programs::FormationNet;
use crate::scenario::{RadioSpec, Scenario};
use crate::snapshot::Channel;
use crate::stripes::StripePattern;
pub use crate::stripes::home_point;
use crate::view::snet_view;
pub use crate::view::{SNetView, selement_positions};
use snet_core::field::SourceField;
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

/// The service channel over `view`'s s-elements serving `inputs` (the reference S-Net's,
/// then each layer's, [`NetLayer::serve`]), started with the robots at `robots`.
fn service_net(
    view: &SNetView,
    inputs: &ServiceInputs,
    robots: &[Point],
    spec: ServiceSpec,
) -> ServiceNet {
    let services = view
        .positions
        .iter()
        .map(|(id, p)| {
            let value = inputs.values.get(id).copied().unwrap_or(f64::NEG_INFINITY);
            let mut svc = crate::link::SElementService::new(
                *id,
                value,
                inputs.frames.get(id).cloned(),
                view.range,
            );
            if let Some(&st) = inputs.stripes.get(id) {
                svc = svc.with_stripe(st);
            }
            (svc, *p)
        })
        .collect();
    let mut net = ServiceNet::new(robots, services, spec.radio, spec.ranging_sigma, spec.seed)
        .with_energy_per_bit(spec.energy_per_bit);
    net.start(robots);
    net
}

/// The s-element side of a run: the reference S-Net, the layers its robots ask for (each a
/// [`NetLayer`], walked in one order: formation, Eikonal, stripes) and the robot service
/// channel, advanced by one `RunSElements` event per step.
pub struct SNetLayer {
    /// The reference S-Net (built when a behaviour uses the service or the stripes).
    view: Option<Rc<SNetView>>,
    /// S-clique formation over the radio, when the scenario runs it in the loop.
    formation: Option<FormationNet>,
    /// The distributed Eikonal from the `[path]` target, on a constrained-path run.
    eikonal: Option<EikonalNet>,
    /// Home and the stripe pattern, on a `[stripes]` run.
    stripes: Option<StripePattern>,
    /// Some behaviour uses the service channel.
    serve: bool,
    /// The robot service channel.
    service: Option<ServiceNet>,
    spec: ServiceSpec,
    service_periods: u64,
    period: f64,
    /// The threads the layers and the service channel run on ([`Self::set_threads`]).
    threads: crate::threads::Threads,
}

impl SNetLayer {
    /// The S-Net side of `s` for robots that use `layers` ([`crate::layers`]): the reference
    /// S-Net ([`crate::view`]) when they use the service or the stripes, Home and the stripes
    /// ([`crate::stripes`]) when they use them, the distributed Eikonal from `[path]` (for
    /// robots of `path_speed`) when they use it, and the in-loop formation when the scenario
    /// runs it; reaction–diffusion stripes are taken from `reuse` when it was grown from the
    /// same inputs ([`crate::rd_stripes::grow`]). Built before the world and the
    /// robots; the service channel opens at [`Self::start`].
    pub fn build(
        s: &Scenario,
        field: &SourceField,
        layers: &BTreeSet<Layer>,
        path_speed: Option<f64>,
        reuse: Option<&crate::rd_stripes::Grown>,
    ) -> Result<Self, SimError> {
        let wants_view = layers.contains(&Layer::Service) || layers.contains(&Layer::Stripes);
        let view = if wants_view {
            Some(Rc::new(snet_view(s, field).ok_or(SimError::NoLayout)?))
        } else {
            None
        };
        let stripes = match &view {
            Some(v) if layers.contains(&Layer::Stripes) => {
                StripePattern::build_reusing(s, v, reuse)?
            }
            _ => None,
        };
        let eikonal = match (&view, path_speed, layers.contains(&Layer::Eikonal)) {
            (Some(v), Some(speed), true) => EikonalNet::of(s, v, speed)?,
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
            view,
            formation,
            eikonal,
            stripes,
            serve: layers.contains(&Layer::Service),
            service: None,
            spec,
            service_periods: 0,
            period: s.radio.period,
            threads: crate::threads::Threads::default(),
        })
    }

    /// The layers of the run, in their one order: formation, Eikonal, stripes.
    pub fn layers(&self) -> impl Iterator<Item = &dyn NetLayer> + '_ {
        let formation = self.formation.as_ref().map(|l| l as &dyn NetLayer);
        let eikonal = self.eikonal.as_ref().map(|l| l as &dyn NetLayer);
        let stripes = self.stripes.as_ref().map(|l| l as &dyn NetLayer);
        formation.into_iter().chain(eikonal).chain(stripes)
    }

    fn layers_mut(&mut self) -> impl Iterator<Item = &mut dyn NetLayer> + '_ {
        let formation = self.formation.as_mut().map(|l| l as &mut dyn NetLayer);
        let eikonal = self.eikonal.as_mut().map(|l| l as &mut dyn NetLayer);
        let stripes = self.stripes.as_mut().map(|l| l as &mut dyn NetLayer);
        formation.into_iter().chain(eikonal).chain(stripes)
    }

    /// The radio counters of the whole S-Net side so far: formation's, the service
    /// channel's, the Eikonal's, the stripes' (the order the totals were always added in,
    /// which fixes the energy sums to the bit).
    #[must_use]
    pub fn totals(&self) -> crate::radio::RadioCounters {
        let c = self.channel_totals();
        let mut t = crate::radio::RadioCounters::default();
        // (Without formation its zeros come first: adding 0.0 leaves each sum's bits.)
        for r in [&c.formation, &c.service, &c.eikonal, &c.stripes] {
            t.add(r);
        }
        t
    }

    /// Each S-Net channel's counters over the run (the crew's is not the S-Net's: zero).
    #[must_use]
    pub fn channel_totals(&self) -> crate::metrics::ChannelTotals {
        let of = |l: Option<&dyn NetLayer>| l.map(NetLayer::totals).unwrap_or_default();
        crate::metrics::ChannelTotals {
            formation: of(self.formation.as_ref().map(|l| l as &dyn NetLayer)),
            service: self
                .service
                .as_ref()
                .map(|n| n.radio().totals())
                .unwrap_or_default(),
            eikonal: of(self.eikonal.as_ref().map(|l| l as &dyn NetLayer)),
            stripes: of(self.stripes.as_ref().map(|l| l as &dyn NetLayer)),
            crew: crate::radio::RadioCounters::default(),
        }
    }

    /// S-elements with a radio on in the run: those of the reference S-Net, or of in-loop
    /// formation (0 on a run without S-Net layers).
    #[must_use]
    pub fn selement_count(&self) -> usize {
        match (&self.view, &self.formation) {
            (Some(v), _) => v.positions.len(),
            (None, Some(f)) => f.selements().len(),
            (None, None) => 0,
        }
    }

    /// The radio channels of the S-Net side with their channel: each layer's that keeps one
    /// during the run, and the service channel once open (formation, service, Eikonal).
    pub fn channels(&self) -> Vec<(Channel, &crate::radio::Radio)> {
        let mut out: Vec<(Channel, &crate::radio::Radio)> = self
            .layers()
            .filter_map(|l| Some((l.channel()?, l.radio()?)))
            .collect();
        if let Some(n) = &self.service {
            let at = usize::from(self.formation.is_some());
            out.insert(at, (Channel::Service, n.radio()));
        }
        out
    }

    /// Home and the stripe pattern of the run, when it has them.
    #[must_use]
    pub fn stripes(&self) -> Option<&StripePattern> {
        self.stripes.as_ref()
    }

    /// What the service serves: the reference S-Net's readings and frames, then each layer's
    /// part in order.
    fn inputs(&self, view: &SNetView) -> ServiceInputs {
        let mut inputs = ServiceInputs {
            values: view.readings.clone(),
            frames: view
                .cliques
                .cliques()
                .iter()
                .filter_map(|c| Some((c.origin, c.frame.clone()?)))
                .collect(),
            stripes: BTreeMap::new(),
        };
        for l in self.layers() {
            l.serve(&mut inputs);
        }
        inputs
    }

    /// Opens the service channel with the robots at `robots`, unless a layer has yet to
    /// settle (then [`Self::run_until`] opens it once they all have, from their results).
    pub fn start(&mut self, robots: &[Point]) {
        self.open_service(robots);
    }

    fn open_service(&mut self, robots: &[Point]) {
        let Some(view) = &self.view else {
            return;
        };
        if !self.serve || self.service.is_some() || !self.layers().all(|l| l.settled()) {
            return;
        }
        let inputs = self.inputs(view);
        let mut net = service_net(view, &inputs, robots, self.spec);
        net.set_threads(&self.threads);
        self.service = Some(net);
        self.service_periods = self.layers().map(|l| l.periods()).max().unwrap_or(0);
    }

    /// The layer has something to run each step.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.view.is_some() || self.layers().next().is_some()
    }

    /// Runs the layers' later periods and the service channel's on `threads`.
    pub fn set_threads(&mut self, threads: &crate::threads::Threads) {
        for l in self.layers_mut() {
            l.set_threads(threads);
        }
        if let Some(net) = &mut self.service {
            net.set_threads(threads);
        }
        self.threads = threads.clone();
    }

    /// Runs every radio period that starts before `end` (s): each layer's, then the service
    /// channel's with the robots at `robots`.
    pub fn run_until(&mut self, end: f64, robots: &[Point]) {
        let period = self.period;
        for l in self.layers_mut() {
            l.run_until(end, period);
        }
        self.open_service(robots);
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
    pub fn eikonal(&self) -> Option<&EikonalNet> {
        self.eikonal.as_ref()
    }

    /// The S-Net the robots use.
    #[must_use]
    pub fn view(&self) -> Option<&SNetView> {
        self.view.as_deref()
    }
}
