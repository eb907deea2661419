"""Figures of a family record (as the thesis's Figures 3.1-3.7): real parts of the reduced
eigenvalues against the family value, one panel per eigenvalue; the imaginary parts, one panel per
eigenvalue and one with all of them; a stability chart; and the whole spectrum in one panel (real
parts solid, imaginary parts dashed, the stable ranges shaded and the located stability changes
marked), the way stability charts are read in the bicycle literature (Meijaard et al. 2007,
Fig. 3). Reads the record only.

"Eigenvalue k" is one curve followed by continuity along the family, not the k-th in sorted order:
the record's eigenvalues are matched point to point along each branch (nhstudy.equilibria.eigen
match_eigenvalues), and each branch is drawn in the order it runs, so where two eigenvalues cross
each keeps its panel and colour.
Files: ``out_dir/figures/<name>_{real,imag,stability,spectrum}.{svg,png}``."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["plot_family"]

COLORS = {"spectrally_stable": "#2a9d8f", "unstable": "#e76f51", "undetermined": "#adb5bd", None: "#ffffff"}


def _series(rec, branch, part):
    """(family values, one list per eigenvalue curve) of a branch, in the order the branch runs
    (the record's order: the grid order for branch 0, the arc order past a fold), so a line is
    drawn along the curve even where a branch turns in the family value."""
    pts = [p for p in rec["points"] if p["branch"] == branch and p["status"] == "ok" and p["family"] is not None]
    xs = [p["family"] for p in pts]
    dim = max((len(p["eigenvalues"]) for p in pts), default=0)
    ys = [[p["eigenvalues"][i][part] if i < len(p["eigenvalues"]) else float("nan") for p in pts] for i in range(dim)]
    return xs, ys


def _save(fig, out_dir: Path, stem: str):
    from ..simulate.plots import save_figure
    return save_figure(fig, out_dir, stem, dpi=110, tight=True)


CURVE_COLORS = ("#264653", "#e76f51", "#2a9d8f", "#8d5a97", "#e9c46a", "#577590", "#f4a261", "#90be6d",
                "#43aa8b", "#bc4749")


def _combined_imaginary(ax, rec, xs0, ys0, xs1, ys1, label):
    """All imaginary parts in one panel, one colour per tracked eigenvalue (branch 1 dashed)."""
    for i, ys in enumerate(ys0):
        color = CURVE_COLORS[i % len(CURVE_COLORS)]
        ax.plot(xs0, ys, lw=1.2, color=color, label=f"{i + 1}")
        if xs1 and i < len(ys1):
            ax.plot(xs1, ys1[i], lw=0.9, ls="--", color=color)
    for end in rec["ends"]:
        if end["kind"] in ("fold", "no_solution"):
            ax.axvline(end["at"], color="#999999", lw=0.8, ls=":")
    ax.axhline(0.0, color="#cccccc", lw=0.6)
    ax.set_title("Imaginary parts of all eigenvalues", fontsize=9)
    ax.legend(fontsize=6, ncol=2, loc="best", frameon=False, title="eigenvalue", title_fontsize=6)
    ax.tick_params(labelsize=7)
    ax.set_xlabel(label, fontsize=8)


def _panels(rec, name, out_dir, part):
    fam = rec["family"]
    label = fam["name"]
    xs0, ys0 = _series(rec, 0, part)
    xs1, ys1 = _series(rec, 1, part)
    dim = len(ys0)
    if dim == 0:
        return None
    panels = dim + (1 if part == 1 else 0)       # the imaginary parts get a panel with all of them
    cols = min(panels, 4)
    rows = -(-panels // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.5 * rows), squeeze=False, sharex=True)
    word = "Real" if part == 0 else "Imaginary"
    for i in range(rows * cols):
        ax = axes[i // cols][i % cols]
        if i >= panels:
            ax.axis("off")
            continue
        if i == dim:
            _combined_imaginary(ax, rec, xs0, ys0, xs1, ys1, label)
            continue
        ax.plot(xs0, ys0[i], lw=1.4, color="#264653", label="branch 0")
        if xs1 and i < len(ys1):
            ax.plot(xs1, ys1[i], lw=1.0, ls="--", color="#e9c46a", label="branch 1")
        for end in rec["ends"]:
            if end["kind"] in ("fold", "no_solution"):
                ax.axvline(end["at"], color="#999999", lw=0.8, ls=":")
        ax.axhline(0.0, color="#cccccc", lw=0.6)
        if part == 0:   # real parts: show the tolerance band, so round-off reads as zero
            band = rec["tolerance"] * max([p.get("scale") or 1.0 for p in rec["points"]] + [1.0])
            ax.axhspan(-band, band, color="#e9f5f2", lw=0)
            top = max([abs(y) for y in ys0[i] + (ys1[i] if i < len(ys1) else []) if y == y] + [0.0])
            lim = max(1.1 * top, 20 * band)
            ax.set_ylim(-lim, lim)
        ax.set_title(f"{word} part of eigenvalue {i + 1}", fontsize=9)
        ax.tick_params(labelsize=7)
        if i // cols == rows - 1 or i + cols >= panels:     # the lowest panel of its column
            ax.set_xlabel(label, fontsize=8)
            ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(f"{name}: {word.lower()} parts of the reduced eigenvalues vs {label} (each eigenvalue followed "
                 f"by continuity)", fontsize=10)
    fig.tight_layout()
    stem = f"{name}_{'real' if part == 0 else 'imag'}"
    svg, png = _save(fig, out_dir, stem)
    title = f"{name}: {word.lower()} parts of the reduced eigenvalues" + (
        ", each followed along the family, and all of them together" if part == 1 else
        ", each followed along the family")
    return {"section": "equilibria", "key": stem, "title": title, "svg": svg, "png": png}


def _stability_chart(rec, name, out_dir):
    fam = rec["family"]
    pts = sorted([p for p in rec["points"] if p["branch"] == 0 and p["family"] is not None],
                 key=lambda p: p["family"])
    if not pts:
        return None
    fig, ax = plt.subplots(figsize=(7.5, 1.6))
    xs = [p["family"] for p in pts]
    for j, p in enumerate(pts):
        lo = xs[j] if j == 0 else 0.5 * (xs[j - 1] + xs[j])
        hi = xs[j] if j == len(pts) - 1 else 0.5 * (xs[j] + xs[j + 1])
        status = p["stability"] if p["status"] == "ok" else None
        ax.axvspan(lo, hi, color=COLORS[status], lw=0)
    for end in rec["ends"]:
        if end["kind"] in ("fold", "no_solution"):
            ax.axvline(end["at"], color="black", lw=0.8, ls=":")
    handles = [plt.Rectangle((0, 0), 1, 1, color=COLORS[k]) for k in ("spectrally_stable", "unstable", "undetermined")]
    handles.append(plt.Rectangle((0, 0), 1, 1, facecolor="white", edgecolor="#999999"))
    ax.legend(handles, ["spectrally stable", "unstable", "undetermined", "no solution"], fontsize=7,
              loc="center left", bbox_to_anchor=(1.01, 0.5), ncol=1, frameon=False)
    ax.set_yticks([])
    ax.set_xlim(min(xs), max(xs))
    ax.set_xlabel(fam["name"], fontsize=8)
    ax.set_title(f"{name}: stability along the family (tolerance {rec['tolerance']:g})", fontsize=9)
    fig.tight_layout()
    svg, png = _save(fig, out_dir, f"{name}_stability")
    return {"section": "equilibria", "key": f"{name}_stability", "title": f"{name}: stability chart", "svg": svg,
            "png": png}


def _spectrum_chart(rec, name, out_dir):
    fam = rec["family"]
    xs, re = _series(rec, 0, 0)
    _, im = _series(rec, 0, 1)
    if not xs or not re:
        return None
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for lo, hi in rec.get("stable_intervals", []):
        ax.axvspan(lo, hi, color="#e9f5f2", lw=0)
    # a stable interval runs between grid points; extend the shading to the located changes
    for c in rec.get("changes", []):
        if c.get("status") == "ok" and c.get("at") is not None:
            lo, hi = c["between"]
            if c["to"] == "spectrally_stable":
                ax.axvspan(c["at"], hi, color="#e9f5f2", lw=0)
            else:
                ax.axvspan(lo, c["at"], color="#e9f5f2", lw=0)
            ax.axvline(c["at"], color="#555555", lw=0.8, ls=":")
            ax.annotate(f" {fam['name']} = {c['at']:.6g}", (c["at"], 0.97), xycoords=("data", "axes fraction"),
                        fontsize=7, ha="left", va="top", color="#333333",
                        bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8})
    values = [abs(y) for ys in re + im for y in ys if y == y]
    if not values:
        plt.close(fig)
        return None
    values.sort()
    lim = 1.15 * max(values[int(0.9 * (len(values) - 1))], 1e-12)
    for i, ys in enumerate(re):
        ax.plot(xs, ys, lw=1.5, color="#264653", label="real part" if i == 0 else None)
    for i, ys in enumerate(im):
        ys = [abs(y) if y == y else y for y in ys]
        if max((y for y in ys if y == y), default=0.0) > 1e-12:
            ax.plot(xs, ys, lw=1.1, ls="--", color="#e76f51", label="|imaginary part|" if i == 0 else None)
    ax.axhline(0.0, color="#999999", lw=0.7)
    ax.set_ylim(-lim, lim)
    ax.set_xlim(min(xs), max(xs))
    ax.set_xlabel(fam["name"], fontsize=9)
    ax.set_ylabel("eigenvalue", fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    handles.append(plt.Rectangle((0, 0), 1, 1, color="#e9f5f2"))
    labels.append("spectrally stable")
    ax.legend(handles, labels, fontsize=7, loc="lower left", frameon=False)
    ax.tick_params(labelsize=8)
    ax.set_title(f"{name}: the reduced eigenvalues along the family", fontsize=10)
    fig.tight_layout()
    svg, png = _save(fig, out_dir, f"{name}_spectrum")
    return {"section": "equilibria", "key": f"{name}_spectrum", "title": f"{name}: spectrum along the family",
            "svg": svg, "png": png}


def plot_family(rec: dict, name: str, out_dir) -> list:
    """Figure records (paths relative to ``out_dir``) for one family record."""
    out = []
    for fig in (_spectrum_chart(rec, name, out_dir), _panels(rec, name, out_dir, 0), _panels(rec, name, out_dir, 1),
                _stability_chart(rec, name, out_dir)):
        if fig is not None:
            out.append(fig)
    return out
