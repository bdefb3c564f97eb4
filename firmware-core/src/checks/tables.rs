//! Fixed-size prediction tables for the [`super::Checker`], built once and interpolated
//! linearly per sample. Memory: [`PredictionTable`] is 64 × (4 × 8 + 2) bytes ≈ 2.2 KiB,
//! [`StabilityTable`] 16 × 17 bytes; both are plain arrays (no heap).

/// Most speed points of a prediction table.
pub const TABLE_LEN: usize = 64;
/// Most h/c points of a stability table.
pub const STAB_LEN: usize = 16;
/// Reason bit: the speed lies outside the table's speed span.
pub const REASON_OUTSIDE_TABLE: u16 = 1 << 15;

/// Errors building a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableError {
    /// More points than the table holds.
    Full,
    /// Abscissae must be finite and strictly increasing.
    NotIncreasing,
}

/// Prediction at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// Savitsky hydrodynamic drag, N (meaningless when `invalid_reason != 0`).
    pub hydro_drag_n: f64,
    /// Aerodynamic drag of wing and body, N.
    pub aero_drag_n: f64,
    /// Aerodynamic lift, N.
    pub aero_lift_n: f64,
    /// Savitsky validity reason bits (0 = valid); the union of the two neighbouring points.
    pub invalid_reason: u16,
}

/// Prediction vs speed.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictionTable {
    len: usize,
    speed_mps: [f64; TABLE_LEN],
    hydro_drag_n: [f64; TABLE_LEN],
    aero_drag_n: [f64; TABLE_LEN],
    aero_lift_n: [f64; TABLE_LEN],
    invalid_reason: [u16; TABLE_LEN],
}

impl Default for PredictionTable {
    fn default() -> Self {
        PredictionTable {
            len: 0,
            speed_mps: [0.0; TABLE_LEN],
            hydro_drag_n: [0.0; TABLE_LEN],
            aero_drag_n: [0.0; TABLE_LEN],
            aero_lift_n: [0.0; TABLE_LEN],
            invalid_reason: [0; TABLE_LEN],
        }
    }
}

fn bracket(xs: &[f64], x: f64) -> Option<(usize, f64)> {
    let n = xs.len();
    if n == 0 || !x.is_finite() || x < xs[0] || x > xs[n - 1] {
        return None;
    }
    if n == 1 {
        return Some((0, 0.0));
    }
    // First index with xs[i] > x, minus one, kept inside [0, n-2].
    let i = xs.partition_point(|&v| v <= x).saturating_sub(1).min(n - 2);
    let w = (x - xs[i]) / (xs[i + 1] - xs[i]);
    Some((i, w))
}

fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + (b - a) * w
}

impl PredictionTable {
    /// Append one speed point (speeds strictly increasing).
    pub fn push(
        &mut self,
        speed_mps: f64,
        hydro_drag_n: f64,
        aero_drag_n: f64,
        aero_lift_n: f64,
        invalid_reason: u16,
    ) -> Result<(), TableError> {
        if self.len >= TABLE_LEN {
            return Err(TableError::Full);
        }
        if !speed_mps.is_finite() || (self.len > 0 && speed_mps <= self.speed_mps[self.len - 1]) {
            return Err(TableError::NotIncreasing);
        }
        let i = self.len;
        self.speed_mps[i] = speed_mps;
        self.hydro_drag_n[i] = hydro_drag_n;
        self.aero_drag_n[i] = aero_drag_n;
        self.aero_lift_n[i] = aero_lift_n;
        self.invalid_reason[i] = invalid_reason;
        self.len += 1;
        Ok(())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Interpolated prediction at `speed_mps`; `None` outside the table's span.
    pub fn at(&self, speed_mps: f64) -> Option<Prediction> {
        let (i, w) = bracket(&self.speed_mps[..self.len], speed_mps)?;
        let j = (i + 1).min(self.len - 1);
        let reason = if w == 0.0 {
            self.invalid_reason[i]
        } else {
            self.invalid_reason[i] | self.invalid_reason[j]
        };
        Some(Prediction {
            hydro_drag_n: lerp(self.hydro_drag_n[i], self.hydro_drag_n[j], w),
            aero_drag_n: lerp(self.aero_drag_n[i], self.aero_drag_n[j], w),
            aero_lift_n: lerp(self.aero_lift_n[i], self.aero_lift_n[j], w),
            invalid_reason: reason,
        })
    }
}

/// Stability at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityPoint {
    /// Static stability margin (X_h − X_α, chords).
    pub ssm: f64,
    /// Worst flying-qualities level of the modes (1–3, 4 = below Level 3), the worse of
    /// the two neighbouring points.
    pub worst_level: u8,
}

/// Stability margin and mode level vs h/c. Outside its span the end values hold (the margin
/// of the lowest/highest tabulated height).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StabilityTable {
    len: usize,
    h_over_c: [f64; STAB_LEN],
    ssm: [f64; STAB_LEN],
    worst_level: [u8; STAB_LEN],
}

impl StabilityTable {
    /// Append one height (strictly increasing h/c).
    pub fn push(&mut self, h_over_c: f64, ssm: f64, worst_level: u8) -> Result<(), TableError> {
        if self.len >= STAB_LEN {
            return Err(TableError::Full);
        }
        if !h_over_c.is_finite() || (self.len > 0 && h_over_c <= self.h_over_c[self.len - 1]) {
            return Err(TableError::NotIncreasing);
        }
        self.h_over_c[self.len] = h_over_c;
        self.ssm[self.len] = ssm;
        self.worst_level[self.len] = worst_level;
        self.len += 1;
        Ok(())
    }

    /// Interpolated stability at `h_over_c` (end values held outside); `None` if empty.
    pub fn at(&self, h_over_c: f64) -> Option<StabilityPoint> {
        if self.len == 0 || !h_over_c.is_finite() {
            return None;
        }
        let xs = &self.h_over_c[..self.len];
        let h = h_over_c.clamp(xs[0], xs[self.len - 1]);
        let (i, w) = bracket(xs, h)?;
        let j = (i + 1).min(self.len - 1);
        let level = if w == 0.0 {
            self.worst_level[i]
        } else {
            self.worst_level[i].max(self.worst_level[j])
        };
        Some(StabilityPoint {
            ssm: lerp(self.ssm[i], self.ssm[j], w),
            worst_level: level,
        })
    }
}
