//! `[[events]]`: agents that fail during a run.

use std::path::Path;

use gvcover_control::{Stepper, StepperConfig, law_by_name};
use gvcover_geometry::Tolerance;
use gvcover_runner::{Scenario, Swarm, evaluate};
use serde_json::Value;

use crate::common::{run_to, scenarios, scratch};

/// The shipped failure case shortened to `duration` s, its event moved to `at_s`.
fn failure_square(duration: f64, at_s: f64) -> Scenario {
    let path = scenarios().join("failure-square.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("duration = 150.0", &format!("duration = {duration}"))
        .replace("at_s = 60.0", &format!("at_s = {at_s}"));
    Scenario::parse(&text, "failure.toml".as_ref()).unwrap()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn error(text: &str) -> String {
    match Scenario::parse(text, "s.toml".as_ref()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A run with failures is the run of all agents up to the failure, then the run of the survivors
/// alone from where they are: the failed agents leave the partition and the objective.
#[test]
fn failed_agents_stop_and_the_survivors_run_as_if_alone() {
    // 8 steps of 0.2 s, agents 1 and 4 fail at 0.6 s, at the start of step 3 (0.6 / 0.2 = 3).
    let scenario = failure_square(1.6, 0.6);
    let dir = scratch("failure-survivors");
    let summary = run_to(&scenario, &dir);
    assert_eq!(summary.steps, 8);
    assert_eq!(
        summary
            .failed
            .iter()
            .map(|f| (f.agent, f.at_s))
            .collect::<Vec<_>>(),
        vec![(1, 0.6000000000000001), (4, 0.6000000000000001)]
    );

    // The reference: the stepper on all six for three steps, then on the four survivors.
    let spec = scenario.control().unwrap();
    let config = StepperConfig {
        dt_s: spec.dt_s(),
        gains: spec.gains(),
        monotone: spec.monotone(),
        max_halvings: gvcover_runner::simulate::MAX_HALVINGS,
    };
    let tol = Tolerance::for_extent(scenario.region().extent());
    let stepper = |swarm: Swarm| {
        Stepper::new(
            scenario.region().clone(),
            scenario.density().clone(),
            swarm,
            law_by_name("gradient").unwrap(),
            config,
            tol,
        )
        .unwrap()
    };
    let mut all = stepper(scenario.swarm().clone());
    for _ in 0..3 {
        all.step().unwrap();
    }
    let Swarm::Ptz { camera, agents } = all.swarm().clone() else {
        unreachable!()
    };
    let survivors: Vec<_> = [0, 2, 3, 5].iter().map(|&i| agents[i]).collect();
    let mut alone = stepper(Swarm::Ptz {
        camera,
        agents: survivors,
    });
    for _ in 3..8 {
        alone.step().unwrap();
    }
    assert_eq!(summary.h, alone.evaluation().h);
    assert_eq!(summary.coverage, alone.evaluation().coverage);

    // summary.json: every agent, the failed ones where they stopped.
    let s = read_json(&dir.join("summary.json"));
    let Swarm::Ptz { agents: end, .. } = alone.swarm() else {
        unreachable!()
    };
    for (k, &i) in [0, 2, 3, 5].iter().enumerate() {
        assert_eq!(s["agents"][i]["position"][0], end[k].pose.q.x);
        assert_eq!(s["agents"][i]["position"][1], end[k].pose.q.y);
    }
    for i in [1, 4] {
        assert_eq!(s["agents"][i]["position"][0], agents[i].pose.q.x);
        assert_eq!(s["agents"][i]["position"][2], agents[i].pose.z_m);
    }
    assert_eq!(s["failed"][0]["agent"], 1);
    assert_eq!(s["failed"][1]["agent"], 4);

    // trajectory.csv: agents 1 and 4 do not move from t = 0.6 on; the others do.
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 9 * 6);
    for agent in 0..6 {
        let track: Vec<&Vec<f64>> = rows.iter().filter(|r| r[1] == agent as f64).collect();
        let moved_after = track[3..].windows(2).any(|w| w[0][2..] != w[1][2..]);
        assert_eq!(moved_after, agent != 1 && agent != 4, "agent {agent}");
    }

    // final.json: the survivors with their own indices, the failed ones listed.
    let f = read_json(&dir.join("final.json"));
    let indices: Vec<u64> = f["agents"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["index"].as_u64().unwrap())
        .collect();
    assert_eq!(indices, vec![0, 2, 3, 5]);
    assert_eq!(f["failed"].as_array().unwrap().len(), 2);
    assert_eq!(f["H"], summary.h);

    // final.toml: a valid scenario of the four survivors, with their H.
    let fin = Scenario::load(&dir.join("final.toml")).unwrap();
    assert_eq!(fin.swarm().len(), 4);
    assert!(fin.events().is_empty());
    assert!((evaluate(&fin).unwrap().h - summary.h).abs() <= 1e-9 * summary.h);
}

#[test]
fn a_failure_takes_effect_at_the_first_step_at_or_after_its_time() {
    let s = failure_square(2.0, 0.5);
    assert_eq!(s.events()[0].step, 3);
    assert_eq!(s.events()[0].agents, vec![1, 4]);
    let s = failure_square(2.0, 0.6);
    assert_eq!(s.events()[0].step, 3);
    // Without events a run is unchanged: no `failed` key.
    let path = scenarios().join("planning-square.toml");
    let plain = Scenario::load(&path).unwrap();
    assert!(plain.events().is_empty());
}

const BASE: &str = r#"name = "t"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
[sensor]
kind = "disk"
[control]
law = "centroid"
dt = 0.5
duration = 10.0
[control.gains]
xy = 0.5
[[agents]]
position = [1.0, 1.0]
radius = 0.5
[[agents]]
position = [3.0, 3.0]
radius = 0.5
[[agents]]
position = [5.0, 1.0]
radius = 0.5
"#;

fn with_events(events: &str) -> String {
    format!("{BASE}{events}")
}

#[test]
fn events_are_validated_with_the_field_named() {
    assert!(
        Scenario::parse(
            &with_events("[[events]]\nat_s = 2.0\nfail = [0, 2]\n"),
            "s.toml".as_ref()
        )
        .is_ok()
    );
    let cases: [(&str, &[&str]); 9] = [
        (
            "[[events]]\nat_s = 2.0\nfail = [3]\n",
            &["events[0].fail[0] = 3", "agents 0 to 2"],
        ),
        (
            "[[events]]\nat_s = 2.0\nfail = [-1]\n",
            &["events[0].fail[0] = -1", "not an agent index"],
        ),
        (
            "[[events]]\nat_s = 10.0\nfail = [1]\n",
            &["events[0].at_s = 10", "(0, 10)", "control.duration"],
        ),
        (
            "[[events]]\nat_s = -1.0\nfail = [1]\n",
            &["events[0].at_s = -1"],
        ),
        (
            "[[events]]\nat_s = 1.0\nfail = [1]\n[[events]]\nat_s = 2.0\nfail = [1]\n",
            &["events[1].fail[0] = 1", "already fails in events[0]"],
        ),
        (
            "[[events]]\nat_s = 1.0\nfail = [0, 1, 2]\n",
            &["events", "at least one must remain"],
        ),
        ("[[events]]\nfail = [1]\n", &["events[0].at_s", "required"]),
        (
            "[[events]]\nat_s = 1.0\nfail = []\n",
            &["events[0].fail", "at least one agent"],
        ),
        ("[[events]]\nat_s = 1.0\nfail = [1]\nwhen = 3\n", &["when"]),
    ];
    for (events, words) in cases {
        let e = error(&with_events(events));
        for w in words {
            assert!(e.contains(w), "no {w:?} in {e:?}");
        }
        // Line and column of the offending value.
        assert!(e.contains("s.toml:"), "{e}");
    }
    // Events need a run, and not a flown one.
    let no_control = with_events("[[events]]\nat_s = 1.0\nfail = [1]\n").replace(
        "[control]\nlaw = \"centroid\"\ndt = 0.5\nduration = 10.0\n[control.gains]\nxy = 0.5\n",
        "",
    );
    let e = error(&no_control);
    assert!(e.contains("events") && e.contains("[control]"), "{e}");
}

#[test]
fn gvcover_run_rejects_bad_events_with_exit_2() {
    let dir = scratch("failure-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, with_events("[[events]]\nat_s = 2.0\nfail = [7]\n")).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", file.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("events[0].fail[0] = 7"), "{stderr}");
    assert!(!dir.join("out").exists());
}

/// The run directory of a run with failures reads back whole (`gvcover run` writes its replay
/// and figures from it; `final.toml` holds the survivors, `trajectory.csv` every agent): the
/// swarm of each step is the one the run evaluated then, failed agents out of it from the step
/// after their `at_s`, and the replay marks them.
#[test]
fn a_failure_run_directory_reads_back_with_the_swarm_of_each_step() {
    let dir = scratch("failure-rundir");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(scenarios().join("failure-square.toml"))
        .unwrap()
        .replace("duration = 150.0", "duration = 1.6")
        .replace("at_s = 60.0", "at_s = 0.6");
    let file = dir.join("failure.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("run");
    let o = crate::common::gvcover(
        &["run", file.to_str().unwrap(), "--quiet", "--out"]
            .into_iter()
            .chain([out.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for f in ["replay.html", "figures/partition.png", "figures/paths.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let run = gvcover_runner::rundir::RunData::read(&out).unwrap();
    assert_eq!(run.scenario.swarm().len(), 6);
    assert_eq!(
        run.failed.iter().map(|f| f.agent).collect::<Vec<_>>(),
        [1, 4]
    );
    // Their parameters come back from summary.json: the scenario's uncertainty.
    let Swarm::Ptz { agents, .. } = run.scenario.swarm() else {
        panic!("a PTZ run")
    };
    let Swarm::Ptz { agents: given, .. } = failure_square(1.6, 0.6).swarm().clone() else {
        panic!("a PTZ scenario")
    };
    for i in [1, 4] {
        assert_eq!(agents[i].uncertainty, given[i].uncertainty);
    }
    assert_eq!(run.trajectory.steps(), 9);
    for k in 0..run.trajectory.steps() {
        let alive = run.alive_at(k);
        // Step 3 starts at 0.6 s: its row is the last planned with all six.
        let expected: &[usize] = if k <= 3 {
            &[0, 1, 2, 3, 4, 5]
        } else {
            &[0, 2, 3, 5]
        };
        assert_eq!(alive, expected, "step {k}");
        // The swarm of each step is the one the run evaluated: its H is the time series'.
        let h = evaluate(&run.scenario_at(k)).unwrap().h;
        let written = run.series[k].h;
        assert!(
            (h - written).abs() <= 1e-9 * written.abs(),
            "step {k}: H {h} from the states read back, {written} in timeseries.csv"
        );
    }
    let page = std::fs::read_to_string(out.join("replay.html")).unwrap();
    assert!(
        page.contains("\"failed\":[1,4]"),
        "the replay marks the failed agents"
    );
}
