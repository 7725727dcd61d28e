//! S-clique tests: hand-made layouts, the guarantees of the module docs on random layouts,
//! and transform chaining.

use super::*;
use crate::frames::LocalFrame;
use crate::ids::SElementId;
use crate::math::Point;
use approx::assert_relative_eq;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Exact distances: coordinates are exact up to rounding in multilateration chains.
const EXACT_TOL: f64 = 1e-7;

fn s(i: u16) -> SElementId {
    SElementId(u32::from(i))
}

fn layout(points: &[(f64, f64)]) -> Vec<(SElementId, Point)> {
    points
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| (s(i as u16), Point::new(x, y)))
        .collect()
}

fn exact(positions: &[(SElementId, Point)], range: f64) -> RangeTable {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    RangeTable::measure(positions, range, 0.0, &mut rng).expect("valid layout")
}

fn random_layout(n: usize, side: f64, seed: u64) -> Vec<(SElementId, Point)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let p = Point::new(rng.random::<f64>() * side, rng.random::<f64>() * side);
            (s(i as u16), p)
        })
        .collect()
}

/// Every pair of located members is as far apart as the true positions say.
fn assert_distances_reproduced(set: &CliqueSet, positions: &[(SElementId, Point)]) {
    let truth: std::collections::BTreeMap<_, _> = positions.iter().copied().collect();
    for c in set.cliques() {
        let Some(f) = &c.frame else { continue };
        let pts: Vec<_> = f.coordinates.iter().collect();
        for (i, (a, pa)) in pts.iter().enumerate() {
            for (b, pb) in &pts[i + 1..] {
                let d = (truth[*a] - truth[*b]).norm();
                assert!(
                    ((*pa - *pb).norm() - d).abs() < EXACT_TOL,
                    "clique {} {a}–{b}",
                    c.origin
                );
            }
        }
    }
}

#[test]
fn square_forms_one_clique() {
    let pos = layout(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    let set = form_cliques(&exact(&pos, 2.0));
    assert_eq!(set.cliques().len(), 1);
    let c = &set.cliques()[0];
    assert_eq!(c.origin, s(0));
    assert_eq!(c.members, vec![s(0), s(1), s(2), s(3)]);
    let f = c.frame.as_ref().expect("frame");
    assert_eq!(f.coordinates.len(), 4);
    assert_relative_eq!(f.coordinates[&s(0)], Point::origin());
    assert_distances_reproduced(&set, &pos);
}

#[test]
fn best_shaped_triangle_is_the_frame() {
    // From s0: (s1, s2) is a thin triangle, (s1, s3) a right isosceles one.
    let pos = layout(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.05), (0.0, 1.0)]);
    let set = form_cliques(&exact(&pos, 2.5));
    let f = set.cliques()[0].frame.as_ref().expect("frame");
    assert_eq!((f.axis, f.third), (s(1), s(3)));
    let [_, p2, p3] = f.local.points();
    assert_relative_eq!(p2, Point::new(1.0, 0.0), epsilon = EXACT_TOL);
    assert_relative_eq!(p3, Point::new(0.0, 1.0), epsilon = EXACT_TOL);
}

#[test]
fn lowest_id_wins_overlaps() {
    // A row 0.8 m apart with range 1: s0 is origin, s1 is covered, s2 is origin (no smaller
    // origin in range), s3 covered, s4 origin.
    let pos = layout(&[(0.0, 0.0), (0.8, 0.0), (1.6, 0.0), (2.4, 0.0), (3.2, 0.0)]);
    let set = form_cliques(&exact(&pos, 1.0));
    let origins: Vec<_> = set.cliques().iter().map(|c| c.origin).collect();
    assert_eq!(origins, vec![s(0), s(2), s(4)]);
    // Collinear: no range triangle, so no frame anywhere, but everyone is a member.
    assert!(set.cliques().iter().all(|c| c.frame.is_none()));
    for (id, _) in &pos {
        assert!(set.cliques_of(*id).count() >= 1, "{id}");
    }
}

/// Rule 2 fires on real layouts: some origin has a smaller-ID origin in range (so rule 1
/// did not elect it), and it locates an s-element that no rule-1 clique locates.
#[test]
fn uncovered_s_elements_assert_themselves() {
    let mut fired = 0;
    for seed in 0..300 {
        let pos = random_layout(40, 6.0, seed);
        let table = exact(&pos, 1.2);
        let set = form_cliques(&table);
        for c in set.cliques() {
            if c.election != Election::Uncovered {
                continue;
            }
            fired += 1;
            let f = c
                .frame
                .as_ref()
                .expect("rule-2 origins always have a frame");
            // Its origin was located by no rule-1 clique: that is why it asserted itself.
            assert!(
                set.cliques()
                    .iter()
                    .filter(|o| o.election == Election::LowestId)
                    .all(|o| o.position(c.origin).is_none()),
                "seed {seed}: {} was already located",
                c.origin
            );
            assert!(f.coordinates.contains_key(&c.origin));
            assert_distances_reproduced(&set, &pos);
        }
    }
    assert!(fired > 0, "rule 2 never fired on 300 sparse layouts");
    eprintln!("rule 2 fired {fired} times in 300 layouts");
}

#[test]
fn isolated_s_element_is_its_own_clique() {
    let pos = layout(&[(0.0, 0.0), (10.0, 0.0)]);
    let set = form_cliques(&exact(&pos, 1.0));
    assert_eq!(set.cliques().len(), 2);
    assert!(
        set.cliques()
            .iter()
            .all(|c| c.members.len() == 1 && c.frame.is_none())
    );
}

#[test]
fn table_errors() {
    assert_eq!(
        RangeTable::new([s(1), s(2), s(1)]),
        Err(CliqueError::DuplicateId(s(1)))
    );
    let mut t = RangeTable::new([s(1), s(2)]).expect("ok");
    assert_eq!(t.insert(s(1), s(3), 1.0), Err(CliqueError::UnknownId(s(3))));
    assert_eq!(t.insert(s(1), s(1), 1.0), Err(CliqueError::SelfRange(s(1))));
    assert!(matches!(
        t.insert(s(1), s(2), 0.0),
        Err(CliqueError::BadDistance { .. })
    ));
    assert!(matches!(
        t.insert(s(1), s(2), f64::NAN),
        Err(CliqueError::BadDistance { .. })
    ));
    t.insert(s(1), s(2), 1.0).expect("ok");
    t.insert(s(2), s(1), 1.2).expect("ok");
    assert_relative_eq!(t.distance(s(1), s(2)).expect("measured"), 1.1);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert!(RangeTable::measure(&layout(&[(0.0, 0.0)]), 0.0, 0.0, &mut rng).is_err());
    assert!(RangeTable::measure(&layout(&[(0.0, 0.0)]), 1.0, -1.0, &mut rng).is_err());
}

/// Checks every guarantee of the module docs on one layout.
fn check_guarantees(
    pos: &[(SElementId, Point)],
    range: f64,
) -> Result<(usize, usize), TestCaseError> {
    let table = exact(pos, range);
    let set = form_cliques(&table);
    let connected = table.is_connected();
    for (id, _) in pos {
        prop_assert!(set.cliques_of(*id).count() >= 1, "{id} in no clique");
    }
    if connected && pos.len() >= 2 {
        prop_assert!(set.cliques().iter().all(|c| c.members.len() >= 2));
    }
    // Membership is exactly "origin or in its range".
    for c in set.cliques() {
        for m in &c.members {
            prop_assert!(*m == c.origin || table.distance(c.origin, *m).is_some());
        }
    }
    // Every vertex of a non-degenerate range triangle is located somewhere.
    for (id, _) in pos {
        let nbrs: Vec<_> = table.neighbours(*id).collect();
        let in_triangle = nbrs.iter().enumerate().any(|(i, &(a, da))| {
            nbrs[i + 1..].iter().any(|&(b, db)| {
                table
                    .distance(a, b)
                    .is_some_and(|dab| LocalFrame::from_distances(da, db, dab).is_ok())
            })
        });
        if in_triangle {
            prop_assert!(
                set.located_in(*id).count() >= 1,
                "{id} is in a triangle but unlocated"
            );
        }
    }
    assert_distances_reproduced(&set, pos);
    // Links map shared s-elements exactly; chained transforms map any s-element located in
    // two connected cliques.
    for l in set.graph().links() {
        for id in &l.common {
            let pa = set.cliques()[l.a].position(*id);
            let pb = set.cliques()[l.b].position(*id);
            let (Some(pa), Some(pb)) = (pa, pb) else {
                return Err(TestCaseError::fail("common s-element not located"));
            };
            prop_assert!((l.b_to_a * pb - pa).norm() < EXACT_TOL);
        }
    }
    let mut chained = 0;
    for (id, _) in pos {
        let located: Vec<usize> = set.located_in(*id).collect();
        for &i in &located {
            for &j in &located {
                if let Some(t) = set.graph().transform(j, i) {
                    let (pi, pj) = (
                        set.cliques()[i].position(*id),
                        set.cliques()[j].position(*id),
                    );
                    if let (Some(pi), Some(pj)) = (pi, pj) {
                        prop_assert!((t * pj - pi).norm() < 1e-6, "{id}: clique {j} → {i}");
                        chained += 1;
                    }
                }
            }
        }
    }
    Ok((set.cliques().len(), chained))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// The thesis's §5 densities: 100–300 s-elements, range 1–2.5 m, in a 10 m square.
    #[test]
    fn guarantees_on_random_layouts(n in 100usize..300, range in 1.0..2.5f64, seed in any::<u64>()) {
        let pos = random_layout(n, 10.0, seed);
        check_guarantees(&pos, range)?;
    }
}

#[test]
fn dense_layout_is_one_linked_component() {
    let pos = random_layout(300, 10.0, 42);
    let (cliques, chained) = check_guarantees(&pos, 2.0).expect("guarantees");
    let table = exact(&pos, 2.0);
    let set = form_cliques(&table);
    assert!(table.is_connected());
    // Every clique with a frame reaches every other through links.
    let framed: Vec<usize> = (0..cliques)
        .filter(|&i| set.cliques()[i].frame.is_some())
        .collect();
    for &i in &framed {
        assert!(
            set.graph().transform(i, framed[0]).is_some(),
            "clique {i} unreachable"
        );
    }
    assert!(chained > 1000, "{chained}");
    // All s-elements located, and the chain of frames agrees with the world up to one rigid
    // motion: map everyone into clique 0's frame and compare distances to the truth.
    let mut into0 = Vec::new();
    for (id, p) in &pos {
        let i = set.located_in(*id).next().expect("located");
        let t = set.graph().transform(i, framed[0]).expect("connected");
        into0.push((*p, t * set.cliques()[i].position(*id).expect("located")));
    }
    for (a, b) in into0.iter().zip(into0.iter().skip(1)) {
        assert!((((a.1 - b.1).norm()) - (a.0 - b.0).norm()).abs() < 1e-6);
    }
}

#[test]
fn noisy_ranges_still_form_frames() {
    let pos = random_layout(200, 10.0, 7);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let table = RangeTable::measure(&pos, 2.0, 0.01, &mut rng).expect("valid");
    let set = form_cliques(&table);
    let located = pos
        .iter()
        .filter(|(id, _)| set.located_in(*id).count() > 0)
        .count();
    assert!(located >= 190, "{located} of 200 located");
    // Distance errors stay at the scale of the range noise.
    let truth: std::collections::BTreeMap<_, _> = pos.iter().copied().collect();
    let mut worst: f64 = 0.0;
    for c in set.cliques() {
        let Some(f) = &c.frame else { continue };
        for (a, pa) in &f.coordinates {
            let pb = f.coordinates[&c.origin];
            let err = ((pa - pb).norm() - (truth[a] - truth[&c.origin]).norm()).abs();
            worst = worst.max(err);
        }
    }
    assert!(worst < 0.5, "worst origin-distance error {worst} m");
}

/// The all-pairs measurement loop `RangeTable::measure` was before its grid: the reference
/// it must equal, noise draws included.
fn measure_all_pairs(
    positions: &[(SElementId, Point)],
    range: f64,
    sigma: f64,
    rng: &mut ChaCha8Rng,
) -> RangeTable {
    let mut t = RangeTable::new(positions.iter().map(|p| p.0)).expect("distinct IDs");
    for (i, (a, pa)) in positions.iter().enumerate() {
        for (b, pb) in &positions[i + 1..] {
            let d = (pa - pb).norm();
            if d < range {
                let noisy = if sigma > 0.0 {
                    d + sigma * range_table::standard_normal(rng)
                } else {
                    d
                };
                t.insert(*a, *b, noisy.max(1e-3)).expect("in the table");
            }
        }
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The grid finds exactly the all-pairs loop's pairs in its order: equal tables, the
    /// same noise on each pair, on uniform layouts, clustered ones (many s-elements per
    /// cell) and long thin ones, in any ID order.
    #[test]
    fn measure_equals_the_all_pairs_loop(
        n in 2usize..300,
        seed in any::<u64>(),
        range in 0.2f64..3.0,
        shape in 0u8..3,
        sigma in prop_oneof![Just(0.0), 0.001f64..0.05],
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (w, h) = match shape {
            0 => (10.0, 10.0),
            1 => (0.5, 0.5),
            _ => (60.0, 0.3),
        };
        let mut positions: Vec<(SElementId, Point)> = (0..n)
            .map(|i| {
                let p = Point::new(w * rng.random::<f64>(), h * rng.random::<f64>());
                (SElementId(i as u32), p)
            })
            .collect();
        // IDs in a shuffled order: the loop follows the list, not the IDs.
        positions.reverse();
        let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(seed ^ 7), ChaCha8Rng::seed_from_u64(seed ^ 7));
        let grid = RangeTable::measure(&positions, range, sigma, &mut a).expect("valid");
        let all = measure_all_pairs(&positions, range, sigma, &mut b);
        prop_assert_eq!(grid, all);
        // The same draws consumed: the streams stand at the same place.
        prop_assert_eq!(a.random::<u64>(), b.random::<u64>());
    }
}
