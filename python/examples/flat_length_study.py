"""The paper's flat-length study from Python: bearing life against wheel-flat length.

Runs the built-in `flat-length` study (flat lengths 0, 10, 20, 30, 40, 50 mm on wheel 1 of the
reference locomotive at 80 km/h, FRA class-6 rail; the paper's Figures 11 and 12), with every
case in parallel inside Rust, and plots the traction-motor bearing life (Lundberg-Palmgren and
ISO 281 modified) against the flat length.

    pip install ./python matplotlib
    python python/examples/flat_length_study.py [--duration-s 10] [--out life_vs_flat.png]

With the default 10 s per case it takes about as long as six reference runs on your cores;
`--duration-s 2` gives the same trend in a fifth of the time (lives from shorter windows).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import locodyn  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration-s", type=float, default=10.0, help="simulated time per case, s")
    parser.add_argument("--jobs", type=int, default=None, help="parallel cases (default: every core)")
    parser.add_argument("--out", default="life_vs_flat.png", help="figure file (PNG, SVG or PDF)")
    args = parser.parse_args()

    settle_s = min(0.5, args.duration_s / 5)
    table = locodyn.study(
        "flat-length",
        jobs=args.jobs,
        set=[f"run.duration_s={args.duration_s}", f"run.settle_time_s={settle_s}"],
    )
    ok = table[table["status"] == "ok"].sort_values("flat_length_mm")
    print(ok[["flat_length_mm", "wheel_force_max_n", "bearing", "lp_life_km", "iso_life_km"]].to_string(index=False))

    fig, ax = plt.subplots(figsize=(85 / 25.4, 65 / 25.4), dpi=300)
    ax.plot(ok["flat_length_mm"], ok["lp_life_km"] / 1e3, "o-", label="L10 Lundberg–Palmgren")
    ax.plot(ok["flat_length_mm"], ok["iso_life_km"] / 1e3, "s--", label="Lnm ISO 281 modified")
    ax.set_xlabel("flat length, mm")
    ax.set_ylabel("bearing life, 10³ km")
    ax.set_title(f"critical motor bearing ({ok['bearing'].iloc[0]}), 80 km/h", fontsize=8)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
