//! Validity flags of one Savitsky speed point (equations.md §2, "Validity").
//!
//! A flag is either *invalidating* (the point is outside the range of Savitsky's empirical
//! equations, or no equilibrium exists: the numbers must not be presented as a prediction) or a
//! *warning* (the numbers are within range but deserve a note). [`Flags::invalidating`] tells
//! which. Flag names are stable lower-case strings for machine output.

/// A set of [`Flag`]s (bit set, no heap).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Flags(u16);

/// One validity condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Flag {
    /// Speed coefficient `Cv = V/sqrt(g·b)` below 0.60 (outside Savitsky's lift equation).
    CvBelowRange = 0,
    /// `Cv` above 13.
    CvAboveRange = 1,
    /// `0.60 ≤ Cv < 1`: inside the lift equation's range but below the planing regime the
    /// procedure assumes (pre-planing hump). Warning.
    PrePlaning = 2,
    /// Equilibrium trim below 2°.
    TrimBelowRange = 3,
    /// Equilibrium trim above 15°.
    TrimAboveRange = 4,
    /// Mean wetted length-beam ratio λ above 4.
    LambdaAboveRange = 5,
    /// Deadrise above 30°.
    DeadriseAboveRange = 6,
    /// Wetted chine length `Lc ≤ 0`: the chines are dry, the wetted-chine lift formula does not
    /// apply.
    DryChines = 7,
    /// Wetted keel length `Lk` longer than the hull.
    KeelBeyondHull = 8,
    /// No trim in the scanned range balances the pitching moment.
    NoEquilibrium = 9,
    /// More than one sign change of the moment in the scan; the first stable one is reported.
    /// Warning.
    MultipleEquilibria = 10,
    /// The reported equilibrium is statically unstable in trim (moment decreasing with trim).
    UnstableEquilibrium = 11,
    /// Aerodynamic lift carries the whole weight: the hull is clear of the water.
    Airborne = 12,
    /// Input not physical (non-positive or non-finite speed, weight, beam, ...).
    InvalidInput = 13,
}

impl Flag {
    /// Every flag, in bit order.
    pub const ALL: [Flag; 14] = [
        Flag::CvBelowRange,
        Flag::CvAboveRange,
        Flag::PrePlaning,
        Flag::TrimBelowRange,
        Flag::TrimAboveRange,
        Flag::LambdaAboveRange,
        Flag::DeadriseAboveRange,
        Flag::DryChines,
        Flag::KeelBeyondHull,
        Flag::NoEquilibrium,
        Flag::MultipleEquilibria,
        Flag::UnstableEquilibrium,
        Flag::Airborne,
        Flag::InvalidInput,
    ];

    /// Stable machine name.
    pub fn name(self) -> &'static str {
        match self {
            Flag::CvBelowRange => "cv_below_range",
            Flag::CvAboveRange => "cv_above_range",
            Flag::PrePlaning => "pre_planing",
            Flag::TrimBelowRange => "trim_below_range",
            Flag::TrimAboveRange => "trim_above_range",
            Flag::LambdaAboveRange => "lambda_above_range",
            Flag::DeadriseAboveRange => "deadrise_above_range",
            Flag::DryChines => "dry_chines",
            Flag::KeelBeyondHull => "keel_beyond_hull",
            Flag::NoEquilibrium => "no_equilibrium",
            Flag::MultipleEquilibria => "multiple_equilibria",
            Flag::UnstableEquilibrium => "unstable_equilibrium",
            Flag::Airborne => "airborne",
            Flag::InvalidInput => "invalid_input",
        }
    }

    /// Does this flag make the point invalid (not a prediction)?
    pub fn invalidating(self) -> bool {
        !matches!(self, Flag::PrePlaning | Flag::MultipleEquilibria)
    }

    fn bit(self) -> u16 {
        1 << (self as u8)
    }
}

impl Flags {
    /// The empty set.
    pub const NONE: Flags = Flags(0);

    /// Add `flag`.
    pub fn set(&mut self, flag: Flag) {
        self.0 |= flag.bit();
    }

    /// Is `flag` present?
    pub fn contains(self, flag: Flag) -> bool {
        self.0 & flag.bit() != 0
    }

    /// No flag at all.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Is any invalidating flag present?
    pub fn invalidating(self) -> bool {
        self.iter().any(Flag::invalidating)
    }

    /// The flags present, in bit order.
    pub fn iter(self) -> impl Iterator<Item = Flag> {
        Flag::ALL.into_iter().filter(move |f| self.contains(*f))
    }

    /// Raw bits (bit `n` is the flag with discriminant `n`).
    pub fn bits(self) -> u16 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_iterate_and_classify() {
        let mut f = Flags::NONE;
        assert!(f.is_empty() && !f.invalidating());
        f.set(Flag::PrePlaning);
        assert!(!f.invalidating());
        f.set(Flag::LambdaAboveRange);
        assert!(f.invalidating());
        let names: std::vec::Vec<&str> = f.iter().map(Flag::name).collect();
        assert_eq!(names, ["pre_planing", "lambda_above_range"]);
        assert_eq!(f.bits(), (1 << 2) | (1 << 5));
        // Names are unique.
        for (i, a) in Flag::ALL.iter().enumerate() {
            assert_eq!(*a as usize, i);
            for b in &Flag::ALL[i + 1..] {
                assert_ne!(a.name(), b.name());
            }
        }
    }
}
