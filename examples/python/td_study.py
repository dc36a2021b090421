"""A study of the deceleration time t_d: sweep t_d (with t_a = t_d) on the paper's Table 2
scenario and find the t_d with the least residual vibration after the stop.

    pip install ./crates/moving-mass-py      # once, from the repository root
    python examples/python/td_study.py [--threads N] [--out td_study.png]

Plots the Region-2 rms of the dynamic deflection against t_d, with T_1m marked, when
matplotlib is installed; prints the best t_d either way.
"""

import argparse

import numpy as np

import moving_mass as mm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=None, help="cores to use (default: all)")
    ap.add_argument("--out", default="td_study.png", help="plot file (needs matplotlib)")
    args = ap.parse_args()

    s = mm.Scenario.example("table2-unshaped")
    td = np.round(np.arange(0.0, 1.5 + 1e-9, 0.05), 10)  # 0, 0.05, ..., 1.5 s
    t = mm.sweep(
        s,
        vary={"profile.decel_time": td},
        tie={"profile.accel_time": "profile.decel_time"},
        threads=args.threads,
    )
    x = t["profile.decel_time"]
    rms = t["rms_residual_dynamic_deflection_m"]
    best = int(np.nanargmin(rms))
    t1 = float(np.nanmedian(t["t1_stop_s"]))
    print(f"best t_d = t_a = {x[best]:.2f} s: residual rms {rms[best] * 1e3:.4f} mm "
          f"(T_1m = {t1:.4f} s; unshaped t_d = 0: {rms[0] * 1e3:.4f} mm)")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogy(x, rms * 1e3, marker=".", label="Region-2 rms of the dynamic deflection")
    for k in range(1, int(x[-1] / t1) + 1):
        ax.axvline(k * t1, color="grey", lw=0.8, ls="--")
    ax.axvline(x[best], color="C3", lw=1.0, label=f"best t_d = {x[best]:.2f} s")
    ax.set_xlabel("t_d = t_a (s)  (dashed: multiples of T_1m)")
    ax.set_ylabel("rms (mm)")
    ax.set_title("table2-unshaped: residual vibration against the deceleration time")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
