//! One S-Net layer of a running simulation ([`NetLayer`]): what the loop, the snapshot, the
//! metrics and the robot service need of every layer, in one trait, so that a layer lives in
//! one module: its construction, its period, its counters, its part of the
//! [`crate::snapshot::Snapshot`] and what it gives the robot service ([`ServiceInputs`]).
//!
//! [`crate::assembly::SNetLayer`] holds the layers of a run and walks them in one order
//! (formation, Eikonal, stripes) for every purpose; the robot service channel itself
//! ([`crate::link::ServiceNet`]) opens once every layer has [`NetLayer::settled`], from the
//! inputs the layers wrote. Instances: [`crate::programs::FormationNet`] (s-clique
//! formation in the loop), [`crate::eikonal_net::EikonalNet`] (the distributed Eikonal) and
//! [`crate::stripes::StripePattern`] (Home and the stripe pattern).

use crate::radio::{Radio, RadioCounters};
use crate::snapshot::{Channel, SElementSnap};
use snet_core::clique::CliqueFrame;
use snet_core::ids::SElementId;
use std::collections::BTreeMap;

/// What the robot service channel serves, each s-element's: written first from the reference
/// S-Net ([`crate::view`]), then by each layer in turn ([`NetLayer::serve`]).
#[derive(Clone, Debug, Default)]
pub struct ServiceInputs {
    /// The value it answers with: its reading, or `−T` on a constrained-path run.
    pub values: BTreeMap<SElementId, f64>,
    /// Its local frame, when it is an s-clique origin.
    pub frames: BTreeMap<SElementId, CliqueFrame>,
    /// Its part of the stripe pattern on a `[stripes]` run.
    pub stripes: BTreeMap<SElementId, crate::link::StripeState>,
}

/// An S-Net layer as the loop runs it.
pub trait NetLayer {
    /// The channel its messages are shown on, when it runs in the loop over a radio.
    fn channel(&self) -> Option<Channel>;

    /// Its radio channel, when it keeps one during the run.
    fn radio(&self) -> Option<&Radio>;

    /// Its radio counters over the whole run (by default its radio's totals).
    fn totals(&self) -> RadioCounters {
        self.radio().map(Radio::totals).unwrap_or_default()
    }

    /// Runs its radio periods (each `period` s) that start before `end` s.
    fn run_until(&mut self, end: f64, period: f64);

    /// Runs its later periods on `threads` (a layer without periods of its own ignores it).
    fn set_threads(&mut self, threads: &crate::threads::Threads) {
        let _ = threads;
    }

    /// The loop's radio periods it has run (a layer computed before the robots start ran
    /// none of them).
    fn periods(&self) -> u64;

    /// Its computation is over: the robot service may open on its results.
    fn settled(&self) -> bool;

    /// Writes its part of the snapshot into `selements` (sorted by ID).
    fn annotate(&self, selements: &mut [SElementSnap]) {
        let _ = selements;
    }

    /// Writes what it gives the robot service into `inputs`.
    fn serve(&self, inputs: &mut ServiceInputs) {
        let _ = inputs;
    }
}

/// Calls `set` on each s-element of `selements` (sorted by ID) that `values` (sorted by ID)
/// names, in one pass over both.
pub fn for_each_matching<V>(
    selements: &mut [SElementSnap],
    values: impl IntoIterator<Item = (SElementId, V)>,
    mut set: impl FnMut(&mut SElementSnap, V),
) {
    let mut at = 0;
    for (id, v) in values {
        while at < selements.len() && selements[at].id < id.0 {
            at += 1;
        }
        match selements.get_mut(at) {
            Some(e) if e.id == id.0 => set(e, v),
            Some(_) => {}
            None => return,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matching_walks_both_lists_once_and_skips_missing_ids() {
        let mut es: Vec<SElementSnap> = [1u32, 3, 4, 9]
            .iter()
            .map(|&id| SElementSnap {
                id,
                ..SElementSnap::default()
            })
            .collect();
        let values = [0u32, 3, 5, 9, 12].map(|i| (SElementId(i), f64::from(i)));
        for_each_matching(&mut es, values, |e, t| e.arrival = Some(t));
        let got: Vec<Option<f64>> = es.iter().map(|e| e.arrival).collect();
        assert_eq!(got, [None, Some(3.0), None, Some(9.0)]);
    }
}
