"""Stage *spec*: read vessel.yaml into a validated :class:`Spec` (see loader.py)."""

from __future__ import annotations

from shaftcheck.spec.schema import Spec

__all__ = ["Spec", "load_spec"]


def load_spec(path):  # noqa: ANN001, ANN201 - replaced by the loader module
    from shaftcheck.spec.loader import load_spec as _load

    return _load(path)
