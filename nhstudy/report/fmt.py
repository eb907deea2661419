"""Numbers and labels as a reader wants them: 3.2×10⁻¹³, 0.412 s, ‘spectrally stable’."""
from __future__ import annotations

import math

from markupsafe import Markup, escape

__all__ = ["num", "seconds", "human", "is_number", "BADGE_CLASS"]

MINUS = "\u2212"

# the badge colour of each verdict / status word
BADGE_CLASS = {
    "passed": "good", "confirmed": "good", "ok": "good", "numeric": "good", "spectrally_stable": "good",
    "improved": "good", "holonomic": "info", "nonholonomic": "info",
    "failed": "bad", "refuted": "bad", "unstable": "bad", "regressed": "bad", "error": "bad",
    "no_solution": "bad",
    "undetermined": "neutral", "changed": "neutral", "added": "neutral", "removed": "neutral",
    "not_applicable": "neutral", "skipped": "neutral", "unchanged": "neutral",
    "typo": "info", "unreadable": "neutral",
}

_HUMAN = {
    "spectrally_stable": "spectrally stable",
    "no_solution": "no solution",
    "not_applicable": "not applicable",
    "lagrange_dalembert": "Lagrange–d’Alembert with multipliers",
    "hamiltonian": "Hamiltonian with constraint forces",
    "bracket": "Nonholonomic bracket",
    "manipulator": "Manipulator form",
}


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def human(word) -> str:
    """A record's identifier as words: ``spectrally_stable`` → ‘spectrally stable’."""
    if word is None:
        return ""
    w = str(word)
    return _HUMAN.get(w, w.replace("_", " "))


def num(value, digits: int = 3) -> Markup:
    """A number for a table cell: 0.25, 1234, 3.2×10<sup>−13</sup>; None → an em dash."""
    if value is None:
        return Markup('<span class="na">—</span>')
    if isinstance(value, bool):
        return Markup("yes" if value else "no")
    if isinstance(value, (list, tuple)) and len(value) == 2 and all(is_number(v) for v in value):
        return complex_num(value, digits)
    if not is_number(value):
        return escape(str(value))
    if isinstance(value, int):
        return Markup(f"{value:,}".replace(",", "\u202f").replace("-", MINUS))
    if math.isnan(value):
        return Markup("NaN")
    if math.isinf(value):
        return Markup(("" if value > 0 else MINUS) + "∞")
    if value == 0:
        return Markup("0")
    a = abs(value)
    if 1e-3 <= a < 1e5:
        s = f"{value:.{digits}g}" if a < 1 else f"{value:.{max(digits, len(str(int(a))))}g}"
        if "e" in s:  # .3g of 12345 may still go scientific
            s = f"{value:.0f}"
        return Markup(s.replace("-", MINUS))
    mant, exp = f"{value:.{digits - 1}e}".split("e")
    mant = mant.rstrip("0").rstrip(".") if "." in mant else mant
    e = int(exp)
    if mant in ("1", "-1"):
        pre = MINUS if mant == "-1" else ""
        return Markup(f"{pre}10<sup>{str(e).replace('-', MINUS)}</sup>")
    return Markup(f"{mant.replace('-', MINUS)}×10<sup>{str(e).replace('-', MINUS)}</sup>")


def complex_num(pair, digits: int = 4) -> Markup:
    re_, im = pair
    if im == 0:
        return num(re_, digits)
    sign = "+" if im > 0 else MINUS
    r = num(re_, digits) if re_ != 0 else Markup("")
    i = num(abs(im), digits)
    if not r:
        return Markup(f"{MINUS if im < 0 else ''}{i}<i>i</i>")
    return Markup(f"{r} {sign} {i}<i>i</i>")


def seconds(value) -> Markup:
    if not is_number(value):
        return num(None)
    if value < 1e-3:
        return Markup("&lt;1 ms")
    if value < 1:
        return Markup(f"{value * 1000:.0f} ms")
    if value < 120:
        return Markup(f"{value:.2f} s")
    return Markup(f"{value / 60:.1f} min")
