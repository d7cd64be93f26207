//! `[control] avoid_collisions` and `overlap` (issue 17 part 5): the shipped crowded scenario run
//! end to end with every pair checked in `trajectory.csv`, the fields' validation, and the round
//! trip through `final.toml`.

use gvcover_runner::Scenario;

use crate::common::{run_to, scenarios, scratch};

fn error(text: &str) -> String {
    match Scenario::parse(text, "s.toml".as_ref()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn crowded_text() -> String {
    std::fs::read_to_string(scenarios().join("crowded-avoid.toml")).unwrap()
}

/// `trajectory.csv` as `(t, agent, x, y)` rows.
fn trajectory(dir: &std::path::Path) -> Vec<(f64, usize, f64, f64)> {
    std::fs::read_to_string(dir.join("trajectory.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
            )
        })
        .collect()
}

/// The `coverage` column of `timeseries.csv`.
fn coverage_series(dir: &std::path::Path) -> Vec<f64> {
    std::fs::read_to_string(dir.join("timeseries.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect()
}

/// The smallest clearance between two disks of radius `r` over every pair of the `n` agents of
/// `rows` (`trajectory.csv`) and every step, each agent moving uniformly over the step (closed-form
/// closest approach): negative when two disks overlap at some instant.
fn worst_clearance(rows: &[(f64, usize, f64, f64)], n: usize, r: f64) -> f64 {
    let steps: Vec<&[(f64, usize, f64, f64)]> = rows.chunks(n).collect();
    let mut worst = f64::INFINITY;
    for w in steps.windows(2) {
        let (a, b) = (w[0], w[1]);
        for i in 0..n {
            for j in i + 1..n {
                let d0 = (a[j].2 - a[i].2, a[j].3 - a[i].3);
                let d1 = (b[j].2 - b[i].2, b[j].3 - b[i].3);
                let v = (d1.0 - d0.0, d1.1 - d0.1);
                let vv = v.0 * v.0 + v.1 * v.1;
                let s = if vv > 0.0 {
                    (-(d0.0 * v.0 + d0.1 * v.1) / vv).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                worst = worst.min((d0.0 + s * v.0).hypot(d0.1 + s * v.1) - 2.0 * r);
            }
        }
    }
    worst
}

/// The shipped crowded run with uniform noise and the four agents nearest the peak failing at
/// 2 s (`scenarios/crowded-fail-noise.toml`): `trajectory.csv` holds the true positions of all 16 (the failed where they stopped), and no
/// two true disks, live or failed, overlap at any instant; the survivors re-cover.
#[test]
fn a_noisy_crowded_run_with_failures_keeps_every_true_disk_apart() {
    let scenario = Scenario::load(&scenarios().join("crowded-fail-noise.toml")).unwrap();
    assert!(scenario.noise().is_some() && scenario.control().unwrap().avoid_collisions());
    let dir = scratch("collide-crowded-fail-noise");
    let summary = run_to(&scenario, &dir);
    assert_eq!(summary.failed.len(), 4);
    let rows = trajectory(&dir);
    let n = 16;
    assert_eq!(rows.len() as u64, n as u64 * (summary.steps + 1));
    // The failed agents did stop.
    let last = &rows[rows.len() - n..];
    let at_failure = &rows[10 * n..11 * n];
    for i in [10, 11, 14, 15] {
        assert_eq!((last[i].2, last[i].3), (at_failure[i].2, at_failure[i].3));
    }
    let worst = worst_clearance(&rows, n, 0.25);
    assert!(worst >= -1e-9, "two true disks overlap by {}", -worst);
    let coverage = coverage_series(&dir);
    // Row 11 is the first after the failure at 2 s (t = 2.2 s).
    assert!(
        coverage[coverage.len() - 1] > 1.2 * coverage[11],
        "no re-cover: {coverage:?}"
    );
}

#[test]
fn the_shipped_crowded_run_never_overlaps_and_covers_more() {
    let scenario = Scenario::parse(&crowded_text(), "crowded-avoid.toml".as_ref()).unwrap();
    let spec = scenario.control().unwrap();
    assert!(spec.avoid_collisions());
    let r = 0.25;
    let dir = scratch("collide-crowded");
    let summary = run_to(&scenario, &dir);
    let rows = trajectory(&dir);
    let n = 16;
    assert_eq!(rows.len() as u64, n as u64 * (summary.steps + 1));
    let worst = worst_clearance(&rows, n, r);
    // trajectory.csv rounds nothing away that matters: the slack is 1e-12 of the extent.
    assert!(worst >= -1e-9, "two disks overlap by {}", -worst);
    let coverage = coverage_series(&dir);
    assert!(
        coverage[coverage.len() - 1] > 2.0 * coverage[0],
        "the swarm froze: {coverage:?}"
    );
    // Written back: final.toml keeps the rule.
    let back = std::fs::read_to_string(dir.join("final.toml")).unwrap();
    let back = Scenario::parse(&back, &dir.join("final.toml")).unwrap();
    assert!(back.control().unwrap().avoid_collisions());
}

#[test]
fn an_overlapping_start_with_avoid_collisions_names_the_pair_and_the_remedy() {
    let text = crowded_text().replacen("position = [1.001, 0.5]", "position = [0.9, 0.5]", 1);
    let e = error(&text);
    assert!(
        e.contains("control.avoid_collisions")
            && e.contains("agents[0] and agents[1]")
            && e.contains("overlap = \"separate\""),
        "{e}"
    );
    // With the separate policy the same start is accepted, and written back.
    let text = text.replace(
        "\navoid_collisions = true\n",
        "\navoid_collisions = true\noverlap = \"separate\"\n",
    );
    let s = Scenario::parse(&text, "s.toml".as_ref()).unwrap();
    assert_eq!(
        s.control().unwrap().overlap(),
        gvcover_runner::control::OverlapPolicy::Separate
    );
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    assert_eq!(back.control().unwrap().overlap().name(), "separate");
}

#[test]
fn unknown_overlap_policies_and_non_boolean_avoid_collisions_are_refused_by_name() {
    let e =
        error(&crowded_text().replace("\navoid_collisions = true\n", "\noverlap = \"sideways\"\n"));
    assert!(
        e.contains("control.overlap") && e.contains("`paper`") && e.contains("`separate`"),
        "{e}"
    );
    let e = error(&crowded_text().replace(
        "\navoid_collisions = true\n",
        "\navoid_collisions = \"yes\"\n",
    ));
    assert!(
        e.contains("control.avoid_collisions") && e.contains("true or false"),
        "{e}"
    );
}
