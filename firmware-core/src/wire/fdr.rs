//! Eagle Tree eLogger / Data Recorder `.FDR` text export (telemetry-formats.md §1.2–§1.6).
//!
//! The export is plain text, one record per line (CRLF or LF), fields separated by runs of
//! whitespace: model name, setup line, `All Sessions` + range, `Session N` + range blocks, the
//! column header line, then one data row per sample with one field per header column.
//!
//! * [`HeaderParser`] / [`Header`]: the header, one line at a time (name, interval, hardware,
//!   software version, session count and ranges, column map).
//! * [`ColumnMap`] / [`Column`]: columns by name (order differs between 5.x and ≥ 6.x; unknown
//!   names are kept with their position).
//! * [`Row`]: one data line parsed into raw cells ([`Cell`]) with SI accessors
//!   (`voltage_v`, `current_a`, `temperature_c`, ...), event decoding and temperature
//!   sentinels (-4596 ⇒ °F file, -2731 ⇒ °C file, both "no sensor"), and `emit` back to text.
//!
//! Units: `PackVolt*100` → V, `Amps*100` / `ServoCurrent*100` → A, `Temp*10` → degrees in the
//! software's unit (converted to °C by the caller's [`TempUnit`]), `GForce*100` → g,
//! `HDOP*10` → HDOP, `Milliseconds` → ms. `RPM`/`RPM2` are already mechanical RPM.
//! `Altitude`, `Airspeed`, `GPSSpeed` are in the software's display units (not in the file).
//!
//! No-panic contract: every function takes bytes and returns a value or an [`FdrError`]
//! naming the line; storage is fixed-size (capacities below) and overflow comes back as an
//! error or a counted/flagged value, never a panic.

mod column;
mod error;
mod header;
mod row;
mod text;

pub use column::{Column, ColumnMap, KNOWN_COLUMNS};
pub use error::FdrError;
pub use header::{
    Header, HeaderParser, RowRange, SETUP_HARDWARE, SETUP_INTERVAL_MS, SETUP_MIN_FIELDS,
    SETUP_SESSIONS, SETUP_VERSION,
};
pub use row::{
    Cell, EVENT_GPS, EVENT_RESTART, EVENT_SPEKTRUM, Event, EventKind, NO_SENSOR_C, NO_SENSOR_F,
    Row, TempUnit, Temperature,
};
pub use text::{Tokens, tokens};

/// Most columns a file may have (real files: 9 to 35).
pub const MAX_COLUMNS: usize = 48;
/// Longest column name, bytes (longest known: `SpektrumRightFades`, 18).
pub const MAX_NAME_LEN: usize = 32;
/// Text bytes one row may hold over all its text cells (`GPSUTC-ASCII` is 22 in the real
/// files; more text is a [`FdrError::BadCell`]).
pub const MAX_ROW_TEXT: usize = 64;
/// Longest model name kept, bytes (longer names are cut and flagged).
pub const MAX_MODEL_NAME: usize = 64;
/// Most setup-line numbers accepted (real files: 28 or 29).
pub const MAX_SETUP_FIELDS: usize = 32;
/// Most `Session N` ranges stored from the header (more are counted).
pub const MAX_HEADER_SESSIONS: usize = 32;

/// A column name.
pub type Name = heapless::String<MAX_NAME_LEN>;
