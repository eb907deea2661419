"""The PDF's formulas: ziamath's pictures drawn as shared glyph XObjects into the boxes WeasyPrint
laid out, looking as WeasyPrint drew the same SVG; drawings memoized on disk equal fresh ones."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from markupsafe import Markup

import nhstudy.report.pdf as P
from nhstudy.report.pdfmath import FormulaLayer, Unsupported, parse_drawing, path_ops

needs_ziamath = pytest.mark.skipif(P._ziamath() is None, reason="ziamath is not installed")
needs_pdf = pytest.mark.skipif(P.pdf_available() is not None or P._ziamath() is None
                               or shutil.which("pdftoppm") is None or shutil.which("pdftotext") is None,
                               reason="WeasyPrint, ziamath and poppler-utils are needed")

FORMULAS = [(r"\dot{x} = \frac{a + b}{\sqrt{c}} \left[\begin{matrix}1 & \cos{\left(\phi \right)}\\2 & x^{2}\end{matrix}\right]", True),
            (r"- \frac{4 G \left(e g + f h\right)}{R \sqrt{g^{2} + h^{2}}} - \ddot{g} e", True),
            (r"\lambda_{1}^{2} + \operatorname{atan_{2}}{\left(y,x \right)}", False)]


def test_quadratic_segments_become_the_equal_cubics():
    assert path_ops("M 0 0 Q 3 3 6 0 L 6 -1 Z") == "0 0 m 2 2 4 2 6 0 c 6 -1 l h"
    assert path_ops("M 1 1 H 4 V 5 C 1 2 3 4 5 6 Z") == "1 1 m 4 1 l 4 5 l 1 2 3 4 5 6 c h"
    with pytest.raises(Unsupported):
        path_ops("M 0 0 a 1 1 0 0 1 2 2")           # arcs: not what ziamath writes
    with pytest.raises(Unsupported):
        path_ops("M 0 0 L 1")                       # a coordinate missing


def test_anything_but_ziamath_s_vocabulary_is_left_to_weasyprint():
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10" viewBox="0 -8 10 10">'
           '<rect x="0" y="0" width="1" height="1" fill="black" transform="rotate(45)"/></svg>')
    with pytest.raises(Unsupported):
        parse_drawing(svg)
    drawn = (svg, 10.0, 10.0, 2.0)
    img = P._img(drawn, "x", "math", FormulaLayer())
    assert "data:image/svg+xml;base64," in img and "nhstudy-formula-" not in img   # embedded as before
    red = svg.replace(' transform="rotate(45)"', "").replace('fill="black"', 'fill="red"')
    with pytest.raises(Unsupported):
        parse_drawing(red)


@needs_ziamath
def test_a_placeholder_has_the_size_and_viewbox_of_the_formula():
    import base64
    import re
    layer = FormulaLayer()
    drawn = P._svg(FORMULAS[0][0], True)
    img = P._img(drawn, FORMULAS[0][0], "math display", layer)
    plain = P._img(drawn, FORMULAS[0][0], "math display")
    strip = re.compile(r' (id|src)="[^"]*"')
    assert strip.sub("", img) == strip.sub("", plain)      # same class, alt and size as the SVG image
    src = base64.b64decode(re.search(r'src="data:image/svg\+xml;base64,([^"]*)"', img).group(1)).decode()
    box = re.search(r'viewBox="[^"]*"', drawn[0]).group(0)
    assert box in src and "<path" not in src and "<use" not in src
    d = parse_drawing(drawn[0])
    uses = [it for it in d.items if it[0] == "use"]
    assert len(uses) > len(d.glyphs) > 5                   # glyphs repeat: each outline is kept once


@needs_ziamath
@pytest.mark.parametrize("latex,display", FORMULAS)
def test_unwrapping_the_outer_row_draws_the_same_formula(latex, display):
    import ziamath as zm
    from nhstudy.report.mathml import convert_mathml
    mathml = convert_mathml(P.unstretch(latex), display)
    unwrapped = P._unwrap_top_row(mathml)
    assert unwrapped != mathml and unwrapped.count("<mrow") == mathml.count("<mrow") - 1
    size = P.DISPLAY_SIZE if display else P.INLINE_SIZE
    assert zm.Math(unwrapped, size=size).svg() == zm.Math(mathml, size=size).svg()


def test_only_a_row_that_holds_the_whole_formula_is_unwrapped():
    two = '<math display="block"><mrow><mi>a</mi></mrow><mrow><mi>b</mi></mrow></math>'
    assert P._unwrap_top_row(two) == two
    one = '<math display="block"><mrow><mi>a</mi><mrow><mi>b</mi></mrow></mrow></math>'
    assert P._unwrap_top_row(one) == '<math display="block"><mi>a</mi><mrow><mi>b</mi></mrow></math>'


@needs_ziamath
def test_a_drawing_from_the_disk_cache_equals_a_fresh_one(tmp_path, monkeypatch):
    from nhstudy.cache import stats
    monkeypatch.setenv("NHSTUDY_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("NHSTUDY_NO_CACHE", raising=False)
    latex, display = FORMULAS[1]
    hits, misses = stats["formula_svg_hit"], stats["formula_svg_miss"]
    first = P._drawn_svg(latex, display)
    again = P._drawn_svg(latex, display)
    assert (stats["formula_svg_miss"] - misses, stats["formula_svg_hit"] - hits) == (1, 1)
    assert first == again == P._draw_svg(latex, display) and first.startswith("<svg")


def _pdf_pages(path: Path, out: Path, dpi=50):
    from PIL import Image
    subprocess.run(["pdftoppm", "-r", str(dpi), "-gray", str(path), str(out)], check=True, timeout=120)
    return [Image.open(p) for p in sorted(out.parent.glob(out.name + "-*.pgm"))]


def _differing(a, b) -> int:
    from PIL import ImageChops
    return sum(ImageChops.difference(a, b).histogram()[96:])


@needs_pdf
def test_the_layer_draws_what_weasyprint_drew_from_the_svg(tmp_path):
    # the same report three ways: formulas drawn by the layer, by WeasyPrint from data-URI SVG (as
    # before), and left blank. Same text and pages; the layer's pixels match WeasyPrint's (up to
    # antialiasing) and differ from the blank ones, so every formula is there and in its place.
    from nhstudy.report.example import sleigh_records
    from nhstudy.report.html import render_html
    from nhstudy.report.pdfmath import FormulaLayer
    out = tmp_path / "rep"
    results = sleigh_records(out)
    P.write_pdf(results, out, tmp_path / "layer.pdf")
    P.html_to_pdf(render_html(results, out, math=P.latex_to_svg_img, pdf=True), out, tmp_path / "svg.pdf")
    layer = FormulaLayer()

    def blank(latex, display=False):
        return P.formula_markup(P.formula_layout(latex, display), latex, display, layer)
    P.html_to_pdf(render_html(results, out, math=blank, pdf=True), out, tmp_path / "blank.pdf")
    assert len(layer) > 10

    def text(name):
        return subprocess.run(["pdftotext", "-layout", str(tmp_path / name), "-"], check=True,
                              capture_output=True, text=True, timeout=60).stdout
    assert text("layer.pdf") == text("svg.pdf")
    layer_pages = _pdf_pages(tmp_path / "layer.pdf", tmp_path / "l")
    svg_pages = _pdf_pages(tmp_path / "svg.pdf", tmp_path / "s")
    blank_pages = _pdf_pages(tmp_path / "blank.pdf", tmp_path / "b")
    assert len(layer_pages) == len(svg_pages) == len(blank_pages) >= 2
    ink = sum(_differing(s, b) for s, b in zip(svg_pages, blank_pages))
    off = sum(_differing(lp, s) for lp, s in zip(layer_pages, svg_pages))
    assert ink > 1000                             # the formulas are a good part of the ink
    print("differing pixels: formulas", ink, "layer against SVG", off)
    assert off < 0.02 * ink, (off, ink)           # and the layer puts the same ink in the same places
    data = (tmp_path / "layer.pdf").read_bytes()
    assert data.count(b"/Subtype /Form") > 10


@needs_ziamath
def test_formula_markup_with_a_layer_keeps_the_lines_of_a_long_formula():
    terms = [rf"\frac{{x_{{{i}}}}}{{y + {i}}}" for i in range(40)]
    latex = " + ".join(terms)
    layout = P.formula_layout(latex, True)
    layer = FormulaLayer()
    html = P.formula_markup(layout, latex, True, layer)
    assert isinstance(html, Markup) and html.startswith('<span class="multline">')
    assert html.count("<img") == len(layout) == len(layer) > 1
    assert html.count('class="math display cont"') == len(layout) - 1


@needs_pdf
def test_a_pdf_the_layer_cannot_draw_into_is_made_with_svg_pictures_instead(tmp_path, monkeypatch):
    import nhstudy.report.pdfmath as pdfmath
    from nhstudy.report.example import sleigh_records
    out = tmp_path / "rep"
    results = sleigh_records(out)
    P.write_pdf(results, out, tmp_path / "layer.pdf")

    def broken(pdf, xobjects):
        raise KeyError("Resources")
    monkeypatch.setattr(pdfmath, "_add_xobjects", broken)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")     # typeset again, not the PDF stored by the first
    calls, real = [], P.html_to_pdf

    def spy(html, base, path, finisher=None):
        calls.append((finisher is not None,))
        return real(html, base, path, finisher=finisher)
    monkeypatch.setattr(P, "html_to_pdf", spy)
    P.write_pdf(results, out, tmp_path / "fallback.pdf")
    assert [c[0] for c in calls] == [True, False]   # the layer failed, then WeasyPrint drew the pictures

    def text(name):
        return subprocess.run(["pdftotext", "-layout", str(tmp_path / name), "-"], check=True,
                              capture_output=True, text=True, timeout=60).stdout
    assert text("fallback.pdf") == text("layer.pdf")


TALL_MATRIX = r"\left[\begin{matrix}" + r"\\".join(rf"a_{{{i}}} & \frac{{b_{{{i}}}}}{{c}}" for i in range(8)) + \
    r"\end{matrix}\right]"


@needs_pdf
def test_a_stretched_bracket_is_drawn_by_the_layer_as_weasyprint_drew_it(tmp_path):
    # ziamath draws a bracket taller than its font's largest size as a group of pieces inside its
    # glyph (<symbol><g><path/>...</g></symbol>): the layer draws that too, with the same ink
    import re
    drawn = P._svg(TALL_MATRIX, True)
    assert re.search(r"<symbol[^>]*><g>", drawn[0]), "no stretched bracket in this formula: the test tests nothing"
    drawing = parse_drawing(drawn[0])
    assert max(len(re.findall(r"\bm\b", ops)) for _, ops in drawing.glyphs.values()) >= 3   # the pieces

    def page(math):
        return f'<html><body style="margin:0"><p>{math}</p></body></html>'
    layer = FormulaLayer()
    P.html_to_pdf(page(P._img(drawn, TALL_MATRIX, "math display", layer)), tmp_path, tmp_path / "layer.pdf",
                  finisher=layer.finish)
    assert len(layer) == 1                           # the layer drew it, not WeasyPrint
    P.html_to_pdf(page(P._img(drawn, TALL_MATRIX, "math display")), tmp_path, tmp_path / "svg.pdf")
    blank = FormulaLayer()
    P.html_to_pdf(page(P._img(drawn, TALL_MATRIX, "math display", blank)), tmp_path, tmp_path / "blank.pdf")
    [lp], [sp], [bp] = (_pdf_pages(tmp_path / f"{n}.pdf", tmp_path / n[0], dpi=100) for n in ("layer", "svg", "blank"))
    ink, off = _differing(sp, bp), _differing(lp, sp)
    assert ink > 1000 and off < 0.02 * ink, (ink, off)


NESTED = r"\left(a + \left(b + \left(c + \left(d + \frac{e}{f}\right) g\right) h\right) k\right)^{2} - \frac{m}{\left(n + \frac{p}{q}\right)}"


@needs_ziamath
@pytest.mark.parametrize("latex, display", FORMULAS + [(NESTED, True), (NESTED, False), (TALL_MATRIX, True)])
def test_rows_measured_once_draw_the_same_formula(latex, display, monkeypatch):
    # ziamath measures each row's children without stretchy brackets before laying them out, and each
    # row inside that measurement measured again (exponential in the nesting); nhstudy skips the
    # nested measurement: the same SVG, with fewer rows built
    from ziamath.nodes.mrow import Mrow
    P._ziamath()
    shortcut = Mrow.__dict__["_get_height_nostretch"]
    assert getattr(shortcut, "nhstudy_measured", False)
    built = []
    init = Mrow.__init__

    def counting(self, *a, **k):
        built.append(1)
        init(self, *a, **k)
    monkeypatch.setattr(Mrow, "__init__", counting)
    fast = P._draw_svg(latex, display)
    fast_rows = len(built)
    monkeypatch.setattr(P, "_MEASURED_ZIAMATH", ())      # ziamath's own layout, not patched again
    monkeypatch.setattr(Mrow, "_get_height_nostretch", shortcut.__closure__[0].cell_contents)
    built.clear()
    assert P._draw_svg(latex, display) == fast and fast.startswith("<svg")
    if latex == NESTED:
        assert fast_rows < len(built) / 2, (fast_rows, len(built))


@needs_ziamath
@pytest.mark.parametrize("latex, display", FORMULAS + [(NESTED, True), (NESTED, False), (TALL_MATRIX, True),
                                                       (r"\mathbf{x} + \mathrm{d} y + \mathit{2} z^{\mathbf{3}}", True)])
def test_parent_styles_read_as_they_are_draw_the_same_formula(latex, display, monkeypatch):
    # ziamath deep-copies each parent's style (dataclasses.asdict) for every node it builds; nhstudy
    # hands it the parent's fields as they are: the same SVG as with the deep copy
    import dataclasses

    from ziamath import styles
    P._ziamath()
    assert getattr(styles.asdict, "nhstudy_shallow", False)
    fast = P._draw_svg(latex, display)
    monkeypatch.setattr(styles, "asdict", dataclasses.asdict)
    assert P._draw_svg(latex, display) == fast and fast.startswith("<svg")
