//! `gvcover eval` without the file reading: [`gvcover_runner::evaluate`] of the paper's scenarios.
//!
//! Each scenario is loaded once (outside the timing); the bench measures the partition, the
//! footprints and the objective `H`. The target of the issue is a median under 1 ms for
//! `planning-square`.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gvcover_runner::{Scenario, evaluate};

/// The scenario file `scenarios/<name>.toml` of the workspace.
fn scenario(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("eval");
    group.measurement_time(Duration::from_secs(5));
    for name in ["planning-square", "gv-square"] {
        let s = scenario(name);
        // Fail loudly before timing if the scenario does not evaluate.
        evaluate(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        group.bench_function(name, |b| b.iter(|| evaluate(black_box(&s))));
    }
    group.finish();
}

criterion_group!(benches, eval);
criterion_main!(benches);
