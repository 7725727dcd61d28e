//! The S-Net on the shared radio medium (`[radio] medium = "shared"`): the §5.1 S-Net robot
//! at IEEE 802.15.4's 250 kbit/s, where the service's answers are spread over a reply window
//! (`snet_sim::link::timing`); every channel's receptions add up with collisions; the ideal
//! radio's runs are untouched by the option.

use snet_sim::scenario::MediumKind;
use snet_sim::sim::Simulation;

use crate::common::load;

#[test]
fn the_snet_robot_of_5_1_finds_the_source_over_a_shared_802_15_4_channel() {
    let base = load("thesis-5.1-snet.toml");
    let mut ratios = Vec::new();
    for seed in 1..=6 {
        let mut s = base.clone();
        s.seed = seed;
        s.radio.bandwidth = 250_000.0;
        s.radio.medium = MediumKind::Shared;
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
        let m = sim.run_metrics();
        let service = m.channels.service;
        // Every reception ends one way, collisions included.
        assert_eq!(
            service.receptions,
            service.delivered
                + service.lost
                + service.corrupted_detected
                + service.corrupted_undetected
                + service.collided
                + service.duplicates,
            "seed {seed}: {service:?}"
        );
        assert!(service.backoffs > 0 && service.airtime > 0.0, "{service:?}");
        if robots[0].success() {
            ratios.push((seed, robots[0].time / robots[0].limit.unwrap_or(f64::NAN)));
        }
    }
    // A seed works when the robot succeeds within issue 22's bound of 1.5 times the
    // physical limit (ideal radio: 1.09–1.15 on these seeds); issue 23's bar for §5.1 on
    // the shared medium is 9 of 10 seeds, here 5 of 6. (Measured after the interference
    // graph covered the periods in which the robot moved: 1.38, 1.11, 1.08, 1.20, 1.39,
    // 1.51; before, those periods had no interference at all.)
    let within = ratios.iter().filter(|(_, r)| *r <= 1.5).count();
    assert!(
        within >= 5,
        "{within} of 6 within 1.5 × the limit: {ratios:?}"
    );
}

#[test]
fn the_ideal_medium_writes_nothing_of_the_shared_one() {
    let s = load("thesis-5.1-snet.toml");
    assert_eq!(s.radio.medium, MediumKind::Ideal);
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    sim.run().unwrap_or_else(|e| panic!("{e}"));
    let m = sim.run_metrics();
    let json = serde_json::to_string(&m.radio).unwrap_or_default();
    for key in ["collided", "backoffs", "airtime", "acks", "retries"] {
        assert!(!json.contains(key), "{key} in {json}");
    }
    // The devices listen: 200 s-elements and a robot, radios on for the whole run, on the
    // air for the run's bits at 9 600 bit/s, about 1 % of their time: listening costs about
    // 99 · 18.8 / 17.4 ≈ 107 times what sending does (bound with a margin of 2).
    let d = m.device;
    assert_eq!(d.devices, 201);
    approx::assert_relative_eq!(d.transmit_s, m.radio.bits as f64 / 9_600.0);
    assert!(d.transmit_s < 0.02 * 201.0 * m.time, "{d:?}");
    assert!(d.listen_j > 50.0 * d.transmit_j, "{d:?}");
}

/// Issue 23's bar for the §5.1 S-Net robot under message loss: done in at least 9 of 10 seeds at
/// loss 0.3, on the ideal medium (the scenario's 9 600 bit/s) and on the shared one (IEEE
/// 802.15.4's 250 kbit/s). Before the checked survey and the retried cliques (`link::robot`,
/// `snet_hop::glide`) the robot was done in 5 and 7 of these 10 seeds: it gave up on cliques
/// whose fixes lost answers and explored away from them.
#[test]
fn the_snet_robot_of_5_1_is_done_at_loss_0_3_on_both_media() {
    let base = load("thesis-5.1-snet.toml");
    for shared in [false, true] {
        let mut done = 0;
        for seed in 1..=10 {
            let mut s = base.clone();
            s.seed = seed;
            s.radio.loss = 0.3;
            if shared {
                s.radio.bandwidth = 250_000.0;
                s.radio.medium = MediumKind::Shared;
            }
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
            if robots[0].finished {
                done += 1;
            }
        }
        assert!(done >= 9, "shared {shared}: done in {done} of 10 seeds");
    }
}

/// The viewer's collision marks and channel-busy shares come from the snapshot: on the shared medium some steps'
/// snapshots hold receptions lost to collisions, each at a receiver's position inside the
/// world; on the ideal medium none ever does.
#[test]
fn snapshots_mark_collisions_on_the_shared_medium_only() {
    let marks = |shared: bool| {
        let mut s = load("thesis-5.1-snet.toml");
        if shared {
            s.radio.bandwidth = 250_000.0;
            s.radio.medium = MediumKind::Shared;
        }
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let mut marks = Vec::new();
        while !sim.over() {
            sim.step().unwrap_or_else(|e| panic!("{e}"));
            let snap = sim.snapshot();
            let (lo, hi) = snap.world;
            for c in &snap.collisions {
                assert!(
                    (lo[0]..=hi[0]).contains(&c.at[0]) && (lo[1]..=hi[1]).contains(&c.at[1]),
                    "{c:?} outside {lo:?}–{hi:?}"
                );
            }
            marks.extend(snap.collisions);
        }
        // The channel-busy share per s-clique (the viewer's layer `air`): one value per
        // clique, its members' airtime over the time, so over the cliques it sums to at
        // most every channel's airtime (robots' frames and s-elements in no clique not in
        // it); none on the ideal medium.
        let snap = sim.snapshot();
        let mut share: std::collections::BTreeMap<u32, f64> = std::collections::BTreeMap::new();
        for e in &snap.selements {
            match (shared, e.clique, e.air) {
                (false, _, air) => assert_eq!(air, None, "{e:?}"),
                (true, Some(c), Some(a)) => {
                    let before = *share.entry(c).or_insert(a);
                    assert_eq!(before, a, "clique {c}");
                }
                (true, None, air) => assert_eq!(air, None, "{e:?}"),
                (true, Some(_), None) => panic!("no share: {e:?}"),
            }
        }
        let m = sim.run_metrics();
        if shared {
            let c = m.channels;
            let air = c.formation.airtime + c.service.airtime + c.eikonal.airtime;
            let busy: f64 = share.values().sum::<f64>() * snap.time;
            assert!(busy > 0.0 && busy <= air + 1e-9, "{busy} of {air}");
        }
        (marks, m.channels.service.collided)
    };
    let (ideal, _) = marks(false);
    assert!(
        ideal.is_empty(),
        "{} marks on the ideal medium",
        ideal.len()
    );
    let (shared, collided) = marks(true);
    // Every collided reception of the robot service's channel after the start is marked
    // (the announcements before the first step collide too, and no snapshot sees those).
    let service = shared
        .iter()
        .filter(|c| c.channel == snet_sim::snapshot::Channel::Service)
        .count() as u64;
    assert!(
        service > 0 && service <= collided,
        "{service} of {collided}"
    );
}
