"""The two user file kinds as pydantic models: attribute names are the YAML keys.

Field constraints here are the single-field checks (ranges, types, unknown
keys).  Checks that relate fields or files (names that must exist, sums, orbit
sanity) live in :mod:`swarmsched.scenario.checks`, so that a file reports all
its problems at once.  Units are in the key names.
"""
from __future__ import annotations

from datetime import datetime, timedelta
from typing import Annotated, Any, Literal, Optional

from pydantic import (
    AwareDatetime,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationInfo,
    WithJsonSchema,
    field_validator,
)

from swarmsched.scenario.numbers import check_magnitude, refuse_bool
from swarmsched.scenario.orbit_spec import EARTH_RADIUS_KM

#: Attitude profile names understood by ``swarmsched.power.attitude``.
ATTITUDE_PROFILES = ("sun", "ram", "nadir", "zenith", "gs-track", "psi-cone", "phi-cone",
                     "sci", "ognc", "tumble", "none")

Attitude = Literal["sun", "ram", "nadir", "zenith", "gs-track", "psi-cone", "phi-cone",
                   "sci", "ognc", "tumble", "none"]
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3, description="body-frame vector [x, y, z] (normalised on use)")]
Fraction01 = Annotated[float, Field(gt=0.0, le=1.0)]
Name = Annotated[str, Field(min_length=1)]
#: A gain, loss or ratio in decibels: |x| <= 100 dB keeps 10**(x/10) a finite, meaningful factor.
Decibel = Annotated[float, Field(ge=-100.0, le=100.0)]
#: An orbit angle in degrees, in [0, 360) as TLEs and sgp4 take it.
AngleDeg = Annotated[float, Field(ge=0.0, lt=360.0)]
#: A temperature in degrees Celsius, above absolute zero.
Celsius = Annotated[float, Field(ge=-273.15, le=1000.0)]


class _Strict(BaseModel):
    # Every number is finite (no .nan/.inf), never a boolean, and of a magnitude the
    # arithmetic downstream can carry (swarmsched.scenario.numbers): for all fields at once.
    model_config = ConfigDict(extra="forbid", validate_default=False, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _no_bool_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        return refuse_bool(value, cls.model_fields[info.field_name].annotation)

    @field_validator("*", mode="after")
    @classmethod
    def _bounded_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        return check_magnitude(value)


# --------------------------------------------------------------------------- model file
class Component(_Strict):
    name: Name
    power_w: float = Field(ge=0.0, le=1e5, description="power drawn while on [W]")
    voltage_v: Optional[float] = Field(None, gt=0.0, le=1e4, description="voltage line [V]")
    radio: Optional[str] = Field(None, description="name of the radio this component is the transmitter of")
    source: Optional[str] = None


class Science(_Strict):
    """What a mode measures: its own data rate and the value of each bit (mission utility)."""

    rate_bps: float = Field(ge=0.0, le=1e11, description="data produced while measuring [bit/s]")
    value_per_bit: float = Field(1.0, ge=0.0, le=1e6, description="utility weight of one bit of this mode's data [-]")
    when: Literal["always", "dayside", "target"] = Field(
        "always", description="when the mode measures: always, in sunlight only (dayside), or over a target zone")
    source: Optional[str] = None


class Mode(_Strict):
    name: Name
    components: list[str] = Field(description="names of the components that are on in this mode")
    attitude: Attitude = Field(description="attitude profile flown in this mode")
    attitude_options: dict[str, Any] = Field(default_factory=dict, description="profile parameters, e.g. {psi_deg: 30}")
    collects: bool = Field(False, description="science data collection allowed in this mode")
    processes: bool = Field(False, description="on-board processing allowed in this mode")
    science: Optional[Science] = Field(None, description="the mode's own science rate and value (overrides data.collection_rate_bps)")
    source: Optional[str] = None


class Segment(_Strict):
    mode: Name
    duty_pct: float = Field(ge=0.0, le=100.0, description="share of the orbit [%]")
    attitude: Optional[Attitude] = Field(None, description="overrides the mode's attitude profile in this segment")
    attitude_options: Optional[dict[str, Any]] = Field(None, description="overrides the mode's attitude_options in this segment")
    source: Optional[str] = None


class Timeline(_Strict):
    name: Name
    segments: list[Segment] = Field(min_length=1, description="ordered (mode, duty_pct) segments; duties sum to 100")
    source: Optional[str] = None


class DragFace(_Strict):
    """A flat face of the outer shape: it meets the flow when its outward normal faces ram."""

    name: Name
    normal_body: Vec3 = Field(description="outward normal in the body frame")
    area_m2: float = Field(gt=0.0, le=1e4, description="face area [m^2]")
    source: Optional[str] = None


class Drag(_Strict):
    """Drag geometry of seed 000 Sec. VI: B = C_D A / m (Eq. 21)."""

    drag_coefficient: float = Field(gt=0.0, le=10.0, description="C_D [-]")
    mass_kg: float = Field(gt=0.0, le=1e6, description="spacecraft mass [kg]")
    faces: list[DragFace] = Field(min_length=1, description="outer faces; a thin plate is two faces (front and back)")
    source: Optional[str] = None


class GroupShare(_Strict):
    """At least ``min_per_day`` orbits per satellite and day fly a timeline of the group."""

    group: Name
    min_per_day: float = Field(ge=0.0, le=1440.0)


class GroupRun(_Strict):
    """At most ``max_consecutive`` consecutive orbits of a satellite fly the group."""

    group: Name
    max_consecutive: int = Field(ge=1, le=1_000_000)


class SwarmPair(_Strict):
    """Every orbit of the window, at least one satellite flies ``low`` and one flies ``high``
    (a differential-drag manoeuvre, seed 000 Sec. VI)."""

    low: Name = Field(description="group of low-drag timelines")
    high: Name = Field(description="group of high-drag timelines")
    from_orbit: int = Field(0, ge=0, le=1_000_000, description="first orbit of the manoeuvre (0 = the first)")
    orbits: Optional[int] = Field(None, ge=1, le=1_000_000, description="length of the manoeuvre [orbits]; None = to the end")
    min_delta_b_pct: float = Field(0.0, ge=0.0, le=1e4, description="required dB (Eq. 21) of every (high, low) pair [%]")


class MissionRules(_Strict):
    """ConOps rules for the timeline planner (``swarmsched conops``)."""

    groups: dict[str, list[str]] = Field(default_factory=dict, description="group name -> timeline names")
    min_share: list[GroupShare] = Field(default_factory=list)
    max_run: list[GroupRun] = Field(default_factory=list)
    swarm_pairs: list[SwarmPair] = Field(default_factory=list)
    source: Optional[str] = None


class BodyFrame(_Strict):
    instrument_axis: Vec3 = Field(description="science instrument boresight (anti-flow side)")
    array_normal: Vec3 = Field(description="outward normal of the main solar array")
    gnss_axis: Optional[Vec3] = Field(None, description="GNSS patch antenna boresight")
    source: Optional[str] = None


class Panel(_Strict):
    name: Name
    normal_body: Vec3 = Field(description="outward normal in the body frame")
    cells: Optional[int] = Field(None, gt=0, le=10_000_000, description="number of cells (power = cells * cell_peak_power_w)")
    area_m2: Optional[float] = Field(None, gt=0.0, le=1e4, description="active cell area [m^2] (power = cell_efficiency * area_m2 * irradiance_w_m2)")
    kind: Literal["wing", "body"] = "body"
    source: Optional[str] = None


class ReferenceArray(_Strict):
    """STK reference array of seed 000 Table 2, for the Eq. 4 scaling."""

    cell_peak_power_w: float = Field(gt=0.0, le=1e4)
    cell_efficiency: Fraction01
    wing_cells: int = Field(ge=0, le=10_000_000)
    body_cells: int = Field(ge=0, le=10_000_000)
    wing_panels: int = Field(ge=0, le=100_000)
    body_panels: int = Field(ge=0, le=100_000)
    source: Optional[str] = None


class SolarArray(_Strict):
    cell_peak_power_w: Optional[float] = Field(None, gt=0.0, le=1e4, description="cell power at normal incidence, reference temperature, BOL [W]")
    cell_efficiency: Fraction01
    irradiance_w_m2: float = Field(1366.0, gt=0.0, le=1e4, description="solar irradiance for area-based panels [W/m^2]")
    temperature_coefficient_per_c: float = Field(0.0, ge=-1.0, le=1.0, description="fractional power change per deg C [1/C]")
    reference_temperature_c: Celsius = 28.0
    cell_temperature_c: Celsius = 28.0
    degradation_per_year: float = Field(0.0, ge=0.0, lt=1.0, description="fractional power loss per year")
    panels: list[Panel] = Field(min_length=1)
    reference: Optional[ReferenceArray] = None
    source: Optional[str] = None


class Battery(_Strict):
    capacity_wh: float = Field(gt=0.0, le=1e7, description="usable capacity at BOL [Wh]")
    min_soc: float = Field(ge=0.0, lt=1.0, description="lowest allowed state of charge [fraction]")
    initial_soc: float = Field(1.0, gt=0.0, le=1.0, description="state of charge at start [fraction]")
    charge_efficiency: Fraction01 = 1.0
    discharge_efficiency: Fraction01 = 1.0
    degradation_per_year: float = Field(0.0, ge=0.0, lt=1.0, description="fractional capacity loss per year")
    source: Optional[str] = None


class Radio(_Strict):
    name: Name
    band: Optional[str] = None
    frequency_hz: float = Field(gt=0.0, le=1e13)
    transmitter: Name = Field(description="component drawn while transmitting")
    boresight_body: Optional[Vec3] = None
    rates_bps: list[Annotated[float, Field(gt=0.0)]] = Field(min_length=1, description="discrete rate set [bit/s]")
    rf_power_w: Optional[float] = Field(None, gt=0.0, le=1e5)
    antenna_gain_dbi: Optional[Decibel] = None
    line_loss_db: Optional[float] = Field(None, ge=0.0, le=100.0)
    required_ebn0_db: Optional[Decibel] = None
    setup_energy_j: float = Field(0.0, ge=0.0, le=1e9, description="energy to start a pass [J]")
    setup_time_s: float = Field(0.0, ge=0.0, le=3600.0,
                                description="time at the start of a used pass that carries no data: warm-up, slew, lock [s]")
    min_pass_s: float = Field(0.0, ge=0.0, le=86400.0,
                              description="passes with less time in view are not worth keying the radio for [s]")
    f_dr: float = Field(1.0, gt=0.0, le=1e3, description="data-rate factor: scales rate and transmit power together (seed 002 Sec. V)")
    source: Optional[str] = None

    @property
    def max_rate_bps(self) -> float:
        return max(self.rates_bps)


class DataSystem(_Strict):
    collection_rate_bps: float = Field(0.0, ge=0.0, le=1e11)
    processing_rate_bps: float = Field(0.0, ge=0.0, le=1e11)
    processing_power_w: float = Field(0.0, ge=0.0, le=1e5)
    raw_buffer_bits: float = Field(1.0e12, gt=0.0)
    downlink_buffer_bits: float = Field(1.0e12, gt=0.0)
    source: Optional[str] = None


class SpacecraftModel(_Strict):
    """A spacecraft model file (``models/*.yaml``)."""

    name: Name
    description: Optional[str] = None
    source: Optional[str] = None
    contingency: float = Field(0.0, ge=0.0, lt=1.0, description="fraction added to every mode load")
    components: list[Component] = Field(min_length=1)
    modes: list[Mode] = Field(min_length=1)
    timelines: list[Timeline] = Field(default_factory=list)
    body_frame: BodyFrame
    solar_array: SolarArray
    battery: Battery
    radios: list[Radio] = Field(default_factory=list)
    data: DataSystem = Field(default_factory=DataSystem)
    drag: Optional[Drag] = Field(None, description="drag geometry and mass (seed 000 Sec. VI)")
    mission_rules: Optional[MissionRules] = Field(None, description="rules of the ConOps timeline planner")

    _path: Optional[str] = PrivateAttr(None)

    @property
    def path(self) -> Optional[str]:
        """The file this model was loaded from (None if built in code)."""
        return self._path

    def mode_by_name(self, name: str) -> Mode:
        return _by_name(self.modes, name, "mode")

    def component_by_name(self, name: str) -> Component:
        return _by_name(self.components, name, "component")

    def radio_by_name(self, name: str) -> Radio:
        return _by_name(self.radios, name, "radio")

    def timeline_by_name(self, name: str) -> Timeline:
        return _by_name(self.timelines, name, "timeline")

    def mode_power_w(self, name: str) -> float:
        """Load of a mode: sum of its components, times (1 + contingency) [W]."""
        mode = self.mode_by_name(name)
        return (1.0 + self.contingency) * sum(self.component_by_name(c).power_w for c in mode.components)

    def mode_radios(self, name: str) -> list[str]:
        """Radios transmitting in a mode: those whose transmitter component is on."""
        on = set(self.mode_by_name(name).components)
        return [r.name for r in self.radios if r.transmitter in on]


def _by_name(items, name, what):
    for item in items:
        if item.name == name:
            return item
    raise KeyError(f"no {what} named {name!r}; known: {', '.join(i.name for i in items)}")


# --------------------------------------------------------------------------- scenario file
class Elements(_Strict):
    """Keplerian mean elements (SGP4 mean elements, Kozai/Brouwer as sgp4init takes them)."""

    epoch_utc: AwareDatetime
    semi_major_axis_km: Optional[float] = Field(None, gt=0.0, le=1e6)
    altitude_km: Optional[float] = Field(None, gt=-6378.135, le=1e6, description="a - 6378.135 km (give this or semi_major_axis_km)")
    eccentricity: float = Field(ge=0.0, lt=1.0)
    inclination_deg: float = Field(ge=0.0, le=180.0)
    raan_deg: AngleDeg
    arg_perigee_deg: AngleDeg
    mean_anomaly_deg: AngleDeg
    bstar: float = Field(0.0, ge=-1.0, le=1.0, description="SGP4 drag term [1/earth radii]; |B*| > 1 decays any orbit within hours")
    source: Optional[str] = None

    @property
    def sma_km(self) -> float:
        """Semi-major axis [km], from whichever of the two keys is given."""
        if self.semi_major_axis_km is not None:
            return self.semi_major_axis_km
        return EARTH_RADIUS_KM + float(self.altitude_km)


class Omm(_Strict):
    """CCSDS OMM mean elements (the keys of CelesTrak's OMM JSON)."""

    model_config = ConfigDict(extra="forbid")
    OBJECT_NAME: Optional[str] = None
    OBJECT_ID: Optional[str] = None
    EPOCH: datetime
    MEAN_MOTION: float = Field(gt=0.0, le=20.0, description="[rev/day]")
    ECCENTRICITY: float = Field(ge=0.0, lt=1.0)
    INCLINATION: float = Field(ge=0.0, le=180.0, description="[deg]")
    RA_OF_ASC_NODE: AngleDeg = Field(description="[deg]")
    ARG_OF_PERICENTER: AngleDeg = Field(description="[deg]")
    MEAN_ANOMALY: AngleDeg = Field(description="[deg]")
    BSTAR: float = Field(0.0, ge=-1.0, le=1.0)
    MEAN_MOTION_DOT: float = Field(0.0, ge=-10.0, le=10.0)
    MEAN_MOTION_DDOT: float = Field(0.0, ge=-10.0, le=10.0)
    NORAD_CAT_ID: Optional[int] = Field(None, ge=0, le=999_999_999)
    EPHEMERIS_TYPE: int = Field(0, ge=0, le=9)
    CLASSIFICATION_TYPE: str = "U"
    ELEMENT_SET_NO: int = Field(999, ge=0, le=99_999)
    REV_AT_EPOCH: int = Field(0, ge=0, le=9_999_999)


class Orbit(_Strict):
    tle: Optional[list[str]] = Field(None, min_length=2, max_length=3, description="[line1, line2] or [name, line1, line2]")
    omm: Optional[Omm] = None
    elements: Optional[Elements] = None
    tle_file: Optional[Name] = Field(None, description="TLE or 3LE file, relative to this scenario file")
    omm_file: Optional[Name] = Field(None, description="CelesTrak OMM file (.json, .csv or .xml), relative to this scenario file")
    satellite: Optional[int | Name] = Field(None, description="record of tle_file / omm_file: catalogue number or object name")
    source: Optional[str] = None

    #: The file the element set was read from (tle_file / omm_file as written), once loaded.
    _from_file: Optional[str] = PrivateAttr(None)

    @property
    def from_file(self) -> Optional[str]:
        """``FILE: satellite`` the element set was read from, or None when written inline."""
        return self._from_file

    @property
    def kind(self) -> str:
        return "tle" if self.tle is not None else "omm" if self.omm is not None else "elements"

    @property
    def tle_lines(self) -> Optional[tuple[str, str]]:
        """The two element lines of a TLE orbit (name line dropped), else None."""
        if self.tle is None:
            return None
        return self.tle[-2], self.tle[-1]


class RadioOverride(_Strict):
    f_dr: Optional[float] = Field(None, gt=0.0, le=1e3)
    rates_bps: Optional[list[Annotated[float, Field(gt=0.0)]]] = Field(None, min_length=1)
    setup_energy_j: Optional[float] = Field(None, ge=0.0, le=1e6, description="energy to start a pass [J]")
    setup_time_s: Optional[float] = Field(None, ge=0.0, le=3600.0, description="dead time at the start of a used pass [s]")
    min_pass_s: Optional[float] = Field(None, ge=0.0, le=86400.0, description="shortest pass worth keying the radio [s]")


def _model_path_text(value: Any) -> Any:
    if isinstance(value, SpacecraftModel):  # already loaded (copies, re-validation)
        return value
    if not isinstance(value, str) or not value:
        raise ValueError("the path of a model file (a string), relative to this scenario file")
    return value


#: In the file: a path.  After loading: the SpacecraftModel (so dumps and copies carry it).
ModelRef = Annotated[Any, BeforeValidator(_model_path_text),
                     WithJsonSchema({"type": "string", "minLength": 1,
                                     "description": "path of the spacecraft model file, relative to this scenario file"})]


class SpacecraftEntry(_Strict):
    name: Name
    model: ModelRef
    mission_year: float = Field(0.0, ge=0.0, le=30.0, description="years since launch, for degradation")
    initial_soc: Optional[float] = Field(None, gt=0.0, le=1.0, description="overrides the model battery initial_soc")
    radio_overrides: dict[str, RadioOverride] = Field(default_factory=dict, description="per-radio overrides, e.g. {uhf: {f_dr: 4}}")
    backlog_raw_bits: Optional[float] = Field(None, ge=0.0, le=1e15,
                                              description="raw data on board at the start (fixes the start buffers) [bit]")
    backlog_processed_bits: Optional[float] = Field(None, ge=0.0, le=1e15,
                                                    description="processed data waiting for downlink at the start [bit]")
    onboard_value: float = Field(0.0, ge=0.0, le=1.0,
                                 description="utility of a processed bit left on board at the end, per downlinked bit [fraction]")
    orbit: Orbit
    source: Optional[str] = None

    _model_path: Optional[str] = PrivateAttr(None)

    @property
    def model_path(self) -> str:
        """The model path as written in the scenario file."""
        return self._model_path if self._model_path is not None else self.model  # type: ignore[return-value]

    @property
    def soc0(self) -> float:
        """Initial state of charge: the scenario override or the model's."""
        return self.initial_soc if self.initial_soc is not None else self.model.battery.initial_soc  # type: ignore[union-attr]


class GroundStation(_Strict):
    name: Name
    lat_deg: float = Field(ge=-90.0, le=90.0, description="geodetic latitude (WGS-84), north positive")
    lon_deg: float = Field(ge=-180.0, le=360.0, description="longitude, east positive")
    altitude_m: float = Field(0.0, ge=-500.0, le=9000.0, description="height above the WGS-84 ellipsoid [m]")
    min_elevation_deg: float = Field(ge=0.0, le=90.0, description="elevation mask")
    radios: list[str] = Field(default_factory=list, description="radio names this station receives")
    fixed_rate_bps: dict[str, Annotated[float, Field(gt=0.0)]] = Field(default_factory=dict, description="fixed rate per radio [bit/s]")
    rx_gain_dbi: Optional[Decibel] = None
    system_noise_temperature_k: Optional[float] = Field(None, gt=0.0, le=1e6)
    rx_gain_dbi_by_radio: dict[str, Decibel] = Field(default_factory=dict, description="per-radio receive gain, overrides rx_gain_dbi [dBi]")
    system_noise_temperature_k_by_radio: dict[str, Annotated[float, Field(gt=0.0)]] = Field(
        default_factory=dict, description="per-radio system noise temperature, overrides system_noise_temperature_k [K]")
    availability: float = Field(1.0, gt=0.0, le=1.0, description="probability a pass is usable: not lost to weather, "
                                "another mission or a fault [fraction]")
    source: Optional[str] = None

    #: ``(csv file, "row N (name)")`` of a station read from ``ground_stations_file``.
    _origin: Optional[tuple[str, str]] = PrivateAttr(None)

    @property
    def origin(self) -> Optional[tuple[str, str]]:
        """Where a CSV station was read (file, row), for messages; None for a scenario entry."""
        return self._origin

    def rx_gain_for(self, radio: str) -> Optional[float]:
        """Receive gain for a radio [dBi]: the per-radio value, else the station's."""
        return self.rx_gain_dbi_by_radio.get(radio, self.rx_gain_dbi)

    def noise_temperature_for(self, radio: str) -> Optional[float]:
        """System noise temperature for a radio [K]: the per-radio value, else the station's."""
        return self.system_noise_temperature_k_by_radio.get(radio, self.system_noise_temperature_k)


class Target(_Strict):
    name: Name
    lat_deg: float = Field(ge=-90.0, le=90.0)
    lon_deg: float = Field(ge=-180.0, le=360.0)
    radius_km: float = Field(gt=0.0, le=20_038.0, description="zone radius on the ground (great-circle) [km]")
    source: Optional[str] = None


class Scenario(_Strict):
    """A scenario file (``instances/*.yaml``)."""

    name: Name
    description: Optional[str] = None
    reference: Optional[Literal["seed-000", "seed-002"]] = Field(
        None, description="the source paper this scenario reproduces; its figures are shown beside ours")
    start_utc: AwareDatetime
    duration_s: float = Field(gt=0.0, le=3.2e9, description="horizon [s]")
    step_s: float = Field(gt=0.0, le=1e7, description="time step, at most duration_s [s]")
    shadow_model: Literal["conical", "cylindrical"] = "conical"
    spacecraft: list[SpacecraftEntry] = Field(min_length=1)
    ground_stations: list[GroundStation] = Field(default_factory=list)
    ground_stations_file: Optional[Name] = Field(
        None, description="stations CSV (name, lat_deg, lon_deg, alt_m, min_elevation_deg, radios, ...), "
                          "relative to this scenario file; its rows follow ground_stations")
    targets: list[Target] = Field(default_factory=list)
    source: Optional[str] = None

    _path: Optional[str] = PrivateAttr(None)
    _warnings: list[str] = PrivateAttr(default_factory=list)

    @property
    def path(self) -> Optional[str]:
        """The scenario file this was loaded from."""
        return self._path

    @property
    def warnings(self) -> list[str]:
        """What loading found questionable but not wrong (an element set days old), one line each."""
        return self._warnings

    @property
    def end_utc(self) -> datetime:
        return self.start_utc + timedelta(seconds=self.duration_s)

    def station_by_name(self, name: str) -> GroundStation:
        return _by_name(self.ground_stations, name, "ground station")

    def target_by_name(self, name: str) -> Target:
        return _by_name(self.targets, name, "target")

    def spacecraft_by_name(self, name: str) -> SpacecraftEntry:
        return _by_name(self.spacecraft, name, "spacecraft")


def json_schemas() -> dict[str, dict]:
    """JSON Schema of both file kinds, ``{"scenario": ..., "model": ...}``."""
    return {"scenario": Scenario.model_json_schema(), "model": SpacecraftModel.model_json_schema()}
