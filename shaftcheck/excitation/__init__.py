"""Stage *excitation*: the rule propeller-ice torque sequence, its bending moment at the Cardan joint,
and the rule loads of a vessel specification.

Angles are in radians (propeller angle phi from the first impact), torques in N*m, forces in N.
"""

from __future__ import annotations

from shaftcheck.excitation.bending import BendingParameters, bending_tables, blade_moment, blade_moment_y
from shaftcheck.excitation.loads import (
    BOLLARD_SPEED_TOLERANCE,
    bending_for_spec,
    blade_force_for_spec,
    bollard_speed_on_torque_curve,
    gear_ratio_total,
    h_ice_for_spec,
    milling_for_spec,
    propeller_bollard_speed,
    propeller_mcr_speed,
    q_max_for_spec,
)
from shaftcheck.excitation.milling import (
    DEFAULT_DPHI,
    IceTables,
    MillingParameters,
    OrderSpectrum,
    blade_ice_torque,
    excitation_order_spectrum,
    ice_tables,
    ice_torque,
    milling_parameters,
    order_spectrum,
    ramp,
    sequence_summary,
)

__all__ = [
    "BOLLARD_SPEED_TOLERANCE",
    "DEFAULT_DPHI",
    "BendingParameters",
    "IceTables",
    "MillingParameters",
    "OrderSpectrum",
    "bending_for_spec",
    "bending_tables",
    "blade_force_for_spec",
    "blade_ice_torque",
    "blade_moment",
    "blade_moment_y",
    "bollard_speed_on_torque_curve",
    "excitation_order_spectrum",
    "gear_ratio_total",
    "h_ice_for_spec",
    "ice_tables",
    "ice_torque",
    "milling_for_spec",
    "milling_parameters",
    "order_spectrum",
    "propeller_bollard_speed",
    "propeller_mcr_speed",
    "q_max_for_spec",
    "ramp",
    "sequence_summary",
]
