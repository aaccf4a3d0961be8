//! A set of points, row-major: one row per run, one column per parameter.

/// `len()` points of `dims()` coordinates each, stored row after row.
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    dims: usize,
    values: Vec<f64>,
}

impl Points {
    /// Points from row-major `values` of `dims` coordinates each (`values.len()` a multiple of
    /// `dims`, `dims ≥ 1`).
    pub(crate) fn from_values(dims: usize, values: Vec<f64>) -> Points {
        debug_assert!(dims >= 1 && values.len().is_multiple_of(dims));
        Points { dims, values }
    }

    /// Number of points (rows).
    pub fn len(&self) -> usize {
        self.values.len() / self.dims
    }

    /// True when there is no point.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Number of coordinates of each point (columns).
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// Point `i` (panics when `i >= len()`, as slice indexing does).
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.dims..(i + 1) * self.dims]
    }

    /// The points in order.
    pub fn iter(&self) -> std::slice::ChunksExact<'_, f64> {
        self.values.chunks_exact(self.dims)
    }

    /// All coordinates, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The points as one `Vec` per row.
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        self.iter().map(<[f64]>::to_vec).collect()
    }
}
