"""Deterministic inline SVG from matplotlib figures (dossier figures, DESIGN §7).

Every figure of the dossier is rendered with the Agg-independent SVG backend of matplotlib and
embedded in the HTML. Three things make the output byte-for-byte reproducible and safe to inline:

* ``rcParams['svg.hashsalt']`` is fixed, so the ids matplotlib derives from hashes (clip paths,
  markers) do not depend on a random salt;
* the metadata block (creator, date) is dropped, and no date is ever written;
* every ``id`` is prefixed with a per-figure key, so that several SVGs in one HTML document never
  share an id (glyph and marker definitions are otherwise named the same in every figure).

Text is drawn as glyph paths (``svg.fonttype = 'path'``), so the figures look the same in a
browser and in the PDF whatever fonts are installed. User text in a figure therefore never
appears as markup; matplotlib's comments (which repeat it, escaped) are removed.
"""

from __future__ import annotations

import io
import re
from typing import Any

SVG_RC: dict[str, Any] = {
    "svg.hashsalt": "shaftcheck-dossier",
    "svg.fonttype": "path",
    "svg.image_inline": True,
    "font.family": "DejaVu Sans",
    "font.size": 8.0,
    "axes.titlesize": 8.5,
    "axes.labelsize": 8.0,
    "legend.fontsize": 7.0,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "path.simplify": True,
}

_HEADER = re.compile(r"\A.*?(?=<svg\b)", re.DOTALL)
_METADATA = re.compile(r"\s*<metadata>.*?</metadata>", re.DOTALL)
_COMMENT = re.compile(r"<!--.*?-->", re.DOTALL)
_ID = re.compile(r'\bid="([^"]+)"')
_HREF = re.compile(r'(xlink:href|href)="#([^"]+)"')
_URL = re.compile(r"url\(#([^)]+)\)")
_SIZE = re.compile(r'<svg([^>]*?) width="([0-9.]+)pt" height="([0-9.]+)pt"')


def figure_svg(fig: Any, key: str) -> str:
    """The SVG text of a matplotlib Figure, ready to inline in HTML.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (object API; no pyplot state is touched).
    key : str
        Prefix for every id of this figure (letters, digits and '-'), unique within the document.

    Returns
    -------
    str
        ``<svg ...>...</svg>`` without XML declaration, DOCTYPE, metadata or comments; the width and
        height attributes are removed and a ``viewBox`` kept, so CSS sizes the figure; the natural
        width in pt is kept in ``data-width-pt``.
    """
    import matplotlib

    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9-]*", key):
        raise ValueError(f"invalid figure key {key!r}")
    buf = io.StringIO()
    with matplotlib.rc_context(SVG_RC):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    text = buf.getvalue()
    text = _HEADER.sub("", text, count=1)
    text = _METADATA.sub("", text, count=1)
    text = _COMMENT.sub("", text)
    text = _ID.sub(lambda m: f'id="{key}-{m.group(1)}"', text)
    text = _HREF.sub(lambda m: f'{m.group(1)}="#{key}-{m.group(2)}"', text)
    text = _URL.sub(lambda m: f"url(#{key}-{m.group(1)})", text)
    text = _SIZE.sub(
        lambda m: (
            f'<svg{m.group(1)} class="fig" data-width-pt="{m.group(2)}" '
            f'preserveAspectRatio="xMidYMid meet" role="img"'
        ),
        text,
        count=1,
    )
    # collapse the indentation matplotlib writes (smaller HTML, same drawing)
    text = re.sub(r">\s+<", "><", text.strip())
    return text
