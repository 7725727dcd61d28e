//! The medium's event loop ([`Medium`]): medium access as a discrete-event simulation that
//! stops at any time and goes on later with the frames, backoffs and transmissions in
//! progress carried over, so a run's periods make one continuous schedule (at §2.2's
//! 9 600 bit/s a frame and its backoffs outlast a 10 ms period).

use super::air::{Near, OnAir, busy, clean};
use super::{Access, Acks, Fate, Frame, Graph, MacCounters, Transmission};
use rand::{Rng, RngExt};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u8)]
enum Step {
    /// The frame is ready for its (next) try: draw its backoff or sense.
    Ready,
    /// A clear channel assessment (its window ends now).
    Assess,
    /// It goes on the air now.
    Send,
    /// A transmission (index into the transmissions) ends.
    End,
}

#[derive(Clone, Copy, Debug, Default)]
struct Try {
    nb: u8,
    be: u8,
    retries: u8,
}

/// The event list: a min-heap by time, then step, then index, each event one integer key
/// (the time's bits, which order as the times do for the non-negative times it holds, then
/// the step and the index). Two events with the same key are the same event (one frame's
/// step at one time), so their order cannot matter.
#[derive(Default)]
struct Events {
    heap: BinaryHeap<Reverse<u128>>,
}

/// Bits of the index in an event's key (the step above them).
const INDEX_BITS: u32 = 62;

fn key(t: f64, step: Step, i: usize) -> u128 {
    // At or after 0 (−0 and NaN to 0): then the bits order as the times.
    let t = t.max(0.0);
    let t = if t == 0.0 { 0.0 } else { t };
    (u128::from(t.to_bits()) << 64) | (u128::from(step as u8) << INDEX_BITS) | i as u128
}

fn unkey(k: u128) -> (f64, Step, usize) {
    let t = f64::from_bits((k >> 64) as u64);
    let step = match (k >> INDEX_BITS) & 3 {
        0 => Step::Ready,
        1 => Step::Assess,
        2 => Step::Send,
        _ => Step::End,
    };
    (t, step, (k & ((1u128 << INDEX_BITS) - 1)) as usize)
}

impl Events {
    fn push(&mut self, t: f64, step: Step, i: usize) {
        self.heap.push(Reverse(key(t, step, i)));
    }

    fn next_time(&self) -> Option<f64> {
        self.heap.peek().map(|Reverse(k)| unkey(*k).0)
    }

    fn pop(&mut self) -> Option<(f64, Step, usize)> {
        self.heap.pop().map(|Reverse(k)| unkey(k))
    }

    /// Renumbers the pending events (`frame(i)` for a frame's step, `tx(i)` for a
    /// transmission's end; `usize::MAX`: dropped) in place. Both maps keep the order of the
    /// indices they keep, so the events are taken in the same order as before.
    fn renumber(&mut self, frame: impl Fn(usize) -> usize, tx: impl Fn(usize) -> usize) {
        let mut v = std::mem::take(&mut self.heap).into_vec();
        v.retain_mut(|Reverse(k)| {
            let (t, step, i) = unkey(*k);
            let j = if step == Step::End { tx(i) } else { frame(i) };
            *k = key(t, step, j);
            j != usize::MAX
        });
        self.heap = BinaryHeap::from(v);
    }
}

/// A transmission that has just ended, as the medium hands it to its caller: who got it
/// cleanly is [`Ended::clean_at`]; the caller says whether its addressee received it (and so
/// whether it is acknowledged, or the acknowledgement heard).
pub struct Ended<'a> {
    /// The transmission.
    pub tx: Transmission,
    /// The frame it carries.
    pub frame: Frame,
    /// Who must receive it for the exchange to go on: the frame's receiver for acknowledged
    /// unicast, the frame's sender for an acknowledgement; `None` for a broadcast.
    pub addressee: Option<usize>,
    k: usize,
    txs: &'a [Transmission],
    air: &'a OnAir,
    graph: &'a Graph<'a>,
    near: Near<'a>,
}

impl Ended<'_> {
    /// Whether `r` received it free of collisions and of its own sending (the module doc's
    /// rules; whether `r` is in range is the caller's to say).
    #[must_use]
    pub fn clean_at(&self, r: usize) -> bool {
        clean(self.txs, self.air, self.graph, r, self.k, Some(&self.near))
    }
}

/// One span of medium access: frames that finished in it (with their fates), the frames it
/// carries into the next span, its counts, and its transmissions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Span {
    /// Frames (this span's numbering: those carried in first, then the new ones) that
    /// finished, in index order.
    pub finished: Vec<(usize, Fate)>,
    /// Frames still in progress, in order: they are the next span's frames `0 ..`.
    pub carried: Vec<usize>,
    /// Counts of this span.
    pub counters: MacCounters,
    /// The span's frames (those carried in, then the new ones).
    pub frames: Vec<Frame>,
    /// Every transmission the span knew (those carried in, then its own) in the order made;
    /// a carried-in transmission whose frame had finished has `frame == usize::MAX`.
    pub transmissions: Vec<Transmission>,
}

/// Medium access in progress between spans: the frames not yet finished, their tries, the
/// transmissions still on the air or recent enough to overlap one that is, and the pending
/// events (numbered for the next span: the frames carried, then the transmissions kept).
/// The last span and the memory of every list are kept for the next: a span at 100 000
/// s-elements has a few dozen frames, and making its lists anew (and re-sorting the pending
/// events) was most of its cost.
#[derive(Default)]
pub struct Medium {
    frames: Vec<Frame>,
    tries: Vec<Try>,
    transmissions: Vec<Transmission>,
    events: Events,
    /// The last span ([`Medium::advance`]'s answer).
    span: Span,
    /// The per-agent memory of the last span, kept for the next (empty).
    spare_air: OnAir,
    spare_queue: Vec<VecDeque<usize>>,
    spare: Spare,
}

/// Lists a span uses and drops, kept for their memory.
#[derive(Default)]
struct Spare {
    tries: Vec<Try>,
    fates: Vec<Option<Fate>>,
    renum: Vec<usize>,
    tx_renum: Vec<usize>,
}

impl Medium {
    /// An idle medium.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Frames in progress (carried into the next span).
    #[must_use]
    pub fn in_progress(&self) -> usize {
        self.frames.len()
    }

    /// Whether `sender` has a frame in progress.
    #[must_use]
    pub fn busy_sender(&self, sender: usize) -> bool {
        self.frames.iter().any(|f| f.sender == sender)
    }

    /// The frames in progress.
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Renumbers the agents (`map(old) → new`, `None`: gone): frames and transmissions of
    /// agents that are gone are dropped, with their pending events. Returns the frames kept
    /// (their old indices, in order).
    pub fn renumber(&mut self, map: impl Fn(usize) -> Option<usize>) -> Vec<usize> {
        let keep: Vec<Option<usize>> = {
            let mut n = 0;
            self.frames
                .iter()
                .map(|f| {
                    let ok = map(f.sender).is_some() && f.to.is_none_or(|r| map(r).is_some());
                    ok.then(|| {
                        n += 1;
                        n - 1
                    })
                })
                .collect()
        };
        let mut frames = Vec::new();
        let mut tries = Vec::new();
        for (i, f) in self.frames.iter().enumerate() {
            if keep[i].is_some() {
                frames.push(Frame {
                    sender: map(f.sender).unwrap_or(0),
                    to: f.to.and_then(&map),
                    ..*f
                });
                tries.push(self.tries[i]);
            }
        }
        let mut tx_keep = Vec::new();
        let mut txs = Vec::new();
        for t in &self.transmissions {
            let frame_ok = t.frame == usize::MAX || keep[t.frame].is_some();
            match map(t.sender) {
                Some(s) if frame_ok => {
                    tx_keep.push(Some(txs.len()));
                    txs.push(Transmission {
                        sender: s,
                        frame: if t.frame == usize::MAX {
                            usize::MAX
                        } else {
                            keep[t.frame].unwrap_or(usize::MAX)
                        },
                        ..*t
                    });
                }
                _ => tx_keep.push(None),
            }
        }
        self.events.renumber(
            |i| keep[i].unwrap_or(usize::MAX),
            |i| tx_keep[i].unwrap_or(usize::MAX),
        );
        self.frames = frames;
        self.tries = tries;
        self.transmissions = txs;
        (0..keep.len()).filter(|&i| keep[i].is_some()).collect()
    }

    /// Runs the medium access of the frames in progress and of `new` (ready times absolute,
    /// a sender's frames in order) up to `until` (events at `until` or later wait for the next
    /// span), on `graph` with `access`, `sense_delay` and `acks`, drawing from `rng`. Each
    /// transmission that ends is handed to `on_end`, in time order, which answers whether its
    /// addressee received it.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        new: &[Frame],
        until: f64,
        graph: &Graph<'_>,
        access: Access,
        sense_delay: f64,
        acks: Option<Acks>,
        rng: &mut impl Rng,
        on_end: impl FnMut(&Ended<'_>) -> bool,
    ) -> &Span {
        let carried_in = self.frames.len();
        let mut frames = std::mem::take(&mut self.span.frames);
        frames.clear();
        frames.extend_from_slice(&self.frames);
        frames.extend_from_slice(new);
        let mut tries = std::mem::take(&mut self.spare.tries);
        tries.clear();
        tries.extend_from_slice(&self.tries);
        tries.resize(frames.len(), Try::default());
        let mut transmissions = std::mem::take(&mut self.span.transmissions);
        transmissions.clear();
        transmissions.extend_from_slice(&self.transmissions);
        let agents = frames
            .iter()
            .map(|f| f.sender.max(f.to.unwrap_or(0)) + 1)
            .chain(transmissions.iter().map(|t| t.sender + 1))
            .chain(std::iter::once(graph.agents()))
            .max()
            .unwrap_or(0);
        let mut air = std::mem::take(&mut self.spare_air);
        air.reset(agents, graph);
        for k in 0..transmissions.len() {
            air.add(&transmissions, k, graph);
        }
        // Every list empty (`carry` clears those it used).
        let mut queue = std::mem::take(&mut self.spare_queue);
        if queue.len() < agents {
            queue.resize_with(agents, VecDeque::new);
        }
        for (i, f) in frames.iter().enumerate() {
            queue[f.sender].push_back(i);
        }
        let mut events = std::mem::take(&mut self.events);
        for (i, f) in frames.iter().enumerate().skip(carried_in) {
            if queue[f.sender].front() == Some(&i) {
                events.push(f.ready, Step::Ready, i);
            }
        }
        let mut fates = std::mem::take(&mut self.spare.fates);
        fates.clear();
        fates.resize(frames.len(), None);
        let mut run = Run {
            fates,
            frames,
            graph,
            access,
            sense_delay,
            acks,
            transmissions,
            counters: MacCounters::default(),
            air,
            queue,
            tries,
            events,
            on_end,
            near: Vec::new(),
        };
        while let Some(t) = run.events.next_time() {
            if t >= until {
                break;
            }
            let Some((now, step, i)) = run.events.pop() else {
                break;
            };
            match step {
                Step::Ready => run.ready(i, now, rng),
                Step::Assess => run.assess(i, now),
                Step::Send => {
                    let f = run.frames[i];
                    run.send(i, f.sender, now, f.airtime, false);
                }
                Step::End => run.end(i, now),
            }
        }
        self.carry(run, until)
    }

    /// Keeps what the next span needs of `run` (numbered for it) and returns the span.
    fn carry<F>(&mut self, mut run: Run<'_, F>, until: f64) -> &Span {
        let mut span = std::mem::take(&mut self.span);
        span.finished.clear();
        span.carried.clear();
        let mut renum = std::mem::take(&mut self.spare.renum);
        renum.clear();
        renum.resize(run.frames.len(), usize::MAX);
        for (i, fate) in run.fates.iter().enumerate() {
            match fate {
                Some(f) => span.finished.push((i, *f)),
                None => {
                    renum[i] = span.carried.len();
                    span.carried.push(i);
                }
            }
        }
        self.frames.clear();
        self.frames
            .extend(span.carried.iter().map(|&i| run.frames[i]));
        self.tries.clear();
        self.tries
            .extend(span.carried.iter().map(|&i| run.tries[i]));
        // Transmissions that can still overlap one on the air or a later assessment, and the
        // frames' own while they wait for an acknowledgement.
        let longest = run
            .transmissions
            .iter()
            .map(|t| t.end - t.start)
            .fold(0.0, f64::max);
        let cca = match run.access {
            Access::CsmaCa(c) => c.cca,
            _ => 0.0,
        };
        let after = until - 2.0 * longest - cca - run.sense_delay;
        let mut tx_renum = std::mem::take(&mut self.spare.tx_renum);
        tx_renum.clear();
        tx_renum.resize(run.transmissions.len(), usize::MAX);
        self.transmissions.clear();
        for (k, t) in run.transmissions.iter().enumerate() {
            let frame = if t.frame == usize::MAX {
                usize::MAX
            } else {
                renum[t.frame]
            };
            if t.end > after || (frame != usize::MAX && !t.ack) {
                tx_renum[k] = self.transmissions.len();
                self.transmissions.push(Transmission { frame, ..*t });
            }
        }
        run.events.renumber(|i| renum[i], |i| tx_renum[i]);
        self.events = std::mem::take(&mut run.events);
        for f in &run.frames {
            if let Some(q) = run.queue.get_mut(f.sender) {
                q.clear();
            }
        }
        self.spare_queue = std::mem::take(&mut run.queue);
        self.spare_air = std::mem::take(&mut run.air);
        self.spare.tries = std::mem::take(&mut run.tries);
        self.spare.fates = std::mem::take(&mut run.fates);
        self.spare.renum = renum;
        self.spare.tx_renum = tx_renum;
        span.counters = run.counters;
        span.transmissions = std::mem::take(&mut run.transmissions);
        span.frames = std::mem::take(&mut run.frames);
        self.span = span;
        &self.span
    }
}

/// One span's medium access in progress.
struct Run<'a, F> {
    frames: Vec<Frame>,
    graph: &'a Graph<'a>,
    access: Access,
    sense_delay: f64,
    acks: Option<Acks>,
    /// Transmissions in the order made.
    transmissions: Vec<Transmission>,
    fates: Vec<Option<Fate>>,
    counters: MacCounters,
    air: OnAir,
    /// Each sender's frames still to go, in order.
    queue: Vec<VecDeque<usize>>,
    tries: Vec<Try>,
    events: Events,
    on_end: F,
    /// The ended transmission's [`Near`] list (its memory kept).
    near: Vec<usize>,
}

impl<F: FnMut(&Ended<'_>) -> bool> Run<'_, F> {
    /// Frame `i` is over with `fate` at `now`: its sender's next frame becomes ready.
    fn finish(&mut self, i: usize, fate: Fate, now: f64) {
        self.fates[i] = Some(fate);
        let s = self.frames[i].sender;
        self.queue[s].pop_front();
        if let Some(&n) = self.queue[s].front() {
            self.events
                .push(self.frames[n].ready.max(now), Step::Ready, n);
        }
    }

    /// Frame `i`'s try went unacknowledged (seen at `now`, the frame's end or its
    /// acknowledgement's): try again after the wait, or give up.
    fn unacknowledged(&mut self, i: usize, now: f64, a: Acks) {
        if self.tries[i].retries >= a.max_retries {
            self.counters.no_ack += 1;
            self.finish(i, Fate::NoAck, now);
        } else {
            self.counters.retries += 1;
            self.tries[i] = Try {
                nb: 0,
                be: 0,
                retries: self.tries[i].retries + 1,
            };
            let end = self
                .transmissions
                .iter()
                .rev()
                .find(|t| t.frame == i && !t.ack);
            let again = end.map_or(now, |t| t.end + a.wait).max(now);
            self.events.push(again, Step::Ready, i);
        }
    }

    fn ready(&mut self, i: usize, now: f64, rng: &mut impl Rng) {
        match self.access {
            Access::Aloha => self.events.push(now, Step::Send, i),
            Access::Slotted { slot } => {
                let at = (now / slot).ceil() * slot;
                self.events.push(at, Step::Send, i);
            }
            Access::NonPersistent { retry_mean } => {
                self.counters.attempts += 1;
                let s = self.frames[i].sender;
                let txs = &self.transmissions;
                if busy(txs, &self.air, self.graph, s, (now, now), self.sense_delay) {
                    self.counters.cca_busy += 1;
                    self.counters.backoffs += 1;
                    let u: f64 = rng.random();
                    self.events
                        .push(now - retry_mean * (1.0 - u).ln(), Step::Ready, i);
                } else {
                    self.events.push(now, Step::Send, i);
                }
            }
            Access::CsmaCa(c) => {
                if self.tries[i].be == 0 {
                    self.tries[i].be = c.min_be;
                }
                self.counters.backoffs += 1;
                let slots = (1u32 << self.tries[i].be) - 1;
                let k = rng.random_range(0..=slots);
                let cca_end = now + f64::from(k) * c.backoff_period + c.cca;
                self.events.push(cca_end, Step::Assess, i);
            }
        }
    }

    fn assess(&mut self, i: usize, now: f64) {
        let Access::CsmaCa(c) = self.access else {
            return;
        };
        self.counters.attempts += 1;
        let s = self.frames[i].sender;
        let window = (now - c.cca, now);
        let txs = &self.transmissions;
        if busy(txs, &self.air, self.graph, s, window, self.sense_delay) {
            self.counters.cca_busy += 1;
            self.tries[i].nb += 1;
            self.tries[i].be = (self.tries[i].be + 1).min(c.max_be);
            if self.tries[i].nb > c.max_backoffs {
                self.counters.access_failed += 1;
                self.finish(i, Fate::AccessFailed, now);
            } else {
                self.events.push(now, Step::Ready, i);
            }
        } else {
            self.events.push(now + c.turnaround, Step::Send, i);
        }
    }

    fn send(&mut self, frame: usize, sender: usize, start: f64, airtime: f64, ack: bool) {
        let k = self.transmissions.len();
        self.transmissions.push(Transmission {
            frame,
            sender,
            start,
            end: start + airtime,
            ack,
        });
        self.air.add(&self.transmissions, k, self.graph);
        self.events.push(start + airtime, Step::End, k);
    }

    fn end(&mut self, k: usize, now: f64) {
        let t = self.transmissions[k];
        let f = self.frames[t.frame];
        let acked = self.acks.filter(|_| f.to.is_some());
        let addressee = match (t.ack, acked) {
            (true, _) => Some(f.sender),
            (false, Some(_)) => f.to,
            (false, None) => None,
        };
        let mut near = std::mem::take(&mut self.near);
        self.air.near(&self.transmissions, self.graph, k, &mut near);
        let got = (self.on_end)(&Ended {
            tx: t,
            frame: f,
            addressee,
            k,
            txs: &self.transmissions,
            air: &self.air,
            graph: self.graph,
            near: Near { k, list: &near },
        });
        self.near = near;
        match (t.ack, acked) {
            // An acknowledgement ends: the try succeeded if the frame's sender got it.
            (true, Some(a)) => {
                if got {
                    self.finish(t.frame, Fate::Sent, now);
                } else {
                    self.unacknowledged(t.frame, now, a);
                }
            }
            (false, Some(a)) => {
                if got {
                    // The receiver answers after the turnaround, without carrier sense.
                    let r = f.to.unwrap_or(f.sender);
                    let start =
                        (now + a.turnaround).max(self.air.busy_until(&self.transmissions, r));
                    self.send(t.frame, r, start, a.airtime, true);
                } else {
                    self.unacknowledged(t.frame, now, a);
                }
            }
            // A broadcast, or no acknowledgements: sent once it is on the air.
            _ => self.finish(t.frame, Fate::Sent, now),
        }
    }
}
