//! Fitting speed on a large rig sweep (target: 10⁵ points in under 50 ms per fit).
//!
//! Run: `cargo bench -p calib --bench fit`. A plain harness (no framework): each case runs 15
//! times (`CALIB_BENCH_REPS`); the minimum and the median are printed, with the minimum's ratio
//! to a baseline measured in the same run, a single mean/sum pass over the same RPM and thrust
//! data (the least any fit must do). `CALIB_BENCH_ONLY=linear` runs one family (for
//! `valgrind --tool=callgrind`, whose instruction counts do not depend on machine load).
//! Data: 10⁵ points of T = 3.05e-7·n² N (the thesis rig's k·n² scale) over 1000..10000 RPM with
//! deterministic pseudo-random noise (LCG), so every run fits the same numbers.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use calib::select::compare;
use calib::{FitInput, FitOptions, ModelKind, fit};

const N: usize = 100_000;
/// Repetitions per case (`CALIB_BENCH_REPS` overrides, e.g. 1 under a profiler).
fn reps() -> usize {
    std::env::var("CALIB_BENCH_REPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&r| r > 0)
        .unwrap_or(15)
}
const TARGET: Duration = Duration::from_millis(50);

fn data() -> (Vec<f64>, Vec<f64>, Vec<u64>) {
    let mut state: u64 = 0x0201_15a9_u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut rpm = Vec::with_capacity(N);
    let mut t = Vec::with_capacity(N);
    for _ in 0..N {
        let n = 1000.0 + 9000.0 * uniform();
        rpm.push(n);
        t.push(3.05e-7 * n * n + 0.2 * (uniform() - 0.5));
    }
    let lines = (2..N as u64 + 2).collect();
    (rpm, t, lines)
}

/// (minimum, median) over the repetitions. The target is judged on the minimum: on a shared
/// machine (many builds on two cores) the median mostly measures waiting for a core.
fn median(mut f: impl FnMut()) -> (Duration, Duration) {
    let reps = reps();
    let mut v: Vec<Duration> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    v.sort();
    (v[0], v[reps / 2])
}

fn main() {
    let (rpm, t, lines) = data();
    let inp = FitInput {
        path: Path::new("bench"),
        rpm: &rpm,
        thrust_n: &t,
        lines: &lines,
    };
    let opts = FitOptions::default();
    let base = median(|| {
        let (mut sr, mut st) = (0.0, 0.0);
        for (a, b) in rpm.iter().zip(&t) {
            sr += a;
            st += b;
        }
        black_box((sr / N as f64, st / N as f64));
    });
    println!("calib fit benchmark: {N} points, {} runs per case", reps());
    let (base, base_med) = base;
    println!(
        "  {:<28} {:>10.3} ms min {:>10.3} ms median  (baseline)",
        "mean/sum pass",
        base.as_secs_f64() * 1e3,
        base_med.as_secs_f64() * 1e3
    );
    let mut all_ok = true;
    let mut case = |name: &str, (d, med): (Duration, Duration), single_fit: bool| {
        let ok = !single_fit || d < TARGET;
        all_ok &= ok;
        println!(
            "  {:<28} {:>10.3} ms min {:>10.3} ms median {:>8.1}× baseline{}",
            name,
            d.as_secs_f64() * 1e3,
            med.as_secs_f64() * 1e3,
            d.as_secs_f64() / base.as_secs_f64().max(1e-9),
            if single_fit {
                if ok {
                    "  < 50 ms: ok"
                } else {
                    "  >= 50 ms: TOO SLOW"
                }
            } else {
                ""
            }
        );
    };
    let d = median(|| {
        black_box(calib::tdist::t975(black_box(N - 2)));
    });
    case("t quantile (dof 99998)", d, false);
    // `CALIB_BENCH_ONLY=NAME` runs one family only (for a profiler).
    let only = std::env::var("CALIB_BENCH_ONLY").ok();
    for m in ModelKind::ALL {
        if only.as_deref().is_some_and(|o| o != m.name()) {
            continue;
        }
        let d = median(|| {
            black_box(fit(&inp, m, &opts).unwrap());
        });
        case(&format!("fit {}", m.name()), d, true);
    }
    if only.is_some() {
        return;
    }
    let d = median(|| {
        black_box(
            fit(
                &inp,
                ModelKind::Linear,
                &FitOptions {
                    weights: None,
                    robust: true,
                },
            )
            .unwrap(),
        );
    });
    case("fit linear --robust (IRLS)", d, false);
    let d = median(|| {
        black_box(compare(&inp, &opts).unwrap());
    });
    case("auto (all 5 families)", d, false);
    println!(
        "  target: every single-model fit < 50 ms (minimum of the runs): {}",
        if all_ok { "met" } else { "NOT met" }
    );
}
