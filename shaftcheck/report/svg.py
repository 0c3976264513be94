"""Deterministic inline SVG from matplotlib figures (dossier figures, docs/dossier.md).

Every figure of the dossier is rendered with matplotlib's SVG backend and embedded in the HTML. Three
things make the output byte-for-byte reproducible and safe to inline:

* ``rcParams['svg.hashsalt']`` is fixed, so the ids matplotlib derives from hashes (clip paths,
  markers) do not depend on a random salt;
* the metadata block (creator, date) is dropped, and no date is ever written;
* every ``id`` is prefixed with a per-figure key, so that several SVGs in one HTML document never
  share an id (:func:`prefix_ids`; :func:`draw_svg` gives the figure without the prefix, which is what
  the figure cache keeps, so that a figure can move to another number and still be reused).

Text is drawn as glyph outlines (``svg.fonttype = 'path'``), so the figures look the same in any
browser whatever fonts are installed. User text in a figure therefore never appears as markup;
matplotlib's comments (which repeat it, escaped) are not written. The PDF prints a PNG of the same
drawing instead (:func:`draw_png`, at print resolution, drawn after the SVG with its layout).

The SVG is written by a subclass of matplotlib's SVG renderer that draws the same picture with far
fewer elements, which is what a browser, or a PDF printer reading the SVG (WeasyPrint), spends its time
on:

* each text is one ``<path>`` holding the outlines of all its glyphs, already placed (matplotlib
  writes one ``<use>`` per glyph, each redrawn from its definition);
* the markers of one line (and the ticks of one axis) are one ``<path>`` when that cannot change a
  pixel — opaque, and face and edge of one colour, so that the drawing order of overlapping markers
  does not matter; otherwise one ``<use>`` per marker as matplotlib does;
* no ``<g id="…">`` wrapper around every artist (they carry nothing but the id);
* coordinates with 3 decimals of a point (0.35 µm on paper; matplotlib writes 6).
"""

from __future__ import annotations

import codecs
import functools
import io
import math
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

PRECISION = 3  # decimals of the SVG coordinates [pt]

_HEADER = re.compile(r"\A.*?(?=<svg\b)", re.DOTALL)
_METADATA = re.compile(r"\s*<metadata>.*?</metadata>", re.DOTALL)
_COMMENT = re.compile(r"<!--.*?-->", re.DOTALL)
_ID = re.compile(r'\bid="([^"]+)"')
_HREF = re.compile(r'(xlink:href|href)="#([^"]+)"')
_URL = re.compile(r"url\(#([^)]+)\)")
_SIZE = re.compile(r'<svg([^>]*?) width="([0-9.]+)pt" height="([0-9.]+)pt"')
_SPACE = re.compile(r">\s+<")
_KEY = re.compile(r"[A-Za-z][A-Za-z0-9-]*")


@functools.cache
def _canvas_class() -> type:
    """The dossier's SVG canvas (built on first use: matplotlib is imported only when drawing)."""
    import numpy as np
    from matplotlib import _path, cbook
    from matplotlib.backends.backend_mixed import MixedModeRenderer
    from matplotlib.backends.backend_svg import (
        FigureCanvasSVG,
        RendererSVG,
        _generate_css,
        _generate_transform,
        _short_float_fmt,
    )
    from matplotlib.colors import rgb2hex
    from matplotlib.path import Path
    from matplotlib.transforms import Affine2D

    codes_txt = [b"M", b"L", b"Q", b"C", b"z"]

    def compact(data: bytes) -> str:
        # matplotlib ends every command with " \n": one space does (a shorter document, the same path)
        return data.decode("ascii").replace(" \n", " ").replace("\n", " ").rstrip()

    def path_data(vertices: Any, codes: Any, digits: int = PRECISION) -> str:
        return compact(
            _path.convert_to_string(Path(vertices, codes), None, None, False, None, digits, codes_txt, False)
        )

    # the unit circle as 4 cubic arcs (radial error 2.7e-4 of the radius: 0.0005 pt on a 4 pt marker);
    # matplotlib's has 8, twice the points for the PDF printer to read for every marker
    kappa = 4.0 * (math.sqrt(2.0) - 1.0) / 3.0
    circle4 = Path(
        [
            (1.0, 0.0),
            (1.0, kappa),
            (kappa, 1.0),
            (0.0, 1.0),
            (-kappa, 1.0),
            (-1.0, kappa),
            (-1.0, 0.0),
            (-1.0, -kappa),
            (-kappa, -1.0),
            (0.0, -1.0),
            (kappa, -1.0),
            (1.0, -kappa),
            (1.0, 0.0),
            (1.0, 0.0),
        ],
        [Path.MOVETO] + [Path.CURVE4] * 12 + [Path.CLOSEPOLY],
    )

    class DossierRendererSVG(RendererSVG):
        """matplotlib's SVG renderer, drawing the same picture with fewer elements (module docstring)."""

        def open_group(self, s: str, gid: str | None = None) -> None:
            pass  # a group that only carries an id: not written

        def close_group(self, s: str) -> None:
            pass

        def _convert_path(self, path, transform=None, clip=None, simplify=None, sketch=None):
            if clip:
                clip = (0.0, 0.0, self.width, self.height)
            else:
                clip = None
            return compact(
                _path.convert_to_string(path, transform, clip, simplify, sketch, PRECISION, codes_txt, False)
            )

        def draw_markers(self, gc, marker_path, marker_trans, path, trans, rgbFace=None):
            style = self._get_style_dict(gc, rgbFace)
            opaque = not {"opacity", "fill-opacity", "stroke-opacity"} & style.keys()
            fill = style.get("fill", "#000000")
            one_colour = fill == "none" or "stroke" not in style or fill == style["stroke"]
            if not (opaque and one_colour) or gc.get_url() is not None or not len(path.vertices):
                super().draw_markers(gc, marker_path, marker_trans, path, trans, rgbFace)
                return
            if marker_path is Path.unit_circle():  # 'o', '.': a circle of 4 arcs instead of 8
                marker_path = circle4
            marker = marker_path.transformed(marker_trans + Affine2D().scale(1.0, -1.0))
            mcodes = marker.codes
            if mcodes is None:
                mcodes = np.full(len(marker.vertices), Path.LINETO, dtype=Path.code_type)
                mcodes[0] = Path.MOVETO
            # the marker positions exactly as matplotlib's draw_markers takes them
            clip = (0, 0, self.width * 72, self.height * 72)
            points = [
                vertices[-2:]
                for vertices, _ in path.iter_segments(
                    self._make_flip_transform(trans), clip=clip, simplify=False
                )
                if len(vertices)
            ]
            if not points:
                return
            at = np.asarray(points, dtype=float)
            vertices = (marker.vertices[None, :, :] + at[:, None, :]).reshape(-1, 2)
            codes = np.tile(mcodes, len(at))
            self.writer.element(
                "path",
                d=path_data(vertices, codes),
                **self._get_clip_attrs(gc),
                style=_generate_css(style),
            )

        def _draw_text_as_path(self, gc, x, y, s, prop, angle, ismath, mtext=None):
            text2path = self._text2path
            features = language = None
            if mtext is not None:
                features = mtext.get_fontfeatures()
                language = mtext.get_language()
            if not ismath:
                font = text2path._get_font(prop)
                glyph_info, glyph_map_new, rects = text2path.get_glyphs_with_font(
                    font,
                    s,
                    features=features,
                    language=language,
                    glyph_map=self._glyph_map,
                    return_new_glyphs_only=True,
                )
            elif ismath == "TeX":
                glyph_info, glyph_map_new, rects = text2path.get_glyphs_tex(
                    prop, s, glyph_map=self._glyph_map, return_new_glyphs_only=True
                )
            else:
                glyph_info, glyph_map_new, rects = text2path.get_glyphs_mathtext(
                    prop, s, glyph_map=self._glyph_map, return_new_glyphs_only=True
                )
            self._glyph_map.update(glyph_map_new)
            # the transforms matplotlib writes on the <g> of the text and on each glyph's <use>
            font_scale = prop.get_size_in_points() / text2path.FONT_SCALE
            # one path in the text's own frame (the transform matplotlib puts on the text's <g>), the
            # glyphs at their advances, in 1/64 font units as matplotlib writes its glyph definitions:
            # integers, the same outline numbers wherever a glyph recurs (the PDF compresses them)
            font_scale = prop.get_size_in_points() / text2path.FONT_SCALE
            parts_v = []
            parts_c = []
            for glyph_repr, xposition, yposition, scale in glyph_info:
                vertices, codes = self._glyph_map[glyph_repr]
                if len(vertices):
                    parts_v.append(np.asarray(vertices, dtype=float) * scale + (xposition, yposition))
                    parts_c.append(np.asarray(codes, dtype=Path.code_type))
            for vertices, codes in rects:
                if len(vertices):
                    parts_v.append(np.asarray(vertices, dtype=float))
                    parts_c.append(np.asarray(codes, dtype=Path.code_type))
            if not parts_v:
                return
            style = {}
            color = rgb2hex(gc.get_rgb())
            if color != "#000000":
                style["fill"] = color
            alpha = gc.get_alpha() if gc.get_forced_alpha() else gc.get_rgb()[3]
            if alpha != 1:
                style["opacity"] = _short_float_fmt(alpha)
            attrib = {
                "d": path_data(np.round(np.concatenate(parts_v) * 64.0), np.concatenate(parts_c), digits=0),
                "transform": _generate_transform(
                    [
                        ("translate", (x, y)),
                        ("rotate", (-angle,)),
                        ("scale", (font_scale / 64.0, -font_scale / 64.0)),
                    ]
                ),
            }
            if style:
                attrib["style"] = _generate_css(style)
            self.writer.element("path", attrib=attrib)

    class DossierCanvasSVG(FigureCanvasSVG):
        """FigureCanvasSVG drawing with :class:`DossierRendererSVG` (``print_svg`` as matplotlib's)."""

        def print_svg(self, filename, *, bbox_inches_restore=None, metadata=None, **ignored):
            # savefig passes dpi, facecolor, edgecolor, orientation to every backend; matplotlib drops
            # those its print_svg does not take (only for its own classes), so this one ignores them
            with cbook.open_file_cm(filename, "w", encoding="utf-8") as fh:
                if not cbook.file_requires_unicode(fh):
                    fh = codecs.getwriter("utf-8")(fh)
                self._print_svg(fh, bbox_inches_restore, metadata)

        def _print_svg(self, fh, bbox_inches_restore, metadata):
            dpi = self.figure.dpi
            self.figure.dpi = 72
            width, height = self.figure.get_size_inches()
            w, h = width * 72, height * 72
            renderer = MixedModeRenderer(
                self.figure,
                width,
                height,
                dpi,
                DossierRendererSVG(w, h, fh, image_dpi=dpi, metadata=metadata),
                bbox_inches_restore=bbox_inches_restore,
            )
            self.figure.draw(renderer)
            renderer.finalize()

    return DossierCanvasSVG


def draw_svg(fig: Any) -> str:
    """The SVG text of a matplotlib Figure, ready to inline once its ids are prefixed (:func:`prefix_ids`).

    ``<svg ...>...</svg>`` without XML declaration, DOCTYPE, metadata or comments; the width and height
    attributes are removed and a ``viewBox`` kept, so CSS sizes the figure; the natural width in pt is
    kept in ``data-width-pt``.
    """
    import matplotlib

    _canvas_class()(fig)  # sets itself as the figure's canvas
    buf = io.StringIO()
    with matplotlib.rc_context(SVG_RC):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    text = buf.getvalue()
    text = _HEADER.sub("", text, count=1)
    text = _METADATA.sub("", text, count=1)
    text = _COMMENT.sub("", text)
    text = _SIZE.sub(
        lambda m: (
            f'<svg{m.group(1)} class="fig" data-width-pt="{m.group(2)}" '
            f'preserveAspectRatio="xMidYMid meet" role="img"'
        ),
        text,
        count=1,
    )
    # collapse the indentation matplotlib writes (smaller HTML, same drawing)
    return _SPACE.sub("><", text.strip())


def draw_png(fig: Any, dpi: float) -> bytes:
    """The figure as an opaque RGB PNG at ``dpi`` pixels per inch of its size (what the PDF prints).

    Call it after :func:`draw_svg` of the same figure (the drawer always does, so that a figure's PNG
    does not depend on whether its SVG was asked for): the PNG is then drawn with the layout the SVG
    was drawn with. matplotlib's savefig lays a figure with a layout engine (constrained layout) out
    twice, in a dry run and in the drawing, and that is most of the time a figure takes; the layout is
    in figure coordinates, the same at any resolution, so it is not computed a third time here (the
    layout engine is switched off first), and the PNG shows what the SVG shows.

    Drawn by matplotlib's Agg renderer on the figure's own (white) face, so no alpha channel is kept:
    WeasyPrint would split one off into a second image. No metadata but the resolution (pHYs), so the
    bytes depend on the drawing alone. The figure is left drawn at ``dpi`` without its layout engine.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    if fig.get_layout_engine() is not None:
        fig.set_layout_engine("none")  # keeps the axes where the last layout put them
    canvas = FigureCanvasAgg(fig)  # sets itself as the figure's canvas
    fig.set_dpi(dpi)
    canvas.draw()
    width, height = canvas.get_width_height(physical=True)
    image = Image.frombuffer("RGBA", (width, height), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
    buf = io.BytesIO()
    image.convert("RGB").save(buf, format="PNG", dpi=(dpi, dpi))
    return buf.getvalue()


def prefix_ids(text: str, key: str) -> str:
    """``text`` (from :func:`draw_svg`) with every id, and every reference to one, prefixed ``key-``."""
    if not _KEY.fullmatch(key):
        raise ValueError(f"invalid figure key {key!r}")
    text = _ID.sub(lambda m: f'id="{key}-{m.group(1)}"', text)
    text = _HREF.sub(lambda m: f'{m.group(1)}="#{key}-{m.group(2)}"', text)
    return _URL.sub(lambda m: f"url(#{key}-{m.group(1)})", text)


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
        :func:`draw_svg` with the ids prefixed by ``key`` (:func:`prefix_ids`).
    """
    if not _KEY.fullmatch(key):
        raise ValueError(f"invalid figure key {key!r}")
    return prefix_ids(draw_svg(fig), key)
