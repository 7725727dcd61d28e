//! The §5.3 claims of `report.md`: linear growth with robots and trips, more robots on the
//! path with the S-Net, its benefit even without noise, and the cost thresholds.

use crate::claim::Claim;
use crate::thesis_5_3::{CellSummary, Shuttle};

/// R² of the least-squares fit `y = a + b·robots + c·trips` over `cells`.
fn r_squared(cells: &[&CellSummary], y: fn(&CellSummary) -> f64) -> f64 {
    // Normal equations of the 3-parameter fit, solved by Cramer's rule.
    let rows: Vec<[f64; 4]> = cells
        .iter()
        .map(|c| [1.0, f64::from(c.robots), f64::from(c.trips), y(c)])
        .collect();
    let mut m = [[0.0f64; 3]; 3];
    let mut v = [0.0f64; 3];
    for r in &rows {
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += r[i] * r[j];
            }
            v[i] += r[i] * r[3];
        }
    }
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-12 {
        return f64::NAN;
    }
    let coef: Vec<f64> = (0..3)
        .map(|k| {
            let mut a = m;
            for i in 0..3 {
                a[i][k] = v[i];
            }
            det(a) / d
        })
        .collect();
    let mean = rows.iter().map(|r| r[3]).sum::<f64>() / rows.len().max(1) as f64;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for r in &rows {
        let fit = coef[0] + coef[1] * r[1] + coef[2] * r[2];
        ss_res += (r[3] - fit).powi(2);
        ss_tot += (r[3] - mean).powi(2);
    }
    if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    }
}

/// R² at or above which the growth counts as linear (a stated margin: 90 % of the variance
/// explained by the plane in robots and trips).
const LINEAR: f64 = 0.9;

/// Appends the §5.3 claims.
pub fn claims(s: &Shuttle, out: &mut Vec<Claim>) {
    let of =
        |mode: &str| -> Vec<&CellSummary> { s.cells.iter().filter(|c| c.mode == mode).collect() };
    let (net, on) = (of("snet"), of("onboard"));
    if net.is_empty() || on.is_empty() {
        return;
    }
    let (rt, rd) = (
        r_squared(&net, |c| c.time_s.mean),
        r_squared(&net, |c| c.distance_m.mean),
    );
    let agrees = rt >= LINEAR && rd >= LINEAR;
    out.push(Claim {
        section: "§5.3, with the S-Net: growth with robots and trips".into(),
        quote: "when the number of robots and trips increase, the average time used and distance traveled by each robot increases linearly, and there are no major deviations from linear".into(),
        numbers: format!(
            "the plane a + b·robots + c·trips explains R² = {rt:.3} of the mean time per robot and {rd:.3} of the distance over the {} S-Net cells (verdict: linear when both ≥ {LINEAR})",
            net.len()
        ),
        agrees,
        reason: if agrees {
            String::new()
        } else {
            "the time or distance per robot departs from linear: robots that lose control (or wait on each other) add the time limit or detours to some cells".to_string()
        },
        figure: "thesis-5.3-tables.md".into(),
    });
    let most = s.robots.iter().copied().max().unwrap_or(1);
    let at = |cells: &[&CellSummary]| -> (f64, u32, u32) {
        let c: Vec<&&CellSummary> = cells.iter().filter(|c| c.robots == most).collect();
        let n = c.len().max(1) as f64;
        (
            c.iter().map(|c| c.robot_contacts_per_robot).sum::<f64>() / n,
            c.iter().map(|c| c.done).sum(),
            c.iter().map(|c| c.robot_runs).sum(),
        )
    };
    let ((cn, dn, rn), (co, d_o, ro)) = (at(&net), at(&on));
    // Support more robots: fewer contacts, and no fewer robots completing their trips.
    let agrees = cn < co && u64::from(dn) * u64::from(ro) >= u64::from(d_o) * u64::from(rn);
    out.push(Claim {
        section: "§5.3, many robots on the path".into(),
        quote: "the s-Net system can support more robots on the trace and prevent collisions happen between each other. On the other hand, if there are too many robots on the trace, in the system without the S-Net, some robots can not move properly".into(),
        numbers: format!(
            "{most} robots, over every trip count: robot–robot contacts per robot {cn:.2} with the S-Net vs {co:.2} on board; robots done {dn}/{rn} vs {d_o}/{ro}"
        ),
        agrees,
        reason: if agrees {
            String::new()
        } else {
            if cn < co {
                "fewer contacts, but fewer S-Net robots completed their trips: robots that lost control among teammates on the same lanes".to_string()
            } else {
                "the S-Net robots touched each other as often: their lanes meet at Home and near the source, where the trips bring them together".to_string()
            }
        },
        figure: "thesis-5.3-snet-trace.png".into(),
    });
    let paired: Vec<(f64, f64)> = net
        .iter()
        .filter_map(|a| {
            let b = on
                .iter()
                .find(|b| b.robots == a.robots && b.trips == a.trips)?;
            Some((a.time_s.mean, b.time_s.mean))
        })
        .collect();
    let faster = paired.iter().filter(|(a, b)| a < b).count();
    let agrees = 2 * faster > paired.len();
    // One robot's one round trip: its physical limit in each setup, so a reader sees that
    // both shuttle as far (§5.3 places the on-board source for that).
    let trip_limit = |cells: &[&CellSummary]| {
        cells
            .iter()
            .find(|c| c.robots == 1 && c.trips == 1)
            .and_then(|c| c.limit_s.as_ref())
            .map_or_else(|| "n/a".to_string(), |e| format!("{:.2} s", e.mean))
    };
    out.push(Claim {
        section: "§5.3, without noise".into(),
        quote: "For the third behavior, the s-net system not only performs much better under realistic situation, but even under ideal condition, it displays its benefit".into(),
        numbers: format!(
            "noise-free, the S-Net robots took less time per robot than the on-board ones in {faster} of {} cells (round trips of about the same length: one robot's one round trip has a physical limit of {} with the S-Net, {} without)",
            paired.len(),
            trip_limit(&net),
            trip_limit(&on)
        ),
        agrees,
        reason: if agrees {
            String::new()
        } else {
            "the on-board robots were faster in most cells: the S-Net robots' orienting start, their departures one after another and the lanes' detour one stripe aside cost more than the on-board robots lose to collisions".to_string()
        },
        figure: "thesis-5.3-tables.md".into(),
    });
    let thresholds: Vec<String> = s
        .cost
        .iter()
        .map(|(name, curve)| {
            let first = curve
                .iter()
                .find(|(_, share)| *share > 0.0)
                .map(|(c, _)| *c);
            let half = curve
                .iter()
                .find(|(_, share)| *share >= 0.5)
                .map(|(c, _)| *c);
            format!(
                "{name}: share {:.2} at a = {:.3}, first win at a = {}, half the cells at a = {}",
                curve.first().map_or(f64::NAN, |x| x.1),
                curve.first().map_or(f64::NAN, |x| x.0),
                first.map_or("never".to_string(), |c| format!("{c:.3}")),
                half.map_or("never".to_string(), |c| format!("{c:.3}"))
            )
        })
        .collect();
    let agrees = s.cost.iter().all(|(_, curve)| {
        curve.first().is_some_and(|x| x.1 == 0.0) && curve.iter().any(|x| x.1 > 0.0)
    });
    out.push(Claim {
        section: "§5.3, cost model".into(),
        quote: "for both the quadratic and linear cost function, there are thresholds below which the non-S-Net out-performs the S-Net".into(),
        numbers: format!(
            "C = N_r·C_r + N_s·C_s-el + a·(tᵏ + dᵏ), t and d per robot, coefficients in units of C_s-el: {}",
            thresholds.join("; ")
        ),
        agrees,
        reason: if agrees {
            String::new()
        } else {
            "the S-Net never became cheaper over the coefficients tried: its time and distance per robot are not lower than on board in enough cells to pay for the s-elements".to_string()
        },
        figure: "thesis-5.3-cost-linear.png".into(),
    });
}
