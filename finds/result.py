"""The result of one simulated flight: plain numpy arrays, no simulator internals."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from finds.channels import TRUTH_CHANNELS, Channel
from finds.events import DESCRIPTORS, EVENT_NAMES


@dataclass(frozen=True)
class SensorRecord:
    """The simulated sensors of one run, as plain rows and arrays.

    ``params`` are the ``sensor_params`` rows and ``failures`` the ``failures`` rows
    (column -> value, without the run's ids; ``finds.store.schemas`` gives the columns);
    ``history`` holds one column per entry of ``channels`` (history group 18: each
    simulated replica's measurement and measurement error, NaN while out of coverage or
    dropped).
    """

    params: tuple[dict, ...] = ()
    failures: tuple[dict, ...] = ()
    channels: tuple[Channel, ...] = ()
    history: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


@dataclass(frozen=True)
class NavigatorRecord:
    """The no-fail filter of one run: its history (one column per
    ``finds.channels.NAVIGATOR_CHANNELS``, NaN before turn-on and for unused bias states),
    the bias states (sensor names) and the start-up values of Fig. 8 Tables II-III; the
    detectors' history (Table 6 groups 7-8: the hypotheses they watched, the MLS replicas'
    residuals), one column per ``detector_channels``."""

    history: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    bias_states: tuple[str, ...] = ()
    initial: dict = field(default_factory=dict)
    detector_channels: tuple[Channel, ...] = ()
    detector_history: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


@dataclass(frozen=True)
class RunResult:
    """What :func:`finds.engine.fly` returns and :mod:`finds.store` writes.

    ``status`` is ``"landed"`` (rolled out to taxi speed on the runway), ``"stopped"``
    (reached ``program.stop_time_s`` first) or ``"excursion"`` (touched down before the
    threshold, or strayed more than ``program.rollout_stop_ft`` from the centreline during
    the rollout). A state that turns non-finite raises ``FloatingPointError`` instead.
    """

    status: str
    t_end_s: float
    event_t_s: np.ndarray  # (n_events,)
    event_code: np.ndarray  # (n_events,) int64, finds.events.Event
    event_ints: np.ndarray  # (n_events, 3) int64: I.D.#1, sensor type, replication
    event_floats: np.ndarray  # (n_events, len(DESCRIPTORS)) float64, NaN where n/a
    history_t_s: np.ndarray  # (n_samples,)
    history: np.ndarray  # (n_samples, len(TRUTH_CHANNELS)) float64
    wall_s: float  # wall-clock seconds spent in the simulation kernel
    startup_s: float = 0.0  # compiling or loading the kernel before this run (first run only)
    sensors: SensorRecord = field(default_factory=SensorRecord)
    navigator: NavigatorRecord | None = None

    def event_rows(self) -> list[dict]:
        """The time line as dicts (t_s, code, name, descriptors), in time order."""
        rows = []
        for i in range(len(self.event_t_s)):
            code = int(self.event_code[i])
            row = {"t_s": float(self.event_t_s[i]), "code": code, "name": EVENT_NAMES[code]}
            row.update(
                {k: float(v) for k, v in zip(DESCRIPTORS, self.event_floats[i], strict=True)}
            )
            rows.append(row)
        return rows

    def event(self, code: int) -> dict | None:
        """The first event with ``code``, or None."""
        for row in self.event_rows():
            if row["code"] == code:
                return row
        return None

    def channel(self, name: str) -> np.ndarray:
        """A history channel's samples: a truth channel or a simulated sensor channel."""
        names = [c.name for c in TRUTH_CHANNELS]
        if name in names:
            return self.history[:, names.index(name)]
        sensor_names = [c.name for c in self.sensors.channels]
        if name in sensor_names:
            return self.sensors.history[:, sensor_names.index(name)]
        from finds.channels import NAV

        if self.navigator is None or name not in NAV:
            raise KeyError(f"{name!r}: no such channel in this run")
        return self.navigator.history[:, NAV[name]]
