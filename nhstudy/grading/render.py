"""Pages of the grading stage (the feedback page, the handout) through the report's templates,
stylesheets and typesetters: MathML in the HTML (renders offline), SVG formulas in the PDF."""
from __future__ import annotations

from pathlib import Path

from markupsafe import Markup

from ..report.html import environment
from ..report.mathml import latex_to_mathml
from ..core.resources import resource_dir

__all__ = ["render_page", "write_pdf", "write_text"]


def _css(pdf: bool) -> Markup:
    folder = resource_dir("templates")
    names = ["report.css", "grading.css"] + (["pdf.css", "grading-pdf.css"] if pdf else [])
    return Markup("\n".join((folder / n).read_text(encoding="utf-8") for n in names))


def render_page(template: str, view: dict, *, pdf: bool = False) -> str:
    if pdf:
        from ..report.pdf import latex_to_svg_img as math
    else:
        math = latex_to_mathml
    env = environment()
    return env.get_template(template).render(math=lambda latex, display=False: math(latex, bool(display)),
                                             css=_css(pdf), pdf=pdf, **view)


def write_text(path: Path, text: str) -> Path:
    """Write atomically: a reader never sees half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def write_pdf(template: str, view: dict, path: Path) -> Path:
    """The page as a PDF (WeasyPrint; raises report.pdf.PDFUnavailable when it is not installed)."""
    from ..report.pdf import html_to_pdf
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return html_to_pdf(render_page(template, view, pdf=True), path.parent, path)
