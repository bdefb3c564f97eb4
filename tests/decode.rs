//! End-to-end tests of `wigbench decode` (run the real binary on shipped data).
