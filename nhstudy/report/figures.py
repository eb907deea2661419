"""Figures: SVG files beside the report, inlined so that the HTML is one self-contained file.

Every inlined SVG gets its own id prefix (matplotlib reuses ids such as glyph and clip-path
names across files) and loses anything that could reach outside the file: scripts, event
handler attributes, metadata, and links that are not fragment or data: links.
"""
from __future__ import annotations

import base64
import re
from pathlib import Path

from markupsafe import Markup

__all__ = ["inline_svg", "load_figure", "svg_picture", "FigureMissing"]

_DROP_BLOCKS = re.compile(r"<\?xml.*?\?>|<!DOCTYPE.*?>|<!--.*?-->|<metadata\b.*?</metadata>|"
                          r"<script\b.*?</script>|<foreignObject\b.*?</foreignObject>",
                          re.S | re.I)
_ON_ATTR = re.compile(r"\son[a-z]+\s*=\s*(\"[^\"]*\"|'[^']*')", re.I)
_HREF = re.compile(r"(\s(?:xlink:)?href\s*=\s*)(\"([^\"]*)\"|'([^']*)')", re.I)
_ID = re.compile(r"(\sid\s*=\s*)([\"'])([^\"']+)\2")
_URL_REF = re.compile(r"url\(\s*#([^)\s]+)\s*\)")
_OUTSIDE_URL = re.compile(r"url\(\s*['\"]?(?:[a-z][a-z0-9+.-]*:|//)(?!image/)[^)]*\)", re.I)
_ROOT = re.compile(r"<svg\b([^>]*)>", re.S)
_MAX_BYTES = 20_000_000


class FigureMissing(Exception):
    pass


def inline_svg(text: str, prefix: str, *, css_class: str = "figure-svg", label: str = "") -> Markup:
    """Clean ``text`` (an SVG document) for inlining in HTML; ids get ``prefix``."""
    text = _DROP_BLOCKS.sub("", text)
    text = _ON_ATTR.sub("", text)
    text = _OUTSIDE_URL.sub("none", text)

    def href(m):
        value = m.group(3) if m.group(3) is not None else m.group(4)
        if value.startswith("#"):
            return f'{m.group(1)}"#{prefix}{value[1:]}"'
        if value.startswith("data:image/"):
            return m.group(0)
        return ""  # an outside link: dropped, the file must render offline

    text = _HREF.sub(href, text)
    text = _ID.sub(lambda m: f'{m.group(1)}"{prefix}{m.group(3)}"', text)
    text = _URL_REF.sub(lambda m: f"url(#{prefix}{m.group(1)})", text)
    # CSS blocks inside the SVG may refer to ids as #name too
    # an SVG's <style> applies to the whole HTML page once inlined: scope it to this figure
    root_id = f"{prefix}root"
    text = re.sub(r"(<style\b[^>]*>)(.*?)(</style>)",
                  lambda m: m.group(1) + _scope_css(m.group(2), prefix, root_id) + m.group(3),
                  text, flags=re.S)
    m = _ROOT.search(text)
    if not m:
        raise ValueError("not an SVG document (no <svg> element)")
    attrs = m.group(1)
    if "viewBox" not in attrs:
        w = re.search(r'\swidth="([\d.]+)(?:pt|px)?"', attrs)
        h = re.search(r'\sheight="([\d.]+)(?:pt|px)?"', attrs)
        if w and h:
            attrs += f' viewBox="0 0 {w.group(1)} {h.group(1)}"'
    attrs = re.sub(r'\s(class|id)="[^"]*"', "", attrs)
    attrs += f' class="{css_class}" id="{root_id}"'
    if label and "aria-label" not in attrs:
        attrs += f' role="img" aria-label="{_attr(label)}"'
    text = f"<svg{attrs}>" + text[m.end():]
    end = text.rfind("</svg>")
    if end < 0:
        raise ValueError("not an SVG document (no closing </svg>)")
    return Markup(text[:end + 6])


def _scope_css(css: str, prefix: str, root_id: str) -> str:
    """Prefix every selector of a flat stylesheet with the figure's root id."""
    css = re.sub(r"/\*.*?\*/", "", css, flags=re.S).replace("<![CDATA[", "").replace("]]>", "")
    out = []
    for sel, body in re.findall(r"([^{}]+)\{([^{}]*)\}", css):
        if sel.strip().startswith("@"):
            continue  # @import, @font-face …: nothing from outside
        sels = [re.sub(r"#([A-Za-z_][\w-]*)", rf"#{prefix}\1", x.strip()) for x in sel.split(",")]
        out.append(",".join(f"#{root_id} {x}" for x in sels if x) + "{" + body + "}")
    return "\n".join(out)


def _attr(s: str) -> str:
    return s.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")


def load_figure(out_dir: Path, relpath: str, prefix: str, label: str = "") -> Markup:
    """Read and inline a figure given by its path relative to the report directory."""
    if not relpath:
        raise FigureMissing("the record gives no SVG file")
    path = (out_dir / relpath)
    try:
        if path.stat().st_size > _MAX_BYTES:
            raise FigureMissing(f"{relpath} is larger than {_MAX_BYTES // 1_000_000} MB")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FigureMissing(f"{relpath} was not found beside the report") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FigureMissing(f"{relpath} could not be read ({exc})") from None
    try:
        return inline_svg(text, prefix, label=label)
    except ValueError as exc:
        raise FigureMissing(f"{relpath}: {exc}") from None


def svg_picture(svg: str, label: str = "") -> Markup:
    """An inlined figure (:func:`inline_svg`) as an ``<img>`` of the same SVG, for the PDF: WeasyPrint
    then reads the SVG as a picture of its own instead of styling each of its thousands of elements as
    part of the HTML (measured on the pseudo-rigid disc's 13 figures: 3 s and 70 MB less)."""
    text = str(svg)
    m = _ROOT.search(text)
    if m and "xmlns=" not in m.group(1):
        text = text[:m.start()] + '<svg xmlns="http://www.w3.org/2000/svg"' + text[m.start() + 4:]
    data = base64.b64encode(text.encode("utf-8")).decode("ascii")
    return Markup(f'<img class="figure-svg" alt="{_attr(label)}" src="data:image/svg+xml;base64,{data}">')
