"""The README's worked example from Python: the sweep of the shipped coach's bar variants over
20-300 km/h (N_MV^Z at the centre per variant, and its change against the coach without bars),
then the centre's EN 12299 Wb-weighted acceleration PSD per variant at 270 km/h, plotted with
matplotlib.

    python examples/worked_example.py                   # the README's sweep (time domain)
    python examples/worked_example.py --method spectral # the frequency-domain method, 0.3 s
    python examples/worked_example.py --out psd.png     # where the figure goes

Run it from the repository root (it reads vehicles/coach.toml and tracks/ore-b176-low.toml),
or give --vehicle and --track.
"""

import argparse
import os
import time

import railride


def main() -> None:
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicle", default=os.path.join(root, "vehicles", "coach.toml"))
    ap.add_argument("--track", default=os.path.join(root, "tracks", "ore-b176-low.toml"))
    ap.add_argument("--speeds", default="20:300:10", help="A:B:STEP, km/h")
    ap.add_argument("--variants", default=None,
                    help="comma list, or all (default: the file's sweep_variants, the bar variants)")
    ap.add_argument("--method", default="time", choices=["time", "spectral"])
    ap.add_argument("--duration", type=float, default=300.0, help="s per time-domain run")
    ap.add_argument("--psd-speed", type=float, default=270.0, help="km/h")
    ap.add_argument("--out", default="centre-psd-wb.png", help="figure file (png, svg, pdf)")
    args = ap.parse_args()

    coach = railride.Vehicle(args.vehicle)
    track = railride.Track(args.track)
    t0 = time.perf_counter()
    result = railride.sweep(
        coach, track, speeds=args.speeds, variants=args.variants, method=args.method,
        duration_s=args.duration,
    )
    wall = time.perf_counter() - t0
    print(
        f"{result.vehicle} on {result.track}: {len(result.runs)} runs "
        f"({result.speeds_kmh.size} speeds x {len(result.variants)} variants), "
        f"{args.method} method, {wall:.1f} s"
    )
    bending = ", ".join(
        f"{v} {f:.2f} Hz" if f == f else f"{v} rigid"
        for v, f in zip(result.variants, result.bending_hz)
    )
    print(f"first bending: {bending}\n")

    # N_MV^Z at the centre, per speed and variant, with the change against the base coach
    # (arrays indexed [variant, speed, position]; the change is NaN for base itself).
    centre = result.position_names.index("centre")
    print("N_MV^Z at centre (change against base)")
    print(f"{'km/h':>7}" + "".join(f" {v:>20}" for v in result.variants))
    for j, speed in enumerate(result.speeds_kmh):
        cells = []
        for i, v in enumerate(result.variants):
            n = result.n_mvz[i, j, centre]
            change = result.n_mvz_change_pct[i, j, centre]
            cells.append(f"{n:.3f}" if change != change else f"{n:.3f} ({change:+.1f} %)")
        print(f"{speed:>7g}" + "".join(f" {cell:>20}" for cell in cells))

    # The centre's Wb-weighted PSD per variant at the PSD speed (spectral method: the expected
    # PSD, free of the record's randomness, as `railride sweep --psd-speed` plots it).
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5.5))
    top = 0.0
    for v in result.variants:
        model = coach.with_variant(None if v == "base" else v)
        s = railride.spectrum(model, track, args.psd_speed)
        label = v if model.first_bending_hz is None else f"{v} ({model.first_bending_hz:.2f} Hz)"
        ax.loglog(s.frequency_hz, s.psd_wb["centre"], label=label, lw=1.6)
        top = max(top, float(s.psd_wb["centre"].max()))
    ax.set_ylim(top * 1e-7, top * 3)  # seven decades: the comfort-relevant range
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("Wb-weighted acceleration PSD ((m/s²)²/Hz)")
    ax.set_title(f"{result.vehicle} centre, {result.track}, {args.psd_speed:g} km/h")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
