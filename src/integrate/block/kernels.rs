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

/// `P[:, b] = H η_{k0+b}` for the block's steps (`η_{k0}` is the last input of the previous
/// block), written into the state buffer.
pub(super) fn input_term(form: &BlockForm, ws: &mut BlockWorkspace, eta: &[f64], count: usize) {
    let (ns, nw) = (form.ns, form.nw);
    for i in 0..ns {
        let row = &mut ws.states[i * L..i * L + count];
        row.fill(0.0);
        if count == 0 {
            continue;
        }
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
/// column of `P`.
pub(super) fn recurrence(form: &BlockForm, ws: &mut BlockWorkspace, count: usize) {
    let ns = form.ns;
    match &form.transition {
        Transition::Modal(m) => {
            let (w, p) = (&mut ws.w[..ns], &mut ws.tmp[..ns]);
            for b in 0..count {
                // Gather the step's input term, step on contiguous slices, scatter the state.
                for (i, p) in p.iter_mut().enumerate() {
                    *p = ws.states[i * L + b];
                }
                modal_step_slices(m, w, p);
                for (i, w) in w.iter().enumerate() {
                    ws.states[i * L + b] = *w;
                }
            }
        }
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

/// One modal step in place on contiguous slices, `w ← Λ w + p` (the pairs' loop vectorises).
#[inline(always)]
fn modal_step_slices(m: &ModalBlocks, w: &mut [f64], p: &[f64]) {
    let np = m.pairs;
    let (first, rest) = w.split_at_mut(np);
    let (second, rest) = rest.split_at_mut(np);
    let (p1, prest) = p.split_at(np);
    let (p2, prest) = prest.split_at(np);
    let (pa, pb, pc, pd) = (&m.pa[..np], &m.pb[..np], &m.pc[..np], &m.pd[..np]);
    for i in 0..np {
        let (x0, x1) = (first[i], second[i]);
        first[i] = pa[i] * x0 + pb[i] * x1 + p1[i];
        second[i] = pc[i] * x0 + pd[i] * x1 + p2[i];
    }
    let ns1 = m.singles.len();
    let (singles, rest) = rest.split_at_mut(ns1);
    let (ps, prest) = prest.split_at(ns1);
    for ((s, l), p) in singles.iter_mut().zip(&m.singles).zip(ps) {
        *s = l * *s + p;
    }
    let mut off = 0;
    for c in &m.clusters {
        let n = c.size;
        let x = &mut rest[off..off + n];
        let mut tmp = [0.0f64; ModalBlocks::MAX_CLUSTER];
        for (i, t) in tmp.iter_mut().enumerate().take(n) {
            *t = dot(&c.matrix[i * n..(i + 1) * n], x) + prest[off + i];
        }
        x.copy_from_slice(&tmp[..n]);
        off += n;
    }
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
/// `y_o = Σ_i C̃[o,i] w̃_i + Σ_j (D̃[o,j] η_j + D_η̇[o,j] η̇_j)`, each row an `axpy` over the block.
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
        y.fill(0.0);
        for i in 0..ns {
            axpy(form.c[o * ns + i], &ws.states[i * L..i * L + count], y);
        }
        for j in 0..nw {
            axpy(form.d_eta[o * nw + j], &eta[j * L..j * L + count], y);
            axpy(form.d_etad[o * nw + j], &etad[j * L..j * L + count], y);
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
