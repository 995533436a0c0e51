"""The figures of a sweep (`meltable sweep collect`): phase_diagram.png,
the points by observed regime over the C1-C3 lines of each h/Delta with
one-order bands (the paper's Fig. 3a), and typical_runs.png, tau/sigma and
theta_hat of one run per regime (Fig. 3b)."""
from __future__ import annotations

from pathlib import Path

from ..analysis.conditions import V_RATIO_PAPER, lines
from ..analysis.regime import RegimeError
from ..drivers.campaign import cycle_times, point_series, read_events
from ..drivers.sweep_tables import by_majority, has_replicas

MARKERS = {"cyclic": ("o", "tab:green"), "fully_melting": ("s", "tab:red"), "non_melting": ("^", "tab:blue"),
           "intermediate": ("D", "tab:orange"), "undetermined": ("x", "0.4"), "None": ("x", "0.4"), "split": ("*", "k")}


def plot_phase_diagram(rows, png, v_ratio=V_RATIO_PAPER):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    ratios = sorted({r["h_over_delta"] for r in rows})
    if has_replicas(rows):                    # one marker per point: its replicas' majority
        rows = [dict(m, regime=m["majority"]) for m in by_majority(rows)]
    fig, axes = plt.subplots(1, len(ratios), figsize=(5.5 * len(ratios), 4.8), squeeze=False)
    for ax, hd in zip(axes[0], ratios):
        pts = [r for r in rows if r["h_over_delta"] == hd]
        Gs = [r["G"] for r in pts]
        Ms = [r["M"] for r in pts]
        gx = np.logspace(np.log10(min(Gs + [1 / v_ratio])) - 1, np.log10(max(Gs + [1 / v_ratio])) + 1, 200)
        my = (min(Ms + [2 * hd]) / 10, max(Ms + [2 * hd]) * 10)
        L = lines(hd, v_ratio)
        band = 10 ** 1.0
        ax.axhline(L["C1_M"], color="k", ls="--", lw=1)
        ax.axhspan(L["C1_M"] / band, L["C1_M"] * band, color="tab:purple", alpha=0.08)
        ax.axvline(L["C2_G"], color="k", ls="-.", lw=1)
        ax.axvspan(L["C2_G"] / band, L["C2_G"] * band, color="tab:cyan", alpha=0.08)
        ax.plot(gx, L["C3_slope"] * gx, color="k", ls=":", lw=1.2)
        ax.fill_between(gx, L["C3_slope"] * gx / band, L["C3_slope"] * gx * band, color="tab:red", alpha=0.08)
        ax.text(gx[-1], L["C1_M"], "C1 ", va="bottom", ha="right", fontsize=8)
        ax.text(L["C2_G"], my[1], " C2", va="top", fontsize=8)
        g3 = min(gx[-1] / 1.5, my[1] / L["C3_slope"] / 1.5)
        ax.text(g3, L["C3_slope"] * g3, "C3 ", va="bottom", ha="right", fontsize=8)
        seen = set()
        for r in pts:
            key = str(r["regime"])
            mk, col = MARKERS.get(key, MARKERS["None"])
            ax.scatter(r["G"], r["M"], marker=mk, color=col, s=55, zorder=3,
                       edgecolor="k" if r["agrees"] else col, label=None if key in seen else key)
            if r.get("replicas", 1) > 1:
                ax.annotate(f"{r['majority_count'] or '-'}/{r['replicas']}", (r["G"], r["M"]), fontsize=7,
                            xytext=(5, 4), textcoords="offset points")
            seen.add(key)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(gx[0], gx[-1])
        ax.set_ylim(*my)
        ax.set_xlabel("G")
        ax.set_ylabel("M")
        ax.set_title(f"h/Delta = {hd:g}, v*/v_D = {v_ratio:g}: C1 --, C2 -., C3 : with one-order bands;\n"
                     "black edge: observed as predicted", fontsize=9)
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


TYPICAL = ("fully_melting", "cyclic", "non_melting")      # the paper's Fig. 3b, in its order


def mark_cycle(axes, times: dict, col):
    """Fig. 3b's marks on a cyclic run: t_slip, t_theta_m, t_stick and t_c as bars with labels."""
    spans = (("t_slip", times["slip_start"], times["t_slip"], 1.3), ("t_theta_m", times["slip_start"],
             times["t_theta_m"], 1.55), ("t_stick", times["slip_end"], times["t_stick"], 1.3),
             ("t_c", times["slip_end"], times["t_c"], 1.8))
    for name, t0, length, y in spans:
        axes[1].annotate("", xy=(t0 + length, y), xytext=(t0, y),
                         arrowprops=dict(arrowstyle="<->", color=col, lw=0.9))
        label = {"t_slip": r"$t_{slip}$", "t_theta_m": r"$t_{\theta_m}$", "t_stick": r"$t_{stick}$",
                 "t_c": r"$t_c$"}[name]
        axes[1].text(t0 + length / 2, y + 0.02, label, ha="center", va="bottom", fontsize=7, color=col)


def plot_typical_runs(rows, sweep_dir: Path, png):
    """The paper's Fig. 3b: tau/sigma and theta_hat of one run per regime (TYPICAL), with
    t_slip, t_theta_m, t_stick and t_c marked on the cyclic one (campaign.cycle_times)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for regime in TYPICAL:
        cands = [r for r in rows if r["regime"] == regime]
        if not cands:
            continue
        # runs that reached their end first, then agreeing ones, then the farthest from the lines
        r = max(cands, key=lambda r: (r["status"] == "ok", bool(r["agrees"]), r["line_distance"] or 0))
        pdir = sweep_dir / r["point"]
        try:
            s = point_series(pdir)
        except RegimeError:
            continue
        mk, col = MARKERS.get(r["regime"], MARKERS["None"])
        lab = f"{r['regime']} (G={r['G']:g}, M={r['M']:g}, h/Delta={r['h_over_delta']:g})"
        axes[0].plot(s["t_over_t_gamma"], s["tau_over_sigma"], lw=0.7, color=col, label=lab)
        axes[1].plot(s["t_over_t_gamma"], s["theta_hat"], lw=1.0, color=col, label=lab)
        times = cycle_times(read_events(pdir), s, r["G"], r["M"]) if regime == "cyclic" else None
        if times:
            mark_cycle(axes, times, col)
    axes[0].set_ylabel(r"$\tau/\sigma_{yy}$")
    axes[1].set_ylabel(r"$(\bar\theta-\theta_0)/\Delta\theta_m$")
    axes[1].axhline(1.0, color="k", ls="--", lw=0.6)
    axes[1].set_xlabel(r"$t/t_\gamma$")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
