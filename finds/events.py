"""Time-line event codes (users' guide Table 5) and their snapshot descriptors.

This module is the one source of truth for event codes, names and the named descriptor
columns of the ``events`` table. Kernels write events into a preallocated buffer
(:func:`new_buffer`); the store turns the buffer into rows.

Table 5 codes are kept as printed. Codes from 23 on are new:

- 23 touchdown: FINDS 3.0 printed the touchdown dispersion only in its output file
  ("ENDPOINT DISPERSION DATA", Fig. 10);
- 24 failure end: a scheduled failure's repair time (``end_s``, beyond FINDS 3.0) was
  reached and the sensor is back to normal. Its integer descriptors are those of the
  failure onset (code 14): failure type, sensor type index, replica.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np


class Event(IntEnum):
    BEGIN_RUN = 1
    END_RUN = 2
    MLS_TURN_ON = 3
    FILTER_DETECTOR_TURN_ON = 4
    RA_TURN_ON = 5
    GS_CAPTURE = 6
    GS_CAPTURE_PLUS_10 = 7
    LOC_ON_COURSE = 8
    BEGIN_DECRAB = 9
    BEGIN_FLARE = 10
    CAT_II_DH = 11
    FAILURE_ONSET = 14
    SINGULAR_DETECTION = 15
    MULTIPLE_DETECTION = 16
    SENSOR_HEALED = 17
    FILTER_COLLAPSED = 18
    FILTER_EXPANDED = 19
    FILTER_DIVERGENT = 20
    MISSION_ABORT = 21
    LOCALIZER_CAPTURE = 22
    TOUCHDOWN = 23
    FAILURE_END = 24


EVENT_NAMES: dict[int, str] = {
    Event.BEGIN_RUN: "begin run",
    Event.END_RUN: "end run",
    Event.MLS_TURN_ON: "MLS turn-on",
    Event.FILTER_DETECTOR_TURN_ON: "filter-detector turn-on",
    Event.RA_TURN_ON: "RA turn-on",
    Event.GS_CAPTURE: "GS capture",
    Event.GS_CAPTURE_PLUS_10: "GS capture + 10",
    Event.LOC_ON_COURSE: "LOC on course",
    Event.BEGIN_DECRAB: "begin decrab",
    Event.BEGIN_FLARE: "begin flare",
    Event.CAT_II_DH: "CAT II DH",
    Event.FAILURE_ONSET: "failure onset",
    Event.SINGULAR_DETECTION: "singular failure detection",
    Event.MULTIPLE_DETECTION: "multiple failure detection",
    Event.SENSOR_HEALED: "sensor healed",
    Event.FILTER_COLLAPSED: "filter collapsed",
    Event.FILTER_EXPANDED: "filter expanded",
    Event.FILTER_DIVERGENT: "filter divergent",
    Event.MISSION_ABORT: "mission abort",
    Event.LOCALIZER_CAPTURE: "localizer capture",
    Event.TOUCHDOWN: "touchdown",
    Event.FAILURE_END: "failure end",
}

# Named floating-point descriptors of a snapshot (FINDS kept 18 unnamed "F.P.D."s whose
# meaning depended on the event's format letter). Every event fills the columns that
# apply to it; the rest are NaN. All SI, runway frame (x along the runway from the
# threshold, y to the right, z down).
DESCRIPTORS: tuple[str, ...] = (
    "x_m",  # format A/C/D position
    "y_m",
    "z_m",
    "height_m",  # main-gear height above the runway surface
    "sink_rate_mps",  # -dh/dt, positive descending (format A item 4)
    "airspeed_mps",  # true airspeed (format A item 5)
    "ground_speed_mps",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",  # heading relative to the runway
    "crab_deg",  # heading minus ground track
    "airspeed_error_mps",  # true airspeed minus desired (format D)
    "cross_track_m",  # true cross-track error from the desired path (format D)
    "vertical_track_m",  # true height minus desired height (format D)
    "cross_track_rate_mps",
    "gpip_distance_m",  # horizontal distance of the aircraft from the GPIP (CAT II DH report)
    "wind_x_mps",  # total wind at the aircraft (steady + shear + gust)
    "wind_y_mps",
    "mls_azimuth_deg",  # true MLS geometry at the event (format B)
    "mls_elevation_deg",
    "mls_range_m",
    "failure_level",  # detection, healing: the estimated failure level (the sensor's unit)
    "failure_level_sd",  # its standard deviation (the information's inverse square root)
)
DESC = {name: i for i, name in enumerate(DESCRIPTORS)}
N_DESCRIPTORS = len(DESCRIPTORS)

# Integer descriptors: I.D.#1 (code-specific: IEST for begin run, failure type for
# onset, ...), sensor type index (Table 1), sensor replication.
N_INT_DESCRIPTORS = 3

MAX_EVENTS = 256


def new_buffer(
    max_events: int = MAX_EVENTS,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Preallocated event buffer: times, codes, integer and float descriptors, count.

    Returns ``(t, code, ints, floats)``; the kernel keeps the count in its own return.
    """
    t = np.zeros(max_events)
    code = np.zeros(max_events, dtype=np.int64)
    ints = np.zeros((max_events, N_INT_DESCRIPTORS), dtype=np.int64)
    floats = np.full((max_events, N_DESCRIPTORS), np.nan)
    return t, code, ints, floats
