"""Pictures of the ejection example (PNG, matplotlib without a display)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

G = 9.80665
#: The DRI limit of the seat specifications (about 5 % risk of spinal injury).
DRI_LIMIT = 18.0
STATIONS = 11


def accelerations(r, path):
    """Seat, hip (pelvis) and head acceleration in g over time, with the phases shaded."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    t = r["time"] * 1e3
    ax.plot(t, r["Seat.seatAcceleration"] / G, label="seat")
    ax.plot(t, r["Seat.hipAcceleration"] / G, label="hip (pelvis)")
    ax.plot(t, r["Spine.headAcceleration"] / G, label="head (top of the spine)")
    phase = r["Seat.phase"]
    names = {1: "catapult", 2: "rocket", 3: "ballistic"}
    for code, name in names.items():
        inside = np.flatnonzero(phase == code)
        if inside.size:
            a, b = t[inside[0]], t[inside[-1]]
            ax.axvspan(a, b, alpha=0.06 * code, color="gray")
            ax.text((a + b) / 2, 0.97, name, transform=ax.get_xaxis_transform(), ha="center",
                    va="top", fontsize=8)
    ax.set_xlabel("time since the catapult fired [ms]")
    ax.set_ylabel("acceleration [g] (kinematic, 0 at 1 g rest)")
    ax.set_title("Ejection: seat, hip and head acceleration (seat and spine FMUs, Jacobi)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def stress(r, length, path):
    """Stress along the spine over time: a map (position x time) and the hip and mid-spine."""
    t = r["time"] * 1e3
    s = np.stack([r[f"Spine.stress[{i}]"] for i in range(1, STATIONS + 1)]) * 1e-3
    x = np.linspace(0.0, length, STATIONS)
    fig, (a0, a1) = plt.subplots(2, 1, figsize=(8, 7), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    lim = np.abs(s).max()
    mesh = a0.pcolormesh(t, x, s, shading="nearest", cmap="RdBu", vmin=-lim, vmax=lim)
    fig.colorbar(mesh, ax=a0, label="stress [kPa] (negative: compression)")
    a0.set_ylabel("distance from the hip [m]")
    a0.set_title("Stress along the spine during the ejection")
    for i in (0, 2, 5, 8):
        a1.plot(t, s[i], label=f"x = {x[i]:.3f} m")
    a1.set_xlabel("time since the catapult fired [ms]")
    a1.set_ylabel("stress [kPa]")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def dri_sweep(sweep, default, path):
    """DRI and the rod's peak compressive stress against the seat pulse (peak seat g)."""
    pulse = np.array([s["peak_seat_g"] for s in sweep])
    dri = np.array([s["dri"] for s in sweep])
    peak_stress = np.array([-s["peak_compressive_stress"] for s in sweep]) * 1e-3
    exit_v = np.array([s["exit_velocity"] for s in sweep])
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    ax.plot(pulse, dri, "o-", color="C0", label="DRI (spine FMU)")
    ax.axhline(DRI_LIMIT, color="C0", ls="--", lw=1)
    ax.text(pulse[0], DRI_LIMIT, " DRI 18: about 5 % risk of spinal injury", va="bottom",
            fontsize=8, color="C0")
    ax.plot([default["peak_seat_g"]], [default["dri"]], "*", ms=14, color="C3",
            label="default ejection (with rocket)")
    for p, d, v in zip(pulse, dri, exit_v):
        ax.annotate(f"{v:.1f} m/s", (p, d), textcoords="offset points", xytext=(5, -12),
                    fontsize=7, color="gray")
    ax.set_ylabel("Dynamic Response Index")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("DRI and peak spinal stress against the catapult pulse\n"
                 "(catapult thrust varied, rocket off; exit velocity labelled)", fontsize=10)
    ax2.plot(pulse, peak_stress, "s-", color="C1", label="rod's peak compressive stress")
    ax2.plot([default["peak_seat_g"]], [-default["peak_compressive_stress"] * 1e-3], "*",
             ms=14, color="C3")
    ax2.set_ylabel("peak compressive stress [kPa]")
    ax2.set_xlabel("catapult pulse: peak seat acceleration in the stroke [g]")
    ax2.grid(alpha=0.3)
    ax2.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def agreement(runs, reference, signals, path):
    """|host - reference| / peak of the signal over time, per host and signal."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ref = runs[reference]
    t = ref["time"] * 1e3
    identical = []
    for host, r in runs.items():
        if host == reference:
            continue
        if all(np.array_equal(r[k], ref[k]) for k in ref if k != "time"):
            identical.append(host)
            continue
        for sig, style in zip(signals, ["-", "--", ":", "-."]):
            peak = np.abs(ref[sig]).max()
            err = np.abs(r[sig] - ref[sig]) / peak
            ax.semilogy(t, np.maximum(err, 1e-17), style, lw=0.8, label=f"{host}: {sig}")
    ax.axhline(1e-6, color="k", lw=1, ls="--")
    ax.text(t[0], 1e-6, " 1e-6 of the peak (required)", va="bottom", fontsize=8)
    if identical:
        ax.text(0.02, 0.04, "bit-identical to the reference in every signal: " + ", ".join(identical),
                transform=ax.transAxes, fontsize=8)
    ax.set_ylim(1e-17, 1e-4)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(f"|host - reference| / peak")
    ax.set_title(f"Agreement of the hosts with the {reference}\n"
                 "(same FMI 2.0 FMUs, same communication step)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
