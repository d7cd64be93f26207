//! The stepping type `Simulation`: the steps of `gvcover run`, the caller's velocities, and the
//! state checked against the limits.

use crate::common::scenarios;
use gvcover_runner::session::{DISK_STATE, PTZ_STATE, state};
use gvcover_runner::{RunError, Scenario, Simulation, StateError};

fn shipped(name: &str) -> Scenario {
    let path = scenarios().join(name);
    Scenario::load(&path).unwrap()
}

fn state_error(e: RunError) -> StateError {
    match e {
        RunError::State(s) => s,
        other => panic!("expected a state error, got {other:?}"),
    }
}

#[test]
fn the_laws_own_velocities_step_exactly_as_the_law() {
    // gv-square has the gain K_xy = 1, so dt · K · v = dt · v bit for bit.
    let scenario = shipped("gv-square.toml");
    let mut by_law = Simulation::new(&scenario).unwrap();
    let mut by_hand = Simulation::new(&scenario).unwrap();
    for _ in 0..5 {
        let v = by_hand.law_direction();
        let a = by_law.step().unwrap();
        let b = by_hand.step_with_velocities(&v).unwrap();
        assert_eq!(by_law.state(), by_hand.state());
        assert_eq!((a.t_s, a.h, a.coverage), (b.t_s, b.h, b.coverage));
    }
    assert_eq!(by_hand.steps(), 5);
    assert!((by_hand.time_s() - 0.5).abs() < 1e-12);
}

#[test]
fn setting_the_state_it_has_changes_nothing_and_keeps_the_clock() {
    let scenario = shipped("planning-square.toml");
    let mut sim = Simulation::new(&scenario).unwrap();
    sim.step().unwrap();
    sim.step().unwrap();
    let (before, h, t) = (sim.state(), sim.evaluation().h, sim.time_s());
    assert_eq!(before.len(), 6 * PTZ_STATE.len());
    sim.set_state(&before).unwrap();
    assert_eq!(sim.state(), before);
    assert_eq!(sim.evaluation().h, h);
    assert_eq!(sim.time_s(), t);
    // The next step is the one the law would have taken anyway.
    let mut reference = Simulation::new(&scenario).unwrap();
    for _ in 0..3 {
        reference.step().unwrap();
    }
    sim.step().unwrap();
    assert_eq!(sim.state(), reference.state());
}

#[test]
fn a_set_state_is_evaluated_and_stepped_from() {
    let scenario = shipped("gv-square.toml");
    let mut sim = Simulation::new(&scenario).unwrap();
    let mut s = sim.state();
    s[0] = 3.0;
    s[1] = 3.0;
    sim.set_state(&s).unwrap();
    let moved = scenario.with_swarm(sim.swarm().clone());
    let e = gvcover_runner::evaluate(&moved).unwrap();
    assert_eq!(sim.evaluation().h, e.h);
    assert_eq!(state(sim.swarm())[..2], [3.0, 3.0]);
}

#[test]
fn refused_states_name_the_agent_and_the_component_and_change_nothing() {
    let scenario = shipped("planning-square.toml");
    let mut sim = Simulation::new(&scenario).unwrap();
    let good = sim.state();
    let cases: Vec<(usize, f64, &str)> = vec![
        (
            2 * 6 + 4,
            f64::NAN,
            "agent 2, tilt = NaN: must be a finite number",
        ),
        (6 + 2, 1e3, "agent 1, z = 1000: must lie in"),
        (3 * 6 + 5, 1.5, "agent 3, half_fov = 1.5: must lie in"),
        (5 * 6, 2e6, "agent 5, x = 2000000: must be at most 1e6 m"),
        (
            4 * 6 + 3,
            f64::INFINITY,
            "agent 4, pan = inf: must be a finite number",
        ),
    ];
    for (k, value, message) in cases {
        let mut bad = good.clone();
        bad[k] = value;
        let e = state_error(sim.set_state(&bad).unwrap_err());
        assert!(e.to_string().starts_with(message), "{e} for {message}");
        assert_eq!(sim.state(), good);
    }
    let e = state_error(sim.set_state(&good[..good.len() - 1]).unwrap_err());
    assert_eq!(
        e.to_string(),
        "expected 36 values (6 agents × 6 components), got 35"
    );
}

#[test]
fn a_tilt_at_the_horizon_is_refused() {
    // h_max = 60° and δ_max = 35°: each within its own limit, together beyond the horizon.
    let path = scenarios().join("planning-square.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("tilt_max_deg = 30.0", "tilt_max_deg = 60.0");
    let scenario = Scenario::parse(&text, "wide.toml".as_ref()).unwrap();
    let mut sim = Simulation::new(&scenario).unwrap();
    let mut s = sim.state();
    s[4] = 60f64.to_radians();
    s[5] = 35f64.to_radians();
    let e = state_error(sim.set_state(&s).unwrap_err());
    assert!(
        e.to_string().starts_with("agent 0, tilt = 1.047")
            && e.to_string().contains("reaches the horizon"),
        "{e}"
    );
    s[4] = 50f64.to_radians();
    sim.set_state(&s).unwrap();
    assert_eq!(sim.state()[4], 50f64.to_radians());
}

#[test]
fn caller_velocities_are_limited_like_the_laws() {
    let scenario = shipped("planning-square.toml");
    let Some(gvcover_runner::Swarm::Ptz { camera, agents }) = Some(scenario.swarm()) else {
        panic!("a PTZ scenario");
    };
    let (l, rz) = (camera.limits, agents[0].uncertainty.vertical_m);
    let mut sim = Simulation::new(&scenario).unwrap();
    let n = sim.swarm().len();
    // Up, tilt and zoom far too fast: clamped to the limits, as the law's steps are.
    let mut v = vec![0.0; n * 6];
    for row in v.chunks_exact_mut(6) {
        row[2] = 1e6;
        row[4] = 1e6;
        row[5] = -1e6;
    }
    sim.step_with_velocities(&v).unwrap();
    let s = sim.state();
    assert_eq!(s[2], l.z_max_m - rz);
    assert_eq!(s[5], l.half_fov_min_rad);
    assert!(s[4] <= l.tilt_max_rad && s[4] + s[5] < std::f64::consts::FRAC_PI_2);
    assert_eq!(sim.steps(), 1);
}

#[test]
fn refused_velocities_leave_the_state_and_the_clock() {
    let scenario = shipped("gv-square.toml");
    let mut sim = Simulation::new(&scenario).unwrap();
    let before = sim.state();
    let n = sim.swarm().len();
    let mut v = vec![0.0; n * DISK_STATE.len()];
    v[3] = f64::NAN;
    let e = state_error(sim.step_with_velocities(&v).unwrap_err());
    assert_eq!(e.to_string(), "agent 1, y = NaN: must be a finite number");
    v[3] = 1e9;
    let e = state_error(sim.step_with_velocities(&v).unwrap_err());
    assert!(
        e.to_string()
            .starts_with("agent 1, y = 1000000000: moves the agent"),
        "{e}"
    );
    assert!(sim.step_with_velocities(&v[1..]).is_err());
    assert_eq!(sim.state(), before);
    assert_eq!(sim.steps(), 0);
}

#[test]
fn a_scenario_without_control_cannot_be_simulated() {
    let text = "name = \"one\"\n[region]\nouter = [[0, 0], [2, 0], [2, 2], [0, 2]]\n\
                [sensor]\nkind = \"disk\"\n[[agents]]\nposition = [1, 1]\nradius = 0.5\n";
    let scenario = Scenario::parse(text, "one.toml".as_ref()).unwrap();
    assert!(matches!(
        Simulation::new(&scenario),
        Err(RunError::NoControl)
    ));
}
