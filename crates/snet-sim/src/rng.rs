//! Per-agent random streams (determinism, `shared/design.md` §4): every agent and purpose gets
//! its own stream ([`AgentRng`]) seeded from a hash of `(run seed, agent, purpose)`, so adding an
//! agent or a draw in one place never shifts the numbers another agent sees.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// The generator of every per-agent stream: PCG-64 MCG, 16 bytes of state (a simulation keeps
/// several streams per robot and touches them every step, so small state matters for large
/// crowds; statistical quality is ample for sensing, radio and layout noise).
pub type AgentRng = Pcg64Mcg;
use snet_core::ids::AgentId;

/// A range measured with additive Gaussian noise of standard deviation `sigma` (m), drawn from
/// the receiver's ranging stream `rng`, kept at least 1 mm: the one ranging model of every
/// channel (formation's node programs, the robot service, the robot-to-robot channel).
pub(crate) fn ranged(distance: f64, sigma: f64, rng: &mut AgentRng) -> f64 {
    use rand::RngExt;
    let z: f64 = rng.sample(rand_distr::StandardNormal);
    (distance + sigma * z).max(1e-3)
}

/// What a stream is used for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Purpose {
    /// Sensor noise.
    Sensing,
    /// Radio loss and bit errors.
    Radio,
    /// Range-measurement noise.
    Ranging,
    /// Random layouts of obstacles.
    Layout,
    /// Random layouts of s-elements.
    SElementLayout,
    /// Odometry noise.
    Odometry,
    /// Loss and bit errors on the robot service channel ([`crate::link`]).
    ServiceRadio,
    /// Loss and bit errors on the robot-to-robot channel ([`crate::crew`]).
    CrewRadio,
    /// Range-measurement noise between robots ([`crate::crew`]).
    CrewRanging,
    /// Loss and bit errors on the distributed Eikonal's channel ([`crate::eikonal_net`]).
    EikonalRadio,
    /// The small random start of a reaction–diffusion pattern (§3.2).
    Pattern,
    /// Loss and bit errors on the flood that finds Home ([`crate::home_net`]).
    HomeRadio,
    /// Loss and bit errors on the reaction–diffusion stripes' channel ([`crate::rd_stripes`]).
    RdRadio,
    /// The robot service's answer and announcement delays on the shared medium
    /// (the link's timing).
    ServiceJitter,
}

/// SplitMix64 finaliser: a bijective 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The stream of `agent` for `purpose` in the run with seed `seed` (`None`: the run itself,
/// e.g. for layouts).
#[must_use]
pub fn stream(seed: u64, agent: Option<AgentId>, purpose: Purpose) -> AgentRng {
    let (kind, id) = match agent {
        None => (0u64, 0u64),
        Some(AgentId::Robot(r)) => (1, u64::from(r.0)),
        Some(AgentId::SElement(s)) => (2, u64::from(s.0)),
    };
    let h = mix(mix(mix(mix(seed) ^ kind) ^ id) ^ purpose as u64);
    AgentRng::seed_from_u64(h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;
    use snet_core::ids::{RobotId, SElementId};

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let r = Some(AgentId::Robot(RobotId(3)));
        let s = Some(AgentId::SElement(SElementId(3)));
        let draw = |mut g: AgentRng| (0..4).map(|_| g.random::<u64>()).collect::<Vec<_>>();
        assert_eq!(
            draw(stream(7, r, Purpose::Sensing)),
            draw(stream(7, r, Purpose::Sensing))
        );
        let all = [
            draw(stream(7, r, Purpose::Sensing)),
            draw(stream(7, r, Purpose::Radio)),
            draw(stream(7, s, Purpose::Sensing)),
            draw(stream(8, r, Purpose::Sensing)),
            draw(stream(7, None, Purpose::Layout)),
        ];
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }
}
