//! The loops of a block: input term, recurrence, outputs. Each has a fixed order of
//! operations (bit-reproducible), works on buffers sized once, and runs along contiguous rows
//! where it can so that the compiler vectorises it.

use super::{BLOCK_STEPS as L, BlockForm, BlockWorkspace, ForceForm, ForceHook, Transition};
use crate::integrate::modal::ModalBlocks;

/// `out = Λ x` (set-up and checks).
pub(super) fn apply_transition(t: &Transition, x: &[f64], out: &mut [f64]) {
    match t {
        Transition::Dense(phi) => {
            let n = x.len();
            out.fill(0.0);
            for (j, &xj) in x.iter().enumerate() {
                axpy(xj, &phi[j * n..(j + 1) * n], out);
            }
        }
        Transition::Modal(m) => {
            out.copy_from_slice(x);
            modal_step(m, out, |_| 0.0);
        }
    }
}

/// Steps per tile of the block products: the tile's partial sums are a `[f64; T]` that the
/// compiler keeps in vector registers.
const T: usize = 8;

/// `acc[l] += a·x[l]` over one tile.
#[inline(always)]
fn tile_axpy(acc: &mut [f64; T], a: f64, x: &[f64]) {
    let x: &[f64; T] = x.try_into().expect("a tile");
    for (s, v) in acc.iter_mut().zip(x) {
        *s += a * v;
    }
}

/// `P[:, b] = H η_{k0+b}` for the block's steps (`η_{k0}` is the last input of the previous
/// block), written into the state buffer: per wheelset an `axpy` along the block.
pub(super) fn input_term(form: &BlockForm, ws: &mut BlockWorkspace, eta: &[f64], count: usize) {
    let (ns, nw) = (form.ns, form.nw);
    if count == 0 {
        return;
    }
    for i in 0..ns {
        let row = &mut ws.states[i * L..i * L + count];
        row.fill(0.0);
        for j in 0..nw {
            let h = form.h[j * ns + i];
            row[0] += h * ws.eta_prev[j];
            let src = &eta[j * L..j * L + count - 1];
            for (r, e) in row[1..].iter_mut().zip(src) {
                *r += h * e;
            }
        }
    }
}

/// The state recurrence over the block, `w̃ ← Λ w̃ + P_b`, each new state written over its
/// column of `P`. In modal form every block of `Λ` is its own recurrence along its rows of the
/// buffer (no gathering of a step's column); four 2×2 blocks (or 1×1 blocks) advance side by
/// side so that their independent chains overlap. Each entry is computed as in
/// [`modal_step`], so the bits are the same.
pub(super) fn recurrence(form: &BlockForm, ws: &mut BlockWorkspace, count: usize) {
    match &form.transition {
        Transition::Modal(m) => modal_rows(m, &mut ws.w, &mut ws.states, count),
        Transition::Dense(phi) => {
            for b in 0..count {
                dense_step(phi, &mut ws.w, &mut ws.tmp, |i| ws.states[i * L + b]);
                for (i, w) in ws.w.iter().enumerate() {
                    ws.states[i * L + b] = *w;
                }
            }
        }
    }
}

/// Pairs advanced side by side.
const Q: usize = 4;

/// The modal recurrence along the rows of `st` (state-major, `L` per row), from `w`; leaves
/// the last state in `w`.
fn modal_rows(m: &ModalBlocks, w: &mut [f64], st: &mut [f64], count: usize) {
    let np = m.pairs;
    let (first, rest) = st.split_at_mut(np * L);
    let (second, rest) = rest.split_at_mut(np * L);
    let mut i = 0;
    while i < np {
        let q = (np - i).min(Q);
        let (mut x0, mut x1) = ([0.0; Q], [0.0; Q]);
        let (mut a, mut bb, mut c, mut d) = ([0.0; Q], [0.0; Q], [0.0; Q], [0.0; Q]);
        for k in 0..q {
            (x0[k], x1[k]) = (w[i + k], w[np + i + k]);
            (a[k], bb[k], c[k], d[k]) = (m.pa[i + k], m.pb[i + k], m.pc[i + k], m.pd[i + k]);
        }
        let (f, s) = (
            &mut first[i * L..(i + q) * L],
            &mut second[i * L..(i + q) * L],
        );
        for b in 0..count {
            for k in 0..q {
                let n0 = a[k] * x0[k] + bb[k] * x1[k] + f[k * L + b];
                let n1 = c[k] * x0[k] + d[k] * x1[k] + s[k * L + b];
                (x0[k], x1[k]) = (n0, n1);
                f[k * L + b] = n0;
                s[k * L + b] = n1;
            }
        }
        for k in 0..q {
            (w[i + k], w[np + i + k]) = (x0[k], x1[k]);
        }
        i += q;
    }
    let n1 = m.singles.len();
    let (singles, rest) = rest.split_at_mut(n1 * L);
    let ws = &mut w[2 * np..];
    let mut i = 0;
    while i < n1 {
        let q = (n1 - i).min(Q);
        let (mut x, mut l) = ([0.0; Q], [0.0; Q]);
        for k in 0..q {
            (x[k], l[k]) = (ws[i + k], m.singles[i + k]);
        }
        let r = &mut singles[i * L..(i + q) * L];
        for b in 0..count {
            for k in 0..q {
                x[k] = l[k] * x[k] + r[k * L + b];
                r[k * L + b] = x[k];
            }
        }
        ws[i..i + q].copy_from_slice(&x[..q]);
        i += q;
    }
    let wc = &mut w[2 * np + n1..];
    let mut off = 0;
    for cl in &m.clusters {
        let n = cl.size;
        let mut x = [0.0f64; ModalBlocks::MAX_CLUSTER];
        x[..n].copy_from_slice(&wc[off..off + n]);
        let r = &mut rest[off * L..(off + n) * L];
        for b in 0..count {
            let mut t = [0.0f64; ModalBlocks::MAX_CLUSTER];
            for (k, t) in t.iter_mut().enumerate().take(n) {
                *t = dot(&cl.matrix[k * n..(k + 1) * n], &x[..n]) + r[k * L + b];
            }
            for k in 0..n {
                x[k] = t[k];
                r[k * L + b] = t[k];
            }
        }
        wc[off..off + n].copy_from_slice(&x[..n]);
        off += n;
    }
}

/// The recurrence with a force hook: before each step the elements sense
/// `s = S̃_x w̃ + S̃_η η + S_η̇ η̇` and the hook's forces enter as `G_f f`.
pub(super) fn recurrence_hooked(
    form: &BlockForm,
    force: &ForceForm,
    ws: &mut BlockWorkspace,
    eta: &[f64],
    etad: &[f64],
    count: usize,
    hook: &mut dyn ForceHook,
) {
    let (ns, nw) = (form.ns, form.nw);
    for b in 0..count {
        for s in 0..force.n_sense {
            let mut v = dot(&force.sx[s * ns..(s + 1) * ns], &ws.w);
            for j in 0..nw {
                let (e, ed) = if b == 0 {
                    (ws.eta_prev[j], ws.etad_prev[j])
                } else {
                    (eta[j * L + b - 1], etad[j * L + b - 1])
                };
                v += force.s_eta[s * nw + j] * e + force.s_etad[s * nw + j] * ed;
            }
            ws.sensed[s] = v;
        }
        hook.force(&ws.sensed, &mut ws.forces);
        for (f, &fv) in ws.forces.iter().enumerate() {
            for i in 0..ns {
                ws.states[i * L + b] += force.gf[f * ns + i] * fv;
            }
        }
        match &form.transition {
            Transition::Modal(m) => {
                let states = &ws.states;
                modal_step(m, &mut ws.w, |i| states[i * L + b]);
            }
            Transition::Dense(phi) => {
                dense_step(phi, &mut ws.w, &mut ws.tmp, |i| ws.states[i * L + b]);
            }
        }
        for (i, w) in ws.w.iter().enumerate() {
            ws.states[i * L + b] = *w;
        }
    }
}

/// One dense step, `w ← Φ w + p(i)` with `Φ` column-major: `axpy`s down its columns.
#[inline(always)]
fn dense_step(phi: &[f64], w: &mut [f64], tmp: &mut [f64], p: impl Fn(usize) -> f64) {
    let n = w.len();
    for (i, t) in tmp.iter_mut().enumerate() {
        *t = p(i);
    }
    for (j, &wj) in w.iter().enumerate() {
        axpy(wj, &phi[j * n..(j + 1) * n], tmp);
    }
    w.copy_from_slice(tmp);
}

/// One modal step in place, `w ← Λ w + p(i)`.
#[inline(always)]
fn modal_step(m: &ModalBlocks, w: &mut [f64], p: impl Fn(usize) -> f64) {
    let np = m.pairs;
    let (first, rest) = w.split_at_mut(np);
    let (second, rest) = rest.split_at_mut(np);
    for i in 0..np {
        let (x0, x1) = (first[i], second[i]);
        first[i] = m.pa[i] * x0 + m.pb[i] * x1 + p(i);
        second[i] = m.pc[i] * x0 + m.pd[i] * x1 + p(np + i);
    }
    let (singles, rest) = rest.split_at_mut(m.singles.len());
    for (i, (s, l)) in singles.iter_mut().zip(&m.singles).enumerate() {
        *s = l * *s + p(2 * np + i);
    }
    let base = 2 * np + m.singles.len();
    let mut off = 0;
    for c in &m.clusters {
        let n = c.size;
        let x = &mut rest[off..off + n];
        let mut tmp = [0.0f64; ModalBlocks::MAX_CLUSTER];
        for (i, t) in tmp.iter_mut().enumerate().take(n) {
            *t = dot(&c.matrix[i * n..(i + 1) * n], x) + p(base + off + i);
        }
        x.copy_from_slice(&tmp[..n]);
        off += n;
    }
}

/// The outputs `rows` at the block's steps, slot by slot:
/// `y_o = Σ_i C̃[o,i] w̃_i + Σ_j (D̃[o,j] η_j + D_η̇[o,j] η̇_j)`, summed in that order from 0 (zero
/// coefficients skipped), a tile of steps at a time.
pub(super) fn outputs(
    form: &BlockForm,
    ws: &mut BlockWorkspace,
    eta: &[f64],
    etad: &[f64],
    count: usize,
    rows: &[usize],
) {
    let (ns, nw) = (form.ns, form.nw);
    for (slot, &o) in rows.iter().enumerate() {
        let y = &mut ws.y[slot * L..slot * L + count];
        let c = &form.c[o * ns..(o + 1) * ns];
        let (de, dd) = (
            &form.d_eta[o * nw..(o + 1) * nw],
            &form.d_etad[o * nw..(o + 1) * nw],
        );
        let mut b = 0;
        while b + T <= count {
            let mut acc = [0.0; T];
            for (i, &a) in c.iter().enumerate() {
                if a != 0.0 {
                    tile_axpy(&mut acc, a, &ws.states[i * L + b..i * L + b + T]);
                }
            }
            for j in 0..nw {
                if de[j] != 0.0 {
                    tile_axpy(&mut acc, de[j], &eta[j * L + b..j * L + b + T]);
                }
                if dd[j] != 0.0 {
                    tile_axpy(&mut acc, dd[j], &etad[j * L + b..j * L + b + T]);
                }
            }
            y[b..b + T].copy_from_slice(&acc);
            b += T;
        }
        let tail = &mut y[b..];
        tail.fill(0.0);
        for (i, &a) in c.iter().enumerate() {
            axpy(a, &ws.states[i * L + b..i * L + count], tail);
        }
        for j in 0..nw {
            axpy(de[j], &eta[j * L + b..j * L + count], tail);
            axpy(dd[j], &etad[j * L + b..j * L + count], tail);
        }
    }
}

#[inline(always)]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    if a == 0.0 {
        return;
    }
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

/// Dot product in a fixed order with four partial sums (independent chains).
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let chunks = n / 4;
    for c in 0..chunks {
        for l in 0..4 {
            s[l] += a[4 * c + l] * b[4 * c + l];
        }
    }
    let mut tail = 0.0;
    for i in 4 * chunks..n {
        tail += a[i] * b[i];
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}
