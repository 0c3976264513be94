"""Render the compliance dossier (HTML and PDF) from a results document (DESIGN §7).

The HTML is one self-contained file (inline CSS and SVG, no external resource); the PDF is printed
from the same HTML by WeasyPrint (A4, running header with vessel name and revision, page numbers).
The report stage reads results only; it never runs an analysis (DESIGN §2).

Determinism: the same document (and the same SOURCE_DATE_EPOCH when the input gives no date) gives
the same HTML byte for byte: figures are deterministic SVG (:mod:`shaftcheck.report.svg`), every
mapping is rendered in document order, and no time stamp is written except the dossier date. That holds
however the figures are drawn: in this process, in a pool of worker processes, or taken from the figure
cache (:mod:`shaftcheck.report.draw`).

Speed: the figures are drawn once, for both formats, in parallel, and with a cache directory only the
figures whose input or code changed are drawn at all. The PDF is printed from the HTML with each inline
SVG figure handed to WeasyPrint as an SVG image (a ``data:`` URI of the same SVG text): WeasyPrint then
reads the figure with its XML parser instead of tokenising it as HTML and styling every element of it
as part of the page, which is most of its layout time; the drawing is the same.

Writes are atomic (:mod:`shaftcheck.atomic`): an interrupted render leaves no complete-looking file.
"""

from __future__ import annotations

import base64
import contextlib
import io
import logging
import os
import re
import warnings
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import jinja2

from shaftcheck.atomic import write_bytes, write_text
from shaftcheck.report.context import build_context
from shaftcheck.report.draw import FigureDrawer
from shaftcheck.report.fmt import FILTERS, num
from shaftcheck.resources import templates_dir

SCHEMA_PREFIX = "shaftcheck.results/"
FORMATS = ("pdf", "html")
# formats another stage writes (``shaftcheck run --format``); accepted and ignored here
OTHER_FORMATS = ("json", "junit")
FILE_NAMES = {"html": "report.html", "pdf": "report.pdf"}
TEMPLATE = "dossier.html.j2"
# a figure of the dossier HTML (templates/partials/macros.html.j2): its inline SVG
_INLINE_FIGURE = re.compile(r'<div class="svgwrap">(<svg\b.*?</svg>)</div>', re.DOTALL)


class ReportError(ValueError):
    """The document cannot be rendered (not a results document, unknown format)."""


# the system packages that WeasyPrint loads (README, "Install"; .ci/run installs the same)
PDF_LIBRARIES_DEBIAN = "libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz0b fonts-dejavu-core"


class MissingLibraryError(ReportError):
    """WeasyPrint cannot load the system libraries it prints the PDF with (Pango, GObject, HarfBuzz,
    fontconfig): the PDF cannot be made on this machine. The HTML needs none of them.

    ``written`` maps the formats already written (the HTML, when it was asked for) to their paths."""

    def __init__(self, reason: str, written: Mapping[str, Path] | None = None):
        self.reason = reason
        self.written: dict[str, Path] = dict(written or {})
        super().__init__(
            f"the PDF dossier cannot be printed: WeasyPrint cannot load the system libraries it needs "
            f"({reason}). Install Pango: on Debian or Ubuntu 'apt-get install {PDF_LIBRARIES_DEBIAN}', "
            "on Fedora 'dnf install pango', on macOS 'brew install pango'. "
            "The HTML dossier needs none of them: --format html"
        )


def _library_reason(exc: OSError) -> str:
    """What WeasyPrint could not load, short: "cannot load library 'libgobject-2.0-0'" (cffi's message
    goes on about ctypes.util.find_library), else the error's own text."""
    text = str(exc)
    m = re.search(r"cannot load library '([^']+)'", text)
    return f"cannot load library '{m.group(1)}'" if m else (text or type(exc).__name__)


def _import_weasyprint() -> Any:
    """``import weasyprint``, with a MissingLibraryError when its system libraries are missing.

    WeasyPrint loads Pango & co. with cffi when it is imported; when one is missing it prints a banner
    to stdout (which would corrupt ``--json`` output) and raises OSError ("cannot load library
    'libgobject-2.0-0': ..."). The banner is dropped; the error names what to install."""
    with warnings.catch_warnings():
        # WeasyPrint warns once that a future version will need HarfBuzz-Subset; not the reader's concern
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                import weasyprint
        except OSError as exc:
            raise MissingLibraryError(_library_reason(exc)) from exc
    return weasyprint


def check_document(doc: Any) -> None:
    """Raise ReportError unless ``doc`` is a results document of schema ``shaftcheck.results/<n>``."""
    if not isinstance(doc, Mapping):
        raise ReportError(f"a results document is a JSON object, not {type(doc).__name__}")
    schema = doc.get("schema")
    if not isinstance(schema, str) or not schema.startswith(SCHEMA_PREFIX):
        raise ReportError(
            f"not a shaftcheck results document: schema is {schema!r}, expected '{SCHEMA_PREFIX}1' "
            "(results.json written by 'shaftcheck run')"
        )
    if not isinstance(doc.get("vessel"), Mapping):
        raise ReportError("the results document has no 'vessel' object")


def _substitute(formula: str, q: Mapping[str, Any]) -> str:
    """The Q_max formula text with the input values written in for its symbols (display only).

    'k*(1 - d/D)*(P07/D)^0.16*(n*D)^0.17*D^3, k = 10.4 (...) [kN*m]' -> the part before the first
    comma or bracket with d, D, P07, n, H_ice replaced by their values (m, rev/s) and * by ×.
    """
    head = re.split(r",|\[", str(formula), maxsplit=1)[0].strip()
    values = {
        "P07": q.get("P07"),
        "H_ice": q.get("H_ice"),
        "D": q.get("D"),
        "d": q.get("d"),
        "n": q.get("n_rev_per_s"),
    }

    def repl(m: re.Match[str]) -> str:
        v = values.get(m.group(0))
        return num(v) if v is not None else m.group(0)

    text = re.sub(r"\bP07\b|\bH_ice\b|\bD\b|\bd\b|\bn\b", repl, head)
    return text.replace("*", " × ")


def environment() -> jinja2.Environment:
    """The Jinja2 environment of the dossier templates (autoescape on for every template)."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        autoescape=True,
        keep_trailing_newline=True,
        trim_blocks=False,
        lstrip_blocks=False,
    )
    env.filters.update(FILTERS)
    env.filters["substitute"] = _substitute
    return env


def render_html(
    doc: Mapping[str, Any], environ: Mapping[str, str] | None = None, drawer: FigureDrawer | None = None
) -> str:
    """The dossier as one self-contained HTML document (str).

    Parameters
    ----------
    doc : results document (docs/results-contract.md), e.g. ``json.load(open("results.json"))``
    environ : environment for SOURCE_DATE_EPOCH (default: ``os.environ``)
    drawer : draws the figures (default: a pool of ``os.cpu_count()`` processes, no figure cache)
    """
    check_document(doc)
    context = build_context(doc, environ, drawer)
    return environment().get_template(TEMPLATE).render(**context)


def _svg_image(match: re.Match[str]) -> str:
    data = base64.b64encode(match.group(1).encode("utf-8")).decode("ascii")
    return f'<div class="svgwrap"><img class="fig" alt="" src="data:image/svg+xml;base64,{data}"></div>'


def pdf_source(html: str) -> str:
    """The dossier HTML as WeasyPrint prints it: every inline SVG figure an ``<img>`` of the same SVG
    (module docstring; templates/style.css sizes both alike)."""
    return _INLINE_FIGURE.sub(_svg_image, html)


def html_to_pdf(html: str) -> bytes:
    """Print the dossier HTML to PDF bytes with WeasyPrint (the print stylesheet sets A4, header, pages).

    Raises MissingLibraryError when WeasyPrint cannot load Pango or the other system libraries."""
    html = pdf_source(html)
    weasyprint = _import_weasyprint()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        logging.getLogger("weasyprint").setLevel(logging.ERROR)
        logging.getLogger("fontTools").setLevel(logging.ERROR)
        return weasyprint.HTML(string=html, base_url=None).write_pdf()


def _formats(formats: Iterable[str] | str) -> list[str]:
    if isinstance(formats, str):
        formats = [f for f in formats.split(",") if f.strip()]
    out: list[str] = []
    for f in formats:
        name = str(f).strip().lower()
        if name in OTHER_FORMATS:
            continue
        if name not in FORMATS:
            raise ReportError(f"unknown dossier format {f!r}: use pdf and/or html")
        if name not in out:
            out.append(name)
    return out


def render(
    doc: Mapping[str, Any],
    out_dir: str | os.PathLike[str],
    formats: Iterable[str] | str = FORMATS,
    environ: Mapping[str, str] | None = None,
    *,
    cache_dir: str | os.PathLike[str] | None = None,
    workers: int | None = None,
    drawer: FigureDrawer | None = None,
) -> dict[str, Path]:
    """Write the dossier of a results document into ``out_dir``.

    Parameters
    ----------
    doc : results document (schema ``shaftcheck.results/1``)
    out_dir : output directory (created if missing)
    formats : 'pdf' and/or 'html' (a comma-separated string is accepted; 'json' and 'junit', which
        ``shaftcheck run`` writes itself, are ignored)
    environ : environment for SOURCE_DATE_EPOCH (default: ``os.environ``)
    cache_dir : directory of the figure cache (figures kept in ``cache_dir/figures``; ``shaftcheck run``
        gives its result cache directory); None: every figure is drawn
    workers : largest number of processes drawing figures (default ``os.cpu_count()``; 1: this process)
    drawer : a :class:`~shaftcheck.report.draw.FigureDrawer` to use instead of ``cache_dir`` and
        ``workers`` (its ``stats`` then say how many figures were drawn and how many came from the cache)

    The figures are drawn once for both formats. The HTML is the same byte for byte with or without
    the cache and whatever the number of workers.

    Returns
    -------
    dict mapping each written format to its path (``report.html``, ``report.pdf``).

    Raises
    ------
    ReportError : not a results document, or an unknown format.
    MissingLibraryError : (a ReportError) the PDF was asked for and WeasyPrint cannot load Pango; the
        HTML, when asked for, is written first (the error's ``written``).
    """
    wanted = _formats(formats)
    check_document(doc)
    out = Path(out_dir)
    written: dict[str, Path] = {}
    if not wanted:
        return written
    if drawer is None:
        drawer = FigureDrawer(cache_dir, workers)
    html = render_html(doc, environ, drawer)
    if "html" in wanted:
        path = out / FILE_NAMES["html"]
        write_text(path, html)
        written["html"] = path
    if "pdf" in wanted:
        path = out / FILE_NAMES["pdf"]
        try:
            pdf = html_to_pdf(html)
        except MissingLibraryError as exc:
            exc.written.update(written)  # the HTML is written all the same
            raise
        write_bytes(path, pdf)
        written["pdf"] = path
    return {k: written[k] for k in FORMATS if k in written}
