//! Writes the scale workload as scenario files, for the end-to-end benchmark (`benches/e2e.sh`)
//! and anyone who wants to try the commands at scale:
//!
//! ```sh
//! cargo run --release -p gvcover-benches --example scale_scenario -- 100000 target/e2e
//! ```
//!
//! writes `DIR/scale-N.toml` with `agents_csv = "scale-N-agents.csv"` and that CSV file: `N`
//! disk agents of [`uniform_disk_swarm`]`(N, 42, 0.5, 0.05)` (one per square metre of
//! `[0, √N]²`, sensing radius r^s = 0.5 m, uncertainty r^u = 0.05 m), GV cells, and a
//! `[control]` table of 100 gradient steps of 0.2 s. With a third argument `tables` it writes
//! `DIR/scale-N-tables.toml` too, the same scenario with `[[agents]]` tables (to compare the two
//! ways of reading a swarm).

use std::fmt::Write as _;
use std::path::PathBuf;

use gvcover_benches::uniform_disk_swarm;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = match args.next().map(|a| a.parse()) {
        Some(Ok(n)) if n > 0 => n,
        _ => {
            eprintln!("usage: scale_scenario N DIR [tables]   (N ≥ 1 agents)");
            std::process::exit(2);
        }
    };
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "target/e2e".into()));
    let tables = args.next().is_some_and(|a| a == "tables");
    let (region, agents) = uniform_disk_swarm(n, 42, 0.5, 0.05);
    let outer: Vec<String> = region
        .outer()
        .iter()
        .map(|p| format!("[{}, {}]", p.x, p.y))
        .collect();
    let head = format!(
        "name = \"scale-{n}\"\n\
         description = \"the scale workload: {n} disk agents, one per square metre, r^s 0.5 m, r^u 0.05 m\"\n"
    );
    let body = format!(
        "\n[region]\nouter = [{}]\n\n[sensor]\nkind = \"disk\"\n\n[uncertainty]\nhorizontal = 0.05\n\n\
         [partition]\nkind = \"gv\"\n\n[control]\nlaw = \"gradient\"\ndt = 0.2\nduration = 20.0\n\n[control.gains]\nxy = 0.25\n",
        outer.join(", ")
    );
    let csv_name = format!("scale-{n}-agents.csv");
    let mut csv = String::from("x,y,radius\n");
    let mut toml_agents = String::new();
    for a in &agents {
        let _ = writeln!(csv, "{},{},{}", a.q.x, a.q.y, a.radius_m);
        if tables {
            let _ = write!(
                toml_agents,
                "\n[[agents]]\nposition = [{}, {}]\nradius = {}\n",
                a.q.x, a.q.y, a.radius_m
            );
        }
    }
    let write = |name: &str, text: &str| {
        if let Err(e) =
            std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(dir.join(name), text))
        {
            eprintln!("cannot write {}: {e}", dir.join(name).display());
            std::process::exit(1);
        }
    };
    write(&csv_name, &csv);
    write(
        &format!("scale-{n}.toml"),
        &format!("{head}agents_csv = \"{csv_name}\"\n{body}"),
    );
    if tables {
        write(
            &format!("scale-{n}-tables.toml"),
            &format!("{head}{body}{toml_agents}"),
        );
    }
    eprintln!("wrote {}/scale-{n}.toml and {csv_name}", dir.display());
}
