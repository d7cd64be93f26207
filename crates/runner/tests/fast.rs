//! Issue 15: one partition per evaluation, and lean JSON reports.

use std::path::{Path, PathBuf};
use std::process::Command;

use gvcover_partition::Retain;
use gvcover_runner::{
    GradientEntry, Scenario, evaluate, evaluate_retaining, evaluate_with_gradients, gradients,
    gradients_with,
};

use crate::common::Scratch;

fn shipped() -> Vec<PathBuf> {
    crate::common::shipped_scenarios()
}

fn bits(g: &GradientEntry) -> Vec<u64> {
    match *g {
        GradientEntry::Ptz {
            x,
            y,
            z,
            pan,
            tilt,
            zoom,
        } => [x, y, z, pan, tilt, zoom].map(f64::to_bits).to_vec(),
        GradientEntry::Disk { x, y } => [x, y].map(f64::to_bits).to_vec(),
    }
}

#[test]
fn the_gradient_from_the_evaluation_equals_a_fresh_one_bit_for_bit() {
    for file in shipped() {
        let s = Scenario::load(&file).unwrap();
        let e = evaluate(&s).unwrap();
        let reused = gradients_with(&s, &e).unwrap();
        let fresh = gradients(&s).unwrap();
        assert_eq!(reused.len(), s.swarm().len());
        let (a, b): (Vec<_>, Vec<_>) = (
            reused.iter().map(bits).collect(),
            fresh.iter().map(bits).collect(),
        );
        assert_eq!(a, b, "{}", file.display());
    }
}

/// `gvcover eval`'s two evaluations keep no cells (at 100,000 disk agents the covered cells were
/// about 1 GB) and are otherwise the full evaluation, with the same gradient, bit for bit.
#[test]
fn the_eval_commands_evaluations_keep_no_cells_and_change_nothing_else() {
    for file in shipped() {
        let s = Scenario::load(&file).unwrap();
        let full = evaluate(&s).unwrap();
        let expected = gradients_with(&s, &full).unwrap();
        let (one_pass, gradient) = evaluate_with_gradients(&s).unwrap();
        let table = evaluate_retaining(&s, Retain::ReportsOnly).unwrap();
        for e in [&one_pass, &table] {
            assert!(
                e.covered_cells.is_empty() && e.gv_cells.is_empty(),
                "{}",
                file.display()
            );
        }
        let stripped = gvcover_partition::Evaluation {
            gv_cells: Vec::new(),
            covered_cells: Vec::new(),
            ..full
        };
        assert_eq!(
            format!("{one_pass:?}"),
            format!("{stripped:?}"),
            "{}",
            file.display()
        );
        assert_eq!(
            format!("{table:?}"),
            format!("{stripped:?}"),
            "{}",
            file.display()
        );
        let (a, b): (Vec<_>, Vec<_>) = (
            gradient.iter().map(bits).collect(),
            expected.iter().map(bits).collect(),
        );
        assert_eq!(a, b, "{}", file.display());
    }
}

#[test]
fn eval_geometry_chooses_the_rings_and_needs_json() {
    let file = shipped()
        .into_iter()
        .find(|f| f.ends_with("gv-square.toml"))
        .unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_gvcover"))
            .arg("eval")
            .arg(&file)
            .args(args)
            .output()
            .unwrap()
    };
    let json = |args: &[&str]| -> serde_json::Value {
        let out = run(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let default = json(&["--json"]);
    let all = json(&["--json", "--geometry", "all"]);
    assert_eq!(default, all, "all is the default");
    let footprints = json(&["--json", "--geometry", "footprints"]);
    let none = json(&["--json", "--geometry", "none"]);
    for (i, a) in all["agents"].as_array().unwrap().iter().enumerate() {
        let (f, n) = (&footprints["agents"][i], &none["agents"][i]);
        assert!(a["cell"].is_array());
        assert_eq!(f["footprint"], a["footprint"]);
        assert_eq!(f["guaranteed_footprint"], a["guaranteed_footprint"]);
        assert!(f.get("cell").is_none());
        for key in ["footprint", "guaranteed_footprint", "cell"] {
            assert!(n.get(key).is_none(), "{key}");
        }
        for key in ["index", "cell_measure", "covered_measure", "gradient"] {
            assert_eq!(n[key], a[key], "{key}");
        }
    }
    assert_eq!(none["H"], all["H"]);
    // --geometry belongs to --json, and only three values are known: usage errors, exit 2.
    assert_eq!(run(&["--geometry", "none"]).status.code(), Some(2));
    let bad = run(&["--json", "--geometry", "cells"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(bad.stdout.is_empty());
}

/// A fresh, existing directory under the system's temporary directory, removed when dropped.
fn scratch(name: &str) -> Scratch {
    let dir = crate::common::scratch(&format!("fast-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `gv-square.toml` with its agents in `agents.csv` instead of `[[agents]]` tables.
const GV_SQUARE_HEAD: &str = "name = \"gv-square\"\n\
    agents_csv = \"agents.csv\"\n\
    [region]\nouter = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]\n\
    [sensor]\nkind = \"disk\"\n[partition]\nkind = \"gv\"\n\
    [control]\nlaw = \"gradient\"\ndt = 0.1\nduration = 0.3\n[control.gains]\nxy = 1.0\n";

const GV_SQUARE_CSV: &str = "x,y,radius,uncertainty_horizontal\n\
    0.3,0.3,0.45,0.1\n0.4,0.8,0.37,0.12\n0.7,0.4,0.49,0.09\n\
    0.8,0.7,0.35,0.05\n0.6,1.3,0.34,0.06\n1.1,1.2,0.7,0.15\n";

fn write_csv_scenario(dir: &Path, head: &str, csv: &str) -> PathBuf {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, head).unwrap();
    std::fs::write(dir.join("agents.csv"), csv).unwrap();
    file
}

#[test]
fn agents_from_csv_are_the_agents_of_the_tables() {
    let dir = scratch("csv-same");
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, GV_SQUARE_CSV);
    let from_csv = Scenario::load(&file).unwrap();
    assert!(from_csv.agents_from_csv());
    let tables = Scenario::load(
        &shipped()
            .into_iter()
            .find(|f| f.ends_with("gv-square.toml"))
            .unwrap(),
    )
    .unwrap();
    assert!(!tables.agents_from_csv());
    assert_eq!(from_csv.swarm(), tables.swarm());
    let (a, b) = (evaluate(&from_csv).unwrap(), evaluate(&tables).unwrap());
    assert_eq!(a.h.to_bits(), b.h.to_bits());
    // Columns in another order, spaces, CRLF and a trailing blank line read the same.
    let shuffled = "radius , y, x,uncertainty_horizontal\r\n0.45,0.3,0.3,0.1\r\n0.37,0.8,0.4,0.12\r\n\
                    0.49,0.4,0.7,0.09\r\n0.35,0.7,0.8,0.05\r\n0.34,1.3,0.6,0.06\r\n0.7,1.2,1.1,0.15\r\n\r\n";
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, shuffled);
    assert_eq!(Scenario::load(&file).unwrap().swarm(), tables.swarm());
}

#[test]
fn csv_problems_name_the_csv_file_row_and_column() {
    let dir = scratch("csv-problems");
    let csv = "x,y,radius\n0.3,0.3,0.45\n0.4,0.8,-0.5\n0.7,nan,0.4\n1,2,abc\n";
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, csv);
    let e = Scenario::load(&file).unwrap_err();
    let csv_path = dir.join("agents.csv");
    let c = csv_path.display();
    assert_eq!(
        e.to_string(),
        format!("{c}:5:5: agents[3].radius = \"abc\": must be a number"),
        "a value that is no number stops before validation"
    );
    let csv = "x,y,radius\n0.3,0.3,0.45\n0.4,0.8,-0.5\n0.7,nan,0.4\n";
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, csv);
    let e = Scenario::load(&file).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{c}:3:9: agents[1].radius = -0.5: must not be negative\n\
             {c}:4:5: agents[2].position[1] = nan: must be a finite number"
        )
    );
    // The command: exit 2, every problem on stderr.
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .arg("eval")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("agents.csv:3:9: agents[1].radius"));
    // PTZ limits are checked as for tables.
    let ptz_head = "name = \"ptz\"\nagents_csv = \"agents.csv\"\n\
        [region]\nouter = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]\n\
        [sensor]\nkind = \"ptz\"\naltitude_range = [0.3, 2.3]\ntilt_max_deg = 30.0\n\
        half_fov_range_deg = [15.0, 35.0]\n";
    let file = write_csv_scenario(
        &dir,
        ptz_head,
        "x,y,z,half_fov_deg,radius\n1,1,0.5,20,\n2,2,0.5,50,\n",
    );
    let e = Scenario::load(&file).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{c}:3:9: agents[1].half_fov_deg = 50: must lie in [15, 35] (sensor.half_fov_range_deg)"
        )
    );
    // A missing required column, a missing file, and both ways at once.
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, "x,radius\n1,0.5\n");
    let e = Scenario::load(&file).unwrap_err();
    assert!(
        e.to_string()
            .contains("agents.csv:1:1: agents_csv: the header has no column y"),
        "{e}"
    );
    let missing = GV_SQUARE_HEAD.replace("agents.csv", "nowhere.csv");
    let file = write_csv_scenario(&dir, &missing, GV_SQUARE_CSV);
    let e = Scenario::load(&file).unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with(&format!(
            "{}:2:14: agents_csv = \"nowhere.csv\": cannot read",
            file.display()
        )),
        "{text}"
    );
    let both = format!("{GV_SQUARE_HEAD}[[agents]]\nposition = [1, 1]\nradius = 0.5\n");
    let file = write_csv_scenario(&dir, &both, GV_SQUARE_CSV);
    let e = Scenario::load(&file).unwrap_err();
    assert!(e.to_string().contains("not both"), "{e}");
}

#[test]
fn a_run_of_csv_agents_writes_final_agents_csv_beside_final_toml() {
    let dir = scratch("csv-run");
    let file = write_csv_scenario(&dir, GV_SQUARE_HEAD, GV_SQUARE_CSV);
    let out_dir = dir.join("out");
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", "--quiet", "--out"])
        .arg(&out_dir)
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let toml = std::fs::read_to_string(out_dir.join("final.toml")).unwrap();
    assert!(toml.contains("agents_csv = \"final-agents.csv\""), "{toml}");
    assert!(!toml.contains("[[agents]]"));
    let csv = std::fs::read_to_string(out_dir.join("final-agents.csv")).unwrap();
    assert!(
        csv.starts_with("x,y,radius,uncertainty_horizontal\n"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 7);
    // final.toml reads back to the final state that final.json evaluates.
    let last = Scenario::load(&out_dir.join("final.toml")).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("final.json")).unwrap()).unwrap();
    assert_eq!(json["H"].as_f64().unwrap(), evaluate(&last).unwrap().h);
}
