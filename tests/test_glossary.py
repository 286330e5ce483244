"""docs/glossary.md documents every GENERAL.INP and SENSOR.INP variable, config key and history
channel."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from finds.channels import ALL_CHANNELS, HISTORY_GROUPS, Channel
from finds.config import FindsConfig, flat_items

GLOSSARY = Path(__file__).resolve().parents[1] / "docs" / "glossary.md"

# Users' guide §3.2: every variable of the GENERAL.INP namelists.
GENERAL_INP = {
    "PROGCN": ("DTIME", "FILTER", "IEST", "TSTOP", "YSTOP"),
    "PRNTPL": ("PLOTS", "OUTPS", "IHEAD", "IPRNT", "KPRINT", "NTICK", "CPUCHK"),
    "ACSTAT": ("PITCH", "ROLL", "YAW", "CG", "RINLO", "RINLA", "AIRSPE", "HIGHT")
    + ("WEIGHT", "RHO", "THRUST", "RE", "PDEG", "QDEG", "RDEG"),
    "WINDAT": ("GUST", "IGUST", "SCALEW", "SDSUBW", "SHEAR", "SH1", "SH2", "WINDSS", "PSIW"),
    "GSLOC": ("GPIPRN", "LOCRAN", "PSIR", "THETAG"),
    "STARTER": ("NW", "WLO", "WLA", "SLO", "SLA", "SHZ", "HG", "VGD", "RT", "NEWPTH")
    + ("KPATH", "IC", "TANLIM", "SNDP"),
}
# Users' guide §3.3: every variable of the SENSOR.INP namelists but the RSDIMU's
# (MPGR, FPGR, FDIGR, MPAR, FPAR, FDIAR: their own issue).
SENSOR_INP = {
    "MPRA": ("IDRA", "IREPRA", "DTRA", "SDNRA", "SDBRA", "SLIMRA"),
    "FPRA": ("FINRA", "FIBRA", "FRRA", "TFRA"),
    "MPAS": ("IDAS", "IREPAS", "DTAS", "SDMNAS", "SDBAS", "SLIMAS"),
    "FPAS": ("FINAS", "FIBAS", "FRAS", "TFAS"),
    "MPRG": ("IDRG", "IREPRG", "DTRG", "SDNRG", "SDBRG", "SDSFRG", "SLIMRG", "SDTMRG"),
    "FPRG": ("FINRG", "FIBRG", "FRRG", "FSFRG", "TFRG"),
    "MPLA": ("IDLA", "IREPLA", "DTLA", "SDNLA", "SDBLA", "SDSFLA", "SLIMLA", "SDTMLA"),
    "FPLA": ("FINLA", "FIBLA", "FRLA", "FSFLA", "TFLA"),
    "MPAG": ("IDAG", "IREPAG", "DTAG", "SDNAG", "SDBAG", "SLIMAG"),
    "FPAG": ("FINAG", "FIBAG", "FRAG", "TFAG"),
    "MPMLS": ("IDML", "IREPML", "IWHMLS", "DTML", "SDNML", "SDBML", "XAZ", "XEL", "BOUNAZ")
    + ("BOUNEL", "BOUNRN", "AC", "CA"),
    "FPMLS": ("FINML", "FIBML", "FRML", "TFML"),
}
# Users' guide §3.4: the FILTIN variables of the no-fail filter and the detectors (PBFIC has
# no counterpart; IRSDF/IRSDFY come with the RSDIMU issue).
FILTRT_INP = {
    "FILTIN": (
        "IIMUF",
        "INOBPS",
        "SIG",
        "PBF0I",
        "SDXIC",
        "SDPIC",
        "POSBND",
        "VELBND",
        "ANGBND",
        "HRADAR",
        "ICNTRL",
        "WINDOW",
        "KMXEWH",
        "KMXHLR",
        "PRIORI",
        "PRIORJ",
        "BTHRSH",
        "FTHRSH",
    ),  # fmt: skip
}
VARIABLES = [
    (namelist, name)
    for namelist, names in (GENERAL_INP | SENSOR_INP | FILTRT_INP).items()
    for name in names
]


def _rows() -> list[list[str]]:
    """The cells of every table body row of the glossary (header rows left out)."""
    lines = GLOSSARY.read_text().splitlines()
    rows = []
    for line, following in zip(lines, [*lines[1:], ""], strict=True):
        if (
            line.startswith("|")
            and not line.startswith("|---")
            and not following.startswith("|---")
        ):
            rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
    return rows


def _keys(cell: str) -> set[str]:
    return set(re.findall(r"`([a-z_]+(?:\.[a-z_0-9]+)+)`", cell))


def _variable_rows() -> list[list[str]]:
    return [row for row in _rows() if re.fullmatch(r"[A-Z][A-Z0-9]*(\(\d\))?", row[0])]


@pytest.mark.parametrize(("namelist", "name"), VARIABLES)
def test_every_general_inp_variable_has_a_row(namelist: str, name: str) -> None:
    rows = [row for row in _variable_rows() if re.fullmatch(rf"{name}(\(\d\))?", row[0])]
    assert rows, name
    assert all(row[1] == namelist for row in rows), rows


def test_no_unknown_variables() -> None:
    names = {name for _, name in VARIABLES}
    assert {row[0].split("(")[0] for row in _variable_rows()} == names


def test_vortac_and_mls_elements_are_both_listed() -> None:
    first = {row[0] for row in _rows()}
    assert {f"{n}({i})" for n in ("SLO", "SLA", "SHZ") for i in (1, 2)} <= first


def test_every_config_key_is_documented_and_every_documented_key_exists() -> None:
    keys = set(flat_items(FindsConfig()))
    documented: set[str] = set()
    for row in _rows():
        for cell in row[:3]:
            documented |= _keys(cell)
    assert keys - documented == set()
    assert documented - keys == set()


def test_each_input_variable_maps_to_one_key() -> None:
    for row in _variable_rows():
        assert len(_keys(row[2])) == (0 if row[0] == "NW" else 1), row


@pytest.mark.parametrize("channel", ALL_CHANNELS, ids=lambda c: c.name)
def test_every_history_channel_has_its_row(channel: Channel) -> None:
    expected = [
        f"`{channel.name}`",
        channel.finds_mnemonic,
        f"`{channel.group}`",
        str(HISTORY_GROUPS[channel.group]),
        channel.unit,
        channel.description,
    ]
    assert expected in _rows()
