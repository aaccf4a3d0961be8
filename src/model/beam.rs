//! Beam finite elements and the assembly of the carbody structure: Hermite (Euler–Bernoulli)
//! and Timoshenko elements, lumped masses, the bars' rotational coupling and the bars as beams.
//!
//! Each node has two DOFs, the vertical displacement `w` (m, up positive) and the section
//! rotation `θ = ∂w/∂x` (rad). References: Przemieniecki, *Theory of Matrix Structural
//! Analysis* (1968), §5 (Hermite beam); Friedman & Kosmatka, "An improved two-node Timoshenko
//! beam finite element", Computers & Structures 47(3), 1993 (interdependent interpolation).
//!
//! Rotary inertia (`ρI` per length, kg·m): the kinetic energy `½∫ρI ψ̇² dx` of the section
//! rotation `ψ`, with `ψ` interpolated by the same interdependent (exact static) shape functions
//! as the stiffness, gives [`rotary_inertia_element`] (Friedman & Kosmatka 1993, eq. 24;
//! Przemieniecki 1968 eq. 11.40 for `Φ = 0`). A beam with `ρI` but no shear flexibility is a
//! Rayleigh beam: the same matrix with `Φ = 0`.

use nalgebra::{DMatrix, Matrix4};

use super::params::{BarParams, BeamParams};

/// Stiffness and consistent mass of a Hermite cubic (Euler–Bernoulli) element of length `l` (m),
/// bending stiffness `ei` (N·m²) and mass per length `m` (kg/m); DOFs `(w1, θ1, w2, θ2)`.
pub fn hermite_element(l: f64, ei: f64, m: f64) -> (Matrix4<f64>, Matrix4<f64>) {
    let l2 = l * l;
    let k = Matrix4::new(
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l,
        6.0 * l,
        4.0 * l2,
        -6.0 * l,
        2.0 * l2,
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l,
        6.0 * l,
        2.0 * l2,
        -6.0 * l,
        4.0 * l2,
    ) * (ei / (l2 * l));
    let mm = Matrix4::new(
        156.0,
        22.0 * l,
        54.0,
        -13.0 * l,
        22.0 * l,
        4.0 * l2,
        13.0 * l,
        -3.0 * l2,
        54.0,
        13.0 * l,
        156.0,
        -22.0 * l,
        -13.0 * l,
        -3.0 * l2,
        -22.0 * l,
        4.0 * l2,
    ) * (m * l / 420.0);
    (k, mm)
}

/// Stiffness and translational consistent mass of a Timoshenko element with interdependent
/// interpolation (exact static shape), length `l` (m), `ei` (N·m²), shear stiffness `kga` (N),
/// mass per length `m` (kg/m). Rotary inertia is added by [`rotary_inertia_element`] (see
/// [`section_element`]). Reduces to [`hermite_element`] as `kga → ∞`.
pub fn timoshenko_element(l: f64, ei: f64, kga: f64, m: f64) -> (Matrix4<f64>, Matrix4<f64>) {
    let l2 = l * l;
    let p = 12.0 * ei / (kga * l2);
    let k = Matrix4::new(
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l,
        6.0 * l,
        (4.0 + p) * l2,
        -6.0 * l,
        (2.0 - p) * l2,
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l,
        6.0 * l,
        (2.0 - p) * l2,
        -6.0 * l,
        (4.0 + p) * l2,
    ) * (ei / ((1.0 + p) * l2 * l));
    let a = 70.0 * p * p + 147.0 * p + 78.0;
    let b = (35.0 * p * p + 77.0 * p + 44.0) * l / 4.0;
    let c = 35.0 * p * p + 63.0 * p + 27.0;
    let d = (35.0 * p * p + 63.0 * p + 26.0) * l / 4.0;
    let e = (7.0 * p * p + 14.0 * p + 8.0) * l2 / 4.0;
    let g = (7.0 * p * p + 14.0 * p + 6.0) * l2 / 4.0;
    let mm = Matrix4::new(a, b, c, -d, b, e, d, -g, c, d, a, -b, -d, -g, -b, e)
        * (m * l / (210.0 * (1.0 + p) * (1.0 + p)));
    (k, mm)
}

/// Consistent rotary-inertia mass `∫ρI ψ_i ψ_j dx` of a Timoshenko element of length `l` (m),
/// shear parameter `Φ = 12 EI/(κGA l²)` (0 for a Rayleigh beam) and rotary inertia per length
/// `rho_i` (`ρI`, kg·m); DOFs `(w1, ψ1, w2, ψ2)`. The section rotation of the interdependent
/// interpolation is `ψ = [6(s² − s)/l · (w1 − w2) + (1 − 4s + 3s² + Φ(1 − s))·ψ1 +
/// (3s² − 2s + Φ s)·ψ2] / (1 + Φ)`; integrating its products over the element gives this matrix.
pub fn rotary_inertia_element(l: f64, p: f64, rho_i: f64) -> Matrix4<f64> {
    let l2 = l * l;
    let a = 36.0;
    let b = (3.0 - 15.0 * p) * l;
    let d = (4.0 + 5.0 * p + 10.0 * p * p) * l2;
    let e = (-1.0 - 5.0 * p + 5.0 * p * p) * l2;
    Matrix4::new(a, b, -a, b, b, d, -b, e, -a, -b, a, -b, b, e, -b, d)
        * (rho_i / (30.0 * (1.0 + p) * (1.0 + p) * l))
}

/// Stiffness and consistent mass of one carbody element of length `l` (m): Euler–Bernoulli
/// (`kga = None`) or Timoshenko, plus the rotary inertia `rho_i` (kg·m, 0 to leave it out).
pub fn section_element(
    l: f64,
    ei: f64,
    kga: Option<f64>,
    m: f64,
    rho_i: f64,
) -> (Matrix4<f64>, Matrix4<f64>) {
    let (k, mut mm, p) = match kga {
        Some(kga) => {
            let (k, mm) = timoshenko_element(l, ei, kga, m);
            (k, mm, 12.0 * ei / (kga * l * l))
        }
        None => {
            let (k, mm) = hermite_element(l, ei, m);
            (k, mm, 0.0)
        }
    };
    if rho_i > 0.0 {
        mm += rotary_inertia_element(l, p, rho_i);
    }
    (k, mm)
}

/// Hermite shape functions at `s = (x − x_a)/l ∈ [0, 1]` for DOFs `(w1, θ1, w2, θ2)` of an element
/// of length `l`: `w(s) = Σ N_i q_i`.
pub fn hermite_shape(s: f64, l: f64) -> [f64; 4] {
    let s2 = s * s;
    let s3 = s2 * s;
    [
        1.0 - 3.0 * s2 + 2.0 * s3,
        l * (s - 2.0 * s2 + s3),
        3.0 * s2 - 2.0 * s3,
        l * (s3 - s2),
    ]
}

/// The assembled carbody structure (carbody beam, lumped masses, bars).
#[derive(Debug, Clone)]
pub struct Structure {
    /// Carbody node positions, m (sorted; carbody node `i` has DOFs `2i` (w) and `2i+1` (θ)).
    pub nodes_x: Vec<f64>,
    /// Position of every DOF's node, m (carbody nodes, then the bars' interior nodes).
    pub dof_x: Vec<f64>,
    /// True for rotation DOFs.
    pub dof_is_rotation: Vec<bool>,
    /// Stiffness, N/m, N, N·m (mixed DOFs).
    pub k: DMatrix<f64>,
    /// Consistent mass.
    pub m: DMatrix<f64>,
    /// Hysteretic stiffness (bar loss factor).
    pub kh: DMatrix<f64>,
    /// Mass matrix of the bar beams alone (to find the bars' local modes), if bars are beams.
    pub m_bar: Option<DMatrix<f64>>,
    /// Rigid bars on rigid anchors: the two anchor rotation DOFs `(θ1, θ2)` made equal.
    pub rigid_bars: Option<(usize, usize)>,
}

impl Structure {
    /// Index of the carbody node at `x` (nodes are placed at every key point).
    pub fn node_at(&self, x: f64) -> usize {
        let mut best = 0;
        for (i, &n) in self.nodes_x.iter().enumerate() {
            if (n - x).abs() < (self.nodes_x[best] - x).abs() {
                best = i;
            }
        }
        best
    }

    /// The carbody element containing `x`, and the local coordinate `s ∈ [0, 1]`.
    pub fn element_at(&self, x: f64) -> (usize, f64) {
        let n = self.nodes_x.len();
        let mut e = 0;
        while e + 2 < n && x > self.nodes_x[e + 1] {
            e += 1;
        }
        let (a, b) = (self.nodes_x[e], self.nodes_x[e + 1]);
        (e, ((x - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// Coefficients of `w(x)` on the structural DOFs (Hermite interpolation in the element; for
    /// Timoshenko elements, whose rotation DOF is the section rotation, this neglects the shear
    /// part of the slope between nodes — exact at the nodes).
    pub fn displacement_coefficients(&self, x: f64) -> Vec<(usize, f64)> {
        let (e, s) = self.element_at(x);
        let l = self.nodes_x[e + 1] - self.nodes_x[e];
        let n = hermite_shape(s, l);
        (0..4).map(|i| (2 * e + i, n[i])).collect()
    }
}

/// Node positions: key points (segment ends, masses, anchors, supports) with elements of about
/// equal length `L / elements` between them.
pub fn mesh(length: f64, elements: usize, key_points: &[f64]) -> Vec<f64> {
    let mut keys: Vec<f64> = key_points
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    keys.push(0.0);
    keys.push(length);
    keys.sort_by(f64::total_cmp);
    keys.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * length);
    let h = length / elements as f64;
    let mut nodes = vec![keys[0]];
    for w in keys.windows(2) {
        let n = ((w[1] - w[0]) / h).round().max(1.0) as usize;
        for i in 1..=n {
            nodes.push(w[0] + (w[1] - w[0]) * i as f64 / n as f64);
        }
    }
    nodes
}

/// Assembles the carbody structure: beam elements, point masses, bar coupling
/// `½·count·k_eff·e²·(θ(x2) − θ(x1))²`, bar masses and (optionally) the bars as beams.
/// `support_points` are positions that must be nodes (bogie pivots, ground springs).
pub fn assemble(beam: &BeamParams, bars: Option<&BarParams>, support_points: &[f64]) -> Structure {
    let length = beam.length_m;
    let mut keys: Vec<f64> = support_points.to_vec();
    keys.extend(beam.segments.iter().flat_map(|s| [s.from_m, s.to_m]));
    keys.extend(beam.point_masses.iter().map(|p| p.0));
    if let Some(b) = bars {
        keys.push(b.x1_m);
        keys.push(b.x2_m);
    }
    let nodes_x = mesh(length, beam.elements, &keys);
    let n_nodes = nodes_x.len();
    let bar_interior = bars
        .and_then(|b| b.beam.map(|bb| bb.elements - 1))
        .unwrap_or(0);
    let ndof = 2 * n_nodes + 2 * bar_interior;
    let mut k = DMatrix::zeros(ndof, ndof);
    let mut m = DMatrix::zeros(ndof, ndof);
    let kh = DMatrix::zeros(ndof, ndof);
    let mut dof_x = Vec::with_capacity(ndof);
    let mut dof_is_rotation = Vec::with_capacity(ndof);
    for &x in &nodes_x {
        dof_x.extend([x, x]);
        dof_is_rotation.extend([false, true]);
    }
    for e in 0..n_nodes - 1 {
        let (a, b) = (nodes_x[e], nodes_x[e + 1]);
        let mid = 0.5 * (a + b);
        let seg = beam
            .segments
            .iter()
            .find(|s| mid >= s.from_m && mid <= s.to_m)
            .unwrap_or(&beam.segments[beam.segments.len() - 1]);
        let (ke, me) = section_element(
            b - a,
            seg.bending_stiffness_n_m2,
            seg.shear_stiffness_n,
            seg.mass_per_length_kg_m,
            seg.rotary_inertia_kg_m,
        );
        add_element(&mut k, &ke, &[2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], 1.0);
        add_element(&mut m, &me, &[2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], 1.0);
    }
    let mut s = Structure {
        nodes_x,
        dof_x,
        dof_is_rotation,
        k,
        m,
        kh,
        m_bar: None,
        rigid_bars: None,
    };
    for &(x, mass) in &beam.point_masses {
        let i = s.node_at(x);
        s.m[(2 * i, 2 * i)] += mass;
    }
    if let Some(b) = bars {
        let i1 = s.node_at(b.x1_m);
        let i2 = s.node_at(b.x2_m);
        let (t1, t2) = (2 * i1 + 1, 2 * i2 + 1);
        s.m[(2 * i1, 2 * i1)] += b.anchor_mass_kg;
        s.m[(2 * i2, 2 * i2)] += b.anchor_mass_kg;
        let k_rot = f64::from(b.count) * b.effective_stiffness_n_m * b.offset_m * b.offset_m;
        if k_rot.is_infinite() {
            s.rigid_bars = Some((t1, t2));
        } else {
            for (mat, f) in [(&mut s.k, 1.0), (&mut s.kh, b.loss_factor)] {
                mat[(t1, t1)] += f * k_rot;
                mat[(t2, t2)] += f * k_rot;
                mat[(t1, t2)] -= f * k_rot;
                mat[(t2, t1)] -= f * k_rot;
            }
        }
        if let Some(bb) = b.beam {
            let ne = bb.elements;
            let span = b.x2_m - b.x1_m;
            let le = span / ne as f64;
            let mut m_bar = DMatrix::zeros(ndof, ndof);
            // DOFs of bar node j: the anchors' (w, θ) at the ends, new DOFs inside.
            let node_dofs = |j: usize| -> [usize; 2] {
                if j == 0 {
                    [2 * i1, 2 * i1 + 1]
                } else if j == ne {
                    [2 * i2, 2 * i2 + 1]
                } else {
                    let d = 2 * n_nodes + 2 * (j - 1);
                    [d, d + 1]
                }
            };
            for j in 1..ne {
                let x = b.x1_m + le * j as f64;
                s.dof_x.extend([x, x]);
                s.dof_is_rotation.extend([false, true]);
            }
            let (ke, me) = hermite_element(le, bb.bending_stiffness_n_m2, bb.mass_per_length_kg_m);
            for j in 0..ne {
                let [a0, a1] = node_dofs(j);
                let [b0, b1] = node_dofs(j + 1);
                let idx = [a0, a1, b0, b1];
                add_element(&mut s.k, &ke, &idx, 1.0);
                add_element(&mut s.kh, &ke, &idx, b.loss_factor);
                add_element(&mut s.m, &me, &idx, 1.0);
                add_element(&mut m_bar, &me, &idx, 1.0);
            }
            s.m_bar = Some(m_bar);
        }
    }
    s
}

fn add_element(global: &mut DMatrix<f64>, local: &Matrix4<f64>, idx: &[usize; 4], factor: f64) {
    if factor == 0.0 {
        return;
    }
    for (a, &i) in idx.iter().enumerate() {
        for (b, &j) in idx.iter().enumerate() {
            global[(i, j)] += factor * local[(a, b)];
        }
    }
}
