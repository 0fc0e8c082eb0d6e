"""The juggler's hardware as one frozen value: springs, tabs, plates, pulleys, tendon.

``RobotSpec`` composes the kinematics' ``JugglerParams`` (plate circumradius
``d``, rest and shortest actuator length, pulley radius ``r_p``, spring
stiffness) with what the kinematics does not need but a lab does: the
springs' double-layer spec and mounting tabs, the acrylic plates, the force
sensor, the motor mount, the pulley and the tendon.  All lengths in mm.

Layout (robot frame, z up, the bottom plate's top face at z = 0): spring
``i`` stands at angle ``120° · i`` on the circle of radius ``d`` (leg 1 on
+x, as in ``kinematics``), rotated by the same angle so the three legs are
identical; its axis is the tendon's line.  Each motor hangs under the
bottom plate on a bracket beyond the spring's footprint, shaft horizontal
and pointing at the plate centre; the pulley's top tangent sits on the
spring's axis, so the tendon drops straight through the bottom plate onto
the spool.  The tendon is knotted over a washer on the top plate.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecError
from ..pattern.double import DoubleSpec
from ..pattern.mount_tabs import MountTabs
from ..pattern.presets import preset
from ..validate import number
from .params import JugglerParams

N_LEGS = 3


MIN_FEATURE = 0.1      # mm: the smallest hole, wall or clearance a laser or a printer makes
MAX_SIZE = 1000.0      # mm: a bench-top robot
MASSES = {"mass": (0.01, 1000.0, "g"), "density": (0.1, 30.0, "g/cm^3"), "mass_per_metre": (0.001, 1000.0, "g/m")}


def _positive(obj: Any, prefix: str, *names: str, zero_ok: tuple[str, ...] = ()) -> None:
    """Validate (and coerce to float) the sizes of a frozen dataclass: each in [0.1, 1000] mm (or a
    mass or density in its own range); a ``zero_ok`` field may also be exactly 0."""
    for name in names:
        v = getattr(obj, name)
        lo, hi, unit = MASSES.get(name, (MIN_FEATURE, MAX_SIZE, "mm"))
        key, default = f"{prefix}.{name}", getattr(type(obj), name)
        if name in zero_ok and not isinstance(v, bool) and v == 0:
            object.__setattr__(obj, name, 0.0)
            continue
        object.__setattr__(obj, name, number(v, key, lo, hi, unit=unit, example=default))


@dataclass(frozen=True)
class PlateSpec:
    """Laser-cut acrylic plates (mm)."""

    thickness: float = 3.0          # acrylic sheet
    edge_margin: float = 4.0        # plate edge beyond the spring footprint and the motor holes
    slot_clearance: float = 0.3     # added to a slot's length and width
    tendon_hole: float = 2.5        # diameter of the tendon hole on each spring axis
    min_web: float = 1.5            # narrowest acrylic left between two cuts
    kerf: float = 0.0               # laser kerf; cuts offset by kerf / 2 (holes shrink, outline grows)

    def __post_init__(self) -> None:
        _positive(self, "plate", "thickness", "edge_margin", "tendon_hole", "min_web")
        _positive(self, "plate", "slot_clearance", "kerf", zero_ok=("slot_clearance", "kerf"))
        if self.thickness > 20:
            raise SpecError("plate.thickness", f"= {self.thickness:g} mm is not a laser-cut sheet",
                            "plate.thickness = 3")
        if self.kerf > 1.0:
            raise SpecError("plate.kerf", f"= {self.kerf:g} mm; a laser kerf is about 0.1-0.3 mm",
                            "plate.kerf = 0.15")


@dataclass(frozen=True)
class SensorSpec:
    """The contact force sensor on the top plate (a round force-sensing resistor by default,
    about the size of an Interlink FSR 402): an engraved locating outline and a wire hole."""

    diameter: float = 18.3
    wire_hole: float = 3.0
    thickness: float = 0.5          # for the preview only
    mass: float = 1.0               # g, for the bill of materials

    def __post_init__(self) -> None:
        _positive(self, "sensor", "diameter", "wire_hole", "thickness", "mass")


@dataclass(frozen=True)
class MotorMount:
    """Bolt pattern of one motor bracket under the bottom plate (mm).

    ``holes`` (2 or 4) clearance holes of ``hole_diameter``: 2 holes ``spacing``
    apart across the radial line, or a ``spacing`` x ``pitch`` rectangle (pitch
    along the radial line); centred ``offset`` beyond the spring axis, radially
    outward.  ``head_diameter`` is the screw head's, kept off the spring.
    """

    holes: int = 4
    hole_diameter: float = 3.4      # M3 clearance
    spacing: float = 16.0
    pitch: float = 8.0
    offset: float = 28.0
    head_diameter: float = 5.5      # M3 socket head
    screw: str = "M3x8 socket head"

    def __post_init__(self) -> None:
        if self.holes not in (2, 4) or isinstance(self.holes, bool):
            raise SpecError("motor.holes", f"= {self.holes!r}; the bracket pattern has 2 or 4 holes",
                            "motor.holes = 4")
        _positive(self, "motor", "hole_diameter", "spacing", "pitch", "offset", "head_diameter")
        if self.head_diameter < self.hole_diameter:
            raise SpecError("motor.head_diameter", f"= {self.head_diameter:g} mm is smaller than the hole "
                            f"{self.hole_diameter:g} mm", f"motor.head_diameter >= {self.hole_diameter:g}")

    def local_holes(self) -> np.ndarray:
        """Hole centres in the spring's frame (x radially outward), (k, 2) mm."""
        ys = (-self.spacing / 2.0, self.spacing / 2.0)
        xs = (self.offset,) if self.holes == 2 else (self.offset - self.pitch / 2.0, self.offset + self.pitch / 2.0)
        return np.asarray([(x, y) for x in xs for y in ys])


@dataclass(frozen=True)
class PulleySpec:
    """A 3D-printed tendon spool; its winding radius is ``JugglerParams.pulley_radius``."""

    width: float = 8.0              # winding width between the flanges
    flange_height: float = 4.0      # flange radius beyond the winding radius
    flange_thickness: float = 1.6
    bore: float = 6.2               # shaft bore diameter (6 mm shaft + print clearance)
    hub_diameter: float = 16.0
    hub_length: float = 8.0         # beyond the rear flange, carries the set screw
    set_screw_hole: float = 2.5     # M3 tap drill, radial through the hub
    anchor_hole: float = 1.5        # tendon anchor: a chordal hole through the spool core
    segments: int = 128             # facets per circle
    density: float = 1.24           # g/cm^3, PLA
    set_screw: str = "M3x4 set screw"

    def __post_init__(self) -> None:
        _positive(self, "pulley", "width", "flange_height", "flange_thickness", "bore", "hub_diameter",
                  "hub_length", "set_screw_hole", "anchor_hole", "density")
        if isinstance(self.segments, bool) or not isinstance(self.segments, int) or not 16 <= self.segments <= 1024:
            raise SpecError("pulley.segments", f"= {self.segments!r} must be a whole number in [16, 1024]",
                            "pulley.segments = 128")
        if self.hub_diameter < self.bore + 2 * self.set_screw_hole:
            raise SpecError("pulley.hub_diameter", f"= {self.hub_diameter:g} mm leaves too little wall round "
                            f"the {self.bore:g} mm bore for the set screw",
                            f"pulley.hub_diameter >= {self.bore + 2 * self.set_screw_hole:g}")
        if self.hub_length < self.set_screw_hole + 2.0:
            raise SpecError("pulley.hub_length", f"= {self.hub_length:g} mm cannot hold a "
                            f"{self.set_screw_hole:g} mm set-screw hole", f"pulley.hub_length >= "
                            f"{self.set_screw_hole + 2:g}")

    def check_radius(self, radius: float) -> None:
        """The winding radius must leave a wall round the bore and room for the anchor hole."""
        need = self.bore / 2.0 + self.anchor_hole + 2.0      # bore, 1 mm wall, hole, 1 mm wall
        if radius < need:
            raise SpecError("pulley_radius", f"= {radius:g} mm leaves no room for the {self.bore:g} mm bore "
                            f"and the {self.anchor_hole:g} mm anchor hole", f"pulley_radius >= {need:g}")

    def anchor_offset(self, radius: float) -> float:
        """Distance of the anchor hole's line from the axis: midway in the core's wall."""
        return 0.5 * (self.bore / 2.0 + radius)


@dataclass(frozen=True)
class TendonSpec:
    """The tendon: braided UHMWPE line (about 0.5 mm, breaking load well above the motor's pull)."""

    diameter: float = 0.5
    material: str = "braided UHMWPE (Dyneema) line, 0.5 mm"
    knot_allowance: float = 60.0    # mm per leg for the top knot and the spool anchor
    mass_per_metre: float = 0.2     # g/m

    def __post_init__(self) -> None:
        _positive(self, "tendon", "diameter", "knot_allowance", "mass_per_metre")


def _juggler_spring() -> DoubleSpec:
    spring = preset("juggler")
    assert isinstance(spring, DoubleSpec)
    return spring


@dataclass(frozen=True)
class RobotSpec:
    """Everything needed to build the juggler (see module doc for the layout)."""

    params: JugglerParams = field(default_factory=JugglerParams)
    spring: DoubleSpec = field(default_factory=_juggler_spring)
    tabs: MountTabs = field(default_factory=MountTabs)
    plate: PlateSpec = field(default_factory=PlateSpec)
    sensor: SensorSpec = field(default_factory=SensorSpec)
    motor: MotorMount = field(default_factory=MotorMount)
    pulley: PulleySpec = field(default_factory=PulleySpec)
    tendon: TendonSpec = field(default_factory=TendonSpec)
    motor_torque: float | None = None    # N·m; if given, l_min follows from the torque limit

    def __post_init__(self) -> None:
        if not isinstance(self.spring, DoubleSpec):
            raise SpecError("spring", "the juggler's springs are double-layer ([outer] and [inner])",
                            "spring = preset juggler")
        if self.motor_torque is not None:
            tau = self.motor_torque
            if isinstance(tau, bool) or not isinstance(tau, (int, float)) or not math.isfinite(tau) or tau <= 0:
                raise SpecError("motor_torque", f"= {tau!r} must be a positive number of N·m", "motor_torque = 0.2277")
            params = JugglerParams.from_torque_limit(
                self.motor_torque, **{k: getattr(self.params, k) for k in
                                      ("d", "l_max", "pulley_radius", "spring_stiffness")})
            object.__setattr__(self, "params", params)
        self.pulley.check_radius(self.params.pulley_radius)

    # -- layout ------------------------------------------------------------
    @property
    def d(self) -> float:
        return self.params.d

    def leg_angles(self) -> np.ndarray:
        """Angle of each spring about the plate centre (degrees)."""
        return 360.0 / N_LEGS * np.arange(N_LEGS)

    def leg_positions(self) -> np.ndarray:
        """(3, 2) spring axes on the plates (mm)."""
        a = np.radians(self.leg_angles())
        return self.d * np.column_stack([np.cos(a), np.sin(a)])

    def layer_tabs(self) -> dict[str, MountTabs]:
        """Tabs of each layer: the inner layer's sit on the panels between the outer's,
        so their slots (0.9 mm apart radially otherwise) never merge."""
        n = self.spring.outer.n_sides
        shift = max(1, math.floor(n / (2 * self.tabs.count) + 0.5)) if self.tabs.count < n else 0
        return {"outer": self.tabs,
                "inner": dataclasses.replace(self.tabs, first_panel=(self.tabs.first_panel + shift) % n)}

    @property
    def spring_outer_radius(self) -> float:
        """Footprint radius of one spring: the outer layer's fin tips plus half a sheet."""
        return max(s.geometry.outer_radius + s.thickness / 2.0 for s in self.spring.parts().values())

    @property
    def spring_length(self) -> float:
        return self.spring.outer.geometry.rest_length

    def replace(self, **changes: Any) -> RobotSpec:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return {
            "params": dataclasses.asdict(self.params),
            "spring": self.spring.to_dict(),
            "tabs": dataclasses.asdict(self.tabs),
            "plate": dataclasses.asdict(self.plate),
            "sensor": dataclasses.asdict(self.sensor),
            "motor": dataclasses.asdict(self.motor),
            "pulley": dataclasses.asdict(self.pulley),
            "tendon": dataclasses.asdict(self.tendon),
            "motor_torque": self.motor_torque,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RobotSpec:
        """From TOML-shaped tables: [params] [spring.outer] [spring.inner] [tabs] [plate] [sensor]
        [motor] [pulley] [tendon] and a top-level ``motor_torque``; every table is optional."""
        tables = {"params": JugglerParams, "tabs": MountTabs, "plate": PlateSpec, "sensor": SensorSpec,
                  "motor": MotorMount, "pulley": PulleySpec, "tendon": TendonSpec}
        kwargs: dict[str, Any] = {}
        for key, value in data.items():
            if key in tables:
                if not isinstance(value, dict):
                    raise SpecError(key, "must be a table", f"[{key}]")
                names = {f.name for f in dataclasses.fields(tables[key])}
                bad = [k for k in value if k not in names]
                if bad:
                    raise SpecError(f"{key}.{bad[0]}", "unknown key", "one of " + ", ".join(sorted(names)))
                kwargs[key] = tables[key](**value)
            elif key == "spring":
                kwargs["spring"] = DoubleSpec.from_dict(value)
            elif key == "motor_torque":
                kwargs["motor_torque"] = value
            else:
                raise SpecError(key, "unknown robot spec table",
                                "one of " + ", ".join(sorted([*tables, "spring", "motor_torque"])))
        return cls(**kwargs)
