//! The PTZ quality partition (Eqs. 22-24, 29).

/// A tie region: points covered by several agents of equal best quality.
#[derive(Debug, Clone, PartialEq)]
pub struct Tie {
    /// The tied agents (indices, increasing).
    pub agents: Vec<usize>,
    /// Their common quality.
    pub quality: f64,
    /// `∫ φ` over the tie region.
    pub measure: f64,
}

/// The quality partition (placeholder).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct QualityPartition;

/// Placeholder.
pub fn quality_partition() -> QualityPartition {
    QualityPartition
}
