"""The HTML report: one self-contained file with MathML equations and inline SVG figures."""
from __future__ import annotations

import ast
import copy
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from nhstudy.report import write_report
from nhstudy.report.example import sleigh_records
from nhstudy.report.figures import inline_svg
from nhstudy.report.sections import MAX_LATEX, MAX_OPS

REPORT_DIR = Path(__file__).resolve().parents[2] / "nhstudy" / "report"



pytestmark = pytest.mark.usefixtures("strict_templates")

@pytest.fixture(scope="module")
def sleigh(tmp_path_factory):
    out = tmp_path_factory.mktemp("sleigh")
    records = sleigh_records(out)
    paths = write_report(records, out, {"html", "json"})
    return records, out, paths["html"].read_text(encoding="utf-8")


class _Tags(HTMLParser):
    """Every start tag with its attributes, and the ids seen."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    handle_startendtag = handle_starttag


def _tags(html: str) -> list[tuple[str, dict]]:
    p = _Tags()
    p.feed(html)
    return p.tags


def _section_ids(html: str) -> list[str]:
    return re.findall(r'<section id="([\w-]+)"', html)


def test_writes_only_the_html_asked_for(sleigh, tmp_path):
    records, out, _ = sleigh
    assert (out / "report.html").is_file()
    assert not (out / "report.pdf").exists()
    assert not (out / "results.json").exists()          # the pipeline's file, not the report's


def test_html_is_self_contained(sleigh):
    _, _, html = sleigh
    tags = _tags(html)
    outside = re.compile(r"^\s*(https?:|//|ftp:|file:)", re.I)
    for tag, attrs in tags:
        for key in ("src", "href", "xlink:href", "action", "data", "poster", "srcset"):
            value = attrs.get(key)
            assert not (value and outside.match(value)), f"<{tag} {key}={value!r}> reaches outside the file"
        assert not (tag == "link" and "stylesheet" in (attrs.get("rel") or "")), "external stylesheet"
        assert tag not in ("script", "iframe", "object", "embed"), f"<{tag}> in a report"
    assert "@import" not in html
    assert not re.search(r"url\(\s*['\"]?(https?:|//)", html, re.I)
    # local links (the CSV files, the large-equation text files) point beside the report
    local = [a["href"] for t, a in tags if t == "a" and a.get("href") and not a["href"].startswith("#")]
    assert "equations/bracket_tensor.txt" in local and "simulations/coast.csv" in local


def test_equations_are_mathml_and_matrices_are_tables(sleigh):
    records, _, html = sleigh
    typeset = [e for eqs in records["equations"].values() for e in eqs
               if e["latex"] and e["ops"] <= MAX_OPS and len(e["latex"]) <= MAX_LATEX]
    blocks = re.findall(r'<math\b[^>]*display="block"', html)
    assert len(blocks) >= len(typeset)
    assert html.count("<mtable>") >= 6                    # the mass matrix, C, G, vectors …
    assert 'class="math-fallback' not in html             # every formula of the fixture converts
    # the equation numbers run (1), (2), … once each
    numbers = [int(n) for n in re.findall(r'<div class="eq-no">\((\d+)\)</div>', html)]
    assert numbers == list(range(1, len(numbers) + 1)) and len(numbers) == len(typeset)


def test_figures_are_inline_svg_with_unique_ids(sleigh):
    records, _, html = sleigh
    n_svg = len(re.findall(r"<svg\b", html))
    assert n_svg == len(records["figures"]) + 1          # + the stability chart drawn from the records
    ids = [a["id"] for _, a in _tags(html) if "id" in a]
    dupes = {i for i in ids if ids.count(i) > 1}
    assert not dupes, f"duplicate ids: {sorted(dupes)[:5]}"
    for fig in records["figures"]:
        assert fig["title"] in html


def test_large_equations_are_summarised_with_a_link(sleigh):
    _, _, html = sleigh
    assert "Too large to typeset: 5\u202f214 operations" in html
    assert "5\u202f131 characters of LaTeX" in html
    assert html.count('href="equations/bracket_vector_field.txt"') == 1
    assert r"\frac{a m p_{\theta} \sin{\left(\theta \right)}}{J + a^{2} m} + \frac" not in html


def test_claims_table_and_refuted_claims_are_explained(sleigh):
    _, _, html = sleigh
    claims = html[html.index('<section id="claims"'):html.index('<section id="checks"')]
    table = claims[:claims.index("</table>")]
    assert table.count('class="badge bad">refuted<') == 2
    assert table.count('class="badge good">confirmed<') == 3
    assert table.count('class="badge neutral">undetermined<') == 1
    explained = claims[claims.index("Refuted and undetermined claims"):]
    assert explained.count('class="badge neutral">undetermined<') == 1   # explained too
    assert "(39) mass matrix" in explained and "student assignment 2, eq. (39)" in explained
    assert "claimed − derived" in explained and "<math" in explained   # the difference, typeset
    assert "must hold" in claims


def test_system_section_lists_parameters_units_constraints_and_eliminations(sleigh):
    _, _, html = sleigh
    system = html[html.index('<section id="system"'):html.index('<section id="equations"')]
    for text in ("mass of the sleigh", "kg m²", "distance from the blade to the centre of mass",
                 "holonomic", "nonholonomic", "not integrable", "eliminates", "(eliminated)"):
        assert text in system, text
    assert system.count("<math") >= 3 + 3 + 2          # parameters, energies, constraints


def test_stability_chart_and_intervals(sleigh):
    _, _, html = sleigh
    eq = html[html.index('<section id="equilibria"'):html.index('<section id="claims"')]
    assert "Stability along the family v" in eq
    assert re.search(r"unstable</span>.*?\[−1\.5, −0\.05\].*?30 points", eq, re.S)
    assert re.search(r"spectrally stable</span>.*?\[0\.05, 1\.5\].*?30 points", eq, re.S)
    assert "Newton&#39;s method did not converge" in eq or "Newton's method did not converge" in eq
    assert "<details" in eq and "All 61 points" in eq


def test_the_stability_chart_axis_has_the_familys_unit(tmp_path):
    from nhstudy.report import write_report
    from nhstudy.report.example import sleigh_records
    records = sleigh_records(tmp_path)
    records["equilibria"]["straight_line"]["family"]["unit"] = "m/s"
    html = write_report(records, tmp_path, {"html"})["html"].read_text(encoding="utf-8")
    eq = html[html.index('<section id="equilibria"'):html.index('<section id="claims"')]
    assert re.search(r">\s*v \(m/s\)\s*</text>", eq), "the axis label of the stability chart"


def test_summary_counts_and_findings(sleigh):
    _, _, html = sleigh
    summary = html[html.index('<section id="summary"'):html.index('<section id="system"')]
    assert "All checks passed" in summary and "5 of 5 checks passed" in summary
    assert "3 confirmed" in summary and "2 refuted" in summary
    assert "claim “(39) mass matrix” is refuted" in summary


def test_section_order_and_navigation(sleigh):
    _, _, html = sleigh
    ids = _section_ids(html)
    assert ids == ["summary", "system", "equations", "simulations", "solutions", "equilibria",
                   "claims", "checks", "provenance"]
    nav = html[html.index('<nav class="toc"'):html.index("</nav>")]
    assert [h[1:] for h in re.findall(r'href="(#[\w-]+)"', nav)] == ids


FAILING = {"passed": False}


def test_a_failing_study_says_so_at_the_top(tmp_path):
    rec = sleigh_records()
    rec["passed"] = False
    rec["checks"][1].update(passed=False, measured=3e-6)
    html = write_report(rec, tmp_path, {"html"})["html"].read_text()
    summary = html[html.index('<section id="summary"'):html.index('<section id="system"')]
    assert "1 of 5 checks failed" in summary and "verdict-fail" in summary
    assert "check energy_drift:reverse failed" in summary
    checks = html[html.index('<section id="checks"'):]
    assert checks.count('class="row-bad"') == 1


@pytest.mark.parametrize("key,section", [
    ("equations", None), ("simulations", "simulations"), ("solutions", "solutions"),
    ("equilibria", "equilibria"), ("claims", "claims"), ("checks", "checks"),
    ("provenance", None), ("figures", None), ("system", None), ("constraints", None),
])
def test_each_optional_key_may_be_missing(tmp_path, key, section):
    rec = sleigh_records(tmp_path)
    del rec[key]
    if key == "equations":
        del rec["formulations"]
    html = write_report(rec, tmp_path, {"html"})["html"].read_text()
    ids = _section_ids(html)
    assert "summary" in ids
    if section:
        assert section not in ids
    if key == "figures":
        assert "<svg" in html and html.count("<svg") == 1    # only the chart drawn from the records


def test_minimal_and_empty_records_render(tmp_path):
    html = write_report({}, tmp_path, {"html"})["html"].read_text()
    assert _section_ids(html) == ["summary"] and "nhstudy report" in html
    html = write_report({"schema": 1, "passed": True, "checks": [
        {"name": "energy_drift:a", "passed": True, "measured": 1e-13, "limit": 1e-9}]},
        tmp_path, {"html"})["html"].read_text()
    assert _section_ids(html) == ["summary", "checks"]


def test_wrongly_typed_records_do_not_break_the_report(tmp_path):
    rec = sleigh_records()
    rec["claims"].append("not a claim")
    rec["simulations"]["broken"] = None
    rec["equilibria"]["odd"] = {"points": [{"family": "x", "eigenvalues": [[1, "i"], 3]}]}
    rec["equations"]["bracket"].append({"label": "no content"})
    rec["system"]["kinetic"] = "m/2*dot(x)**2 +"                 # not an expression: shown as text
    html = write_report(rec, tmp_path, {"html"})["html"].read_text()
    assert '<code class="expr">m/2*dot(x)**2 +</code>' in html
    assert "Not recorded." in html


def test_a_missing_figure_is_named_and_the_rest_renders(tmp_path):
    rec = sleigh_records(tmp_path)
    (tmp_path / rec["figures"][0]["svg"]).unlink()
    html = write_report(rec, tmp_path, {"html"})["html"].read_text()
    assert "figures/coast_path.svg was not found beside the report" in html
    assert "Incomplete report" in html
    assert len(re.findall(r"<svg\b", html)) == len(rec["figures"])   # one fewer figure + the chart


def test_inlined_svg_loses_scripts_outside_links_and_global_styles():
    svg = ('<?xml version="1.0"?><!DOCTYPE svg><svg xmlns="http://www.w3.org/2000/svg" width="10pt" '
           'height="5pt" onload="alert(1)"><metadata><rdf:RDF about="http://purl.org/x"/></metadata>'
           '<style>*{stroke:red} #p1{fill:blue}</style><script>alert(2)</script>'
           '<defs><clipPath id="p1"><rect/></clipPath></defs>'
           '<image href="https://example.org/x.png"/><use xlink:href="#p1"/>'
           '<g clip-path="url(#p1)" style="fill:url(http://evil/x)"/></svg>')
    out = str(inline_svg(svg, "f9-"))
    assert "<script" not in out and "onload" not in out and "http://purl" not in out
    assert "https://example.org" not in out and "http://evil" not in out
    assert 'id="f9-p1"' in out and 'xlink:href="#f9-p1"' in out and "url(#f9-p1)" in out
    assert "#f9-root *{stroke:red}" in out and "#f9-root #f9-p1{fill:blue}" in out
    assert 'viewBox="0 0 10 5"' in out and out.startswith("<svg")


def test_the_pdf_takes_each_figure_as_a_picture_of_the_same_svg(tmp_path):
    # the HTML report inlines a figure; the PDF's HTML has it as an <img> of the same cleaned SVG,
    # which WeasyPrint parses apart instead of styling each element as part of the page
    import base64
    from nhstudy.report.html import render_html
    svg = ('<svg width="10pt" height="5pt"><style>*{stroke:red}</style>'
           '<g id="a"><path d="M 0 0 L 10 5" style="fill:none"/></g></svg>')
    (tmp_path / "f.svg").write_text(svg)
    rec = {"figures": [{"section": "simulations", "key": "a", "title": "a line", "svg": "f.svg", "png": None}],
           "simulations": {"a": {"status": "ok", "energy_drift": 1e-12}}}
    html, pdf = (render_html(copy.deepcopy(rec), tmp_path, pdf=p) for p in (False, True))
    inline = re.search(r"<svg\b.*?</svg>", html, re.S).group(0)
    assert "<svg" not in pdf.split("</style>")[-1]
    img = [a for t, a in _tags(pdf) if t == "img" and a.get("class") == "figure-svg"]
    assert len(img) == 1 and img[0]["alt"] == "a line"
    picture = base64.b64decode(img[0]["src"].split(",", 1)[1]).decode()
    assert picture == inline.replace("<svg", '<svg xmlns="http://www.w3.org/2000/svg"', 1)


def test_a_matplotlib_svg_is_inlined(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt
    for i in range(2):                                   # two figures: their ids must not clash
        fig, ax = plt.subplots(figsize=(4, 3))
        ax.semilogy([0, 1, 2], [1e-15, 1e-13, 1e-12], label="drift")
        ax.legend()
        fig.savefig(tmp_path / f"m{i}.svg")
        plt.close(fig)
    rec = {"figures": [{"section": "simulations", "key": "a", "title": f"mpl {i}", "svg": f"m{i}.svg",
                        "png": None} for i in range(2)],
           "simulations": {"a": {"status": "ok", "energy_drift": 1e-12}}}
    html = write_report(rec, tmp_path, {"html"})["html"].read_text()
    ids = [a["id"] for _, a in _tags(html) if "id" in a]
    assert len(ids) == len(set(ids)) and len(re.findall(r"<svg\b", html)) == 2
    assert "Created with matplotlib" not in html and "<metadata" not in html


def test_report_code_never_imports_sympy_scipy_or_the_solvers():
    forbidden = {"sympy", "scipy", "matplotlib", "symengine", "numpy"}
    forbidden_local = {"derive", "numeric", "simulate", "equilibria", "claims", "model", "expr", "run"}
    for path in sorted(REPORT_DIR.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                if node.level >= 2 or mod.startswith("nhstudy."):
                    top = mod.split(".")[1 if mod.startswith("nhstudy.") else 0] if mod else ""
                    assert top not in forbidden_local, f"{path.name} imports nhstudy.{mod}"
                names = [mod]
            for n in names:
                assert n.split(".")[0] not in forbidden, f"{path.name} imports {n}"


def test_pdf_missing_degrades_with_a_message_and_keeps_the_html(tmp_path, monkeypatch):
    from nhstudy.report import pdf
    monkeypatch.setattr(pdf, "pdf_available", lambda: "WeasyPrint is not available; " + pdf.INSTALL_HINT)
    said = []
    paths = write_report(copy.deepcopy(sleigh_records()), tmp_path, {"html", "pdf"}, on_message=said.append)
    assert set(paths) == {"html"} and paths["html"].is_file()
    assert not (tmp_path / "report.pdf").exists()
    assert any("PDF not written" in m and "install nhstudy[pdf]" in m for m in said)


def test_a_failing_pdf_engine_is_reported_and_the_html_kept(tmp_path, monkeypatch):
    from nhstudy.report import pdf

    def broken(*args, **kwargs):
        raise RuntimeError("cairo exploded")
    monkeypatch.setattr(pdf, "write_pdf", broken)
    said = []
    paths = write_report(sleigh_records(), tmp_path, {"html", "pdf"}, on_message=said.append)
    assert set(paths) == {"html"} and not (tmp_path / "report.pdf").exists()
    assert any("cairo exploded" in m for m in said)
