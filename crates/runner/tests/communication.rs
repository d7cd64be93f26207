//! `[communication]`: each agent's cell from the agents within range.

use gvcover_control::local::neighbours;
use gvcover_control::safe_range_m;
use gvcover_runner::{Scenario, Simulation};

use crate::common::{run_to, scenarios, scratch};

/// A shipped scenario's text, shortened to `duration` s (its `duration = …` line replaced).
fn text(file: &str, duration: f64) -> String {
    let t = std::fs::read_to_string(scenarios().join(file)).unwrap();
    let line = t
        .lines()
        .find(|l| l.starts_with("duration = "))
        .unwrap()
        .to_owned();
    t.replace(&line, &format!("duration = {duration}"))
}

/// `text` without its `[communication]` table (the full-information run).
fn without_communication(text: &str) -> String {
    text.replace("[communication]\nrange_m = 1.2\n", "")
}

fn parse(text: &str) -> Scenario {
    Scenario::parse(text, "c.toml".as_ref()).unwrap()
}

/// Every state of a run of `scenario` (the start and each step), and the largest safe range
/// over them.
fn states(scenario: &Scenario) -> (Vec<Vec<f64>>, f64, Vec<(f64, f64)>) {
    let mut sim = Simulation::new(scenario).unwrap();
    let mut out = vec![sim.state()];
    let mut safe = safe_range_m(sim.swarm()).unwrap();
    let mut h = vec![(sim.evaluation().h, sim.h_local().unwrap_or(f64::NAN))];
    for _ in 0..sim.steps_planned() {
        sim.step().unwrap();
        out.push(sim.state());
        safe = safe.max(safe_range_m(sim.swarm()).unwrap());
        h.push((sim.evaluation().h, sim.h_local().unwrap_or(f64::NAN)));
    }
    (out, safe, h)
}

/// Whether, at some state, some agent does not see every other (the range prunes for real).
fn prunes(scenario: &Scenario, states: &[Vec<f64>], range_m: f64) -> bool {
    let n = scenario.swarm().len();
    states.iter().any(|s| {
        let swarm = gvcover_runner::session::swarm_with_state(scenario.swarm(), s).unwrap();
        (0..n).any(|i| neighbours(&swarm, i, range_m).len() < n)
    })
}

/// The area error of flattening every guaranteed disk of `scenario`: `Σ 2π ρ_i chord_m`.
fn flattening(scenario: &Scenario) -> f64 {
    let chord = gvcover_geometry::Tolerance::for_extent(scenario.region().extent()).chord_m;
    scenario
        .swarm()
        .disk_agents()
        .unwrap()
        .iter()
        .map(|a| std::f64::consts::TAU * (a.radius_m - a.uncertainty_m) * chord)
        .sum()
}

fn max_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_range_at_least_the_safe_radius_gives_the_full_information_run_of_disks() {
    let base = text("communication-square.toml", 3.0);
    let full = parse(&without_communication(&base));
    let (reference, safe, _) = states(&full);
    assert!((safe - 2.2).abs() < 1e-12, "2 r^s + 2 r^u = {safe}");
    let local = parse(&base.replace("range_m = 1.2", &format!("range_m = {safe}")));
    let (got, _, h) = states(&local);
    assert!(prunes(&full, &reference, safe), "the range must prune");
    // Every agent's direction from its neighbourhood is the full-information one bit for bit:
    // the covered cells the gradient reads are built from the guaranteed disks, and the far
    // agents change no operation on them (docs/model.md §13).
    assert_eq!(
        reference,
        got,
        "max difference {}",
        max_difference(&reference, &got)
    );
    // The local objectives add up to H bit for bit: each `H_i` is the covered measure the
    // global evaluation has.
    for (k, (h, h_local)) in h.iter().enumerate() {
        assert_eq!(
            h.to_bits(),
            h_local.to_bits(),
            "step {k}: H {h}, H_local {h_local}"
        );
    }
}

#[test]
fn a_range_at_least_the_safe_radius_gives_the_full_information_run_of_ptz_cameras_bit_for_bit() {
    // Section 5.2 case 1 without noise: the quality partition of a camera only reads the
    // cameras whose footprints can overlap its own, so the local views are the global one
    // bit for bit.
    let base = text("noise-square.toml", 4.0).replace(
        "[noise]                              # our choice of seed\nlocalisation = { kind = \"uniform\", seed = 7 }\n",
        "",
    );
    let full = parse(&base);
    assert!(full.noise().is_none());
    let (reference, safe, _) = states(&full);
    let local = parse(&format!("{base}\n[communication]\nrange_m = {safe}\n"));
    let (got, _, _) = states(&local);
    assert!(prunes(&full, &reference, safe), "the range must prune");
    assert_eq!(
        reference,
        got,
        "max difference {}",
        max_difference(&reference, &got)
    );
}

#[test]
fn a_short_range_changes_the_run_and_every_agent_believes_it_covers_at_least_its_share() {
    let base = text("communication-square.toml", 3.0);
    let (reference, _, _) = states(&parse(&without_communication(&base)));
    let local = parse(&base);
    let (got, _, h) = states(&local);
    assert!(max_difference(&reference, &got) > 1e-3);
    // A GV cell built from fewer agents contains the true one: the agents' local objectives add
    // up to at least the true H, and at the start (packed agents) to strictly more.
    let slack = flattening(&local);
    for (k, (h, h_local)) in h.iter().enumerate() {
        assert!(*h_local >= h - slack, "step {k}: H {h}, H_local {h_local}");
    }
    // Packed at the start every agent hears its grid neighbours (0.8 and 1.13 m away), which
    // set its cell; as they spread they lose each other and count area twice.
    assert!((h[0].1 - h[0].0).abs() <= slack, "{:?}", h[0]);
    let (h_end, h_local_end) = *h.last().unwrap();
    assert!(
        h_local_end > 1.2 * h_end,
        "H {h_end}, H_local {h_local_end}"
    );
    // The outputs report both.
    let dir = scratch("communication");
    let summary = run_to(&local, &dir);
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert!(series.starts_with("t,H,coverage,quality_ratio,H_local\n"));
    assert_eq!(summary.h_local, Some(h.last().unwrap().1));
    let json = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(json.contains("\"H_local\""), "{json}");
    let back = parse(&std::fs::read_to_string(dir.join("final.toml")).unwrap());
    assert_eq!(back.communication(), local.communication());
}
