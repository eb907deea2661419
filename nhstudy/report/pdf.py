"""The PDF: the same HTML, typeset by WeasyPrint, with the mathematics as SVG.

WeasyPrint renders HTML and CSS but not MathML, so for the PDF every formula is turned into an
SVG picture by ziamath (pure Python; it reads LaTeX through latex2mathml and draws the glyphs
of its bundled STIX Two Math font as paths, matrices and stretchy brackets included), each
distinct formula once, in parallel processes, memoized on disk. :func:`latex_to_svg_img` puts the
SVG in as an ``<img>`` data URI; :func:`write_pdf` puts in an empty picture of the same size and
lets a :class:`~.pdfmath.FormulaLayer` draw the glyphs into the finished PDF (each glyph outline
once), which is what makes the report's PDF fast. Both packages come with the ``pdf`` extra;
without them the HTML is still written and the message says what to install.
"""
from __future__ import annotations

import base64
import re
import warnings
from functools import lru_cache
from pathlib import Path

from markupsafe import Markup, escape

from .html import render_html
from .mathml import break_lines, convert_mathml, estimate_width, fallback, split_top_level

__all__ = ["PDFUnavailable", "write_pdf", "html_to_pdf", "latex_to_svg_img", "pdf_available", "pdf_document"]

INSTALL_HINT = "install nhstudy[pdf] (pip install 'nhstudy[pdf]')"
# body text is 10 pt ≈ 13.3 px; formulas a little larger read better
DISPLAY_SIZE = 14.5
INLINE_SIZE = 13.3


class PDFUnavailable(RuntimeError):
    """The PDF cannot be written here; ``str()`` says what to install."""


def pdf_available() -> str | None:
    """None when PDFs can be written; otherwise the reason."""
    try:
        import weasyprint  # noqa: F401
    except Exception as exc:  # ImportError, or OSError for missing system libraries
        return f"WeasyPrint is not available ({type(exc).__name__}: {exc}); {INSTALL_HINT}"
    return None


def _ziamath():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)   # its pkg_resources use
            import ziamath
    except Exception:
        return None
    _measure_rows_once(ziamath)
    _shallow_parent_styles(ziamath)
    return ziamath


# the ziamath releases whose row layout _measure_rows_once is known to leave every drawing as it was
_MEASURED_ZIAMATH = ("0.13",)


def _measure_rows_once(zm) -> None:
    """ziamath lays out each child of a row twice: first without its stretchy brackets, to measure how
    tall they must be (``Mrow._get_height_nostretch``), then for real. Inside that measuring pass every
    row in the row measures its own children again, so the work doubles with each level of rows in
    rows: 9 s of CPU for one equation of the pseudo-rigid disc, 38 s for its 127 formulas. The
    measuring pass keeps only heights, and leaves the stretchy brackets out of them (ziamath's
    moperator), which is all that the nested measurement decides; so a row inside it skips it. On
    the disc's 127 formulas: 7.9 s, every SVG the same to the byte. Applied to the releases in
    ``_MEASURED_ZIAMATH`` only (another one is left as it is)."""
    if str(getattr(zm, "__version__", "")) not in _MEASURED_ZIAMATH:
        return
    try:
        from ziamath.nodes.mrow import Mrow
    except ImportError:
        return
    original = Mrow.__dict__.get("_get_height_nostretch")
    if original is None or getattr(original, "nhstudy_measured", False):
        return

    def measure(self, line, **kwargs):
        if kwargs.get("nostretch"):
            return 0.0, 0.0             # inside a measuring pass: only for the brackets, left out
        return original(self, line, **kwargs)
    measure.nhstudy_measured = True
    Mrow._get_height_nostretch = measure


def _shallow_parent_styles(zm) -> None:
    """ziamath builds each node's style from its parent's through ``dataclasses.asdict``, a deep copy
    of the parent's style (its font variant converted to a dict too) for every node: 5 of the 15 s of
    CPU of the disc's formulas under the profiler. The copy is only read for the parent's plain
    fields (colour, background, size, script level, display style; the variant is taken from the
    parent's style object itself), so the parent's fields as they are give the same styles: the
    disc's 127 formulas drawn to the same bytes, 11.0-11.6 s -> 9.7 s. Applied to the releases in
    ``_MEASURED_ZIAMATH`` only."""
    if str(getattr(zm, "__version__", "")) not in _MEASURED_ZIAMATH:
        return
    try:
        from ziamath import styles
    except ImportError:
        return
    if getattr(styles.asdict, "nhstudy_shallow", False):
        return

    def fields(style):
        return dict(vars(style))
    fields.nhstudy_shallow = True
    styles.asdict = fields


# the width a display formula may take: A4 text width (172 mm ≈ 650 px) less the equation number
LINE_WIDTH_PX = 590.0
# an inline formula wider than LINE_WIDTH_PX (one in a table cell, as the rattleback's eliminated z
# beside its constraint) is broken into lines this wide, at top-level + and −, that a cell can hold
# (a line still wider shrinks to its cell, pdf.css)
INLINE_BREAK_PX = 240.0


def _unwrap_top_row(mathml: str) -> str:
    """``<math><mrow>…</mrow></math>`` → ``<math>…</math>``: the same formula (one row holding
    another is that row). ziamath lays out every row's children twice, once to measure them without
    stretchy brackets, so the outer row latex2mathml writes doubles the work for the whole formula;
    the drawing is identical without it (checked on every formula of the bundled reports)."""
    head = mathml.find(">") + 1
    if not mathml.startswith("<mrow>", head) or not mathml.endswith("</mrow></math>"):
        return mathml
    depth = 0
    for m in re.finditer(r"<(/?)mrow\b[^>]*?(/?)>", mathml):
        if m.group(2):
            continue                                # <mrow/>
        depth += -1 if m.group(1) else 1
        if depth == 0:
            if m.end() != len(mathml) - len("</math>"):
                return mathml                       # the first row closes before the end
            return mathml[:head] + mathml[head + len("<mrow>"):m.start()] + "</math>"
    return mathml


def _draw_svg(latex: str, display: bool) -> str:
    """ziamath's SVG text of a formula; "" if it cannot be drawn."""
    zm = _ziamath()
    if zm is None:
        return ""
    try:
        mathml = _unwrap_top_row(convert_mathml(unstretch(latex), display))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            return zm.Math(mathml, size=DISPLAY_SIZE if display else INLINE_SIZE).svg()
    except Exception:
        return ""


@lru_cache(maxsize=1)
def _versions() -> str:
    from importlib.metadata import PackageNotFoundError, version
    out = []
    for name in ("ziamath", "ziafont", "latex2mathml"):
        try:
            out.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            out.append(f"{name} -")
    return ", ".join(out)


def _drawn_svg(latex: str, display: bool) -> str:
    """:func:`_draw_svg`, from the disk cache when this formula was drawn before by the same code and
    the same ziamath (nhstudy.cache; off with NHSTUDY_NO_CACHE=1)."""
    if _ziamath() is None:
        return ""
    from ..cache import cached_result
    return cached_result("formula_svg", lambda: _draw_svg(latex, display), code=_DRAWING_CODE,
                         latex=latex, display=bool(display), engine=_versions())


# the files whose code decides how a formula is drawn (a change to them redraws every formula)
_DRAWING_CODE = ("report/pdf.py", "report/mathml.py")


@lru_cache(maxsize=8192)
def _svg(latex: str, display: bool) -> tuple[str, float, float, float] | None:
    """(svg text, width, height, descent) of a formula drawn by ziamath, or None. Memoized here and
    on disk: ziamath takes up to seconds for one large formula, and reports repeat formulas (a
    claim's and the tool's form, a line that fits on its own, the same equations run after run)."""
    svg = _drawn_svg(latex, display)
    if not svg:
        return None
    box = re.search(r'viewBox="([-\d.e]+) ([-\d.e]+) ([-\d.e]+) ([-\d.e]+)"', svg)
    if not box:
        return svg, 0.0, 0.0, 0.0
    _, miny, w, h = (float(v) for v in box.groups())
    return svg, w, h, h + miny                  # the baseline is at y = 0


def _attrs(drawn, latex: str, cls: str) -> str:
    _, w, h, descent = drawn
    style = f' style="width:{w:.2f}px;height:{h:.2f}px;vertical-align:{-descent:.2f}px"' if w else ""
    return f'class="{cls}" alt="{escape(latex)}"{style}'


def _img(drawn, latex: str, cls: str, layer=None) -> str:
    """The ``<img>`` of one drawn formula: the SVG as a data URI, or, with a :class:`FormulaLayer`,
    an empty picture of the same size that the layer draws into the PDF."""
    attrs = _attrs(drawn, latex, cls)
    if layer is not None:
        placed = layer.img(drawn[0], attrs)
        if placed is not None:
            return placed
    data = base64.b64encode(drawn[0].encode("utf-8")).decode("ascii")
    return f'<img {attrs} src="data:image/svg+xml;base64,{data}">'


TALL = (r"\frac", r"\begin", r"\sqrt", r"\sum", r"\int", r"\dfrac")


def unstretch(latex: str) -> str:
    r"""``\left( … \right)`` around content with nothing taller than a letter (no fraction, root,
    matrix) becomes plain ( … ): such brackets would not grow anyway, and ziamath's stretchy
    brackets cost seconds in a deeply nested formula (sympy's printer writes them everywhere)."""
    out = list(latex)
    stack = []              # (index of '\left(' in latex)
    i, n = 0, len(latex)
    while i < n:
        if latex.startswith(r"\left(", i):
            stack.append(i)
            i += 6
            continue
        if latex.startswith(r"\right)", i) and stack:
            start = stack.pop()
            inner = latex[start + 6:i]
            if not any(t in inner for t in TALL):
                out[start:start + 6] = ["("] + [""] * 5
                out[i:i + 7] = [")"] + [""] * 6
            i += 7
            continue
        i += 1
    return "".join(out)


# the gap between two terms drawn apart, in px (the thick space around a binary + or −)
TERM_GAP_PX = 2.0


# a line is grouped from its terms' widths estimated from their MathML (no drawing) times this: on the
# terms of the bundled reports the drawn width is 0.82-1.20 of the estimate (median 1.05); a line that
# still comes out too wide is grouped again from its terms drawn one by one
ESTIMATE_MARGIN = 1.15


def _lines(latex: str, display: bool = True, limit: float = LINE_WIDTH_PX) -> list[tuple[str, tuple]] | None:
    """Break a formula wider than ``limit`` px into lines at top-level + and −, each line drawn once.
    The lines are grouped from the terms' estimated widths; only a line whose drawing is still wider
    than ``limit`` is grouped again from its terms' drawn widths (drawing every term of a long formula
    and then every line cost 16 of the 20 s of the disc's formulas; every longer prefix, minutes)."""
    def estimated(piece):                     # an estimate of 0: the MathML could not be read
        return ESTIMATE_MARGIN * _estimated_px(piece, display) or float("inf")

    drawn = []
    for src in break_lines(latex, lambda src: _line_width(src, estimated), limit):
        d = _svg(src, display)
        if d is None:
            return None
        if d[1] > limit and len(split_top_level(src)) > 1:
            again = _measured_lines(src, display, limit)
            if again is None:
                return None
            drawn.extend(again)
        else:
            drawn.append((src, d))
    return drawn


def _measured_lines(latex: str, display: bool, limit: float) -> list[tuple[str, tuple]] | None:
    """The lines of ``latex`` grouped by the sum of its terms' drawn widths (each term drawn once)."""
    def drawn_width(piece):
        d = _svg(piece, display)
        return d[1] if d is not None else float("inf")
    lines = break_lines(latex, lambda src: _line_width(src, drawn_width), limit)
    drawn = [(src, _svg(src, display)) for src in lines]
    return None if any(d is None for _, d in drawn) else drawn


def _line_width(src: str, term_width) -> float:
    """The width of a candidate line: its top-level terms' widths (``term_width(term)``) and the gaps."""
    return sum(term_width(p) for p in split_top_level(src)) + TERM_GAP_PX * src.count(" + ")


@lru_cache(maxsize=8192)
def _estimated_px(latex: str, display: bool = True) -> float:
    """The width of a formula from its MathML (no drawing), in px; 0 if it cannot be read."""
    try:
        return estimate_width(convert_mathml(latex, display)) * (DISPLAY_SIZE if display else INLINE_SIZE)
    except Exception:  # latex2mathml raises many kinds of errors on bad input
        return 0.0


def formula_layout(latex: str, display: bool = False, width: float | None = None) -> list[tuple[str, tuple]] | None:
    """The drawn lines of a formula, [(latex of the line, drawing)], one line unless it is wider
    than ``width`` px (a display formula: the text's width by default; an inline one where a width
    is given, as in a table cell, or where it is wider than the text, then in lines of
    INLINE_BREAK_PX) — then broken at top-level + and −; None if it cannot be drawn."""
    limit = width if width is not None else (LINE_WIDTH_PX if display else None)
    if display and limit is not None and _estimated_px(latex) > 1.5 * limit:
        # surely too wide: go to the lines at once instead of drawing the whole of it first
        lines = _lines(latex, display, limit)
        if lines and len(lines) > 1:
            return lines
    drawn = _svg(latex, display)
    if drawn is None:
        return None
    if limit is None and drawn[1] > LINE_WIDTH_PX:
        limit = INLINE_BREAK_PX         # an inline formula wider than the text is never read inline
    if limit is not None and drawn[1] > limit:
        lines = _lines(latex, display, limit)
        if lines and len(lines) > 1:
            return lines
    return [(latex, drawn)]


def formula_markup(layout, latex: str, display: bool, layer=None) -> Markup:
    """The HTML of a formula laid out by :func:`formula_layout` (its LaTeX source if it could not be
    drawn); with ``layer``, placeholders that the layer draws into the PDF."""
    if layout is None:
        return fallback(latex, display)
    cls = "math display" if display else "math line"
    if len(layout) == 1:
        return Markup(_img(layout[0][1], latex, "math display" if display else "math", layer))
    parts = [_img(d, src, cls + (" cont" if k else ""), layer) for k, (src, d) in enumerate(layout)]
    return Markup('<span class="multline">' + "".join(parts) + "</span>")


@lru_cache(maxsize=4096)
def latex_to_svg_img(latex: str, display: bool = False, width: float | None = None) -> Markup:
    """An ``<img>`` with the formula drawn as SVG (display formulas wider than the text, and any
    formula wider than ``width``, are broken into lines at top-level + and −); the LaTeX source if
    it cannot be drawn."""
    return formula_markup(formula_layout(latex, display, width), latex, display)


def _draw(item):
    """Worker: one formula's layout (plain tuples: they cross processes)."""
    return formula_layout(*item)


# formulas are drawn here, shortest first, for this long before the rest goes to other processes:
# all of them when they come from the disk cache (a re-run), where starting processes costs more
SERIAL_BUDGET_S = 0.3


def longest_first(formulas) -> list:
    """The distinct formulas (latex, display[, width]), the longest (slowest to draw) first, in a fixed order."""
    return sorted(set(formulas), key=lambda it: (-len(it[0]), it[0], it[1], (tuple(it) + (None,))[2] or 0))


def draw_all(formulas, workers: int | None = None) -> dict:
    """{(latex, display[, width]): layout} (see :func:`formula_layout`) for every formula, drawn in parallel
    processes (ziamath is pure Python and takes up to a second for a large formula; each formula is
    independent, and drawing the same formula twice gives the same SVG, so the PDF does not depend
    on how the work is split)."""
    import os
    import time
    # the longest (slowest) first; an item is (latex, display) or (latex, display, width)
    items = longest_first(formulas)
    done = {}
    start = time.perf_counter()
    while items and time.perf_counter() - start < SERIAL_BUDGET_S:
        it = items.pop()
        done[it] = formula_layout(*it)
    workers = workers if workers is not None else min(len(items) // 8, os.cpu_count() or 1, 4)
    if workers <= 1 or len(items) < 2:
        return {**done, **{it: formula_layout(*it) for it in items}}
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    try:
        ctx = multiprocessing.get_context("fork")
    except ValueError:                       # pragma: no cover - a platform without fork
        ctx = None
    try:
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            drawn = list(pool.map(_draw, items))   # one by one: a few formulas take most of the time
    except (OSError, RuntimeError):          # no processes to be had: draw them here
        return {**done, **{it: formula_layout(*it) for it in items}}
    return {**done, **dict(zip(items, drawn))}


def _first_pass(results: dict, out_dir: Path) -> tuple[str, list]:
    """The report's print HTML without its formulas, and the formulas it asks for, in order:
    [(latex, display, width)]."""
    wanted = []

    def collect(latex, display=False, width=None):
        wanted.append((latex, bool(display), width))
        return Markup("")
    return render_html(results, out_dir, math=collect, pdf=True), wanted


def _formula_markup(results: dict, out_dir: Path, first_pass: tuple | None = None):
    """``markup(latex, display, width, layer=None)``: the HTML of every formula of the report, all of
    them drawn first (a first pass of the report only collects them, :func:`draw_all` draws them)."""
    _, wanted = first_pass or _first_pass(results, out_dir)
    layouts = draw_all(wanted)

    def markup(latex, display=False, width=None, layer=None):
        key = (latex, bool(display), width)
        layout = layouts[key] if key in layouts else formula_layout(*key)
        return formula_markup(layout, latex, bool(display), layer)
    return markup


def pdf_document(results: dict, out_dir: Path):
    """The PDF's pages laid out by WeasyPrint (a ``weasyprint.Document``), the formulas as pictures of
    the size the PDF gives them: what a check of the page layout reads (nothing past the margins)."""
    reason = pdf_available()
    if reason:
        raise PDFUnavailable(reason)
    import weasyprint
    _quiet_weasyprint()
    html = render_html(results, out_dir, pdf=True, math=_formula_markup(results, out_dir))
    return weasyprint.HTML(string=html, base_url=str(Path(out_dir).resolve()) + "/").render()


def _quiet_weasyprint():
    """WeasyPrint logs every CSS property it does not know (the screen-only ones) as a warning."""
    import logging
    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    logging.getLogger("fontTools").setLevel(logging.ERROR)


def write_pdf(results: dict, out_dir: Path, path: Path, *, reused: set | None = None) -> Path:
    """The report's PDF into ``path``: the stored one when the same report was typeset before by the
    same code (nhstudy.report.pdfcache; then "pdf" is added to ``reused``), else typeset and stored."""
    reason = pdf_available()
    if reason:
        raise PDFUnavailable(reason)
    from .pdfcache import content, pdf_inputs, store_pdf, stored_pdf
    # formulas do not depend on the run's own provenance: one first pass serves the key and the drawing
    first_pass = _first_pass(content(results), out_dir)
    key = pdf_inputs(*first_pass)
    data = stored_pdf(key)
    if data is not None:
        Path(path).write_bytes(data)
        if reused is not None:
            reused.add("pdf")
        return path
    _typeset(results, out_dir, path, first_pass)
    store_pdf(key, path)
    return path


def _typeset(results: dict, out_dir: Path, path: Path, first_pass: tuple) -> Path:
    from .pdfmath import FormulaLayer, LayerFailed
    from .pdfpictures import PictureLayer
    markup = _formula_markup(results, out_dir, first_pass)
    layer, pictures = FormulaLayer(), PictureLayer()
    html = render_html(results, out_dir, math=lambda *a, **k: markup(*a, **k, layer=layer), pdf=True,
                       picture=pictures.picture)

    def finish(document, pdf):
        layer.finish(document, pdf)
        try:
            pictures.finish(document, pdf)
        except Exception as exc:      # a WeasyPrint or pydyf whose PDF objects look otherwise
            raise LayerFailed(f"{type(exc).__name__}: {exc}") from exc
    try:
        return html_to_pdf(html, out_dir, path, finisher=finish)
    except LayerFailed:
        # the formulas as SVG pictures that WeasyPrint draws itself: slower, the same pages
        html = render_html(results, out_dir, pdf=True, math=markup)
        return html_to_pdf(html, out_dir, path)


def html_to_pdf(html: str, base_dir: Path, path: Path, finisher=None) -> Path:
    """Typeset an HTML string (formulas already SVG, see :func:`latex_to_svg_img`, or placeholders
    that ``finisher``, a :class:`~.pdfmath.FormulaLayer`'s, draws) into ``path``."""
    reason = pdf_available()
    if reason:
        raise PDFUnavailable(reason)
    import weasyprint
    _quiet_weasyprint()
    base = Path(base_dir).resolve()
    doc = weasyprint.HTML(string=html, base_url=str(base) + "/")

    def finish(document, pdf):
        if finisher is not None:
            finisher(document, pdf)
        _relative_links(pdf, base.as_uri() + "/")
    doc.write_pdf(str(path), finisher=finish)
    return path


def _relative_links(pdf, base_uri: str) -> int:
    """Links to the report's own files (equations/*.txt, simulations/*.csv) relative to the PDF, as a
    PDF reader resolves them (against the document's own location): WeasyPrint writes them absolute,
    under the folder it was given, which for a run is the staging folder renamed once the run is done
    (and a stored PDF may have been typeset in another folder). The number of links rewritten."""
    n = 0
    for obj in pdf.objects:
        action = obj.get("A") if isinstance(obj, dict) else None
        uri = action.get("URI") if isinstance(action, dict) and action.get("S") == "/URI" else None
        text = getattr(uri, "string", None)
        if isinstance(text, str) and text.startswith(base_uri) and len(text) > len(base_uri):
            uri.string = text[len(base_uri):]
            n += 1
    return n


def math_note() -> str | None:
    """Why formulas will be shown as LaTeX source in the PDF, or None if they will be typeset."""
    if _ziamath() is None:
        return f"ziamath is not installed, so the PDF shows formulas as LaTeX source; {INSTALL_HINT}"
    return None
