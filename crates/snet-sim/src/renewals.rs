//! When the nodes of a flooding network send (the distributed Eikonal, the Home flood): a
//! node whose value changed sends it in the next period, and repeats it every `every`
//! periods, `times` times after its last change, so that a lost message delays the flood but
//! does not cut it; then it falls silent.

/// The send schedule of `n` nodes.
#[derive(Clone, Debug)]
pub struct Renewals {
    /// Per node: the period of its last change (`None`: no value yet), and whether the change
    /// is still unsent.
    changed: Vec<(Option<u64>, bool)>,
    every: u64,
    times: u64,
}

impl Renewals {
    /// `n` nodes without values, repeating every `every` periods, `times` times.
    #[must_use]
    pub fn new(n: usize, every: u64, times: u64) -> Self {
        Self {
            changed: vec![(None, false); n],
            every,
            times,
        }
    }

    /// Node `i`'s value changed in period `now`.
    pub fn mark(&mut self, i: usize, now: u64) {
        if let Some(slot) = self.changed.get_mut(i) {
            *slot = (Some(now), true);
        }
    }

    /// The nodes that send in period `now`, each with whether its value is new (`false`: a
    /// renewal); their changes count as sent.
    pub fn due(&mut self, now: u64) -> Vec<(usize, bool)> {
        let (every, times) = (self.every, self.times);
        let mut out = Vec::new();
        for (i, (at, fresh)) in self.changed.iter_mut().enumerate() {
            let Some(at) = *at else { continue };
            let age = now.saturating_sub(at);
            let renew = age > 0 && age.is_multiple_of(every) && age / every <= times;
            if *fresh || renew {
                out.push((i, *fresh));
                *fresh = false;
            }
        }
        out
    }

    /// No node has anything left to send after period `now`.
    #[must_use]
    pub fn settled(&self, now: u64) -> bool {
        self.changed.iter().all(|(at, fresh)| {
            !fresh && at.is_none_or(|a| now.saturating_sub(a) > self.every * self.times)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A change is sent at once, renewed at ages 4 and 8 (every 4, twice), then silent.
    #[test]
    fn changes_are_sent_then_renewed_then_silent() {
        let mut r = Renewals::new(2, 4, 2);
        r.mark(1, 3);
        let sends: Vec<(u64, Vec<(usize, bool)>)> = (3..16)
            .map(|now| (now, r.due(now)))
            .filter(|(_, d)| !d.is_empty())
            .collect();
        assert_eq!(
            sends,
            vec![
                (3, vec![(1, true)]),
                (7, vec![(1, false)]),
                (11, vec![(1, false)])
            ]
        );
        assert!(!r.settled(11) && r.settled(12));
    }
}
