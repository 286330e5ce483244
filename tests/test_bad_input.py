"""Bad input through the real ``finds run``: one stderr line naming key, value and what is
allowed; exit status 2; no database directory created."""

from __future__ import annotations

import pytest

from finds.cli import main

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
ELEVEN = "[" + ",".join(["40.25"] * 11) + "]"


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        (["wind.nonsense=1"], ["wind.nonsense", "unknown key"]),
        (["program.dt_s=abc"], ["program.dt_s", "abc", "number"]),
        (["program.dt_s=0"], ["program.dt_s=0", "(0, 0.1]"]),
        (["program.dt_s=-0.05"], ["program.dt_s=-0.05", "(0, 0.1]"]),
        (["route.latitude_deg=[40.25]"], ["route.latitude_deg", "NW", "2..10"]),
        ([f"route.latitude_deg={ELEVEN}"], ["route.latitude_deg", "NW", "2..10"]),
        (["route.turn_radius_ft=[7500,0]"], ["route.turn_radius_ft", "0", "> 0"]),
        (["route.turn_radius_ft=[7500,-10]"], ["route.turn_radius_ft", "-10", "> 0"]),
        (["route.airspeed_kt=[145,135,125]"], ["route.airspeed_kt", "3", "4"]),
        (["route.turn_sense=[-1]"], ["route.turn_sense", "1", "2"]),
        (["route.path_method=sideways"], ["route.path_method", "sideways"]),
        (["wind.gust_kind=hurricane"], ["wind.gust_kind", "hurricane"]),
        (["aircraft.airspeed_kt=1000"], ["aircraft.airspeed_kt=1000", "400"]),
        # geometry only the route builder can check: turns too large for the legs
        (["route.turn_radius_ft=[75000,75000]"], ["route", "leg", "turn_radius_ft"]),
    ],
)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, overrides, expected):
    root = tmp_path / "db"
    status = main(["run", *SAMPLE, f"store.root={root}", *overrides])
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for fragment in expected:
        assert fragment in lines[0], (fragment, lines[0])
    assert not root.exists()
