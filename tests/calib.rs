//! End-to-end tests of `wigbench calib` (run the real binary on shipped data).
