//! The coordinate registry: bodies ask it for coordinates, it hands out indices in order and
//! records what each coordinate is, its typed class and the body's inertia on it.

use crate::model::system::{Coordinate, ModeClass};

/// Coordinates handed out so far.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    coordinates: Vec<Coordinate>,
    classes: Vec<ModeClass>,
    masses: Vec<(usize, f64)>,
}

impl Registry {
    /// A new coordinate of class `class`; `mass` (kg or kg·m²) goes on the diagonal of `M`
    /// (`None` for coordinates whose inertia the body stamps itself, e.g. modal coordinates).
    pub fn add(&mut self, coordinate: Coordinate, class: ModeClass, mass: Option<f64>) -> usize {
        let i = self.coordinates.len();
        self.coordinates.push(coordinate);
        self.classes.push(class);
        if let Some(m) = mass {
            self.masses.push((i, m));
        }
        i
    }

    /// Number of coordinates `n`.
    pub fn len(&self) -> usize {
        self.coordinates.len()
    }

    /// True before any body is added.
    pub fn is_empty(&self) -> bool {
        self.coordinates.is_empty()
    }

    /// What each coordinate is.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }

    /// The class of each coordinate.
    pub fn classes(&self) -> &[ModeClass] {
        &self.classes
    }

    /// Lumped inertias `(coordinate, kg or kg·m²)`.
    pub fn masses(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.masses.iter().copied()
    }
}

/// A unit vector of length `n` on coordinate `i`.
pub fn unit(i: usize, n: usize) -> nalgebra::DVector<f64> {
    let mut v = nalgebra::DVector::zeros(n);
    v[i] = 1.0;
    v
}
