//! End-to-end tests of `wigbench hydro` (run the real binary on shipped data).
