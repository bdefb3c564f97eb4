//! Live calibration-rig sessions: ESC telemetry + load cell → rig table → fit
//! (`wigbench calib record`, `wigbench calib loadcell`).
//!
//! * [`loadcell`]: the load-cell line protocol (a number, CSV fields or `key=value` pairs per
//!   line) and the tare/scale calibration that turns raw counts into newtons.
//! * [`steps`]: throttle/RPM step detection on the merged, timestamped streams, step averages
//!   with standard errors, zero-drift correction and up/down hysteresis.
//!
//! Units: s, rev/min, N. The rig table written by [`steps::write_rig_csv`] is what
//! `wigbench calib fit` reads (`rpm,thrust_n,...`).

pub mod loadcell;
pub mod steps;
