"""Table schemas of the run database: the one source of truth (DESIGN §7).

Every file of a table has exactly the schema below, whatever the run did (zero events,
no touchdown, ...), so readers never need ``union_by_name``. Each ``*_table`` function
builds one table, in memory, from a configuration, a :class:`~finds.result.RunResult`
and the run's :class:`~finds.store.ids.RunIds`.

Conventions:

- Column names carry units where they are not obvious (``t_s``, ``touchdown_x_ft``).
  The ``runs`` table uses the configuration's engineering units (ft, kt, as in the users'
  guide); ``events`` and ``history`` keep the simulator's SI units (``finds.events``,
  ``finds.channels``).
- "Not applicable" is SQL NULL, never NaN: the simulator's NaN descriptors and samples are
  written as NULL so that ``avg``, ``min`` and friends skip them.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from datetime import UTC, datetime

import numpy as np
import pyarrow as pa

from finds.channels import ALL_CHANNELS, HISTORY_GROUPS, NAVIGATOR_CHANNELS, TRUTH_CHANNELS
from finds.config import FindsConfig, to_dict
from finds.events import DESC, DESCRIPTORS, EVENT_NAMES, Event
from finds.result import RunResult
from finds.sensors.catalog import FAILURE_TYPES, SENSOR_TYPES
from finds.store.ids import RunIds, current_code_version
from finds.units import FT, KT

# 2: runs.job_id and runs.error; the sweeps table. 3: navigator_params Tables IV-V columns
SCHEMA_VERSION = "3"

# Key configuration parameters copied into typed ``runs`` columns, so sweeps can be grouped
# without parsing config_json: (column, config group, config field, type).
RUN_PARAMETERS: tuple[tuple[str, str, str, pa.DataType], ...] = (
    ("program_dt_s", "program", "dt_s", pa.float64()),
    ("program_stop_time_s", "program", "stop_time_s", pa.float64()),
    ("aircraft_weight_lb", "aircraft", "weight_lb", pa.float64()),
    ("aircraft_airspeed_kt", "aircraft", "airspeed_kt", pa.float64()),
    ("wind_speed_kt", "wind", "speed_kt", pa.float64()),
    ("wind_direction_deg", "wind", "direction_deg", pa.float64()),
    ("wind_gust", "wind", "gust", pa.bool_()),
    ("wind_gust_kind", "wind", "gust_kind", pa.string()),
    ("wind_gust_sd_fps", "wind", "gust_sd_fps", pa.float64()),
    ("wind_shear", "wind", "shear", pa.bool_()),
    ("route_path_method", "route", "path_method", pa.string()),
    ("route_new_path_at_mls", "route", "new_path_at_mls", pa.bool_()),
    ("runway_heading_deg", "runway", "heading_deg", pa.float64()),
)

# Touchdown dispersion (users' guide Fig. 10, "ENDPOINT DISPERSION DATA"), NULL without a
# touchdown: (column, descriptor, factor from SI to the column's unit). The sink rate is
# FINDS' -HDOT, positive descending.
TOUCHDOWN_COLUMNS: tuple[tuple[str, str, float], ...] = (
    ("touchdown_x_ft", "x_m", 1.0 / FT),
    ("touchdown_y_ft", "y_m", 1.0 / FT),
    ("touchdown_sink_fps", "sink_rate_mps", 1.0 / FT),
    ("touchdown_airspeed_kt", "airspeed_mps", 1.0 / KT),
)


def _schema(table: str, fields: list[pa.Field]) -> pa.Schema:
    return pa.schema(
        fields, metadata={"finds.table": table, "finds.schema_version": SCHEMA_VERSION}
    )


RUNS_SCHEMA = _schema(
    "runs",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("point_id", pa.string(), nullable=False),
        pa.field("job_id", pa.string(), nullable=False),  # the file it landed in
        pa.field("seed", pa.int64(), nullable=False),
        pa.field("status", pa.string(), nullable=False),
        pa.field("error", pa.string()),  # the message of a run with status "error"
        pa.field("t_end_s", pa.float64()),
        pa.field("wall_s", pa.float64()),
        pa.field("created_at", pa.timestamp("us", tz="UTC"), nullable=False),
        pa.field("code_version", pa.string(), nullable=False),
        pa.field("config_json", pa.string(), nullable=False),
        *(pa.field(name, typ) for name, _, _, typ in RUN_PARAMETERS),
        pa.field("touchdown_t_s", pa.float64()),
        *(pa.field(name, pa.float64()) for name, _, _ in TOUCHDOWN_COLUMNS),
    ],
)

EVENTS_SCHEMA = _schema(
    "events",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("t_s", pa.float64(), nullable=False),
        pa.field("code", pa.int16(), nullable=False),
        pa.field("name", pa.string(), nullable=False),
        pa.field("detail", pa.int32()),  # I.D.#1 of Table 5 (IEST, failure type, ...)
        pa.field("sensor", pa.string()),
        pa.field("replica", pa.int16()),
        pa.field("failure_mode", pa.string()),
        *(pa.field(name, pa.float64()) for name in DESCRIPTORS),
    ],
)

HISTORY_SCHEMA = _schema(
    "history",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("t_s", pa.float64(), nullable=False),
        pa.field("channel", pa.string(), nullable=False),  # Parquet dictionary-encodes it
        pa.field("value", pa.float64()),
    ],
)

CHANNELS_SCHEMA = _schema(
    "channels",
    [
        pa.field("channel", pa.string(), nullable=False),
        pa.field("group", pa.string(), nullable=False),
        pa.field("group_number", pa.int16(), nullable=False),
        pa.field("unit", pa.string(), nullable=False),
        pa.field("finds_mnemonic", pa.string(), nullable=False),
        pa.field("description", pa.string(), nullable=False),
    ],
)

# One row per sweep, rewritten by every launch of it (``finds sweep`` resuming it).
SWEEPS_SCHEMA = _schema(
    "sweeps",
    [
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("created_at", pa.timestamp("us", tz="UTC"), nullable=False),  # first launch
        pa.field("launched_at", pa.timestamp("us", tz="UTC"), nullable=False),  # latest
        pa.field("launches", pa.int32(), nullable=False),
        pa.field("command_line", pa.string(), nullable=False),
        pa.field("overrides", pa.list_(pa.string()), nullable=False),
        pa.field("swept_keys", pa.list_(pa.string()), nullable=False),
        pa.field("launcher", pa.string(), nullable=False),
        pa.field("points", pa.int64(), nullable=False),
        pa.field("jobs", pa.int64(), nullable=False),
        pa.field("runs_planned", pa.int64(), nullable=False),
        pa.field("code_version", pa.string(), nullable=False),
        pa.field("host", pa.string(), nullable=False),
    ],
)

# Injected failures: the ground truth the detection metrics are scored against. ``level``
# is absolute, in ``unit`` (the sensor's unit of the events/history tables; "1" for a
# multiplicative-noise σ or a scale-factor fraction, "<unit>/s" for a ramp slope);
# ``level_sigma`` the same in multiples of the first replica's σ (NULL where the level is
# absolute: ramps, hardovers, nulls, or σ = 0). ``onset_s`` is the onset after the random
# jitter (eq. 9); ``end_s`` NULL means permanent.
FAILURES_SCHEMA = _schema(
    "failures",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("failure_index", pa.int16(), nullable=False),
        pa.field("sensor", pa.string(), nullable=False),
        pa.field("sensor_type", pa.int16(), nullable=False),
        pa.field("replica", pa.int16(), nullable=False),
        pa.field("mode", pa.string(), nullable=False),
        pa.field("level", pa.float64(), nullable=False),
        pa.field("level_sigma", pa.float64()),
        pa.field("unit", pa.string(), nullable=False),
        pa.field("scheduled_onset_s", pa.float64(), nullable=False),
        pa.field("onset_s", pa.float64(), nullable=False),
        pa.field("end_s", pa.float64()),
    ],
)

# The users' guide summary Table I (Fig. 8), one row per simulated sensor replica. Values
# are in ``unit`` except ``noise_sd`` of multiplicative noise and ``scale_factor``
# (fractions). ``misalignment_ij`` is element (i, j) of the replica's misalignment matrix
# T_M (eq. 2), NULL for families without one; NULL limits: no stop limits.
SENSOR_PARAMS_SCHEMA = _schema(
    "sensor_params",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("sensor", pa.string(), nullable=False),
        pa.field("sensor_type", pa.int16(), nullable=False),
        pa.field("family", pa.string(), nullable=False),
        pa.field("replica", pa.int16(), nullable=False),
        pa.field("unit", pa.string(), nullable=False),
        pa.field("init", pa.string(), nullable=False),
        pa.field("noise_sd", pa.float64(), nullable=False),
        pa.field("noise_kind", pa.string(), nullable=False),
        pa.field("noise_correlation_time_s", pa.float64()),
        pa.field("bias", pa.float64(), nullable=False),
        pa.field("scale_factor", pa.float64()),
        pa.field("limit_upper", pa.float64()),
        pa.field("limit_lower", pa.float64()),
        *(pa.field(f"misalignment_{i}{j}", pa.float64()) for i in (1, 2, 3) for j in (1, 2, 3)),
    ],
)

# The users' guide summary Tables II-V (Fig. 8), the no-fail filter's start-up values and
# the detector parameters: ``summary_table`` "II" (a state's or bias state's initial
# error, true − estimated, and initial σ), "III" (a process or measurement noise's σ per
# replica, the average actual bias and the replications used), "IV" (per sensor type the
# detectors' prior, estimation window, σ of a failure-level estimate and χ² decision
# threshold; PRIORJ rows; header rows) or "V" (the healer's window, BTHRSH, FTHRSH and
# decision threshold), in the guide's units (``unit``; "1" for misalignment and
# scale-factor states). NULL where a column does not apply to the row; no rows when the
# navigator did not run, no IV-V rows without the detectors. finds.navigator.tables
# defines the rows.
NAVIGATOR_PARAMS_SCHEMA = _schema(
    "navigator_params",
    [
        pa.field("run_id", pa.string(), nullable=False),
        pa.field("sweep_id", pa.string(), nullable=False),
        pa.field("summary_table", pa.string(), nullable=False),
        pa.field("section", pa.string(), nullable=False),
        pa.field("row_index", pa.int16(), nullable=False),
        pa.field("variable", pa.string(), nullable=False),
        pa.field("label", pa.string(), nullable=False),
        pa.field("sensor", pa.string()),
        pa.field("bias_type", pa.int16()),
        pa.field("unit", pa.string(), nullable=False),
        pa.field("initial_error", pa.float64()),
        pa.field("initial_sd", pa.float64()),
        pa.field("noise_sd", pa.float64()),
        pa.field("noise_sd_relative", pa.float64()),
        pa.field("noise_correlation_time_s", pa.float64()),
        pa.field("average_bias", pa.float64()),
        pa.field("replicas_used", pa.int16()),
        pa.field("prior", pa.float64()),
        pa.field("window_s", pa.float64()),
        pa.field("estimate_sd", pa.float64()),
        pa.field("chi2_threshold", pa.float64()),
        pa.field("bias_threshold", pa.float64()),
        pa.field("failure_threshold", pa.float64()),
        pa.field("heal_threshold", pa.float64()),
        pa.field("note", pa.string()),
    ],
)

SCHEMAS: dict[str, pa.Schema] = {
    "sweeps": SWEEPS_SCHEMA,
    "runs": RUNS_SCHEMA,
    "events": EVENTS_SCHEMA,
    "history": HISTORY_SCHEMA,
    "channels": CHANNELS_SCHEMA,
    "failures": FAILURES_SCHEMA,
    "sensor_params": SENSOR_PARAMS_SCHEMA,
    "navigator_params": NAVIGATOR_PARAMS_SCHEMA,
}

# SENSOR_TYPES (Table 1 index -> name) and FAILURE_TYPES (Table 5 footnote code -> mode)
# come from the sensor catalog, finds.sensors.catalog.


def failure_mode(code: int, detail: int) -> str | None:
    """The failure mode an event names: failure onsets (14) and ends (24) carry one."""
    failure_codes = (Event.FAILURE_ONSET, Event.FAILURE_END)
    if code not in failure_codes or not 0 < detail < len(FAILURE_TYPES):
        return None
    return FAILURE_TYPES[detail]


def sensor_name(type_index: int) -> str | None:
    """Name of a Table 1 sensor type index; None for 0 (no sensor)."""
    if type_index <= 0:
        return None
    if type_index < len(SENSOR_TYPES):
        return SENSOR_TYPES[type_index]
    return f"sensor_type_{type_index}"


def config_json(cfg: FindsConfig) -> str:
    """The resolved configuration as JSON with sorted keys (the ``runs.config_json`` cell)."""
    return json.dumps(to_dict(cfg), sort_keys=True, separators=(",", ":"))


def _repeat(value: str, n: int) -> pa.Array:
    return pa.repeat(pa.scalar(value, pa.string()), n)


def _nullable_floats(values: np.ndarray) -> pa.Array:
    values = np.asarray(values, dtype=np.float64)
    return pa.array(values, type=pa.float64(), mask=np.isnan(values))


def touchdown(result: RunResult) -> dict[str, float | None]:
    """Touchdown dispersion columns of ``runs`` (None without a touchdown event)."""
    codes = np.asarray(result.event_code)
    hits = np.flatnonzero(codes == int(Event.TOUCHDOWN))
    out: dict[str, float | None] = {"touchdown_t_s": None}
    out.update({name: None for name, _, _ in TOUCHDOWN_COLUMNS})
    if hits.size == 0:
        return out
    i = int(hits[0])
    out["touchdown_t_s"] = float(result.event_t_s[i])
    for name, descriptor, factor in TOUCHDOWN_COLUMNS:
        value = float(result.event_floats[i, DESC[descriptor]])
        out[name] = None if np.isnan(value) else value * factor
    return out


def run_row(
    cfg: FindsConfig,
    result: RunResult | None,
    ids: RunIds,
    *,
    created_at: datetime | None = None,
    code_version: str | None = None,
    error: str | None = None,
    wall_s: float | None = None,
) -> dict[str, object]:
    """The ``runs`` row of a flown run, or of a failed one (``result`` None, ``error`` its
    message, status ``"error"``, ``wall_s`` the seconds until it failed)."""
    if created_at is None:
        created_at = datetime.now(UTC)
    if code_version is None:
        code_version = current_code_version()
    row: dict[str, object] = {
        "run_id": ids.run_id,
        "sweep_id": ids.sweep_id,
        "point_id": ids.point_id,
        "job_id": ids.job_id or ids.run_id,
        "seed": ids.seed,
        "status": "error" if result is None else result.status,
        "error": error if result is None else None,
        "t_end_s": None if result is None else float(result.t_end_s),
        "wall_s": float(result.wall_s) if result is not None else wall_s,
        "created_at": created_at,
        "code_version": code_version,
        "config_json": config_json(cfg),
    }
    for name, group, key, _ in RUN_PARAMETERS:
        row[name] = getattr(getattr(cfg, group), key)
    if result is None:
        row["touchdown_t_s"] = None
        row.update({name: None for name, _, _ in TOUCHDOWN_COLUMNS})
    else:
        row.update(touchdown(result))
    return row


def runs_table(
    cfg: FindsConfig,
    result: RunResult,
    ids: RunIds,
    *,
    created_at: datetime | None = None,
    code_version: str | None = None,
) -> pa.Table:
    """One row: the run's identity, outcome, resolved config and key parameters."""
    row = run_row(cfg, result, ids, created_at=created_at, code_version=code_version)
    return pa.Table.from_pylist([row], schema=RUNS_SCHEMA)


def events_table(cfg: FindsConfig, result: RunResult, ids: RunIds) -> pa.Table:
    """One row per time-line event, in the simulator's (time) order."""
    n = len(result.event_t_s)
    codes = np.asarray(result.event_code, dtype=np.int64).reshape(n)
    ints = np.asarray(result.event_ints, dtype=np.int64).reshape(n, 3)
    floats = np.asarray(result.event_floats, dtype=np.float64).reshape(n, len(DESCRIPTORS))
    # event 4 (filter-detector turn-on) carries Table 5's I.D. 1-3 = ICNTRL, IIMUF, IRSDF in
    # its integer descriptors: ICNTRL is its detail; it names no sensor
    about_sensor = codes != int(Event.FILTER_DETECTOR_TURN_ON)
    replicas = np.where(about_sensor, ints[:, 2], 0)
    sensor_types = np.where(about_sensor, ints[:, 1], 0)
    columns: dict[str, pa.Array] = {
        "run_id": _repeat(ids.run_id, n),
        "sweep_id": _repeat(ids.sweep_id, n),
        "t_s": pa.array(np.asarray(result.event_t_s, dtype=np.float64), pa.float64()),
        "code": pa.array(codes.astype(np.int16), pa.int16()),
        "name": pa.array([EVENT_NAMES[int(c)] for c in codes], pa.string()),
        "detail": pa.array(ints[:, 0].astype(np.int32), pa.int32()),
        "sensor": pa.array([sensor_name(int(s)) for s in sensor_types], pa.string()),
        "replica": pa.array(replicas.astype(np.int16), pa.int16(), mask=replicas == 0),
        "failure_mode": pa.array(
            [failure_mode(int(c), int(d)) for c, d in zip(codes, ints[:, 0], strict=True)],
            pa.string(),
        ),
    }
    for j, name in enumerate(DESCRIPTORS):
        columns[name] = _nullable_floats(floats[:, j])
    return pa.Table.from_pydict(columns, schema=EVENTS_SCHEMA)


def history_table(cfg: FindsConfig, result: RunResult, ids: RunIds) -> pa.Table:
    """Long layout, channel-major (all samples of a channel, then the next channel).

    Only the channels of ``cfg.program.history_groups`` (Table 6 groups) are written; the
    sensor channels (group 18) of the simulated replicas only.
    Channel-major order keeps each channel in few row groups, so ``where channel = ...``
    reads little.
    """
    t = np.asarray(result.history_t_s, dtype=np.float64)
    data = np.asarray(result.history, dtype=np.float64).reshape(len(t), len(TRUTH_CHANNELS))
    groups = set(cfg.program.history_groups)
    keep = [j for j, c in enumerate(TRUTH_CHANNELS) if c.group in groups]
    names = [TRUTH_CHANNELS[j].name for j in keep]
    data = data[:, keep]
    sensors = result.sensors
    if sensors.channels and "measurement_errors" in groups:
        names += [c.name for c in sensors.channels]
        data = np.hstack([data, np.asarray(sensors.history, dtype=np.float64)[: len(t)]])
    nav = result.navigator
    if nav is not None:
        biases = tuple(f"bias_{s}_" for s in nav.bias_states)
        cols = [
            j
            for j, c in enumerate(NAVIGATOR_CHANNELS)
            if c.group in groups and (c.group != "nf_bias" or c.name.startswith(biases))
        ]
        names += [NAVIGATOR_CHANNELS[j].name for j in cols]
        data = np.hstack([data, np.asarray(nav.history, dtype=np.float64)[: len(t), cols]])
        dcols = [j for j, c in enumerate(nav.detector_channels) if c.group in groups]
        if dcols:
            names += [nav.detector_channels[j].name for j in dcols]
            det = np.asarray(nav.detector_history, dtype=np.float64)[: len(t)]
            data = np.hstack([data, det[:, dcols]])
    n = len(t) * len(names)
    columns = {
        "run_id": _repeat(ids.run_id, n),
        "sweep_id": _repeat(ids.sweep_id, n),
        "t_s": pa.array(np.tile(t, len(names)), pa.float64()),
        "channel": pa.DictionaryArray.from_arrays(
            pa.array(np.repeat(np.arange(len(names), dtype=np.int32), len(t))),
            pa.array(names, pa.string()),
        ).cast(pa.string()),
        "value": _nullable_floats(data.T.reshape(n)),
    }
    return pa.Table.from_pydict(columns, schema=HISTORY_SCHEMA)


def channels_table() -> pa.Table:
    """The history channel catalog (``finds.channels``, every channel a run can write:
    the truth channels and three replicas of every sensor type); the same for every run."""
    rows = [
        {
            "channel": c.name,
            "group": c.group,
            "group_number": HISTORY_GROUPS[c.group],
            "unit": c.unit,
            "finds_mnemonic": c.finds_mnemonic,
            "description": c.description,
        }
        for c in ALL_CHANNELS
    ]
    return pa.Table.from_pylist(rows, schema=CHANNELS_SCHEMA)


def _sensor_rows_table(rows: tuple[dict, ...], ids: RunIds, schema: pa.Schema) -> pa.Table:
    ident = {"run_id": ids.run_id, "sweep_id": ids.sweep_id}
    return pa.Table.from_pylist([{**ident, **row} for row in rows], schema=schema)


def failures_table(cfg: FindsConfig, result: RunResult, ids: RunIds) -> pa.Table:
    """One row per scheduled failure (``failures.schedule`` order), onsets after jitter."""
    return _sensor_rows_table(result.sensors.failures, ids, FAILURES_SCHEMA)


def sensor_params_table(cfg: FindsConfig, result: RunResult, ids: RunIds) -> pa.Table:
    """One row per simulated sensor replica: noise, drawn bias, scale factor, limits,
    misalignment (the users' guide summary Table I)."""
    return _sensor_rows_table(result.sensors.params, ids, SENSOR_PARAMS_SCHEMA)


def navigator_params_table(cfg: FindsConfig, result: RunResult, ids: RunIds) -> pa.Table:
    """One row per no-fail filter state and noise: initial errors, σs, noise levels and
    biases (the users' guide summary Tables II-III), and the detector and healer parameters
    (Tables IV-V) when the detectors run; empty without the navigator."""
    # here, not at the top: the navigator loads numba, which readers of the schemas never need
    from finds.navigator.tables import navigator_param_rows

    rows = tuple(navigator_param_rows(cfg, result))
    return _sensor_rows_table(rows, ids, NAVIGATOR_PARAMS_SCHEMA)


BUILDERS: dict[str, Callable[[FindsConfig, RunResult, RunIds], pa.Table]] = {
    "runs": runs_table,
    "events": events_table,
    "history": history_table,
    "channels": lambda cfg, result, ids: channels_table(),
    "failures": failures_table,
    "sensor_params": sensor_params_table,
    "navigator_params": navigator_params_table,
}
