"""SVG read with an XML parser and written back with an allow-list: what a figure may contain.

    clean_svg(text, prefix="", root_id=None, root_attrs=None, root_defaults=None) -> str

A figure is data: paths, shapes, text, clip paths, gradients and patterns, and the style that
draws them. Everything else is removed, whatever it is called: scripts, event handlers (``on*``),
animation (``set``, ``animate`` …, which can write any attribute), ``foreignObject``, links
(``a``), metadata, comments, processing instructions, every attribute outside the list, and any
reference that is not to an ``#id`` of the figure itself (``href`` only as ``#id``, or on an
``image`` as ``data:image/png|jpeg|gif;base64``; ``url(…)`` only as ``url(#id)``; no CSS function
outside colours and transforms, no CSS escapes, no ``@`` rules). The document is read by expat
(the standard library's XML parser) with no entity declarations: a DOCTYPE with an internal
subset (the "billion laughs", external entities) is refused, as is anything not well-formed.
What is written is well-formed XML that an HTML parser reads as the same elements (every text and
attribute value escaped), so it can be inlined into a report or stored as a file of its own.

Used by the report (nhstudy.report.figures: ids get a per-figure ``prefix`` and the style sheet is
scoped to ``root_id``) and by the cache (a stored figure file is written back cleaned).
"""
from __future__ import annotations

import re
import xml.parsers.expat as expat

__all__ = ["clean_svg", "SvgRefused", "ELEMENTS", "ATTRIBUTES"]

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"

# what matplotlib's SVG backend and the report's own charts (nhstudy.report.svgplot) draw with
ELEMENTS = frozenset({
    "svg", "g", "defs", "symbol", "use", "path", "rect", "circle", "ellipse", "line", "polyline", "polygon",
    "text", "tspan", "title", "desc", "style", "image", "clipPath", "pattern", "linearGradient",
    "radialGradient", "stop", "marker"})
ATTRIBUTES = frozenset({
    "id", "d", "x", "y", "x1", "x2", "y1", "y2", "cx", "cy", "r", "rx", "ry", "fx", "fy", "width", "height",
    "points", "transform", "viewBox", "preserveAspectRatio", "version", "style", "type", "href", "xlink:href",
    "xml:space", "fill", "fill-opacity", "fill-rule", "stroke", "stroke-width", "stroke-opacity",
    "stroke-dasharray", "stroke-dashoffset", "stroke-linecap", "stroke-linejoin", "stroke-miterlimit",
    "opacity", "clip-path", "clip-rule", "clipPathUnits", "color", "display", "visibility", "overflow",
    "font-family", "font-size", "font-style", "font-weight", "font-variant", "text-anchor",
    "dominant-baseline", "alignment-baseline", "baseline-shift", "letter-spacing", "word-spacing",
    "dx", "dy", "rotate", "textLength", "lengthAdjust", "writing-mode", "patternUnits",
    "patternContentUnits", "patternTransform", "gradientUnits", "gradientTransform", "spreadMethod",
    "offset", "stop-color", "stop-opacity", "markerWidth", "markerHeight", "markerUnits", "refX", "refY",
    "orient", "vector-effect", "shape-rendering", "image-rendering", "text-rendering", "paint-order",
    "role", "aria-label"})
_ROOT_DROPPED = {"id", "style"}          # the root's place on the page is the report's to set
_ID = re.compile(r"^[A-Za-z_][A-Za-z0-9_.:-]{0,200}$")
_DATA_IMAGE = re.compile(r"^data:image/(?:png|jpeg|gif);base64,[A-Za-z0-9+/=\s]*$")
_URL = re.compile(r"url\(\s*(['\"]?)#([^)'\"\s]+)\1\s*\)", re.I)
_FUNCTION = re.compile(r"([A-Za-z_-][A-Za-z0-9_-]*)\s*\(")
_FUNCTIONS = {"url", "rgb", "rgba", "hsl", "hsla", "translate", "translatex", "translatey", "scale", "rotate",
              "matrix", "skewx", "skewy"}
_CSS_BAD = re.compile(r"[\\<@]|/\*|javascript:|vbscript:|expression|behavior|binding", re.I)
_PROPERTY = re.compile(r"^\s*-?[A-Za-z][A-Za-z-]*\s*$")
_SIZE = re.compile(r"^\s*([\d.]+)(?:pt|px)?\s*$")
_PLAIN = re.compile(r"^[\w\s.,+#%-]*$")     # numbers, words, colours: no function, url, colon or escape


class SvgRefused(ValueError):
    """Text that is not an SVG document this module reads."""


def _escape(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def _value(value: str, prefix: str):
    """An attribute or CSS value with its ``url(#id)`` references prefixed; None when it names
    anything else (a function outside colours and transforms, an outside url, a CSS escape …)."""
    if _CSS_BAD.search(value):
        return None
    if any(f.lower() not in _FUNCTIONS for f in _FUNCTION.findall(value)):
        return None
    if value.lower().count("url(") != len(_URL.findall(value)) or any(not _ID.match(i) for _, i in _URL.findall(value)):
        return None
    return _URL.sub(lambda m: f"url(#{prefix}{m.group(2)})", value)


def _declarations(body: str, prefix: str) -> str:
    """The declarations of a style attribute or rule that pass :func:`_value`, as written."""
    out = []
    for decl in body.split(";"):
        prop, sep, value = decl.partition(":")
        if sep and _PROPERTY.match(prop) and (v := value if _PLAIN.match(value) else _value(value, prefix)) is not None:
            out.append(f"{prop}:{v}" if v != value else decl)
    return ";".join(out)


def _stylesheet(css: str, prefix: str, root_id: str | None) -> str:
    """The rules of a flat style sheet, without ``@`` rules or anything :func:`_value` refuses;
    ids prefixed; every selector scoped to ``#root_id`` when given (inlined, a style sheet would
    apply to the whole page)."""
    css = re.sub(r"/\*.*?\*/", "", css, flags=re.S)
    out = []
    for sel, body in re.findall(r"([^{}]+)\{([^{}]*)\}", css):
        if sel.strip().startswith("@") or _CSS_BAD.search(sel) or "(" in sel:
            continue
        decls = _declarations(body, prefix)
        sels = [re.sub(r"#([A-Za-z_][\w-]*)", rf"#{prefix}\1", x.strip()) for x in sel.split(",")]
        sels = [f"#{root_id} {x}" if root_id else x for x in sels if x]
        if decls and sels:
            out.append(",".join(sels) + "{" + decls + "}")
    return "\n".join(out)


def _attribute(element: str, name: str, value: str, prefix: str):
    """The value to write for attribute ``name`` of ``element``, or None to leave it out."""
    if name not in ATTRIBUTES:
        return None
    if name == "id":
        return prefix + value if _ID.match(value) else None
    if name in ("href", "xlink:href"):
        if value.startswith("#") and _ID.match(value[1:]):
            return f"#{prefix}{value[1:]}"
        return value if element == "image" and _DATA_IMAGE.match(value) else None
    if name == "style":
        return _declarations(value, prefix) or None
    if name in ("role", "aria-label") or _PLAIN.match(value):
        return value                  # words and numbers, not a reference: written escaped
    return _value(value, prefix)


def _root(attrs: dict, extra: dict | None, defaults: dict | None) -> dict:
    out = {**(defaults or {}), **{k: v for k, v in attrs.items() if k not in _ROOT_DROPPED}}
    if "viewBox" not in out:
        w, h = (_SIZE.match(attrs.get(k, "")) for k in ("width", "height"))
        if w and h:
            out["viewBox"] = f"0 0 {w.group(1)} {h.group(1)}"
    if extra:
        out.update(extra)
    return out


class _Writer:
    def __init__(self, prefix, root_id, root_attrs, root_defaults):
        self.prefix, self.root_id, self.root_attrs, self.root_defaults = prefix, root_id, root_attrs, root_defaults
        self.out: list = []
        self.stack: list = []         # the open elements written
        self.skipped = 0              # depth inside an element left out (with all it holds)
        self.pending = False          # a start tag written without its ">" (closed "/>" if empty)
        self.css: list | None = None  # the text of an open <style>

    def _close_pending(self):
        if self.pending:
            self.out.append(">")
            self.pending = False

    def start(self, name, attrs):
        if self.skipped or name not in ELEMENTS:
            if not self.stack and not self.skipped:
                raise SvgRefused(f"not an SVG document (its root element is <{name}>)")
            self.skipped += 1
            return
        self._close_pending()
        kept = {}
        for key, value in attrs.items():
            v = _attribute(name, key, value, self.prefix)
            if v is not None:
                kept[key] = v
        if not self.stack:
            if name != "svg":
                raise SvgRefused(f"not an SVG document (its root element is <{name}>)")
            kept = _root(kept, self.root_attrs, self.root_defaults)
            if "xmlns" in attrs:
                kept = {"xmlns": SVG_NS, **kept}
            if "xmlns:xlink" in attrs:
                kept = {**kept, "xmlns:xlink": XLINK_NS}
        self.out.append(f"<{name}" + "".join(f' {k}="{_escape(v)}"' for k, v in kept.items()))
        self.pending = True
        self.stack.append(name)
        if name == "style":
            self.css = []

    def end(self, name):
        if self.skipped:
            self.skipped -= 1
            return
        self.stack.pop()
        if name == "style":
            css = _stylesheet("".join(self.css), self.prefix, self.root_id)
            self.css = None
            if css:
                self._close_pending()
                self.out.append(_escape(css))
        if self.pending:
            self.out.append("/>")
            self.pending = False
        else:
            self.out.append(f"</{name}>")

    def text(self, data):
        if self.skipped or not self.stack:
            return
        if self.css is not None:
            self.css.append(data)
            return
        self._close_pending()
        self.out.append(_escape(data))


def _refuse(what):
    def handler(*_):
        raise SvgRefused(f"{what} are not read in a figure")
    return handler


def _doctype(name, system_id, public_id, has_internal_subset):
    if has_internal_subset:
        raise SvgRefused("a DOCTYPE with declarations of its own is not read in a figure")


def clean_svg(text: str, prefix: str = "", *, root_id: str | None = None, root_attrs: dict | None = None,
              root_defaults: dict | None = None) -> str:
    """``text`` (an SVG document) as the allow-list keeps it (module docstring); ids get ``prefix``,
    the style sheet is scoped to ``#root_id`` when given, ``root_attrs`` are set on the root element
    and ``root_defaults`` where it has none of its own. SvgRefused when it is not a well-formed SVG
    document without entity declarations."""
    w = _Writer(prefix, root_id, root_attrs, root_defaults)
    p = expat.ParserCreate()          # no namespace processing: names are read as an HTML parser reads them
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.StartDoctypeDeclHandler = _doctype
    p.EntityDeclHandler = _refuse("entity declarations")
    p.UnparsedEntityDeclHandler = _refuse("entity declarations")
    p.NotationDeclHandler = _refuse("notation declarations")
    p.ExternalEntityRefHandler = _refuse("external entities")
    p.StartElementHandler, p.EndElementHandler, p.CharacterDataHandler = w.start, w.end, w.text
    p.buffer_text = True
    try:
        p.Parse(text, True)
    except expat.ExpatError as exc:
        raise SvgRefused(f"not well-formed XML ({exc})") from None
    if not w.out:
        raise SvgRefused("not an SVG document (no <svg> element)")
    return "".join(w.out)
