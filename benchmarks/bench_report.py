"""Dossier rendering of a saved results.json, stage by stage (docs/dossier.md, "Rendering speed").

    python benchmarks/bench_report.py OUT/results.json [--workers 2]

Prints the machine facts, the load average before the run (another job on the machine shows in every
figure), the page count of the PDF, and the wall time of

* context build: the template context from the document, figures described but not drawn;
* figures: all figures drawn, as SVG (for the HTML) and PNG (for the PDF), in this process (serial,
  cold), in a pool of ``--workers`` processes (parallel, cold), in the pool into an empty figure cache,
  and from that cache (cached);
* HTML write: Jinja2 and the atomic write of report.html;
* PDF write: WeasyPrint (layout and drawing, figures as the PNGs) and the atomic write of report.pdf;
* ``shaftcheck report`` as a subprocess (imports included): without cache, and with the filled cache.

Every figure must be the same, byte for byte, from all four figure runs (checked). Nothing is written
next to RESULTS: the outputs and the figure cache live in a temporary directory.

The script also times a shaftcheck without the figure cache and pool (an older checkout first on
PYTHONPATH, e.g. ``git worktree add /tmp/before <commit>``; ``PYTHONPATH=/tmp/before python
benchmarks/bench_report.py ...``): then the figure runs are one "context build incl. figures" and the
subprocess runs plain ``shaftcheck report``; a shaftcheck whose drawer has no ``draw_formats`` draws
SVG only and prints the PDF from it.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import print_facts


def timed(label: str, fn, rows: list[tuple[str, float]]):
    t0 = time.perf_counter()
    value = fn()
    rows.append((label, time.perf_counter() - t0))
    print(f"{label:>38}: {rows[-1][1]:7.2f} s", flush=True)
    return value


def page_count(pdf: bytes) -> int:
    try:
        import io

        from pypdf import PdfReader

        return len(PdfReader(io.BytesIO(pdf)).pages)
    except ImportError:  # pypdf is a test dependency
        return len(re.findall(rb"/Type\s*/Page\b", pdf))


def first_difference(a: str, b: str) -> str:
    """Where two renders of the dossier HTML part: the figure (or the text) and the two texts there."""
    i = next((k for k, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), min(len(a), len(b)))
    figures = list(re.finditer(r'<figure class="figure" id="(fig\d+)">', a[:i]))
    where = (
        f"in {figures[-1].group(1)}"
        if figures and "</figure>" not in a[figures[-1].end() : i]
        else "in the text"
    )
    return f"{where}, character {i}: {a[max(0, i - 80) : i + 80]!r} / {b[max(0, i - 80) : i + 80]!r}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("results", type=Path, help="results.json written by 'shaftcheck run'")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes drawing figures")
    args = ap.parse_args()
    results = args.results.resolve()

    print_facts()
    print(f"{'load':>11}: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min, before the run)")
    import shaftcheck.report.context as context
    from shaftcheck.atomic import write_bytes, write_text
    from shaftcheck.report.render import TEMPLATE, environment, html_to_pdf

    try:
        from shaftcheck.report.draw import FigureDrawer
    except ImportError:  # a shaftcheck without the figure cache and pool
        FigureDrawer = None
    print(f"{'renderer':>11}: {Path(context.__file__).resolve().parent}")
    env = {**os.environ, "SOURCE_DATE_EPOCH": os.environ.get("SOURCE_DATE_EPOCH", "1767225600")}
    rows: list[tuple[str, float]] = []
    with tempfile.TemporaryDirectory(prefix="bench-report-") as tmp:
        work = Path(tmp)
        doc = timed("load results.json", lambda: json.loads(results.read_text(encoding="utf-8")), rows)
        if FigureDrawer is not None:
            builder = context.DossierBuilder(doc, env)
            ctx = timed("context build (figures not drawn)", lambda: builder.build(draw=False), rows)
            jobs = [f.job for f in builder.n.figures]
            print(f"{'':>38}  {len(jobs)} figures")
            cache = work / "cache"
            formats = ("svg", "png") if hasattr(FigureDrawer, "draw_formats") else ("svg",)
            print(f"{'':>38}  formats: {', '.join(formats)}")

            def draw_all(drawer):
                if formats == ("svg",):
                    return drawer.draw(jobs)
                return drawer.draw_formats(jobs, formats)

            runs = {}
            for label, drawer in (
                ("figures, serial, cold", FigureDrawer(None, 1)),
                (f"figures, {args.workers} workers, cold", FigureDrawer(None, args.workers)),
                (f"figures, {args.workers} workers, into cache", FigureDrawer(cache, args.workers)),
                ("figures, from cache", FigureDrawer(cache, args.workers)),
            ):
                runs[label] = timed(label, lambda d=drawer: draw_all(d), rows)
                print(f"{'':>38}  {drawer.stats}")
            first = next(iter(runs.values()))
            assert all(svgs == first for svgs in runs.values()), "figures differ between the drawing runs"
            if formats == ("svg",):
                builder.n.draw(FigureDrawer(cache, 1))
            else:
                builder.n.draw(FigureDrawer(cache, 1), formats)
        else:
            ctx = timed("context build incl. figures", lambda: context.build_context(doc, env), rows)

        def write_html() -> str:
            text = environment().get_template(TEMPLATE).render(**ctx)
            write_text(work / "report.html", text)
            return text

        images = {f.key: f.png for f in ctx["figures"] if getattr(f, "png", b"")}

        def write_pdf() -> bytes:
            data = html_to_pdf(html, images) if images else html_to_pdf(html)
            write_bytes(work / "report.pdf", data)
            return data

        html = timed("HTML write", write_html, rows)
        pdf = timed("PDF write (WeasyPrint)", write_pdf, rows)
        pages = page_count(pdf)
        print(f"{'':>38}  {pages} pages, PDF {len(pdf) / 1e6:.2f} MB, HTML {len(html) / 1e6:.2f} MB")
        command = [sys.executable, "-m", "shaftcheck", "report", str(results), "--format", "pdf,html"]
        variants = [("shaftcheck report", [])]
        if FigureDrawer is not None:
            variants = [
                ("shaftcheck report, no cache", ["--no-cache"]),
                ("shaftcheck report, cached figures", ["--cache-dir", str(cache)]),
            ]
        for label, extra in variants:
            out = work / re.sub(r"\W+", "-", label)
            res = timed(
                label,
                # cwd: python -m puts the working directory first on sys.path (before PYTHONPATH)
                lambda out=out, extra=extra: subprocess.run(
                    [*command, "--out", str(out), *extra], env=env, cwd=work, capture_output=True, text=True
                ),
                rows,
            )
            if res.returncode != 0:
                raise SystemExit(f"{label} failed (exit {res.returncode}):\n{res.stdout}\n{res.stderr}")
            other = (out / "report.html").read_text(encoding="utf-8")
            if other != html:  # the same document gives the same HTML byte for byte
                where = first_difference(html, other)
                raise SystemExit(f"{label}: report.html differs from the in-process render, {where}")
    print(f"{'pages':>11}: {pages}")


if __name__ == "__main__":
    main()
