"""The vessel.yaml data model (schema 1), as pydantic v2 models.

Every quantity is stored as a float in SI units (rad, rad/s, W, N*m, Pa, m, kg*m^2, s) after the
conversion in :mod:`shaftcheck.spec.units`; the *input* unit of a bare number is documented per field
in docs/input.md. Unknown keys are errors (``extra='forbid'``) so that a typo never vanishes.

The line is ordered from the prime mover to the propeller. Each list item is a one-key mapping whose
key names the element kind (``inertia``, ``shaft``, ``coupling``, ``clutch``, ``gear``, ``cardan``),
so that a field path reads like the file: ``line.3.shaft.d``.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from shaftcheck.spec.units import (
    Angle,
    Damping,
    Density,
    GainI,
    GainP,
    Inertia,
    Length,
    Modulus,
    Number,
    Power,
    Speed,
    Stiffness,
    Stress,
    Time,
    Torque,
)

SCHEMA_VERSION = 1

FSICR_CLASSES = ("IA Super", "IA", "IB", "IC")
POLAR_CLASSES = ("PC1", "PC2", "PC3", "PC4", "PC5", "PC6", "PC7")
RULE_SETS = ("fsicr-2017", "iacs-ur-i3-rev2")


class StrictModel(BaseModel):
    """Base of every spec model: unknown keys are errors, values are validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)


# --------------------------------------------------------------------------------------------------
# vessel, propeller, prime mover


class Vessel(StrictModel):
    name: str = Field(min_length=1, max_length=200)
    ice_class: Literal["IA Super", "IA", "IB", "IC", "PC1", "PC2", "PC3", "PC4", "PC5", "PC6", "PC7"]
    rules: Literal["fsicr-2017", "iacs-ur-i3-rev2"]
    notation: str | None = Field(default=None, description="class society notation as printed, e.g. DNV 'Ice(1A)'")
    revision: str = Field(default="0", max_length=40, description="document revision shown on the dossier")
    date: str | None = Field(default=None, description="date printed on the dossier (ISO 8601); default: build date")
    project: str | None = None
    author: str | None = None

    @model_validator(mode="after")
    def _class_matches_rules(self) -> Vessel:
        if self.rules == "fsicr-2017" and self.ice_class not in FSICR_CLASSES:
            raise ValueError(f"ice class {self.ice_class!r} is a Polar Class: use rules 'iacs-ur-i3-rev2'")
        if self.rules == "iacs-ur-i3-rev2" and self.ice_class not in POLAR_CLASSES:
            raise ValueError(f"ice class {self.ice_class!r} is a Baltic class: use rules 'fsicr-2017'")
        return self


class Propeller(StrictModel):
    diameter: Length = Field(gt=0, description="propeller diameter D [m]")
    hub_diameter: Length = Field(gt=0, description="hub diameter d at the propeller plane [m]")
    blades: int = Field(ge=3, le=6, description="number of blades Z (the rule tables cover 3 to 6)")
    pitch_07: Length = Field(gt=0, description="pitch at 0.7 R, free-running MCR [m]")
    pitch_07_bollard: Length | None = Field(default=None, gt=0, description="CP propeller: pitch at bollard MCR [m]")
    expanded_area_ratio: Number = Field(default=0.55, gt=0, le=1.5, description="EAR, for the blade ice force")
    kind: Literal["open", "ducted"] = "open"
    pitch: Literal["fixed", "controllable"] = "fixed"
    node: str = Field(description="name of the line inertia that is the propeller")
    entrained_water: Inertia = Field(default=0.0, ge=0, description="entrained-water inertia added to the node")
    distance_to_joint: Length | None = Field(
        default=None, gt=0, description="axial distance from the propeller plane to the nearest Cardan joint [m]"
    )
    bollard_speed: Speed | None = Field(default=None, gt=0, description="propeller speed at MCR bollard [rpm]")
    torque_at_rated: Torque | None = Field(
        default=None, gt=0, description="hydrodynamic propeller torque at rated speed, free running [N*m]"
    )

    @model_validator(mode="after")
    def _hub_smaller(self) -> Propeller:
        if self.hub_diameter >= self.diameter:
            raise ValueError(
                f"hub_diameter ({self.hub_diameter:g} m) must be smaller than diameter ({self.diameter:g} m)"
            )
        return self


class TorqueCurve(StrictModel):
    """Maximum prime-mover torque against speed, linearly interpolated; constant outside the points."""

    points: list[tuple[Speed, Torque]] = Field(min_length=1)

    @field_validator("points")
    @classmethod
    def _increasing(cls, pts: list[tuple[float, float]]) -> list[tuple[float, float]]:
        for i in range(1, len(pts)):
            if pts[i][0] <= pts[i - 1][0]:
                raise ValueError("torque_curve speeds must increase strictly")
        for w, t in pts:
            if w < 0 or t <= 0:
                raise ValueError("torque_curve needs speeds >= 0 and torques > 0")
        return pts


class Control(StrictModel):
    mode: Literal["speed", "torque", "fixed_speed"] = "speed"
    kp: GainP | None = Field(default=None, ge=0, description="proportional gain [N*m per rad/s]")
    ki: GainI | None = Field(default=None, ge=0, description="integral gain [N*m per rad]")


class Harmonic(StrictModel):
    order: float = Field(gt=0, le=60, description="order relative to the prime-mover shaft")
    amplitude: Torque = Field(ge=0)
    phase: Angle = 0.0


class PrimeMover(StrictModel):
    kind: Literal["electric_motor", "diesel", "turbine"]
    rated_power: Power = Field(gt=0, description="MCR power [kW]")
    rated_speed: Speed = Field(gt=0, description="MCR speed of the prime mover [rpm]")
    node: str | None = Field(default=None, description="line inertia the torque acts on; default: the first")
    max_torque: Torque | None = Field(default=None, gt=0, description="peak torque (motor: Q_motor)")
    torque_curve: list[tuple[Speed, Torque]] | None = None
    control: Control = Field(default_factory=Control)
    harmonics: list[Harmonic] = Field(default_factory=list)
    strokes: Literal[2, 4] | None = None
    direct_drive: bool = Field(default=False, description="diesel coupled directly (no elastic coupling)")

    @field_validator("torque_curve")
    @classmethod
    def _curve_ok(cls, pts: list[tuple[float, float]] | None) -> list[tuple[float, float]] | None:
        if pts is None:
            return pts
        if len(pts) < 2:
            raise ValueError("torque_curve needs at least two [speed, torque] points")
        TorqueCurve(points=pts)
        return pts


# --------------------------------------------------------------------------------------------------
# line elements


class Material(StrictModel):
    uts: Stress = Field(gt=0, description="specified minimum tensile strength sigma_B [MPa]")
    yield_strength: Stress = Field(gt=0, alias="yield", description="yield or 0.2 % proof stress [MPa]")
    G: Modulus = Field(default=80e9, gt=0, description="shear modulus [GPa]")
    density: Density = Field(default=7850.0, gt=0)
    kind: Literal["carbon", "alloy", "stainless"] = "carbon"

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    @model_validator(mode="after")
    def _yield_below_uts(self) -> Material:
        if self.yield_strength > self.uts:
            raise ValueError("yield must not exceed uts")
        return self


class RelativeDamping(StrictModel):
    """Relative damping of a spring: exactly one of c, loss_factor, psi, dynamic_magnifier."""

    c: Damping | None = Field(default=None, ge=0)
    loss_factor: Number | None = Field(default=None, ge=0, le=2)
    psi: Number | None = Field(default=None, ge=0, le=10, description="relative damping (energy ratio)")
    dynamic_magnifier: Number | None = Field(default=None, gt=0)

    @model_validator(mode="after")
    def _one(self) -> RelativeDamping:
        given = [n for n in ("c", "loss_factor", "psi", "dynamic_magnifier") if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of c, loss_factor, psi, dynamic_magnifier")
        return self


class InertiaElement(StrictModel):
    name: str = Field(min_length=1)
    J: Inertia = Field(gt=0, description="mass moment of inertia [kg*m^2]")
    damping: Damping = Field(default=0.0, ge=0, description="absolute damping to ground [N*m*s/rad]")


class ShaftElement(StrictModel):
    name: str = Field(min_length=1)
    length: Length | None = Field(default=None, gt=0)
    d: Length | None = Field(default=None, gt=0, description="outer diameter [m]")
    d_i: Length = Field(default=0.0, ge=0, description="bore diameter [m]")
    k: Stiffness | None = Field(default=None, gt=0, description="torsional stiffness; default G*Ip/L")
    J: Inertia | None = Field(default=None, ge=0, description="shaft inertia, lumped half to each end")
    material: Material | None = None
    section: Literal["intermediate", "thrust", "propeller", "stern_tube", "other"] = "intermediate"
    ck: Number | None = Field(default=None, gt=0, le=1, description="UR M68 C_K stress-concentration factor")
    alpha_t: Number = Field(default=1.0, ge=1, description="UR I3 torsional notch factor of the section")
    damping: RelativeDamping | None = None

    @model_validator(mode="after")
    def _geometry(self) -> ShaftElement:
        if self.k is None and (self.length is None or self.d is None):
            raise ValueError("a shaft needs either k or both length and d")
        if self.d is not None and self.d_i >= self.d:
            raise ValueError(f"d_i ({self.d_i:g} m) must be smaller than d ({self.d:g} m)")
        return self


class CouplingElement(StrictModel):
    name: str = Field(min_length=1)
    k: Stiffness = Field(gt=0, description="dynamic torsional stiffness")
    damping: RelativeDamping | None = None
    T_KN: Torque | None = Field(default=None, gt=0, description="nominal torque rating")
    T_Kmax: Torque | None = Field(default=None, gt=0, description="maximum torque for one cycle T_Kmax(N=1)")
    T_Kmax1: Torque | None = Field(default=None, gt=0, description="maximum torque at 5e4 cycles")
    T_KV: Torque | None = Field(default=None, gt=0, description="permissible vibratory torque at 1e6 cycles")
    delta_T_Kmax: Torque | None = Field(default=None, gt=0, description="torque range at 5e4 cycles")
    J_in: Inertia = Field(default=0.0, ge=0, description="inertia of the input half")
    J_out: Inertia = Field(default=0.0, ge=0, description="inertia of the output half")


class ClutchElement(StrictModel):
    name: str = Field(min_length=1)
    k: Stiffness = Field(gt=0)
    static_friction_torque: Torque = Field(gt=0)
    damping: RelativeDamping | None = None


class GearElement(StrictModel):
    name: str = Field(min_length=1)
    ratio: float = Field(gt=0, le=100, description="input speed / output speed")
    J_in: Inertia = Field(default=0.0, ge=0, description="pinion-side inertia")
    J_out: Inertia = Field(default=0.0, ge=0, description="wheel-side inertia")
    rated_torque: Torque | None = Field(default=None, gt=0, description="output-side rating (maker)")


class Inclination(StrictModel):
    mode: Literal["fixed", "dynamic"] = "fixed"
    k_beta: Stiffness | None = Field(default=None, gt=0, description="bending stiffness seen by beta")
    J_beta: Inertia | None = Field(default=None, gt=0, description="tilt inertia about the joint centre")
    c_beta: Damping = Field(default=0.0, ge=0)

    @model_validator(mode="after")
    def _dynamic_needs(self) -> Inclination:
        if self.mode == "dynamic" and (self.k_beta is None or self.J_beta is None):
            raise ValueError("a dynamic inclination needs k_beta and J_beta")
        return self


class CardanElement(StrictModel):
    name: str = Field(min_length=1)
    beta: Angle = Field(gt=0, description="design inclination beta0 [deg]; overridden by analysis.inclinations")
    yokes_J: tuple[Inertia, Inertia] = Field(description="[input yoke, output yoke] inertias")
    spider_I: tuple[Inertia, Inertia, Inertia] = Field(
        description="spider principal inertias [about arm in input yoke, about arm in output yoke, about normal]"
    )
    T_rated: Torque | None = Field(default=None, gt=0, description="maker's rated torque")
    T_peak: Torque | None = Field(default=None, gt=0, description="maker's peak torque rating")
    yoke_phase: Literal["in_phase", "crossed"] | float = Field(
        default="in_phase",
        description="second joint of a pair: intermediate-shaft yokes in one plane, crossed, or an angle [deg]",
    )
    arrangement: Literal["Z", "W"] = "Z"
    inclination: Inclination = Field(default_factory=Inclination)

    @field_validator("beta")
    @classmethod
    def _beta_range(cls, b: float) -> float:
        if b >= math.radians(45.0):
            raise ValueError(f"beta must be below 45 deg (got {math.degrees(b):.4g} deg)")
        return b

    @field_validator("yokes_J", "spider_I")
    @classmethod
    def _nonneg(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        if any(x < 0 for x in v):
            raise ValueError("inertias must be >= 0")
        return v


ELEMENT_KINDS = {
    "inertia": InertiaElement,
    "shaft": ShaftElement,
    "coupling": CouplingElement,
    "clutch": ClutchElement,
    "gear": GearElement,
    "cardan": CardanElement,
}


class LineItem(StrictModel):
    """One line element; exactly one key is given."""

    inertia: InertiaElement | None = None
    shaft: ShaftElement | None = None
    coupling: CouplingElement | None = None
    clutch: ClutchElement | None = None
    gear: GearElement | None = None
    cardan: CardanElement | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> LineItem:
        given = [k for k in ELEMENT_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "each line item is one mapping with exactly one of: " + ", ".join(ELEMENT_KINDS)
                + (f" (got {', '.join(given)})" if given else "")
            )
        return self

    @property
    def kind(self) -> str:
        return next(k for k in ELEMENT_KINDS if getattr(self, k) is not None)

    @property
    def element(self) -> BaseModel:
        return getattr(self, self.kind)


# --------------------------------------------------------------------------------------------------
# damping, operation, analysis


class ModalDamping(StrictModel):
    zeta: float = Field(gt=0, lt=1, description="modal damping ratio for every elastic mode")


class RayleighDamping(StrictModel):
    zeta: tuple[float, float] = Field(description="damping ratios at the two frequencies")
    frequencies: tuple[float, float] = Field(description="the two frequencies [Hz]")


class DampingSpec(StrictModel):
    """Global damping added to the element dampers. Relative damping given as a loss factor, psi or
    dynamic magnifier is converted to viscous at ``reference_frequency`` (default: the first elastic mode)."""

    modal: ModalDamping | None = None
    rayleigh: RayleighDamping | None = None
    reference_frequency: float | None = Field(default=None, gt=0, description="[Hz]")

    @model_validator(mode="after")
    def _not_both(self) -> DampingSpec:
        if self.modal is not None and self.rayleigh is not None:
            raise ValueError("give modal or rayleigh damping, not both")
        return self


class Operation(StrictModel):
    speed_min: Speed = Field(gt=0, description="lowest continuous propeller-shaft speed [rpm]")
    speed_max: Speed | None = Field(default=None, gt=0, description="highest; default MCR")
    mcr_speed: Speed | None = Field(default=None, gt=0, description="propeller speed at MCR; default from gear")
    bollard_speed: Speed | None = Field(default=None, gt=0)
    reference: Literal["propeller", "prime_mover"] = Field(
        default="propeller", description="which shaft the speeds of operation and analysis refer to"
    )

    @model_validator(mode="after")
    def _range(self) -> Operation:
        if self.speed_max is not None and self.speed_min >= self.speed_max:
            raise ValueError("speed_min must be below speed_max")
        return self


class SpeedGrid(StrictModel):
    start: Speed | None = Field(default=None, alias="from", gt=0)
    stop: str | float | None = Field(default=None, alias="to", description="rpm or a percentage of MCR")
    step: Speed = Field(default=10 * 2 * math.pi / 60, gt=0)

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class IceBending(StrictModel):
    enabled: bool = True
    scale: float = Field(default=1.0, ge=0, le=10)
    radius_fraction: float = Field(default=0.35, gt=0, lt=0.5, description="load radius / D")


class Analysis(StrictModel):
    cases: Literal["all"] | list[Literal[1, 2, 3, 4]] = "all"
    speeds: SpeedGrid = Field(default_factory=SpeedGrid)
    phase_step: Angle = Field(default=math.radians(1.0), gt=0)
    inclinations: list[Angle] | None = None
    dt: Literal["auto"] | Time = "auto"
    steps_per_pulse: int = Field(default=50, ge=10)
    steps_per_period: int = Field(default=20, ge=8, description="per period of the highest retained mode")
    max_frequency: float | None = Field(default=None, gt=0, description="highest mode retained [Hz]")
    coupling_tol: float = Field(default=1e-9, gt=0, lt=1e-2)
    coupling: Literal["staggered", "monolithic"] = "staggered"
    settle_revolutions: float = Field(default=20.0, ge=1)
    tail_revolutions: float = Field(default=1.0, ge=0)
    executor: Literal["serial", "processes", "dask"] = "processes"
    ice_bending: IceBending = Field(default_factory=IceBending)

    @field_validator("inclinations")
    @classmethod
    def _incl(cls, v: list[float] | None) -> list[float] | None:
        if v is None:
            return v
        if not v:
            raise ValueError("inclinations must list at least one angle")
        for b in v:
            if not 0 <= b < math.radians(45):
                raise ValueError("every inclination must be in [0, 45) deg")
        return v


class Spec(StrictModel):
    schema_: Literal[1] = Field(alias="schema")
    vessel: Vessel
    propeller: Propeller
    prime_mover: PrimeMover
    line: list[LineItem] = Field(min_length=2)
    damping: DampingSpec = Field(default_factory=DampingSpec)
    operation: Operation
    analysis: Analysis = Field(default_factory=Analysis)

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    @model_validator(mode="after")
    def _cross_checks(self) -> Spec:
        names = [item.element.name for item in self.line]  # type: ignore[attr-defined]
        seen: set[str] = set()
        for n in names:
            if n in seen:
                raise ValueError(f"line element name {n!r} is used twice; names must be unique")
            seen.add(n)
        inertia_names = {item.inertia.name for item in self.line if item.inertia is not None}
        if self.propeller.node not in inertia_names:
            raise ValueError(
                f"propeller.node {self.propeller.node!r} is not the name of an inertia in line"
            )
        if self.prime_mover.node is not None and self.prime_mover.node not in inertia_names:
            raise ValueError(f"prime_mover.node {self.prime_mover.node!r} is not an inertia in line")
        return self

    # convenience accessors used by later stages -------------------------------------------------
    def elements(self) -> list[tuple[str, BaseModel]]:
        """(kind, element) in line order."""
        return [(item.kind, item.element) for item in self.line]
