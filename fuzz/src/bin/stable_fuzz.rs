//! A stable-toolchain fuzz loop for machines where libFuzzer cannot be built: mutates a corpus
//! with a seeded xorshift and runs the same entry points as the libFuzzer targets under
//! `catch_unwind`, for a fixed wall time.
//!
//! `stable_fuzz <scenario_parser|partition> <seconds> <seed> <corpus file or dir>...`
//!
//! Crashing inputs are written to `fuzz/artifacts/<target>/stable-crash-<n>` and the loop goes on;
//! at the end it prints the number of executions and crashes.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Tokens that matter to the scenario format, spliced in by the mutator.
const TOKENS: &[&str] = &[
    "[region]",
    "[sensor]",
    "[[agents]]",
    "[density]",
    "[uncertainty]",
    "[partition]",
    "[control]",
    "[control.gains]",
    "outer",
    "holes",
    "kind",
    "\"ptz\"",
    "\"disk\"",
    "\"gaussian\"",
    "\"uniform\"",
    "\"voronoi\"",
    "\"gv\"",
    "\"quality\"",
    "\"exact\"",
    "\"paper\"",
    "position",
    "radius",
    "uncertainty",
    "half_fov_deg",
    "tilt_deg",
    "pan_deg",
    "altitude_range",
    "tilt_max_deg",
    "half_fov_range_deg",
    "mean",
    "covariance",
    "dt",
    "duration",
    "law",
    "monotone",
    "horizontal",
    "vertical",
    "name",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-0.0",
    "0",
    "1e-300",
    "1e6",
    "1e7",
    "89.999999",
    "90",
    "= ",
    "[",
    "]",
    ",",
    "\n",
    "\"",
    "{",
    "}",
    "#",
    "'''",
    "\"\"\"",
    "[[0,0],[1,0],[1,1],[0,1]]",
    "[0.5, 0.5, 0.5]",
];

fn mutate(rng: &mut XorShift, input: &[u8], corpus: &[Vec<u8>]) -> Vec<u8> {
    let mut v = input.to_vec();
    let rounds = 1 + rng.below(8);
    for _ in 0..rounds {
        let len = v.len();
        match rng.below(10) {
            0 if len > 0 => {
                let i = rng.below(len);
                v[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                v[i] = rng.next() as u8;
            }
            2 if len > 0 => {
                let i = rng.below(len);
                let n = 1 + rng.below((len - i).min(16));
                v.drain(i..i + n);
            }
            3 => {
                let i = rng.below(len + 1);
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                v.splice(i..i, t.iter().copied());
            }
            4 if len > 0 => {
                // Duplicate a chunk (repeats agents, tables, digits).
                let i = rng.below(len);
                let n = 1 + rng.below((len - i).min(64));
                let chunk = v[i..i + n].to_vec();
                let at = rng.below(len + 1);
                v.splice(at..at, chunk);
            }
            5 if !corpus.is_empty() => {
                // Splice with another corpus entry.
                let other = &corpus[rng.below(corpus.len())];
                if !other.is_empty() {
                    let i = rng.below(other.len());
                    let n = 1 + rng.below((other.len() - i).min(128));
                    let at = rng.below(len + 1);
                    v.splice(at..at, other[i..i + n].iter().copied());
                }
            }
            6 if len > 0 => {
                // Replace a digit run with an interesting number.
                let i = rng.below(len);
                if v[i].is_ascii_digit() {
                    let mut j = i;
                    while j < v.len() && (v[j].is_ascii_digit() || v[j] == b'.') {
                        j += 1;
                    }
                    let nums = ["0", "1e-3", "1e5", "1e300", "nan", "-1", "90", "0.0001"];
                    let t = nums[rng.below(nums.len())].as_bytes();
                    v.splice(i..j, t.iter().copied());
                }
            }
            7 if len > 0 => {
                // Arithmetic on a byte.
                let i = rng.below(len);
                v[i] = v[i].wrapping_add((rng.below(33) as u8).wrapping_sub(16));
            }
            8 if len > 1 => {
                v.truncate(rng.below(len));
            }
            _ => {
                let n = rng.below(8);
                for _ in 0..n {
                    v.push(rng.next() as u8);
                }
            }
        }
    }
    v.truncate(1 << 16);
    v
}

fn read_corpus(paths: &[PathBuf]) -> Vec<Vec<u8>> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
                .unwrap_or_default();
            entries.sort();
            files.extend(entries.into_iter().filter(|e| e.is_file()));
        } else {
            files.push(p.clone());
        }
    }
    files.iter().filter_map(|f| std::fs::read(f).ok()).collect()
}

fn save(dir: &Path, n: usize, data: &[u8]) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let path = dir.join(format!("stable-crash-{n}"));
    let _ = std::fs::write(&path, data);
    path
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 3 && args[1] == "show" {
        // Print a `partition` input as the swarm it decodes to.
        let data = std::fs::read(&args[2]).expect("readable input");
        println!("{:#?}", gvcover_fuzz::decode_partition(&data));
        return;
    }
    if args.len() < 4 {
        eprintln!("usage: stable_fuzz <scenario_parser|partition> <seconds> <seed> <corpus>...");
        std::process::exit(2);
    }
    let target: fn(&[u8]) = match args[1].as_str() {
        "scenario_parser" => gvcover_fuzz::scenario_parser,
        "partition" => gvcover_fuzz::partition,
        other => {
            eprintln!("unknown target {other}");
            std::process::exit(2);
        }
    };
    let seconds: u64 = args[2].parse().expect("seconds");
    let seed: u64 = args[3].parse().expect("seed");
    let mut corpus = read_corpus(&args[4..].iter().map(PathBuf::from).collect::<Vec<_>>());
    if corpus.is_empty() {
        corpus.push(Vec::new());
    }
    let artifacts = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("artifacts")
        .join(&args[1]);
    // Panics are caught and counted; keep their messages short.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("panic: {info}");
    }));
    let mut rng = XorShift(seed | 1);
    let start = Instant::now();
    let limit = Duration::from_secs(seconds);
    let (mut execs, mut crashes) = (0u64, 0usize);
    // Seeds first, unmutated.
    let seeds = corpus.clone();
    for s in &seeds {
        execs += 1;
        if std::panic::catch_unwind(|| target(s)).is_err() {
            crashes += 1;
            eprintln!("crash saved to {}", save(&artifacts, crashes, s).display());
        }
    }
    while start.elapsed() < limit {
        let base = corpus[rng.below(corpus.len())].clone();
        let input = mutate(&mut rng, &base, &corpus);
        execs += 1;
        if std::panic::catch_unwind(|| target(&input)).is_err() {
            crashes += 1;
            eprintln!(
                "crash saved to {}",
                save(&artifacts, crashes, &input).display()
            );
        } else if rng.below(64) == 0 && corpus.len() < 4096 {
            // Without coverage feedback, keep a sample of mutants to walk further from the seeds.
            corpus.push(input);
        }
    }
    println!(
        "{}: {} executions in {:.1} s, {} crashes",
        args[1],
        execs,
        start.elapsed().as_secs_f64(),
        crashes
    );
}
