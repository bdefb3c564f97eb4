//! End-to-end tests of `wigbench aero` (run the real binary on shipped data).
