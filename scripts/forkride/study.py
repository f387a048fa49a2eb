"""The study: the validated ``config.yaml`` as one typed, immutable object.

The workflow validates the configuration against ``workflow/schemas/config.schema.yaml`` (which holds
every default and bound), builds one :class:`Study` from it with :meth:`Study.from_config`, and passes
its sections to the stages as rule ``params``. A section's fields are the schema's keys, with the same
names and units; a test checks the two stay the same set. Every section is a
:class:`forkride.sections.Section`, which builds it from the mapping config.yaml holds.

Only the standard library is imported here: every job builds its sections from these classes.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from forkride.sections import Section, _band

#: ``analysis.solver`` of the paper's model: periodic steady state, or the exact transient from rest
SOLVERS = ("steady_state", "from_rest")
#: ``road.model``: Eq. 16 as printed, the same pulse train from the geometry, the rolling wheel's path
ROAD_MODELS = ("eq16", "pulse", "rolling")


@dataclass(frozen=True)
class Protocol(Section):
    """``protocol``: the drop-test protocol and the plausibility thresholds of the fits."""

    PATH: typing.ClassVar[str] = "protocol"
    drop_height_m: float
    drop_height_tolerance_m: float
    mass_tolerance_rel: float
    natural_frequency_band_hz: tuple[float, ...]
    sanity_band_hz: tuple[float, ...]
    max_ci_rel: float
    max_repeat_spread_rel: float
    max_nrmse: float
    max_method_disagreement_rel: float

    def __post_init__(self):
        _band("protocol.natural_frequency_band_hz", self.natural_frequency_band_hz)
        _band("protocol.sanity_band_hz", self.sanity_band_hz)


@dataclass(frozen=True)
class Tire(Section):
    """A tire of the paper's Table 1 (``reference_tires.front`` / ``.rear``)."""

    model: str
    diameter_m: float
    mass_kg: float
    k_n_per_m: float
    c_n_s_per_m: float

    def ride_tire(self, source: str = "reference") -> dict:
        """The tire record the ride model takes (as in ``results/fits/<supplier>/<position>.json``)."""
        return {"k_n_per_m": self.k_n_per_m, "c_n_s_per_m": self.c_n_s_per_m, "mass_kg": self.mass_kg,
                "diameter_m": self.diameter_m, "model": self.model, "source": source}


@dataclass(frozen=True)
class ReferenceTires(Section):
    """``reference_tires``: the paper's Table 1, the reference row and the stand-in of an untested position."""

    PATH: typing.ClassVar[str] = "reference_tires"
    manufacturer: str
    front: Tire
    rear: Tire

    def at(self, position: str) -> Tire:
        """The reference tire at ``position`` (``"front"`` or ``"rear"``)."""
        if position not in ("front", "rear"):
            raise ValueError(f"position must be 'front' or 'rear', got {position!r}")
        return getattr(self, position)


@dataclass(frozen=True)
class Mount(Section):
    """``vehicle.mount``: body-to-axle stiffness and damping (not in the paper)."""

    k_front_n_per_m: float
    k_rear_n_per_m: float
    c_front_n_s_per_m: float
    c_rear_n_s_per_m: float


@dataclass(frozen=True)
class LoadCase(Section):
    """One entry of ``vehicle.load_cases`` (paper Table 3)."""

    label: str
    body_mass_kg: float
    cog_behind_front_axle_m: float
    pitch_inertia_kg_m2: float


#: Bounds of ``vehicle.seat`` (as the schema's): a suspension seat carrying a driver resonates near 1.5-2.5 Hz
#: with a damping ratio of about 0.2-0.5; the bounds leave room for a stiff cushion seat and an overdamped one.
SEAT_FREQUENCY_RANGE_HZ = (0.5, 10.0)
SEAT_DAMPING_RATIO_RANGE = (0.02, 2.0)


@dataclass(frozen=True)
class SeatSpec(Section):
    """``vehicle.seat``: a stated seat, a suspension carrying the driver as one base-excited degree of freedom.

    Used where no measured ride has a seat-pad channel; ``None`` (the default) keeps the seat a rigid
    point of the body, as in the paper.
    """

    PATH: typing.ClassVar[str] = "vehicle.seat"
    natural_frequency_hz: float
    damping_ratio: float
    source: str = ""  # where the values come from, e.g. "EN 13490 data sheet"

    def __post_init__(self):
        for name, (low, high), unit in (("natural_frequency_hz", SEAT_FREQUENCY_RANGE_HZ, " Hz"),
                                        ("damping_ratio", SEAT_DAMPING_RATIO_RANGE, "")):
            value = getattr(self, name)
            if not low <= value <= high:
                raise ValueError(f"The parameter 'vehicle.seat.{name}' must lie in [{low:g}, {high:g}]{unit}, "
                                 f"got {value!r}.")


@dataclass(frozen=True)
class Vehicle(Section):
    """``vehicle``: the truck (paper Table 3) and its load cases."""

    PATH: typing.ClassVar[str] = "vehicle"
    name: str
    wheelbase_m: float
    seat_behind_front_axle_m: float
    mount: Mount
    load_cases: dict[str, LoadCase]
    seat: SeatSpec | None = None  # None: the seat is a rigid point of the body (the paper's)

    def __post_init__(self):
        if not self.load_cases:
            raise ValueError("The parameter 'vehicle.load_cases' must name at least one load case.")

    @property
    def case_ids(self) -> list[str]:
        """The load-case ids, sorted (the order of every per-case output)."""
        return sorted(self.load_cases)

    @property
    def report_order(self) -> list[str]:
        """The load cases in report order: lightest body first (the paper's no-load case before the
        loaded). Mapping order is not relied on: configuration may arrive with its keys sorted."""
        return sorted(self.load_cases, key=lambda c: (self.load_cases[c].body_mass_kg, c))

    def case(self, case: str) -> LoadCase:
        """The load case ``case``, or ValueError listing the known ones."""
        if case not in self.load_cases:
            raise ValueError(f"The parameter 'vehicle.load_cases' has no load case {case!r}; "
                             f"known: {self.case_ids}.")
        return self.load_cases[case]


@dataclass(frozen=True)
class Road(Section):
    """``road``: the paper's endless periodic bar train (section 3, Eq. 16)."""

    PATH: typing.ClassVar[str] = "road"
    model: str
    harmonics: int
    bar_height_m: float
    bar_width_m: float
    bar_spacing_m: float
    speed_m_per_s: float

    def __post_init__(self):
        if self.model not in ROAD_MODELS:
            raise ValueError(f"The parameter 'road.model' must be one of {list(ROAD_MODELS)}, got {self.model!r}.")
        if not self.speed_m_per_s > 0:
            raise ValueError(f"The parameter 'road.speed_m_per_s' must be > 0 m/s, got {self.speed_m_per_s!r}.")
        if self.harmonics < 1:
            raise ValueError(f"The parameter 'road.harmonics' must be >= 1, got {self.harmonics!r}.")


@dataclass(frozen=True)
class Analysis(Section):
    """``analysis``: simulation and ISO 2631-1 evaluation of the paper's model."""

    PATH: typing.ClassVar[str] = "analysis"
    duration_s: float
    fs_hz: float
    solver: str
    comfort_band_hz: tuple[float, ...]
    peak_band_hz: tuple[float, ...]
    daily_exposure_h: float
    rigid_mount: bool

    def __post_init__(self):
        if not self.fs_hz > 0:
            raise ValueError(f"The parameter 'analysis.fs_hz' must be > 0 Hz, got {self.fs_hz!r}.")
        if not self.duration_s > 0:
            raise ValueError(f"The parameter 'analysis.duration_s' must be > 0 s, got {self.duration_s!r}.")
        if self.solver not in SOLVERS:
            raise ValueError(f"The parameter 'analysis.solver' must be one of {list(SOLVERS)}, got {self.solver!r}.")
        if self.n < 2:
            raise ValueError(f"The parameters 'analysis.duration_s' x 'analysis.fs_hz' must give >= 2 samples, "
                             f"got {self.n}.")
        _band("analysis.comfort_band_hz", self.comfort_band_hz)
        _band("analysis.peak_band_hz", self.peak_band_hz)

    @property
    def n(self) -> int:
        """Samples simulated."""
        return int(round(self.duration_s * self.fs_hz))


@dataclass(frozen=True)
class Parametric(Section):
    """``parametric``: the paper's sweeps (Figs 12-13) and the k x c map."""

    PATH: typing.ClassVar[str] = "parametric"
    stiffness_factors: tuple[float, ...]
    damping_factors: tuple[float, ...]
    map_points: int
    map_k_range_n_per_m: tuple[float, ...]
    map_c_range_n_s_per_m: tuple[float, ...]

    def __post_init__(self):
        for name in ("stiffness_factors", "damping_factors"):
            f = getattr(self, name)
            if not f or any(v <= 0 for v in f):
                raise ValueError(f"The parameter 'parametric.{name}' must be a non-empty list of numbers > 0, "
                                 f"got {list(f)!r}.")
        if self.map_points < 2:
            raise ValueError(f"The parameter 'parametric.map_points' must be an integer >= 2, got {self.map_points!r}.")
        _band("parametric.map_k_range_n_per_m", self.map_k_range_n_per_m)
        _band("parametric.map_c_range_n_s_per_m", self.map_c_range_n_s_per_m)
        if not self.map_k_range_n_per_m[0] > 0 or not self.map_c_range_n_s_per_m[0] >= 0:
            raise ValueError("The parameters 'parametric.map_k_range_n_per_m' and 'map_c_range_n_s_per_m' must "
                             f"start at k > 0 and c >= 0, got {list(self.map_k_range_n_per_m)} and "
                             f"{list(self.map_c_range_n_s_per_m)}.")


@dataclass(frozen=True)
class Track(Section):
    """``ranking.track``: the finite test track of the ranking model."""

    PATH: typing.ClassVar[str] = "ranking.track"
    bars: int
    first_bar_m: float
    spacing_m: float
    bar_height_m: float
    bar_width_m: float
    spacing_jitter_rel: float
    run_out_s: float
    geometry: str
    floor: str


@dataclass(frozen=True)
class Uncertainty(Section):
    """``ranking.uncertainty``: the relative uncertainty parts of a tire's k and c (docs/method.md formula)."""

    PATH: typing.ClassVar[str] = "ranking.uncertainty"
    transfer_k_rel: float
    transfer_c_rel: float
    single_drop_repeat_k_rel: float
    single_drop_repeat_c_rel: float
    reference_k_rel: float
    reference_c_rel: float

    def rel(self, name: str) -> float:
        """The part ``name`` (e.g. ``"transfer_k"``) as a relative value."""
        return float(getattr(self, f"{name}_rel"))


@dataclass(frozen=True)
class Ranking(Section):
    """``ranking``: the ranking model's track, speeds and Monte Carlo."""

    PATH: typing.ClassVar[str] = "ranking"
    track: Track
    speeds_m_per_s: tuple[float, ...]
    fs_hz: float
    draws: int
    seed: int
    tie_probability: float
    map_points: int
    uncertainty: Uncertainty

    def __post_init__(self):
        if not self.speeds_m_per_s:
            raise ValueError("The parameter 'ranking.speeds_m_per_s' must list at least one speed.")


@dataclass(frozen=True)
class Report(Section):
    """``report``: what the cover says."""

    PATH: typing.ClassVar[str] = "report"
    title: str
    organisation: str
    prepared_by: str


@dataclass(frozen=True)
class Study(Section):
    """The whole validated configuration, one typed section per config.yaml section."""

    raw_data: str
    truck_data: str
    strict: bool
    max_file_mb: float
    max_test_age_years: float
    protocol: Protocol
    reference_tires: ReferenceTires
    vehicle: Vehicle
    road: Road
    analysis: Analysis
    parametric: Parametric
    ranking: Ranking
    report: Report

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> "Study":
        """The study of a configuration validated by the schema (its defaults filled in)."""
        return cls.coerce(config, "")

    @property
    def max_file_bytes(self) -> int:
        """The size cap of an export, in bytes."""
        return int(self.max_file_mb * 2**20)

    def truck_folder(self, workdir: str | Path = ".") -> Path:
        """The truck folder (``truck_data``) as the workflow finds it: see :func:`resolve_data_folder`."""
        return resolve_data_folder(self.truck_data, workdir)


def resolve_data_folder(folder: str | Path, workdir: str | Path = ".") -> Path:
    """A data folder of the study (``raw_data``, ``truck_data``) as the workflow resolves it.

    The workflow runs in the study's folder (Snakemake's working directory, ``--directory``) and names
    its data folders from there (``workflow/rules/common.smk``: ``Path(STUDY.raw_data)``): a relative
    ``folder`` is taken relative to ``workdir``, an absolute one as given.
    """
    folder = Path(folder)
    return folder if folder.is_absolute() else Path(workdir) / folder
