//! Calibration-rig curve fitting for wigbench (work in progress; see issue 3).
#![forbid(unsafe_code)]
