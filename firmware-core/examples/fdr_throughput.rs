//! Decode throughput of the `.FDR` streaming decoder on the real export
//! `logs/eagletree/multi-session-2.fdr`, against a plain line-splitting baseline (count LFs and
//! sum the bytes) measured in the same run.
//!
//! Run: `cargo run --release -p firmware-core --example fdr_throughput`
use firmware_core::sample::MotorConfig;
use firmware_core::stream::SampleSource;
use firmware_core::stream::fdr::FdrDecoder;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../logs/eagletree/multi-session-2.fdr"
    );
    let one = std::fs::read(path).expect("read multi-session-2.fdr");
    let reps = 20;
    let mb = (one.len() * reps) as f64 / 1e6;

    let t = Instant::now();
    let mut lines = 0u64;
    let mut sum = 0u64;
    for _ in 0..reps {
        for &b in black_box(&one[..]) {
            lines += u64::from(b == b'\n');
            sum = sum.wrapping_add(u64::from(b));
        }
    }
    black_box((lines, sum));
    let base = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut samples = 0u64;
    let mut rows = 0u32;
    for _ in 0..reps {
        let mut d = FdrDecoder::new(0, MotorConfig::default());
        d.feed(black_box(&one[..]), &mut |s| {
            black_box(s);
            samples += 1;
        });
        d.flush(&mut |_| samples += 1);
        rows += d.rows();
    }
    let dec = t.elapsed().as_secs_f64();

    println!(
        "input {} bytes x {reps}, {} rows per pass, {} samples total",
        one.len(),
        rows / reps as u32,
        samples
    );
    println!("baseline (LF count + byte sum): {:8.1} MB/s", mb / base);
    println!("FdrDecoder (bytes -> samples):  {:8.1} MB/s", mb / dec);
    println!("ratio decoder/baseline: {:.3}", base / dec);
    println!(
        "decoder size {} bytes, Row size {} bytes",
        std::mem::size_of::<FdrDecoder>(),
        std::mem::size_of::<firmware_core::wire::fdr::Row>()
    );
}
