"""Stage *model*: the mass-elastic shaft line built from a validated spec (no YAML, no rules)."""

from __future__ import annotations

from shaftcheck.model.shaftline import Body, Joint, PrimeMoverModel, PropellerModel, ShaftLine, Spring

__all__ = ["Body", "Joint", "PrimeMoverModel", "PropellerModel", "ShaftLine", "Spring", "build_model"]


def build_model(spec):
    """Build the :class:`ShaftLine` of a validated :class:`~shaftcheck.spec.schema.Spec`."""
    from shaftcheck.model.assemble import build_model as _build

    return _build(spec)
