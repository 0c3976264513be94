"""Rule data and rule formulas (FSICR 2017, IACS UR I3 Rev.2, IACS UR M68).

The numbers live in ``rules/*.yaml`` with their clause and verification status; :func:`load_ruleset`
reads them, and the formula modules (:mod:`.ice`, :mod:`.blade`, :mod:`.allowables`, :mod:`.m68`)
evaluate them in SI units.
"""

from __future__ import annotations

from shaftcheck.rules.allowables import CheckResult
from shaftcheck.rules.blade import BladeForce
from shaftcheck.rules.ice import (
    FrequencyDomainCoefficients,
    PitchChoice,
    QemaxChoice,
    QmaxDerivation,
    ShortcutTorque,
    SpeedChoice,
    d_limit_torque,
    derive_q_max,
    h_ice,
    q_max_fsicr,
    q_max_ur_i3,
)
from shaftcheck.rules.ruleset import (
    RULESET_NAMES,
    STATUSES,
    Discrepancy,
    RuleSet,
    RuleValue,
    available_rulesets,
    load_ruleset,
    ruleset_for_class,
)

__all__ = [
    "RULESET_NAMES",
    "STATUSES",
    "BladeForce",
    "CheckResult",
    "Discrepancy",
    "FrequencyDomainCoefficients",
    "PitchChoice",
    "QemaxChoice",
    "QmaxDerivation",
    "RuleSet",
    "RuleValue",
    "ShortcutTorque",
    "SpeedChoice",
    "available_rulesets",
    "d_limit_torque",
    "derive_q_max",
    "h_ice",
    "load_ruleset",
    "q_max_fsicr",
    "q_max_ur_i3",
    "ruleset_for_class",
]
