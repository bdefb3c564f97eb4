//! End-to-end tests of `wigbench ingest` (run the real binary on shipped data).
