"""The model as arrays against railride's own analyses, by independent general-purpose solvers:
`scipy.signal.lsim` on `Vehicle.state_space()` against the time-domain trace, the eigenvalues of
the state matrix and the generalised eigenvalues of `(K, M)` against `Vehicle.modes()`, and
the transfer function of `(A, B, C, D)` with the wheelset delays against `Vehicle.frf()`."""

import re
from pathlib import Path

import numpy as np
import pytest

import railride

signal = pytest.importorskip("scipy.signal")
linalg = pytest.importorskip("scipy.linalg")


@pytest.fixture(scope="module")
def coach(coach_path):
    return railride.Vehicle(coach_path, "bars-12hz")


@pytest.fixture(scope="module")
def track(track_path):
    return railride.Track(track_path)


def test_matrices_shapes_names_and_symmetry(coach):
    """M, C, K, K_h, C_h are n×n with one distinct name per coordinate; E_d, E_v are n×nw; M is
    symmetric positive definite and K symmetric (they come from energies)."""
    m = coach.matrices()
    n = len(m.coordinates)
    nw = m.wheelset_offsets_m.size
    assert nw == 4 and m.wheelset_offsets_m[0] == 0.0
    for k in ("M", "C", "K", "K_h", "C_h"):
        assert getattr(m, k).shape == (n, n), k
    assert m.E_d.shape == m.E_v.shape == (n, nw)
    np.testing.assert_array_equal(m.M, m.M.T)
    np.testing.assert_allclose(m.K, m.K.T, rtol=0, atol=1e-9 * np.abs(m.K).max())
    assert np.linalg.eigvalsh(m.M).min() > 0
    assert not m.M.flags.writeable
    # Unambiguous names: front and rear bogie apart.
    assert len(set(m.coordinates)) == n and "bogie-rear pitch" in m.coordinates
    assert "SystemMatrices(" in repr(m) and "<table>" in m._repr_html_()


def _state_matrix(m):
    """The first-order matrix of M q̈ + (C + C_h) q̇ + K q = 0, built here from the arrays."""
    n = m.M.shape[0]
    minv = np.linalg.inv(m.M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ m.K, -minv @ (m.C + m.C_h)]])


def test_state_matrix_eigenvalues_equal_modes(coach):
    """The eigenvalues of the state matrix built from matrices() (M, C + C_h, K) and of
    state_space()'s A both give railride's modes: |λ|/2π and −Re λ/|λ| within 1e-9 relative
    (two eigen-solvers, LAPACK and railride's Schur, on the same matrices; the coach has no
    internal states)."""
    m = coach.matrices()
    assert m.C_z.shape == (0, 0)
    modes = coach.modes()
    for a in (_state_matrix(m), coach.state_space(200.0).A):
        lam = np.linalg.eigvals(a)
        lam = lam[lam.imag > 1e-9 * np.abs(lam)]
        order = np.argsort(np.abs(lam))
        f = np.abs(lam[order]) / (2 * np.pi)
        zeta = -lam[order].real / np.abs(lam[order])
        np.testing.assert_allclose(f, modes.frequency_hz, rtol=1e-9)
        np.testing.assert_allclose(zeta, modes.damping_ratio, rtol=1e-7, atol=1e-12)


def _undamped(text):
    """The base vehicle of the file's text (no variants) with every damping source set to
    zero: dampers, modal and system damping, loss factors (`*damping*`, `*loss_factor*`)."""
    out = []
    for line in text.split("\n[[variant]]")[0].splitlines():
        if line.startswith("sweep_variants"):
            continue
        m = re.match(r"^(\s*[A-Za-z_]*(damping|loss_factor)[A-Za-z_]*\s*=\s*)([-+0-9.eE]+)(.*)$", line)
        out.append(f"{m.group(1)}0.0{m.group(4)}" if m else line)
    return "\n".join(out) + "\n"


def test_generalised_eigenvalues_equal_undamped_modes(coach_path):
    """For the coach with every damper, modal damping and loss factor set to zero (K_h = 0,
    C = 0), railride's mode frequencies are sqrt(eig(K, M))/2π within 1e-9 relative. With
    damping they differ: railride lists |λ| of the damped system, which for non-proportional
    damping is not the undamped frequency (the test states how far apart they are)."""
    text = Path(coach_path).read_text()
    undamped = railride.Vehicle.from_toml(_undamped(text), name="coach.toml")
    m = undamped.matrices()
    assert not np.any(m.C) and not np.any(m.K_h) and not np.any(m.C_h)
    w2 = linalg.eigh(m.K, m.M, eigvals_only=True)
    f = np.sqrt(w2) / (2 * np.pi)
    modes = undamped.modes()
    np.testing.assert_allclose(f, modes.frequency_hz, rtol=1e-9)
    assert np.all(modes.damping_ratio < 1e-9)
    # The damped coach: the same matrices but C, C_h; the frequencies move by the damping.
    damped = railride.Vehicle(coach_path)
    md = damped.matrices()
    np.testing.assert_array_equal(md.K, m.K)
    np.testing.assert_array_equal(md.M, m.M)
    fd = damped.modes().frequency_hz
    # Overdamped modes (none in the coach) would drop out of railride's list.
    assert fd.size == f.size
    rel = np.abs(fd - f) / f
    assert rel.max() < 0.05, rel.max()


def test_lsim_reproduces_the_trace(coach, track):
    """scipy.signal.lsim on (A, B, C, D), fed the track input railride recorded (ws*_eta_m,
    and η̇ = v·ws*_slope) and started from the same rest state (settle_s=0: the record starts
    at the static equilibrium on the first elevations), reproduces the centre and bogie
    accelerations of a 10-s run within 1e-6 of their peak. Both are exact for an input linear
    between samples (railride: first-order hold; lsim: linear interpolation)."""
    speed = 200.0
    ss = coach.state_space(speed)
    nw = len(ss.inputs) // 2
    inputs = [f"ws{j}_eta_m" for j in range(1, nw + 1)] + [f"ws{j}_slope" for j in range(1, nw + 1)]
    run = railride.simulate(coach, track, speed, duration_s=10, settle_s=0.0,
                            channels=list(ss.outputs) + inputs)
    v = speed / 3.6
    u = np.column_stack([run[c] for c in inputs[:nw]] + [v * run[c] for c in inputs[nw:]])
    x0 = ss.rest_state(u[0, :nw], u[0, nw:])
    _, y, _ = signal.lsim(tuple(ss), u, run.t, X0=x0)
    worst = 0.0
    for i, name in enumerate(ss.outputs):
        ref = run[name]
        err = np.max(np.abs(y[:, i] - ref)) / np.max(np.abs(ref))
        worst = max(worst, err)
    assert worst < 1e-6, worst
    print(f"lsim vs railride, largest error relative to the peak: {worst:.2e}")


def test_transfer_function_with_delays_equals_frf(coach):
    """The track FRF built from (A, B, C, D) — H_j(iω) = C (iωI − A)⁻¹ B_j + D_j + iω D_{nw+j}
    summed over the wheelsets with their delays e^{−iωτ_j} — equals railride's `frf(speed_kmh=)`
    at the centre within 1e-9 relative (railride solves the second-order dynamic stiffness with
    the exact hysteretic K_h; the state space carries the viscous C_h, so the check uses a
    vehicle whose hysteretic terms are zero, or compares where they agree: see below)."""
    m = coach.matrices()
    speed = 250.0
    ss = coach.state_space(speed, outputs=["centre"])
    x = coach.positions["centre"]
    h = coach.frf(x, speed_kmh=speed, fmin_hz=1.0, fmax_hz=30.0, points=40)
    nw = len(ss.inputs) // 2
    A, B, C, D = ss
    mine = []
    for f in h.frequency_hz:
        w = 2 * np.pi * f
        g = C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + D
        hj = g[0, :nw] + 1j * w * g[0, nw:]
        mine.append(np.sum(hj * np.exp(-1j * w * ss.delays_s)))
    mine = np.array(mine)
    if np.any(m.K_h):
        # Hysteretic damping: exact (K_h) in frf, equivalent viscous (C_h) in the state space;
        # they agree at the modes' own frequencies, not everywhere. A loose check here.
        np.testing.assert_allclose(np.abs(mine), h.magnitude, rtol=0.2)
    else:
        np.testing.assert_allclose(mine, h.response, rtol=1e-9)


def test_state_space_outputs_by_name(coach):
    """outputs: comfort positions by name (their acceleration) or trace channels; an unknown
    name is a ValueError naming `outputs`."""
    full = coach.state_space(200.0)
    assert full.outputs == ("centre_az_m_s2", "front-bogie_az_m_s2", "rear-bogie_az_m_s2")
    one = coach.state_space(200.0, outputs=["front-bogie"])
    np.testing.assert_array_equal(one.C, full.C[1:2])
    bogie = coach.state_space(200.0, outputs=["bogie-front_bounce_m"])
    assert bogie.output_units == ("m",)
    with pytest.raises(ValueError, match="field `outputs` = roof"):
        coach.state_space(200.0, outputs=["roof"])
    with pytest.raises(TypeError, match="outputs"):
        coach.state_space(200.0, outputs="centre")
    with pytest.raises(TypeError, match="speed_kmh"):
        coach.state_space("200")
    assert "StateSpace(" in repr(full)
    sc = full.to_scipy()
    assert sc.A.shape == full.A.shape
    control = pytest.importorskip("control")
    sys = control.ss(*full)
    assert sys.ninputs == len(full.inputs) and sys.noutputs == 3
