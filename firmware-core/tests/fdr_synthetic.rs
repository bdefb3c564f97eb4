//! Property test on synthetic `.FDR` files built from the layout of telemetry-formats.md §1.2
//! (header lines) and §1.3 (column names and scales): a random subset of the known columns in
//! random order (plus unknown names), random rows with restart rows, random separators and
//! line ends. Every value must come back from the column it was written to (columns are mapped
//! by name, §1.5 pitfall 1), and sessions must split on the restart rows (§1.4).
mod fdr_util;

use fdr_util::decode;
use firmware_core::stream::SampleSource;
use firmware_core::wire::fdr::{Column, TempUnit, Temperature};
use proptest::prelude::*;

/// Integer columns the generator fills, with (name, column, max raw value).
const INT_COLUMNS: [(&str, Column, i64); 7] = [
    ("PackVolt*100", Column::PackVolt, 7000),
    ("Amps*100", Column::Amps, 10_000),
    ("Temp1*10", Column::Temp1, 2000),
    ("RPM", Column::Rpm, 60_000),
    ("RPM2", Column::Rpm2, 60_000),
    ("Throttle", Column::Throttle, 210),
    ("Airspeed", Column::Airspeed, 120),
];

#[derive(Debug, Clone)]
struct Spec {
    /// Which INT_COLUMNS are present.
    present: Vec<bool>,
    /// Unknown extra columns.
    unknown: usize,
    /// Sort keys giving the column order.
    order: Vec<u32>,
    interval_ms: u32,
    /// Per row: restart?, raw values for INT_COLUMNS, unknown value, CRLF?
    rows: Vec<(bool, Vec<i64>, i64, bool)>,
    /// Temp1 no-sensor (°C sentinel) on every row.
    temp_sentinel: bool,
    sep: &'static str,
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        proptest::collection::vec(any::<bool>(), INT_COLUMNS.len()),
        0usize..3,
        proptest::collection::vec(any::<u32>(), INT_COLUMNS.len() + 4 + 3),
        prop_oneof![Just(100u32), Just(250u32)],
        proptest::collection::vec(
            (
                proptest::bool::weighted(0.1),
                proptest::collection::vec(0i64..60_000, INT_COLUMNS.len()),
                -5000i64..5000,
                any::<bool>(),
            ),
            0..80,
        ),
        any::<bool>(),
        prop_oneof![Just(" "), Just("  "), Just("\t")],
    )
        .prop_map(
            |(present, unknown, order, interval_ms, rows, temp_sentinel, sep)| Spec {
                present,
                unknown,
                order,
                interval_ms,
                rows,
                temp_sentinel,
                sep,
            },
        )
}

/// Column names in file order: (name, Some(index into INT_COLUMNS) / None for the others).
fn layout(s: &Spec) -> Vec<(String, Option<usize>)> {
    let mut cols: Vec<(u32, String, Option<usize>)> = Vec::new();
    for (i, (name, _, _)) in INT_COLUMNS.iter().enumerate() {
        if s.present[i] {
            cols.push((s.order[i], name.to_string(), Some(i)));
        }
    }
    for (k, name) in ["Milliseconds", "IsEvent", "EventError", "EventData"]
        .iter()
        .enumerate()
    {
        cols.push((s.order[INT_COLUMNS.len() + k], name.to_string(), None));
    }
    for u in 0..s.unknown {
        cols.push((
            s.order[INT_COLUMNS.len() + 4 + u],
            format!("Mystery{u}*7"),
            None,
        ));
    }
    cols.sort_by_key(|c| c.0);
    cols.into_iter().map(|(_, n, i)| (n, i)).collect()
}

fn clamp(i: usize, v: i64) -> i64 {
    v % (INT_COLUMNS[i].2 + 1)
}

fn render(s: &Spec) -> Vec<u8> {
    let cols = layout(s);
    let restarts = s.rows.iter().filter(|r| r.0).count();
    let mut out = String::from("Synthetic WIG\n");
    let mut setup = vec!["0".to_string(); 29];
    setup[22] = s.interval_ms.to_string();
    setup[23] = "73".into();
    setup[25] = "6.93".into();
    setup[27] = restarts.to_string();
    out += &setup.join(" ");
    out += &format!("\nAll Sessions\n0 {}\n", s.rows.len());
    let starts: Vec<usize> = (0..s.rows.len()).filter(|&i| s.rows[i].0).collect();
    for (k, &st) in starts.iter().enumerate() {
        let end = starts.get(k + 1).map_or(s.rows.len(), |&e| e);
        out += &format!("Session {}\n{} {}\n", k + 1, st, end.saturating_sub(1));
    }
    out += &cols
        .iter()
        .map(|c| c.0.as_str())
        .collect::<Vec<_>>()
        .join(s.sep);
    out += "\n";
    for (r, (restart, vals, unknown, crlf)) in s.rows.iter().enumerate() {
        let cells: Vec<String> = cols
            .iter()
            .map(|(name, idx)| match (name.as_str(), idx) {
                ("Milliseconds", _) => (r as u64 * u64::from(s.interval_ms)).to_string(),
                ("IsEvent", _) => u8::from(*restart).to_string(),
                ("EventError", _) => if *restart { "9" } else { "0" }.to_string(),
                ("EventData", _) => if *restart { "12" } else { "0" }.to_string(),
                ("Temp1*10", _) if s.temp_sentinel => "-2731".to_string(),
                (_, Some(i)) => clamp(*i, vals[*i]).to_string(),
                _ => unknown.to_string(),
            })
            .collect();
        out += &cells.join(s.sep);
        out += if *crlf { "\r\n" } else { "\n" };
    }
    out.into_bytes()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn synthetic_files_decode_by_column_name(s in spec()) {
        let bytes = render(&s);
        let d = decode(&bytes);
        prop_assert!(d.decoder.errors().is_empty(), "{:?}", d.decoder.errors());
        let h = d.decoder.header().unwrap();
        prop_assert_eq!(h.interval_ms(), s.interval_ms);
        prop_assert_eq!(h.columns().len(), layout(&s).len());
        prop_assert_eq!(h.columns().unknown().count(), s.unknown);
        prop_assert_eq!(d.rows.len(), s.rows.len());
        for (r, ((row, info), (restart, vals, _, _))) in d.rows.iter().zip(&s.rows).enumerate() {
            prop_assert_eq!(row.milliseconds(), Some(r as i64 * i64::from(s.interval_ms)));
            prop_assert_eq!(row.is_restart(), *restart);
            prop_assert_eq!(info.index as usize, r);
            for (i, (_, col, _)) in INT_COLUMNS.iter().enumerate() {
                let want = s.present[i].then(|| clamp(i, vals[i]) as f64 / col.divisor());
                if *col == Column::Temp1 && s.temp_sentinel && s.present[i] {
                    prop_assert_eq!(row.temperature(1), Some(Temperature::NoSensor(TempUnit::Celsius)));
                } else {
                    prop_assert_eq!(row.scaled(*col), want);
                }
            }
        }
        // Sessions: one per restart row, plus one for rows before the first restart.
        let restarts = s.rows.iter().filter(|r| r.0).count();
        let leading = usize::from(!s.rows.is_empty() && !s.rows[0].0);
        prop_assert_eq!(d.decoder.sessions().len(), restarts + leading);
        prop_assert_eq!(
            d.decoder.sessions().iter().map(|x| x.rows as usize).sum::<usize>(),
            s.rows.len()
        );
        let chk = d.decoder.session_check().unwrap();
        prop_assert_eq!(chk.matching_starts, restarts);
        // Samples: one per non-event row, plus an RPM2 sample when that column exists.
        let plain = s.rows.iter().filter(|r| !r.0).count();
        let per_row = 1 + usize::from(s.present[4]);
        prop_assert_eq!(d.samples.len(), plain * per_row);
        let st = d.decoder.stats();
        prop_assert_eq!(st.bytes_in, bytes.len() as u64);
        prop_assert_eq!(st.frames_rejected, 0);
        prop_assert_eq!(st.bytes_skipped, 0);
    }
}
