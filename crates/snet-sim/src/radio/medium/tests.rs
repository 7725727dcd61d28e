//! The shared medium against closed forms and textbook cases: pure and slotted ALOHA,
//! non-persistent CSMA (Kleinrock–Tobagi), the hidden terminal with and without
//! acknowledgements, and IEEE 802.15.4's backoff windows.

use super::*;
use crate::rng::{Purpose, stream};
use rand::RngExt;

/// Frame time of the closed-form tests, s.
const T: f64 = 1.0;

/// Poisson arrivals of `rate` frames per frame time over `horizon` frame times, each from its
/// own sender (the infinite population of the closed forms); agent `0` only listens.
fn poisson(rate: f64, horizon: f64, seed: u64) -> Vec<Frame> {
    let mut rng = stream(seed, None, Purpose::Radio);
    let mut t = 0.0;
    let mut out = Vec::new();
    loop {
        let u: f64 = rng.random();
        t += -(1.0 - u).ln() * T / rate;
        if t >= horizon * T {
            return out;
        }
        out.push(Frame {
            sender: out.len() + 1,
            ready: t,
            airtime: T,
            to: None,
        });
    }
}

/// Throughput: frames the listener got cleanly, per frame time.
fn throughput(s: &Schedule, graph: &Graph<'_>, horizon: f64) -> f64 {
    let good = received_by(s, graph, 0).iter().filter(|&&ok| ok).count();
    good as f64 * T / (horizon * T)
}

#[test]
fn pure_aloha_matches_g_e_minus_2g() {
    let graph = Graph::everyone();
    let horizon = 100_000.0;
    for (k, g) in [0.1, 0.25, 0.5, 1.0, 1.5, 2.0].into_iter().enumerate() {
        let frames = poisson(g, horizon, 10 + k as u64);
        let mut rng = stream(1, None, Purpose::Radio);
        let s = schedule(&frames, &graph, Access::Aloha, 0.0, None, &mut rng);
        let got = throughput(&s, &graph, horizon);
        let want = g * (-2.0 * g).exp();
        eprintln!("pure ALOHA G {g}: S {got:.4}, G·e^(−2G) {want:.4}");
        assert!((got - want).abs() <= 0.05 * want, "G {g}: {got} vs {want}");
    }
}

#[test]
fn slotted_aloha_matches_g_e_minus_g() {
    let graph = Graph::everyone();
    let horizon = 100_000.0;
    for (k, g) in [0.1, 0.5, 1.0, 2.0].into_iter().enumerate() {
        let frames = poisson(g, horizon, 20 + k as u64);
        let mut rng = stream(1, None, Purpose::Radio);
        let s = schedule(
            &frames,
            &graph,
            Access::Slotted { slot: T },
            0.0,
            None,
            &mut rng,
        );
        let got = throughput(&s, &graph, horizon);
        let want = g * (-g).exp();
        eprintln!("slotted ALOHA G {g}: S {got:.4}, G·e^(−G) {want:.4}");
        assert!((got - want).abs() <= 0.05 * want, "G {g}: {got} vs {want}");
    }
}

#[test]
fn non_persistent_csma_matches_kleinrock_tobagi() {
    let graph = Graph::everyone();
    let horizon = 50_000.0;
    for a in [0.01, 0.1] {
        for (k, rate) in [0.2, 0.5, 1.0, 2.0].into_iter().enumerate() {
            let frames = poisson(rate, horizon, 30 + k as u64);
            let mut rng = stream(2, None, Purpose::Radio);
            // A long mean delay after a busy channel keeps the scheduling points Poisson.
            let access = Access::NonPersistent {
                retry_mean: 20.0 * T,
            };
            let s = schedule(&frames, &graph, access, a * T, None, &mut rng);
            // G: every scheduling point (first tries and tries after a busy channel) per T; the
            // few past the horizon (a mean delay of 20 T in 50 000 T) change it by < 0.1 %.
            let g = s.counters.attempts as f64 / horizon;
            let got = throughput(&s, &graph, horizon);
            let e = (-a * g).exp();
            let want = g * e / (g * (1.0 + 2.0 * a) + e);
            eprintln!("non-persistent CSMA a {a} G {g:.3}: S {got:.4}, Kleinrock–Tobagi {want:.4}");
            assert!(
                (got - want).abs() <= 0.10 * want,
                "a {a} G {g}: {got} vs {want}"
            );
        }
    }
}

/// A — B — C on a line: A and C each reach only B.
fn hidden() -> Graph<'static> {
    Graph::from_lists(&[vec![1], vec![0, 2], vec![1]])
}

/// A and C each send `n` frames of `airtime` to B, Poisson with `rate` frames/s each.
fn to_b(n: usize, rate: f64, airtime: f64, seed: u64) -> Vec<Frame> {
    let mut rng = stream(seed, None, Purpose::Radio);
    let mut out = Vec::new();
    for sender in [0, 2] {
        let mut t = 0.0;
        for _ in 0..n {
            let u: f64 = rng.random();
            t += -(1.0 - u).ln() / rate;
            out.push(Frame {
                sender,
                ready: t,
                airtime,
                to: Some(1),
            });
        }
    }
    out
}

#[test]
fn hidden_terminals_collide_at_b_only_and_acknowledgements_recover_them() {
    let bandwidth = 250_000.0;
    let airtime = 50.0 * 8.0 / bandwidth;
    let csma = Access::CsmaCa(CsmaCa::ieee802154(bandwidth));
    let graph = hidden();
    // Moderate load without acknowledgements: A and C cannot hear each other, so B loses
    // frames; A and C hear only B, which sends nothing: no collision there.
    let frames = to_b(2_000, 0.2 / airtime, airtime, 5);
    let mut rng = stream(3, None, Purpose::Radio);
    let s = schedule(&frames, &graph, csma, 0.0, None, &mut rng);
    let at = |r: usize| {
        let ok = received_by(&s, &graph, r);
        let heard: Vec<usize> = (0..s.transmissions.len())
            .filter(|&k| {
                graph
                    .reaching(r)
                    .contains(&(s.transmissions[k].sender as u32))
            })
            .collect();
        let lost = heard.iter().filter(|&&k| !ok[k]).count();
        (heard.len(), lost)
    };
    let (heard_b, lost_b) = at(1);
    eprintln!("hidden terminals, no acks: B lost {lost_b} of {heard_b}");
    assert_eq!(heard_b, 4_000);
    assert!(lost_b > 100, "B lost only {lost_b} of {heard_b}");
    assert_eq!(at(0), (0, 0));
    assert_eq!(at(2), (0, 0));
    // Low load (each sender on the air 0.5 % of the time) with acknowledgements and retries:
    // B gets ≥ 99 % of the frames. Not 100 %: two frames that collided end together, so
    // their retries start together and, A and C deaf to each other, collide again with
    // P(|k₁ − k₂| ≤ 4) = 52/64 for backoffs k of 0 … 7 periods against a 5-period frame; at
    // 2 % load B got 97.7 %.
    let frames = to_b(4_000, 0.005 / airtime, airtime, 6);
    let mut rng = stream(4, None, Purpose::Radio);
    let acks = Acks::ieee802154(bandwidth);
    let s = schedule(&frames, &graph, csma, 0.0, Some(acks), &mut rng);
    let sent = s.fates.iter().filter(|f| **f == Fate::Sent).count();
    let at_b = received_by(&s, &graph, 1);
    let mut got_frame = vec![false; frames.len()];
    for (k, t) in s.transmissions.iter().enumerate() {
        if !t.ack && at_b[k] {
            got_frame[t.frame] = true;
        }
    }
    let got = got_frame.iter().filter(|&&g| g).count();
    eprintln!(
        "hidden terminals, acks: B got {got} of {}, {sent} acknowledged, {} retries",
        frames.len(),
        s.counters.retries
    );
    assert!(got as f64 >= 0.99 * frames.len() as f64, "{got}");
    assert!(sent as f64 >= 0.99 * frames.len() as f64, "{sent}");
    assert!(s.counters.retries > 0);
    // Without them, at the same low load, fewer get through.
    let mut rng = stream(4, None, Purpose::Radio);
    let plain = schedule(&frames, &graph, csma, 0.0, None, &mut rng);
    let plain_got = received_by(&plain, &graph, 1)
        .iter()
        .filter(|&&ok| ok)
        .count();
    assert!(plain_got < got, "{plain_got} vs {got}");
}

#[test]
fn csma_ca_backoffs_are_uniform_in_the_standard_windows() {
    let bandwidth = 250_000.0;
    let c = CsmaCa::ieee802154(bandwidth);
    // Symbol time 4 / bandwidth: 16 µs at 250 kbit/s; a unit backoff period 320 µs.
    assert!((c.backoff_period - 320e-6).abs() < 1e-12);
    assert!((c.cca - 128e-6).abs() < 1e-12);
    let graph = Graph::from_lists(&[vec![]]);
    // A lone sender on an idle channel: it sends k·backoff + CCA + turnaround after ready,
    // k uniform in 0 … 2^macMinBE − 1 = 0 … 7.
    let frames: Vec<Frame> = (0..8_000)
        .map(|i| Frame {
            sender: 0,
            ready: f64::from(i) * 0.1,
            airtime: 1e-3,
            to: None,
        })
        .collect();
    let mut rng = stream(7, None, Purpose::Radio);
    let s = schedule(&frames, &graph, Access::CsmaCa(c), 0.0, None, &mut rng);
    let mut counts = [0u32; 8];
    for t in &s.transmissions {
        let k = (t.start - frames[t.frame].ready - c.cca - c.turnaround) / c.backoff_period;
        let r = k.round();
        assert!((k - r).abs() < 1e-6 && (0.0..=7.0).contains(&r), "k = {k}");
        counts[r as usize] += 1;
    }
    // χ² with 7 degrees of freedom: 24.3 is its 0.999 quantile.
    let chi2: f64 = counts
        .iter()
        .map(|&n| (f64::from(n) - 1000.0).powi(2) / 1000.0)
        .sum();
    assert!(chi2 < 24.3, "{counts:?}: χ² {chi2}");
    assert_eq!(s.counters.cca_busy, 0);
    // Against a channel busy throughout (a jammer, agent 1): five assessments, BE 3, 4, 5, 5,
    // 5, then failure; the time to fail lies within the windows' sum.
    let graph = Graph::from_lists(&[vec![1], vec![]]);
    for seed in 0..200 {
        let frames = [
            Frame {
                sender: 1,
                ready: 0.0,
                airtime: 10.0,
                to: None,
            },
            // Ready after the jammer is surely on the air (its backoff ≤ 7 periods + CCA +
            // turnaround = 2.56 ms).
            Frame {
                sender: 0,
                ready: 0.01,
                airtime: 1e-3,
                to: None,
            },
        ];
        let mut rng = stream(seed, None, Purpose::Radio);
        let s = schedule(&frames, &graph, Access::CsmaCa(c), 0.0, None, &mut rng);
        assert_eq!(s.fates[1], Fate::AccessFailed);
        assert_eq!(
            s.counters.backoffs, 6,
            "the jammer's and five of the sender's"
        );
        assert_eq!(s.counters.cca_busy, 5);
        assert_eq!(s.counters.access_failed, 1);
        assert_eq!(s.transmissions.len(), 1);
    }
}

#[test]
fn a_sender_sends_its_frames_one_at_a_time_and_never_hears_itself() {
    let graph = Graph::everyone();
    let frames: Vec<Frame> = (0..5)
        .map(|_| Frame {
            sender: 1,
            ready: 0.0,
            airtime: T,
            to: None,
        })
        .collect();
    let mut rng = stream(1, None, Purpose::Radio);
    let s = schedule(&frames, &graph, Access::Aloha, 0.0, None, &mut rng);
    let starts: Vec<f64> = s.transmissions.iter().map(|t| t.start).collect();
    assert_eq!(starts, [0.0, 1.0, 2.0, 3.0, 4.0]);
    assert!(received_by(&s, &graph, 0).iter().all(|&ok| ok));
    // The sender cannot receive while it sends (half-duplex), even a frame of its own.
    assert!(!received_by(&s, &graph, 1)[0]);
}

proptest::proptest! {
    /// Any seed and any windows: a lone sender's first backoff is a whole number of unit
    /// periods in 0 … 2^macMinBE − 1; against a channel busy throughout it assesses exactly
    /// macMaxCSMABackoffs + 1 times and gives up.
    #[test]
    fn csma_ca_backoff_windows_hold_for_any_parameters(
        seed in proptest::prelude::any::<u64>(),
        min_be in 0u8..=5,
        extra in 0u8..=3,
        max_backoffs in 0u8..=5,
    ) {
        let c = CsmaCa {
            min_be,
            max_be: min_be + extra,
            max_backoffs,
            ..CsmaCa::ieee802154(250_000.0)
        };
        let lone = Graph::from_lists(&[vec![]]);
        let frame = Frame { sender: 0, ready: 0.5, airtime: 1e-3, to: None };
        let mut rng = stream(seed, None, Purpose::Radio);
        let s = schedule(&[frame], &lone, Access::CsmaCa(c), 0.0, None, &mut rng);
        proptest::prop_assert_eq!(s.transmissions.len(), 1);
        let k = (s.transmissions[0].start - 0.5 - c.cca - c.turnaround) / c.backoff_period;
        proptest::prop_assert!((k - k.round()).abs() < 1e-6);
        proptest::prop_assert!(k.round() >= 0.0 && k.round() <= f64::from((1u32 << min_be) - 1));
        let jammed = Graph::from_lists(&[vec![1], vec![]]);
        let frames = [
            Frame { sender: 1, ready: 0.0, airtime: 100.0, to: None },
            Frame { sender: 0, ready: 0.5, airtime: 1e-3, to: None },
        ];
        let mut rng = stream(seed, None, Purpose::Radio);
        let s = schedule(&frames, &jammed, Access::CsmaCa(c), 0.0, None, &mut rng);
        proptest::prop_assert_eq!(s.fates[1], Fate::AccessFailed);
        proptest::prop_assert_eq!(s.counters.cca_busy, u64::from(max_backoffs) + 1);
    }
}

/// A transmission's end as `on_end` sees it: sender, start and end bits, acknowledgement.
type EndSeen = (usize, u64, u64, bool);

/// Every transmission's end as `on_end` sees it, and each frame's fate by input index, when
/// `frames` (ready times ascending) are handed to one [`Medium`] span by span of `span` s
/// (each frame in the span its ready time falls in), or all at once when `span` is infinite.
fn in_spans(
    frames: &[Frame],
    graph: &Graph<'_>,
    access: Access,
    acks: Option<Acks>,
    span: f64,
    seed: u64,
) -> (Vec<EndSeen>, Vec<Fate>) {
    in_spans_seen(frames, graph, access, acks, span, seed, |_| ())
}

/// [`in_spans`], handing every ended transmission to `seen` too.
fn in_spans_seen(
    frames: &[Frame],
    graph: &Graph<'_>,
    access: Access,
    acks: Option<Acks>,
    span: f64,
    seed: u64,
    mut seen: impl FnMut(&Ended<'_>),
) -> (Vec<EndSeen>, Vec<Fate>) {
    let mut rng = stream(seed, None, Purpose::Radio);
    let mut medium = Medium::new();
    let mut ended = Vec::new();
    let mut fates = vec![Fate::AccessFailed; frames.len()];
    // Input index of each of the medium's frames in progress.
    let mut ids: Vec<usize> = Vec::new();
    let mut next = 0;
    let mut k = 0u32;
    while next < frames.len() || medium.in_progress() > 0 {
        let until = if span.is_finite() {
            f64::from(k + 1) * span
        } else {
            f64::INFINITY
        };
        let first = next;
        while next < frames.len() && frames[next].ready < until {
            next += 1;
        }
        ids.extend(first..next);
        let s = medium.advance(
            &frames[first..next],
            until,
            graph,
            access,
            0.0,
            acks,
            &mut rng,
            |e| {
                ended.push((
                    e.tx.sender,
                    e.tx.start.to_bits(),
                    e.tx.end.to_bits(),
                    e.tx.ack,
                ));
                seen(e);
                e.addressee.is_none_or(|r| e.clean_at(r))
            },
        );
        for &(i, f) in &s.finished {
            fates[ids[i]] = f;
        }
        ids = s.carried.iter().map(|&i| ids[i]).collect();
        k += 1;
        assert!(k < 1_000_000, "the medium never drained");
    }
    (ended, fates)
}

proptest::proptest! {
    /// One continuous schedule: handing the frames to the medium period by period (the
    /// radio's way, frames and backoffs carried over) gives exactly the transmissions and
    /// fates of scheduling them all at once, for CSMA/CA with acknowledgements on a random
    /// graph, at a load where backoffs and retries cross the periods.
    #[test]
    fn spans_make_one_continuous_schedule(seed in 0u64..1_000, period_ms in 1u32..20) {
        let bandwidth = 9_600.0;
        let c = CsmaCa::ieee802154(bandwidth);
        let mut rng = stream(seed, None, Purpose::Layout);
        let n = 12;
        let lists: Vec<Vec<usize>> = (0..n)
            .map(|a| (0..n).filter(|&b| b != a && (a + b) % 3 != 0).collect())
            .collect();
        let graph = Graph::from_lists(&lists);
        let mut frames: Vec<Frame> = (0..80)
            .map(|_| {
                let sender = rng.random_range(0..n);
                let to = rng.random_bool(0.5).then(|| (sender + 1) % n);
                Frame { sender, ready: rng.random::<f64>() * 0.5, airtime: 72.0 / bandwidth, to }
            })
            .collect();
        frames.sort_by(|a, b| a.ready.total_cmp(&b.ready));
        let acks = Some(Acks::ieee802154(bandwidth));
        let once = in_spans(&frames, &graph, Access::CsmaCa(c), acks, f64::INFINITY, seed);
        let spans = in_spans(&frames, &graph, Access::CsmaCa(c), acks, f64::from(period_ms) * 1e-3, seed);
        proptest::prop_assert_eq!(&once.0, &spans.0);
        proptest::prop_assert_eq!(&once.1, &spans.1);
        proptest::prop_assert!(once.1.iter().any(|f| *f != Fate::Sent), "a load with losses");
    }
}

/// Every transmission's end, with whether each of the `n` agents got it cleanly, handing
/// `frames` to one [`Medium`] in spans of `span` s ([`in_spans`], CSMA/CA with
/// acknowledgements at 9 600 bit/s).
fn clean_sets(
    frames: &[Frame],
    n: usize,
    graph: &Graph<'_>,
    span: f64,
    seed: u64,
) -> Vec<(EndSeen, Vec<bool>)> {
    let bandwidth = 9_600.0;
    let access = Access::CsmaCa(CsmaCa::ieee802154(bandwidth));
    let acks = Some(Acks::ieee802154(bandwidth));
    let mut cleans = Vec::new();
    let (ended, _) = in_spans_seen(frames, graph, access, acks, span, seed, |e| {
        cleans.push((0..n).map(|r| e.clean_at(r)).collect());
    });
    ended.into_iter().zip(cleans).collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// The disc graph (transmissions by their sender's cell, each ended transmission's
    /// block of cells) judges every receiver as the lists of every agent within the
    /// interference range do, searched pair by pair: the same transmissions, the same clean
    /// receptions at every agent, on layouts that span many cells, one agent without a
    /// position among them.
    #[test]
    fn the_disc_graph_judges_as_the_lists_within_range(seed in 0u64..1_000, side in 2.0f64..12.0) {
        let mut rng = stream(seed, None, Purpose::Layout);
        let n = 40;
        let range = 1.5;
        let mut points: Vec<snet_core::math::Point> = (0..n)
            .map(|_| snet_core::math::Point::new(side * rng.random::<f64>(), side * rng.random::<f64>()))
            .collect();
        points[7] = snet_core::math::Point::new(f64::NAN, 0.0);
        let lists: Vec<Vec<usize>> = (0..n)
            .map(|r| (0..n).filter(|&b| (points[b] - points[r]).norm() < range).collect())
            .collect();
        let disc = Disc::new(points, range);
        let by_disc = Graph::disc(&disc);
        for (r, l) in lists.iter().enumerate() {
            let want: Vec<u32> = l.iter().map(|&b| b as u32).collect();
            proptest::prop_assert_eq!(by_disc.reaching(r).to_vec(), want);
        }
        let bandwidth = 9_600.0;
        let mut frames: Vec<Frame> = (0..150)
            .map(|_| {
                let sender = rng.random_range(0..n);
                let to = rng.random_bool(0.3).then(|| (sender + 1) % n);
                Frame { sender, ready: rng.random::<f64>() * 0.6, airtime: 72.0 / bandwidth, to }
            })
            .collect();
        frames.sort_by(|a, b| a.ready.total_cmp(&b.ready));
        let by_lists = Graph::from_lists(&lists);
        let a = clean_sets(&frames, n, &by_lists, 0.01, seed);
        let b = clean_sets(&frames, n, &by_disc, 0.01, seed);
        proptest::prop_assert!(a.iter().any(|(_, c)| c.iter().any(|ok| !ok)), "some collisions");
        proptest::prop_assert_eq!(a, b);
    }
}
