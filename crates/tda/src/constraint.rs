//! What a variant enforces and what it measures from: [`Constraint`] and [`Reference`]. A leaf
//! module: the method model, the problem and the shared results use it without importing
//! one another through it.

/// Which tension limits a method guarantees on a solved answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Constraint {
    /// Only `W f = w` (the paper's "unconstrained").
    None,
    /// `f ≥ f_min` (the paper's "sign-constrained", since its f_min is 0).
    Lower,
    /// `f_min ≤ f ≤ f_max`.
    Box,
}

impl Constraint {
    /// Every choice, in YAML spelling order.
    pub const ALL: [Constraint; 3] = [Constraint::None, Constraint::Lower, Constraint::Box];

    /// The YAML / Parquet spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Constraint::None => "none",
            Constraint::Lower => "lower",
            Constraint::Box => "box",
        }
    }

    /// Parses the YAML spelling.
    pub fn parse(text: &str) -> Option<Constraint> {
        Constraint::ALL.into_iter().find(|c| c.as_str() == text)
    }
}

/// The point the norm is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reference {
    /// ‖f‖ ("absolute").
    Zero,
    /// ‖f − f_mid‖ with f_mid = (f_min + f_max)/2 ("relative", Gosselin & Grenier 2011).
    Mid,
}

impl Reference {
    /// Every choice.
    pub const ALL: [Reference; 2] = [Reference::Zero, Reference::Mid];

    /// The YAML / Parquet spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Reference::Zero => "zero",
            Reference::Mid => "mid",
        }
    }

    /// Parses the YAML spelling.
    pub fn parse(text: &str) -> Option<Reference> {
        Reference::ALL.into_iter().find(|c| c.as_str() == text)
    }
}
