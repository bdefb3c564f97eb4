//! End-to-end tests of `wigbench replay` (run the real binary on shipped data).
