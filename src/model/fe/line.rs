//! The line of nodes that carries the carbody's vertical motion, and the natural cubic spline
//! that interpolates the mode shapes along it.
//!
//! A natural spline (`w'' = 0` at both ends) is the interpolant a free–free carbody calls for:
//! the bending moment, so the curvature, vanishes at free ends. It reproduces rigid modes
//! (linear in `x`) exactly; its error is O(h⁴) in `w` and O(h³) in `θ = ∂w/∂x` (de Boor, *A
//! Practical Guide to Splines*, ch. IV–V). Being linear in the data, one factorisation serves
//! every mode, and a combination of modes is the spline of the combination.

use nalgebra::DMatrix;

/// Natural cubic spline through stations `x` (strictly increasing, m) for several data columns.
#[derive(Debug, Clone)]
pub struct LineSpline {
    /// Stations, m.
    pub x: Vec<f64>,
    /// Values at the stations (stations × columns).
    pub values: DMatrix<f64>,
    /// Second derivatives at the stations (stations × columns), 0 at both ends.
    pub second: DMatrix<f64>,
}

impl LineSpline {
    /// Fits the spline to `values` (stations × columns). Needs at least 2 stations.
    pub fn new(x: Vec<f64>, values: DMatrix<f64>) -> LineSpline {
        let n = x.len();
        let cols = values.ncols();
        let mut second = DMatrix::zeros(n, cols);
        if n > 2 {
            // Tridiagonal system for the interior second derivatives (Thomas algorithm):
            // h_{k-1} M_{k-1} + 2(h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (Δ_k − Δ_{k-1}).
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let m = n - 2;
            let mut diag: Vec<f64> = (0..m).map(|i| 2.0 * (h[i] + h[i + 1])).collect();
            let mut rhs = DMatrix::zeros(m, cols);
            for i in 0..m {
                for c in 0..cols {
                    let d1 = (values[(i + 2, c)] - values[(i + 1, c)]) / h[i + 1];
                    let d0 = (values[(i + 1, c)] - values[(i, c)]) / h[i];
                    rhs[(i, c)] = 6.0 * (d1 - d0);
                }
            }
            for i in 1..m {
                let f = h[i] / diag[i - 1];
                diag[i] -= f * h[i];
                for c in 0..cols {
                    rhs[(i, c)] -= f * rhs[(i - 1, c)];
                }
            }
            for i in (0..m).rev() {
                for c in 0..cols {
                    let upper = if i + 1 < m {
                        h[i + 1] * second[(i + 2, c)]
                    } else {
                        0.0
                    };
                    second[(i + 1, c)] = (rhs[(i, c)] - upper) / diag[i];
                }
            }
        }
        LineSpline { x, values, second }
    }

    /// A spline of the combined columns `values · t` (same stations).
    pub fn combine(&self, t: &DMatrix<f64>) -> LineSpline {
        LineSpline {
            x: self.x.clone(),
            values: &self.values * t,
            second: &self.second * t,
        }
    }

    /// The interval containing `x` (clamped to the line) and `t ∈ [0, 1]` in it.
    fn interval(&self, x: f64) -> (usize, f64, f64) {
        let n = self.x.len();
        let k = match self.x.partition_point(|&s| s <= x) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        };
        let h = self.x[k + 1] - self.x[k];
        (k, ((x - self.x[k]) / h).clamp(0.0, 1.0), h)
    }

    /// Values of every column at `x`.
    pub fn value(&self, x: f64) -> Vec<f64> {
        let (k, t, h) = self.interval(x);
        let (a, b) = ((1.0 - t).powi(3) - (1.0 - t), t.powi(3) - t);
        (0..self.values.ncols())
            .map(|c| {
                (1.0 - t) * self.values[(k, c)]
                    + t * self.values[(k + 1, c)]
                    + h * h / 6.0 * (a * self.second[(k, c)] + b * self.second[(k + 1, c)])
            })
            .collect()
    }

    /// First derivatives of every column at `x` (`θ = ∂w/∂x`).
    pub fn slope(&self, x: f64) -> Vec<f64> {
        let (k, t, h) = self.interval(x);
        let (a, b) = (-(3.0 * (1.0 - t).powi(2) - 1.0), 3.0 * t * t - 1.0);
        (0..self.values.ncols())
            .map(|c| {
                (self.values[(k + 1, c)] - self.values[(k, c)]) / h
                    + h / 6.0 * (a * self.second[(k, c)] + b * self.second[(k + 1, c)])
            })
            .collect()
    }
}
