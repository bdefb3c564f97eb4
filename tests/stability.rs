//! End-to-end tests of `wigbench stability` (run the real binary on shipped data).
