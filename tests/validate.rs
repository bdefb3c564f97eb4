//! End-to-end tests of `wigbench validate` (run the real binary on shipped data).
