"""The human summary of one run, printed by ``finds run``.

It gathers what FINDS 3.0 spread over its summary, time line and output files: the sensor
model parameters (Fig. 8, Table I, when sensors are simulated), the no-fail filter's
initial conditions, noise and initial bias levels (Fig. 8, Tables II-III, when the
navigator runs), the detector and healer parameters (Tables IV-V, when the detectors run),
the time line (Fig. 9),
the touchdown "ENDPOINT DISPERSION DATA" (Fig. 10), and, by the PRNTPL
flags, the configuration echo (OUTPS), a time-history printout (IPRNT, IHEAD), the CPU
summary (CPUCHK) and debug descriptors (KPRINT). Units are the users' guide's: ft, kt, deg.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from finds.channels import CH
from finds.config import FindsConfig, flat_items
from finds.events import DESCRIPTORS, EVENT_NAMES, Event
from finds.result import RunResult
from finds.sensors.catalog import BY_NAME
from finds.store.schemas import failure_mode, sensor_name, touchdown
from finds.units import FT, KT


def format_summary(
    cfg: FindsConfig,
    result: RunResult,
    run_id: str,
    paths: Mapping[str, Path | str],
    *,
    write_s: float | None = None,
) -> str:
    """The summary text (no trailing newline).

    ``write_s`` is the wall time spent writing the tables, shown by the CPU summary.
    """
    program = cfg.program
    lines = [
        f"FINDS run {run_id}  (sweep {cfg.store.sweep_id}, seed {program.seed})",
        f"status {result.status}, t_end {result.t_end_s:.2f} s",
    ]
    if program.echo_config:
        lines += ["", "configuration", *config_echo(cfg)]
    if result.sensors.params:
        lines += ["", *sensor_table(result)]
    if result.navigator is not None:
        # imported here: the navigator's modules load numba, which a summary of a truth-only
        # run does not need
        from finds.navigator.tables import navigator_param_rows

        rows = navigator_param_rows(cfg, result)
        by_table: dict[str, list[dict]] = {}
        for r in rows:
            by_table.setdefault(r["summary_table"], []).append(r)
        table_ii = initial_conditions_lines(by_table["II"])
        table_iii = noise_levels_lines(by_table["III"], cfg.aircraft.airspeed_kt)
        lines += ["", "no-fail filter initial conditions (Fig. 8 Table II)", *table_ii]
        lines += ["", "no-fail filter noise and initial bias levels (Fig. 8 Table III)", *table_iii]
        if "IV" in by_table:
            table_iv = detector_lines(by_table["IV"], cfg.aircraft.airspeed_kt)
            lines += ["", "detectors (Fig. 8 Table IV)", *table_iv]
            lines += ["", "sensor healer (Fig. 8 Table V)", *healer_lines(by_table["V"])]
    lines += ["", "time line", *time_line(result, debug=program.debug_print > 0)]
    lines += ["", "endpoint dispersion", *endpoint_dispersion(result)]
    if program.print_every > 0:
        lines += ["", "time history", *time_history(cfg, result)]
    if program.cpu_check:
        lines += ["", "cpu summary", *cpu_summary(result, write_s)]
    lines += ["", "tables", *(f"  {name:<9} {path}" for name, path in paths.items())]
    return "\n".join(lines)


def config_echo(cfg: FindsConfig) -> list[str]:
    """One line per config group: ``program: dt_s=0.05 stop_time_s=300 ...``."""
    items = flat_items(cfg)
    pairs: Iterable[tuple[str, object]] = items.items() if isinstance(items, Mapping) else items
    groups: dict[str, list[str]] = {}
    for key, value in pairs:
        group, _, name = key.partition(".")
        groups.setdefault(group, []).append(f"{name}={_value(value)}")
    return [f"  {group}: {' '.join(fields)}" for group, fields in groups.items()]


def _value(value: object) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.10g}"
    if isinstance(value, list | tuple):
        return "[" + ",".join(_value(v) for v in value) + "]"
    text = str(value)
    return repr(text) if not text or " " in text else text


def time_line(result: RunResult, *, debug: bool = False) -> list[str]:
    """One line per event: time, code, name, what it concerns; with ``debug`` (KPRINT=1)
    a second line with every descriptor that applies."""
    if len(result.event_t_s) == 0:
        return ["  (no events)"]
    lines = [f"  {'t (s)':>8}  code  event"]
    for i in range(len(result.event_t_s)):
        code = int(result.event_code[i])
        detail, sensor_type, replica = (int(v) for v in result.event_ints[i])
        text = f"  {result.event_t_s[i]:8.2f}  {code:4d}  {EVENT_NAMES[code]}"
        about = []
        sensor = sensor_name(sensor_type) if code != Event.FILTER_DETECTOR_TURN_ON else None
        if code == Event.FILTER_DETECTOR_TURN_ON:
            # Table 5's I.D. 1-3
            about.append(f"ICNTRL={detail}, IIMUF={sensor_type}, IRSDF={replica}")
        if sensor is not None:
            about.append(sensor + (f" #{replica}" if replica > 0 else ""))
        mode = failure_mode(code, detail)
        if mode is not None:
            about.append(mode)
        if code in (Event.SINGULAR_DETECTION, Event.MULTIPLE_DETECTION, Event.SENSOR_HEALED):
            level = result.event_floats[i][DESCRIPTORS.index("failure_level")]
            level_sd = result.event_floats[i][DESCRIPTORS.index("failure_level_sd")]
            if not math.isnan(level):
                unit = BY_NAME[sensor].unit if sensor in BY_NAME else ""
                sd = "" if math.isnan(level_sd) else f" ± {level_sd:.3g}"
                about.append(f"estimated level {level:.4g}{sd} {unit}".rstrip())
        if code == Event.TOUCHDOWN:
            about.append(_dispersion_inline(result.event_floats[i]))
        elif code == Event.CAT_II_DH:
            about.append(_decision_height_inline(result.event_floats[i]))
        if about:
            text += ": " + ", ".join(about)
        lines.append(text)
        if debug:
            values = [
                f"{name}={v:.6g}"
                for name, v in zip(DESCRIPTORS, result.event_floats[i], strict=True)
                if not math.isnan(v)
            ]
            lines.append("            " + (" ".join(values) if values else "(no descriptors)"))
    return lines


def _side(y_ft: float) -> str:
    return f"{abs(y_ft):.2f} ft {'right' if y_ft >= 0 else 'left'}"


def _decision_height_inline(floats: np.ndarray) -> str:
    """The CAT II decision-height report (Fig. 10): height, lateral deviation, airspeed
    error, and the aircraft's distance from the GPIP."""
    h_ft = floats[DESCRIPTORS.index("height_m")] / FT
    y_ft = floats[DESCRIPTORS.index("y_m")] / FT
    dv_kt = floats[DESCRIPTORS.index("airspeed_error_mps")] / KT
    gpip_ft = floats[DESCRIPTORS.index("gpip_distance_m")] / FT
    return (
        f"height {h_ft:.2f} ft, lateral {_side(y_ft)}, airspeed error {dv_kt:+.2f} kt, "
        f"{gpip_ft:.0f} ft from the GPIP"
    )


def _dispersion_inline(floats: np.ndarray) -> str:
    x_ft, y_ft = floats[DESCRIPTORS.index("x_m")] / FT, floats[DESCRIPTORS.index("y_m")] / FT
    sink = floats[DESCRIPTORS.index("sink_rate_mps")] / FT
    kt = floats[DESCRIPTORS.index("airspeed_mps")] / KT
    return f"x {x_ft:.2f} ft, y {_side(y_ft)}, sink {sink:.2f} ft/s, airspeed {kt:.2f} kt"


def endpoint_dispersion(result: RunResult) -> list[str]:
    """Touchdown dispersion as in Fig. 10 (distance past threshold, lateral offset, sink
    rate, airspeed, time)."""
    td = touchdown(result)
    if td["touchdown_t_s"] is None:
        return ["  no touchdown"]

    def show(value: float | None, fmt: str) -> str:
        return "n/a" if value is None else fmt.format(value)

    y = td["touchdown_y_ft"]
    return [
        f"  distance past threshold  {show(td['touchdown_x_ft'], '{:.2f} ft')}",
        f"  lateral offset           {'n/a' if y is None else _side(y)}",
        f"  sink rate                {show(td['touchdown_sink_fps'], '{:.2f} ft/s')}",
        f"  airspeed                 {show(td['touchdown_airspeed_kt'], '{:.2f} kt')}",
        f"  time                     {show(td['touchdown_t_s'], '{:.2f} s')}",
    ]


# (header, channel, factor from SI to the printed unit)
_HISTORY_COLUMNS: tuple[tuple[str, str, float], ...] = (
    ("x ft", "x_true_m", 1.0 / FT),
    ("y ft", "y_true_m", 1.0 / FT),
    ("height ft", "z_true_m", -1.0 / FT),
    ("aspd err kt", "airspeed_error_true_mps", 1.0 / KT),
    ("x-track ft", "cross_track_true_m", 1.0 / FT),
    ("roll deg", "roll_true_deg", 1.0),
    ("pitch deg", "pitch_true_deg", 1.0),
    ("yaw deg", "yaw_true_deg", 1.0),
)


def time_history(cfg: FindsConfig, result: RunResult) -> list[str]:
    """Time-history printout (IPRNT, IHEAD).

    FINDS printed every IPRNT simulation steps. Here the printout reads the recorded
    history, which is sampled every NTICK (``program.history_every``) steps, so it prints
    the history samples at least IPRNT steps apart: every max(IPRNT, NTICK) steps when one
    divides the other. The header line is repeated every IHEAD
    (``program.print_header_every``) lines; IHEAD = 0 prints it once.
    """
    program = cfg.program
    t = np.asarray(result.history_t_s, dtype=np.float64)
    if t.size == 0:
        return ["  (no history samples)"]
    header = f"  {'t s':>8}" + "".join(f" {h:>11}" for h, _, _ in _HISTORY_COLUMNS)
    steps = np.rint(t / program.dt_s).astype(np.int64)
    lines: list[str] = []
    printed = 0
    last_step: int | None = None
    for i, step in enumerate(steps):
        if last_step is not None and step - last_step < program.print_every:
            continue
        last_step = int(step)
        every = program.print_header_every
        if printed == 0 or (every > 0 and printed % every == 0):
            lines.append(header)
        row = "".join(f" {result.history[i, CH[ch]] * f:11.2f}" for _, ch, f in _HISTORY_COLUMNS)
        lines.append(f"  {t[i]:8.2f}{row}")
        printed += 1
    return lines


def cpu_summary(result: RunResult, write_s: float | None) -> list[str]:
    """Wall time of the simulation kernel and of writing; real-time factor (CPUCHK)."""
    rtf = result.t_end_s / result.wall_s if result.wall_s > 0 else math.inf
    lines = [f"  simulation kernel  {result.wall_s:.3f} s wall"]
    if result.startup_s > 0:
        lines.append(f"  kernel load/JIT    {result.startup_s:.3f} s wall (before the run)")
    if write_s is not None:
        lines.append(f"  writing tables     {write_s:.3f} s wall")
    lines.append(f"  real-time factor   {rtf:.1f} (simulated s per wall s)")
    return lines


_FAILURE_LABELS = {
    "increased_noise": "INC. NOISE",
    "bias": "INC. BIAS",
    "scale_factor": "INC. S.F.",
    "hardover": "HARDOVER",
    "null": "NULL",
    "ramp": "RAMP",
}
_TABLE_UNITS = {"m/s^2": "m/s/s"}


def _e(value: float | None) -> str:
    return "N/A" if value is None else f"{value:.4E}"


def sensor_table(result: RunResult) -> list[str]:
    """Users' guide Fig. 8 Table I: per sensor replica the noise level, the normal bias, the
    scale factor and stop limits, and its failures; footnotes give the misalignments.

    As in Fig. 8, scale factors and the (multiplicative) airspeed noise are in percent. The
    failure magnitude is the level the failure applies (``failures.level``, in percent where
    that is a fraction; for a bias failure the bias that replaces the drawn one, eq. 12), so
    it does not depend on the seed; docs/sensors.md explains why Fig. 8's 0.24 deg is not
    reproduced.
    """
    from finds.sensors.catalog import BY_NAME, FAMILIES

    params = result.sensors.params
    failures = {}
    for f in result.sensors.failures:
        failures.setdefault((f["sensor"], f["replica"]), []).append(f)
    lines = [
        "TABLE I : SENSOR MODEL PARAMETERS",
        f"  {'Sensor Type / Repl.':<20} {'Units':<6} {'Noise Level':>11} {'Bias Level':>11}"
        f" {'Scale Fac.':>11} {'Stop Limits':>11}  {'Failure Type':<12}"
        f" {'Failure Mag.':>11} {'Onset Time':>10}",
    ]
    family = None
    for p in params:
        if p["family"] != family:
            family = p["family"]
            lines.append(f"  {FAMILIES[family].label}")
        s = BY_NAME[p["sensor"]]
        noise = p["noise_sd"] * (100.0 if p["noise_kind"] == "multiplicative" else 1.0)
        sf = None if p["scale_factor"] is None else 100.0 * p["scale_factor"]
        limits = _e(p["limit_upper"])
        if p["limit_upper"] is not None and p["limit_lower"] != -p["limit_upper"]:
            limits = f"{p['limit_upper']:.4E}/{p['limit_lower']:.4E}"
        unit = _TABLE_UNITS.get(p["unit"], p["unit"])
        base = (
            f"    {s.label + ' / ' + str(p['replica']):<18} {unit:<6}"
            f" {noise:>11.4E} {p['bias']:>11.4E} {_e(sf):>11} {limits:>11}"
        )
        rows = failures.get((p["sensor"], p["replica"]), [])
        if not rows:
            lines.append(base)
        for f in rows:
            # fractions (scale factor, airspeed noise) in percent, like their columns
            magnitude = 100.0 * f["level"] if f["unit"] == "1" else f["level"]
            lines.append(
                f"{base}  {_FAILURE_LABELS[f['mode']]:<12} {magnitude:>11.4E} {f['onset_s']:>10.3f}"
            )
    lines.append("FOOTNOTES TO TABLE I :")
    for family in ("accelerometer", "rate_gyro"):
        rows = [p for p in params if p["family"] == family and p["sensor"].endswith(("_x", "_p"))]
        for p in rows:
            m = [p[f"misalignment_{i}{j}"] for i in (1, 2, 3) for j in (1, 2, 3)]
            what = "accelerometers" if family == "accelerometer" else "rate gyros"
            lines.append(
                f"  Body mounted {what} (replica {p['replica']}) are misaligned by T_M ="
                f" {' '.join(f'{v:.4E}' for v in m)}"
            )
    mls = [p for p in params if p["family"] == "mls"]
    if mls:
        tau = mls[0]["noise_correlation_time_s"]
        kind = "WHITE" if tau is None else f"TIME CORRELATED (tau = {tau:g} s)"
        lines.append(f"  M.L.S. noise is {kind}")
    if any(p["family"] == "airspeed" for p in params):
        lines.append(
            "  Since indicated airspeed noise is multiplicative, its standard deviation is in"
            " percent (%)."
        )
    lines.append("  Scale factors are in percent (%).")
    return lines


_NAV_SECTIONS = {
    "state": "States:",
    "bias": "Ave. Biases:",
    "process_noise": "Process Noise:",
    "measurement_noise": "Measurement Noises:",
}


def _nav_unit(unit: str) -> str:
    return _TABLE_UNITS.get(unit, unit)


def initial_conditions_lines(rows: list[dict]) -> list[str]:
    """Users' guide Fig. 8 Table II from the ``navigator_params`` rows of table "II": per
    state and bias state, the initial estimation error (true − estimated) and σ."""
    lines = [f"  {'Variable':<16}  {'Est. Error':>11}  {'Uncertainty (S.D.)':>18}  Units"]
    section = None
    for r in rows:
        if r["section"] != section:
            section = r["section"]
            lines.append(f"  {_NAV_SECTIONS[section]}")
        lines.append(
            f"    {r['label']:<14}  {_e(r['initial_error']):>11}  {_e(r['initial_sd']):>18}"
            f"  {_nav_unit(r['unit'])}"
        )
    return lines


def noise_levels_lines(rows: list[dict], airspeed_kt: float) -> list[str]:
    """Users' guide Fig. 8 Table III from the ``navigator_params`` rows of table "III": per
    process and measurement noise, the σ of one replica, the average actual bias of the
    replicas used and their number; a note where Fig. 8 footnoted what the σ means (the
    multiplicative IAS noise, shown at ``airspeed_kt``; time-correlated MLS noise)."""
    lines = [
        f"  {'Variable':<16}  {'Noise S.D. Per Repl.':>20}  {'Ave. Bias':>11}"
        f"  {'Replications Used':>17}  {'Units':<11}  Note"
    ]
    section = None
    for r in rows:
        if r["section"] != section:
            section = r["section"]
            lines.append(f"  {_NAV_SECTIONS[section]}")
        notes = []
        if r["noise_sd_relative"] is not None:
            notes.append(
                f"{100.0 * r['noise_sd_relative']:.4E} % x predicted airspeed"
                f" (shown at {airspeed_kt:g} kt)"
            )
        if r["noise_correlation_time_s"] is not None:
            notes.append(f"time correlated, tau = {r['noise_correlation_time_s']:g} s")
        used = "N/A" if r["replicas_used"] is None else str(r["replicas_used"])
        text = (
            f"    {r['label']:<14}  {_e(r['noise_sd']):>20}  {_e(r['average_bias']):>11}"
            f"  {used:>17}  {_nav_unit(r['unit']):<11}  {'; '.join(notes)}"
        )
        lines.append(text.rstrip())
    return lines


def _f5(value: float | None) -> str:
    """Fig. 8's F-format for windows: 3.00000."""
    return "N/A" if value is None else f"{value:.5f}"


def detector_lines(rows: list[dict], airspeed_kt: float) -> list[str]:
    """Users' guide Fig. 8 Table IV from the ``navigator_params`` rows of table "IV": the
    MLS noise the detectors assume and the decision window, then per sensor type the prior,
    the estimation window, the σ of a failure-level estimate from one window ("estimation
    information") and the χ² decision threshold λ* = 2 ln((1 − P)/P); the simultaneous
    (dual MLS) failures' priors."""
    header = {r["variable"]: r for r in rows if r["section"] == "header"}
    mls = header["mls_noise"]
    tau = mls["noise_correlation_time_s"]
    lines = [
        f"  Detectors assume M.L.S. noise is {mls['note']}"
        + ("" if tau is None else f" (tau = {tau:g} s)"),
        f"  Detector Window Length = {_f5(header['decision_window']['window_s'])} Seconds",
        f"  {'Sensor Type':<16}  {'Apriori Prob':>12}  {'Est. Window (sec)':>17}"
        f"  {'Estimation Information (S.D.)':>29}  {'Decision Threshold (chi2)':>25}"
        f"  {'Units':<6}  Note",
    ]
    titles = {
        "single_failure": "Singular Failures:",
        "dual_failure": "Simultaneous Multiple Failures:",
    }
    section = None
    for r in rows:
        if r["section"] == "header":
            continue
        if r["section"] != section:
            section = r["section"]
            lines.append(f"  {titles[section]}")
        notes = [] if r["note"] is None else [r["note"]]
        if r["noise_sd_relative"] is not None and r["estimate_sd"] is not None:
            notes.append(f"S.D. at {airspeed_kt:g} kt (noise x airspeed)")
        window = "" if r["window_s"] is None else _f5(r["window_s"])
        info = "" if r["section"] == "dual_failure" else _e(r["estimate_sd"])
        chi2 = "" if r["chi2_threshold"] is None else _e(r["chi2_threshold"])
        text = (
            f"    {r['label']:<14}  {_e(r['prior']):>12}  {window:>17}  {info:>29}"
            f"  {chi2:>25}  {_nav_unit(r['unit']):<6}  {'; '.join(notes)}"
        )
        lines.append(text.rstrip())
    return lines


def healer_lines(rows: list[dict]) -> list[str]:
    """Users' guide Fig. 8 Table V from the ``navigator_params`` rows of table "V": the
    healer window, then per sensor type BTHRSH, FTHRSH and the decision threshold on the
    failed replica's mean level over a healing window, (BTHRSH + FTHRSH)/2."""
    header = next(r for r in rows if r["section"] == "header")
    lines = [
        f"  Healer Window Length = {_f5(header['window_s'])} Seconds",
        f"  {'Sensor Type':<16}  {'Bias Est Threshold':>18}  {'Failure Est Threshold':>21}"
        f"  {'Decision Threshold':>18}  {'Units':<6}  Note",
    ]
    for r in rows:
        if r["section"] == "header":
            continue
        text = (
            f"    {r['label']:<14}  {_e(r['bias_threshold']):>18}"
            f"  {_e(r['failure_threshold']):>21}  {_e(r['heal_threshold']):>18}"
            f"  {_nav_unit(r['unit']):<6}  {r['note'] or ''}"
        )
        lines.append(text.rstrip())
    return lines
