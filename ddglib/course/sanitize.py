"""Nothing executable in what people open: student content made safe with a maintained sanitizer.

Everything ``ddg-course grade`` writes under ``--out`` that a browser renders (the feedback
pages, and the autograded and submitted notebooks that nbgrader's formgrader renders inside the
instructor's Jupyter, with the Jupyter API at hand) passes through here. The HTML sanitizer is
`nh3 <https://nh3.readthedocs.io>`_ (the Python binding of the Rust crate Ammonia); nothing is
sanitized with regular expressions.

* :func:`clean_fragment` is the allowlist for student HTML (a markdown answer, an HTML output):
  text structure only. No scripts, event handlers, ``style``, ``class`` or ``id`` (so nothing can
  hide content or dress up as the grader's verdicts), no forms, frames or SVG; links only to
  ``http``, ``https`` and ``mailto`` and images only as embedded PNG, JPEG or GIF. Each fragment
  is cleaned on its own, so an unclosed tag or comment cannot swallow what follows it.
* :func:`clean_page` is the second line for a whole page the kit assembled: the same kind of
  allowlist, plus the classes of the kit's own layout and of Pygments' code highlighting.
* :func:`sanitize_notebook` rewrites a notebook so that any renderer is safe with it: outputs
  keep only plain text, PNG/JPEG images and sanitized HTML; markdown cells whose raw HTML or
  links would not survive the sanitizer are replaced by their sanitized rendering; raw cells,
  attachments and metadata that templates put into the page are cleaned or dropped.
"""

from __future__ import annotations

import base64
import binascii
import copy
import html

import nh3

__all__ = [
    "clean_fragment",
    "clean_page",
    "markdown_html",
    "markdown_is_safe",
    "safe_image",
    "sanitize_notebook",
    "SAFE_IMAGE_TYPES",
]

SAFE_IMAGE_TYPES = ("image/png", "image/jpeg", "image/gif")

# Text structure, and nothing that acts, hides or restyles.
_TAGS = {
    "a", "abbr", "b", "blockquote", "br", "caption", "cite", "code", "col", "colgroup", "dd",
    "del", "dfn", "div", "dl", "dt", "em", "figcaption", "figure", "h1", "h2", "h3", "h4", "h5",
    "h6", "hr", "i", "img", "ins", "kbd", "li", "mark", "ol", "p", "pre", "q", "s", "samp",
    "small", "span", "strong", "sub", "sup", "table", "tbody", "td", "tfoot", "th", "thead", "tr",
    "u", "ul", "var",
}  # fmt: skip
_ATTRIBUTES = {
    "a": {"href", "title"},
    "img": {"src", "alt", "title", "width", "height"},
    "td": {"colspan", "rowspan", "align"},
    "th": {"colspan", "rowspan", "align", "scope"},
    "ol": {"start"},
    "abbr": {"title"},
}
_URL_SCHEMES = {"http", "https", "mailto", "data"}


def _attribute_filter(tag: str, attr: str, value: str) -> str | None:
    if tag == "img" and attr == "src":
        return value if _is_safe_data_image(value) else None
    if attr == "href" and value.strip().lower().startswith("data:"):
        return None  # a data: link can carry a page of its own
    if attr in ("width", "height"):
        return value if value.isdigit() and len(value) <= 5 else None
    return value


def _is_safe_data_image(url: str) -> bool:
    head, _, data = url.partition(",")
    kind = head.strip().lower()
    if not any(kind == f"data:{t};base64" for t in SAFE_IMAGE_TYPES):
        return False
    return safe_image(data) is not None


def clean_fragment(fragment: str) -> str:
    """Student HTML reduced to safe text structure (see the module docstring)."""
    return nh3.clean(
        str(fragment),
        tags=_TAGS,
        attributes=_ATTRIBUTES,
        url_schemes=_URL_SCHEMES,
        attribute_filter=_attribute_filter,
        strip_comments=True,
        link_rel="noopener noreferrer nofollow",
    )


def _pygments_classes() -> set[str]:
    from pygments.token import STANDARD_TYPES

    return {c for c in STANDARD_TYPES.values() if c} | {"highlight"}


def clean_page(body: str, kit_classes: set[str]) -> str:
    """A page body the kit assembled, cleaned again: the kit's classes and Pygments' survive,
    and nothing executable does."""
    classes = kit_classes | _pygments_classes()
    tags = _TAGS | {"section", "header"}
    return nh3.clean(
        str(body),
        tags=tags,
        attributes={**_ATTRIBUTES, "div": {"title"}, "span": {"title"}},
        allowed_classes={t: classes for t in tags},
        url_schemes=_URL_SCHEMES,
        attribute_filter=_attribute_filter,
        strip_comments=True,
        link_rel="noopener noreferrer nofollow",
    )


def safe_image(data) -> str | None:
    """Base64 image data with whitespace removed, or None when it is not valid base64."""
    if isinstance(data, list):
        data = "".join(data)
    if not isinstance(data, str):
        return None
    text = "".join(data.split())
    try:
        base64.b64decode(text, validate=True)
    except (binascii.Error, ValueError):
        return None
    return text


# ---------------------------------------------------------------------------------------------
# markdown
# ---------------------------------------------------------------------------------------------


def markdown_html(text: str) -> str:
    """Markdown (with ``$...$`` math left for MathJax) rendered and sanitized."""
    from nbconvert.filters.markdown_mistune import IPythonRenderer, MarkdownWithMath

    renderer = IPythonRenderer(
        escape=False, allow_harmful_protocols=False, exclude_anchor_links=True
    )
    return clean_fragment(MarkdownWithMath(renderer=renderer).render(str(text)))


_SAFE_LINK_PREFIXES = ("http://", "https://", "mailto:", "attachment:", "#")


def _safe_url(url: str) -> bool:
    u = "".join(str(url).split()).lower()
    if u.startswith(_SAFE_LINK_PREFIXES):
        return True
    scheme, sep, _ = u.partition(":")
    # a relative link (no scheme before the first / ? #) is safe
    return not sep or any(ch in scheme for ch in "/?#")


def markdown_is_safe(text: str) -> bool:
    """Whether a markdown text renders to nothing the sanitizer would remove: no raw HTML, and
    links and images only to safe places (tokens of nbconvert's own markdown parser)."""
    import mistune

    parse = mistune.create_markdown(renderer=None, plugins=["math", "table", "strikethrough"])

    def ok(tokens) -> bool:
        for t in tokens:
            kind = t.get("type", "")
            if kind in ("inline_html", "block_html"):
                return False
            if kind in ("link", "image") and not _safe_url(t.get("attrs", {}).get("url", "")):
                return False
            if not ok(t.get("children") or []):
                return False
        return True

    try:
        return ok(parse(str(text)))
    except Exception:  # a parser failure: treat as unsafe (it is rendered sanitized)
        return False


# ---------------------------------------------------------------------------------------------
# notebooks
# ---------------------------------------------------------------------------------------------

_KEEP_TEXT = ("text/plain",)
_CELL_META_KEEP = ("nbgrader",)
_NB_META_KEEP = ("kernelspec", "language_info", "nbgrader")


def _clean_output(out: dict) -> dict | None:
    kind = out.get("output_type")
    if kind == "stream":
        name = out.get("name") if out.get("name") in ("stdout", "stderr") else "stdout"
        text = out.get("text", "")
        return {"output_type": "stream", "name": name, "text": _text(text)}
    if kind == "error":
        return {
            "output_type": "error",
            "ename": _text(out.get("ename", "Error"))[:200],
            "evalue": _text(out.get("evalue", "")),
            "traceback": [_text(t) for t in out.get("traceback", []) if isinstance(t, str)],
        }
    if kind not in ("display_data", "execute_result"):
        return None
    data = out.get("data", {}) if isinstance(out.get("data"), dict) else {}
    clean: dict = {}
    for mime in _KEEP_TEXT:
        if mime in data:
            clean[mime] = _text(data[mime])
    for mime in ("image/png", "image/jpeg"):
        img = safe_image(data.get(mime))
        if img is not None:
            clean[mime] = img
    if "text/html" in data:
        clean["text/html"] = clean_fragment(_text(data["text/html"]))
    dropped = sorted(m for m in data if m not in clean)
    if not clean:
        clean["text/plain"] = f"[output of type {', '.join(dropped)} removed by the grader]"
    new = {"output_type": kind, "data": clean, "metadata": {}}
    if kind == "execute_result":
        count = out.get("execution_count")
        new["execution_count"] = count if type(count) is int else None
    return new


def _text(x) -> str:
    if isinstance(x, list):
        return "".join(str(i) for i in x)
    return str(x) if x is not None else ""


def sanitize_notebook(nb, trusted_markdown: set[str] | None = None):
    """A copy of ``nb`` that no notebook renderer can turn into script, hidden or faked content.

    ``trusted_markdown`` holds the sources of the instructor's markdown cells (left as they
    are). Code cells keep their source (renderers escape it) and sanitized outputs; markdown
    cells that :func:`markdown_is_safe` rejects become their sanitized rendering; raw cells
    become escaped text; attachments keep only embedded PNG, JPEG or GIF images; notebook and
    cell metadata keep only what grading and kernels need.
    """
    import nbformat

    nb = copy.deepcopy(nb)
    trusted = trusted_markdown or set()
    nb.metadata = nbformat.from_dict(
        {k: v for k, v in nb.get("metadata", {}).items() if k in _NB_META_KEEP}
    )
    for cell in nb.cells:
        cell.metadata = nbformat.from_dict(
            {k: v for k, v in cell.get("metadata", {}).items() if k in _CELL_META_KEEP}
        )
        src = _text(cell.get("source", ""))
        if cell.cell_type == "code":
            outs = [_clean_output(o) for o in cell.get("outputs", [])]
            cell.outputs = [nbformat.from_dict(o) for o in outs if o is not None]
            count = cell.get("execution_count")
            cell.execution_count = count if type(count) is int else None
        elif cell.cell_type == "markdown":
            if src not in trusted and not markdown_is_safe(src):
                cell.source = markdown_html(src)
        elif cell.cell_type == "raw":
            cell.source = html.escape(src)
        if "attachments" in cell:
            kept = {}
            for name, bundle in dict(cell.get("attachments") or {}).items():
                for mime in SAFE_IMAGE_TYPES:
                    img = safe_image((bundle or {}).get(mime))
                    if img is not None and str(name).replace(".", "").replace("-", "").isalnum():
                        kept[str(name)] = {mime: img}
                        break
            cell.attachments = nbformat.from_dict(kept)
    return nb
