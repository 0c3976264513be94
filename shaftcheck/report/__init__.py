"""Stage *report*: the compliance dossier (HTML and PDF) rendered from the results document.

    from shaftcheck.report import render
    render(doc, "out")            # -> {"pdf": out/report.pdf, "html": out/report.html}

The report reads results only (docs/results-contract.md); it never runs an analysis.
docs/dossier.md describes every section and where its numbers come from.
"""

from __future__ import annotations

from shaftcheck.report.render import (
    FORMATS,
    MissingLibraryError,
    ReportError,
    check_document,
    html_to_pdf,
    render,
    render_html,
)

__all__ = [
    "FORMATS",
    "MissingLibraryError",
    "ReportError",
    "check_document",
    "html_to_pdf",
    "render",
    "render_html",
]
