//! A weighted sum of Gaussians, `φ = Σ_k w_k N(μ_k, Σ_k)`, as coverage libraries give importance
//! maps. Every integral is linear in `φ`, so each is the weighted sum of the components' exact
//! ones ([`Gaussian::integrate_polygon`]).

use geo::{Coord, Polygon};
use thiserror::Error;

use crate::density::Gaussian;

/// Why a mixture cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MixtureError {
    /// No component. Remedy: give at least one `{ weight, mean, sigma }`.
    #[error("a mixture needs at least one component")]
    Empty,
    /// A weight is negative, NaN or infinite. Remedy: weights are finite and `≥ 0`.
    #[error("component {index}: the weight must be finite and at least 0, got {weight}")]
    Weight {
        /// The component, from 0.
        index: usize,
        /// Its weight.
        weight: f64,
    },
    /// Every weight is zero. Remedy: give some component a positive weight.
    #[error("every weight is 0: the importance must be positive somewhere")]
    AllZero,
}

/// `Σ_k w_k N(μ_k, Σ_k)`, weights `≥ 0`, not all zero (module docs). The total mass is `Σ w_k`;
/// the weights are not normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixture {
    components: Vec<(f64, Gaussian)>,
}

impl Mixture {
    /// A mixture of `(weight, Gaussian)` components.
    ///
    /// ```
    /// use gvcover_geometry::{Coord, Gaussian, Mixture};
    /// let g = |x: f64| Gaussian::new(Coord { x, y: 0.0 }, [[1.0, 0.0], [0.0, 1.0]]).unwrap();
    /// let m = Mixture::new(vec![(2.0, g(-3.0)), (1.0, g(3.0))]).unwrap();
    /// assert!((m.value(Coord { x: -3.0, y: 0.0 }) - 2.0 * g(-3.0).peak()).abs() < 1e-6);
    /// ```
    pub fn new(components: Vec<(f64, Gaussian)>) -> Result<Self, MixtureError> {
        if components.is_empty() {
            return Err(MixtureError::Empty);
        }
        if let Some((index, &(weight, _))) = components
            .iter()
            .enumerate()
            .find(|(_, (w, _))| !(w.is_finite() && *w >= 0.0))
        {
            return Err(MixtureError::Weight { index, weight });
        }
        if components.iter().all(|(w, _)| *w == 0.0) {
            return Err(MixtureError::AllZero);
        }
        Ok(Self { components })
    }

    /// The components, `(weight, Gaussian)`.
    pub fn components(&self) -> &[(f64, Gaussian)] {
        &self.components
    }

    /// `φ(p)`.
    pub fn value(&self, p: Coord<f64>) -> f64 {
        self.components
            .iter()
            .map(|(w, g)| w * g.value(p))
            .fold(0.0, |a, b| a + b)
    }

    /// An upper bound of `φ`: `Σ_k w_k` times each component's peak.
    pub fn peak_bound(&self) -> f64 {
        self.components
            .iter()
            .map(|(w, g)| w * g.peak())
            .fold(0.0, |a, b| a + b)
    }

    /// `∫_P φ`: the weighted sum of the components' integrals.
    pub fn integrate_polygon(&self, poly: &Polygon<f64>) -> f64 {
        self.components
            .iter()
            .filter(|(w, _)| *w > 0.0)
            .map(|(w, g)| w * g.integrate_polygon(poly))
            .fold(0.0, |a, b| a + b)
    }
}
