//! Host-side vortex-lattice solver (work in progress; see issue 5).
