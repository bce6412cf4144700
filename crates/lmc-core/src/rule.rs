//! What values a parameter accepts: the [`Rule`] every parameter table ([`crate::drive`],
//! [`crate::params`], [`crate::fluxmap::params`]) states per key, and the rules several keys
//! share.

/// What values a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// An even whole number ≥ 2.
    EvenCount,
    /// Finite, within `[min, max]`.
    Range {
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// Finite, within `[min, max)`.
    HalfOpen {
        /// Smallest accepted value.
        min: f64,
        /// The bound it must stay below.
        max: f64,
    },
}

impl Rule {
    /// The rule in words, for messages.
    pub const fn describe(self) -> &'static str {
        match self {
            Rule::EvenCount => "an even whole number >= 2",
            Rule::NonNegative => "finite and >= 0",
            Rule::Range { .. } | Rule::HalfOpen { .. } => "finite and within its range",
            Rule::Positive => "finite and > 0",
        }
    }

    /// Whether `value` meets the rule.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Rule::Positive => value > 0.0,
                Rule::NonNegative => value >= 0.0,
                Rule::EvenCount => value >= 2.0 && value % 2.0 == 0.0,
                Rule::Range { min, max } => (min..=max).contains(&value),
                Rule::HalfOpen { min, max } => (min..max).contains(&value),
            }
    }
}

/// What `modulation_limit` accepts: `0.1 ..= 2√3/π` (six-step).
pub const MODULATION_RULE: Rule = Rule::Range {
    min: 0.1,
    max: crate::conventions::SIX_STEP_MODULATION,
};

/// What `voltage_reserve` accepts: `0 ≤ r < 0.5`.
pub const RESERVE_RULE: Rule = Rule::HalfOpen { min: 0.0, max: 0.5 };

/// What `temp_ref_c` accepts (°C).
pub const TEMP_REF_RULE: Rule = Rule::Range {
    min: -60.0,
    max: 250.0,
};
/// What `psi_m_temp_coeff` accepts (1/K; NdFeB −0.0009 … −0.0012, ferrite about −0.002).
pub const PSI_M_COEFF_RULE: Rule = Rule::Range {
    min: -0.005,
    max: 0.005,
};
/// What `rs_temp_coeff` accepts (1/K; copper 0.00393, aluminium 0.0040).
pub const RS_COEFF_RULE: Rule = Rule::Range {
    min: 0.0,
    max: 0.01,
};

/// Accepted range of the iron-loss speed exponent γ of eq. 7, for both machine kinds.
///
/// Why this range: `P_fe ∝ |ω|^γ` mixes hysteresis (∝ f) and eddy-current loss (∝ f²), so
/// physical fits of electrical steel give 1 … 2 (the paper 1.5–1.6); 0.5 … 3 leaves room for
/// fits of measured data and still refuses a slip of units or digits (`gamma = 15`).
pub const GAMMA_RANGE: (f64, f64) = (0.5, 3.0);

/// What `gamma` accepts ([`GAMMA_RANGE`]), for both machine kinds.
pub const GAMMA_RULE: Rule = Rule::Range {
    min: GAMMA_RANGE.0,
    max: GAMMA_RANGE.1,
};
