"""Composing conf/, the Fig. 7 preset, and the one-line configuration errors."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import ConfigCompositionException

from finds.config import (
    CONF_DIR,
    AircraftConfig,
    ConfigError,
    FailuresConfig,
    FailureSpec,
    FindsConfig,
    NavigatorConfig,
    ProgramConfig,
    RouteConfig,
    RunwayConfig,
    SensorsConfig,
    WindConfig,
    compose,
    flat_items,
    from_omegaconf,
    to_dict,
    validate,
)

SAMPLE = ["+experiment=users_guide_sample"]

# Users' guide Fig. 7, GENERAL.INP.
# ACSTAT
PITCH = -2.4383
ROLL = 0.0
YAW = 170.0
RINLA = 40.29510787
RINLO = -77.14320754
PDEG = QDEG = RDEG = 0.0
AIRSPE = 145.0
HIGHT = 3106.4
WEIGHT = 80000.0
CG = 20.0
THRUST = 13900.0
RE = 20914003.03
# WINDAT
SHEAR = False
IGUST = "thunderstorm"  # IGUST=1
SDSUBW = 2.0
GUST = False
PSIW = 165.0
WINDSS = 30.0
# PROGCN (FILTER=T, IEST=1 wait for the navigator)
TSTOP = 300.0
# PRNTPL
CPUCHK = True
PLOTS = True
OUTPS = True
IHEAD = 10
IPRNT = 0
NTICK = 20
# GSLOC
PSIR = 30.0
# STARTER
NEWPTH = True  # NEWPTH=1
WLO = (-77.14538380, -77.13148869, -77.05845224, -77.02320521)
WLA = (40.29759451, 40.23788553, 40.20574384, 40.25237254)
HG = (3263.3, 2102.4, 953.9, 0.0)
VGD = (145.0, 135.0, 125.0, 125.0)
RT = (7500.0, 7500.0)
IC = (0, 0)
SNDP = (-1.0, -1.0)
SLO2 = -77.025
SLA2 = 40.25
SHZ2 = 0.0
KPATH = "continued_track"  # KPATH=2
TANLIM = 0.0

SAMPLE_ROUTE = RouteConfig(
    latitude_deg=WLA,
    longitude_deg=WLO,
    altitude_ft=HG,
    airspeed_kt=VGD,
    turn_radius_ft=RT,
    turn_center=IC,
    turn_sense=SNDP,
    mls_latitude_deg=SLA2,
    mls_longitude_deg=SLO2,
    mls_msl_ft=SHZ2,
    new_path_at_mls=NEWPTH,
    path_method=KPATH,
    tangent_limit_ft=TANLIM,
)

# SENSOR.INP of Fig. 7: dual RG, LA, AG, RA, IAS and MLS; SDBML(3)=SDBML(6)=4.0 m;
# TFML(5,2)=75.0, a bias failure of MLS elevation replica 2 at 75 s.
_S = SensorsConfig()
FIG7_SENSORS = replace(
    _S,
    **{
        family: replace(getattr(_S, family), replicas=2)
        for family in ("rate_gyro", "accelerometer", "attitude_gyro", "radar_altimeter", "airspeed")
    },
    mls=replace(_S.mls, replicas=2, bias_sd=(0.03, 0.03, 4.0, 0.03, 0.03, 4.0, 0.03, 0.03, 14.0)),
)
FIG7_FAILURES = replace(
    FailuresConfig(),
    schedule=(FailureSpec(sensor="mls_elevation", replica=2, mode="bias", onset_s=75.0),),
)

FIG7 = FindsConfig(
    program=replace(
        ProgramConfig(),
        navigator=True,  # FILTER=T
        guidance_source="estimate",  # IEST=1
        stop_time_s=TSTOP,
        cpu_check=CPUCHK,
        history=PLOTS,
        echo_config=OUTPS,
        print_header_every=IHEAD,
        print_every=IPRNT,
        history_every=NTICK,
    ),
    aircraft=replace(
        AircraftConfig(),
        pitch_deg=PITCH,
        roll_deg=ROLL,
        yaw_deg=YAW,
        latitude_deg=RINLA,
        longitude_deg=RINLO,
        roll_rate_dps=PDEG,
        pitch_rate_dps=QDEG,
        yaw_rate_dps=RDEG,
        airspeed_kt=AIRSPE,
        height_ft=HIGHT,
        weight_lb=WEIGHT,
        cg_mac_percent=CG,
        thrust_lb=THRUST,
        earth_radius_ft=RE,
    ),
    wind=replace(
        WindConfig(),
        shear=SHEAR,
        gust_kind=IGUST,
        gust_sd_fps=SDSUBW,
        gust=GUST,
        direction_deg=PSIW,
        speed_kt=WINDSS,
    ),
    runway=replace(RunwayConfig(), heading_deg=PSIR),
    route=SAMPLE_ROUTE,
    sensors=FIG7_SENSORS,
    failures=FIG7_FAILURES,
    # FILTIN: IIMUF=1, INOBPS=1..6, and the detector priors and healer thresholds of
    # Fig. 8 Tables IV-V
    navigator=replace(
        NavigatorConfig(),
        use_imu_attitude=True,
        failure_prior=(4.6e-9,) * 5
        + (4.6e-10,)
        + (3.5e-9,) * 3
        + (3.15e-8,)
        + (2.25e-8,) * 2
        + (2.25e-9, 3.5e-10),
        dual_failure_prior=(1.225e-14,) * 3,
        bias_threshold=(0.2,) * 3 + (1.2e-3,) * 3 + (0.06, 0.06, 12.0, 1.2) + (0.2,) * 3 + (0.61,),
        failure_threshold=(0.5,) * 3
        + (1.2e-2,) * 3
        + (0.15, 0.15, 20.0, 2.5)
        + (0.5,) * 3
        + (1.5,),
        bias_states=(
            "accel_x",
            "accel_y",
            "accel_z",
            "rate_gyro_p",
            "rate_gyro_q",
            "rate_gyro_r",
        ),
    ),
)


def test_preset_is_fig7_general_inp() -> None:
    assert compose(SAMPLE) == FIG7


def test_preset_is_the_full_fig7_case() -> None:
    """FILTER=T, IEST=1 with the detectors (ICNTRL=0); the truth flight is an override."""
    cfg = compose(SAMPLE)
    assert cfg.program.navigator is True
    assert cfg.program.guidance_source == "estimate"
    assert cfg.navigator.detectors is True
    truth = compose([*SAMPLE, "program.navigator=false", "program.guidance_source=truth"])
    assert truth.program.navigator is False
    text = (CONF_DIR / "experiment" / "users_guide_sample.yaml").read_text()
    assert "FILTER=T" in text and "IEST=1" in text


def test_default_options_are_the_users_guide_defaults() -> None:
    # AIRSPE=0 (the guide's default) is not flyable; everything else is the guide's.
    cfg = compose(["aircraft.airspeed_kt=145"])
    expected = FindsConfig(
        aircraft=replace(AircraftConfig(), airspeed_kt=145.0), route=SAMPLE_ROUTE
    )
    assert cfg == expected


def test_bare_default_asks_for_an_airspeed() -> None:
    with pytest.raises(ConfigError) as err:
        compose()
    assert str(err.value) == "aircraft.airspeed_kt=0.0: must be in (50, 400]"


def test_overrides_apply_and_repeated_calls_work() -> None:
    first = compose([*SAMPLE, "program.dt_s=0.02", "wind.speed_kt=10"])
    second = compose(SAMPLE)
    assert first.program.dt_s == 0.02 and first.wind.speed_kt == 10.0
    assert second == FIG7


def test_compose_restores_an_initialised_hydra() -> None:
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        compose(SAMPLE)
        assert GlobalHydra.instance().is_initialized()
        assert hydra_compose(config_name="config", overrides=SAMPLE).wind.speed_kt == WINDSS
    assert not GlobalHydra.instance().is_initialized()


@pytest.mark.parametrize("override", ["wind.nonsense=1", "program.dt_s=abc"])
def test_schema_rejects_at_compose_time(override: str) -> None:
    # Plain Hydra, no finds conversion: the ConfigStore schema alone must refuse these.
    GlobalHydra.instance().clear()
    with (
        initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"),
        pytest.raises(ConfigCompositionException),
    ):
        hydra_compose(config_name="config", overrides=[*SAMPLE, override])


WIND_KEYS = ", ".join(
    [
        "gust",
        "gust_kind",
        "gust_scale_ft",
        "gust_sd_fps",
        "shear",
        "shear_gradient_upper_fps_per_ft",
        "shear_gradient_lower_fps_per_ft",
        "speed_kt",
        "direction_deg",
    ]
)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("wind.nonsense=1", f"wind.nonsense: unknown key (allowed: {WIND_KEYS})"),
        ("+wind.nonsense=1", f"wind.nonsense: unknown key (allowed: {WIND_KEYS})"),
        (
            "+nonsense=1",
            "nonsense: unknown key (allowed: program, aircraft, wind, runway, route, sensors,"
            " failures, navigator, store, run)",
        ),
        ("program.dt_s=abc", "program.dt_s='abc': must be a number"),
        ("program.dt_s=[1,2]", "program.dt_s=[1, 2]: must be a number"),
        ("wind.speed_kt=null", "wind.speed_kt=None: must be a number"),
        ("program.print_every=1.5", "program.print_every=1.5: must be an integer"),
        ("program.history=maybe", "program.history='maybe': must be true or false"),
        ("route.latitude_deg=5", "route.latitude_deg=5: must be a list"),
        ("route.turn_center=[1,a]", "route.turn_center[1]='a': must be an integer"),
        ("program.dt_s=???", "program.dt_s: missing value"),
        ("wind=nope", "wind='nope': no such option (available: calm)"),
        (
            "+experiment=nope",
            "experiment='nope': no such option (available: users_guide_sample)",
        ),
    ],
)
def test_hydra_errors_become_one_line(override: str, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        compose([*SAMPLE, override])
    assert str(err.value) == message


def test_bad_override_syntax_is_one_line() -> None:
    with pytest.raises(ConfigError) as err:
        compose([*SAMPLE, "program.dt_s=(1"])
    assert "program.dt_s=(1" in str(err.value)
    assert "\n" not in str(err.value)


def _conf_copy(tmp_path: Path) -> Path:
    conf = tmp_path / "conf"
    shutil.copytree(CONF_DIR, conf)
    return conf


def test_bad_key_in_a_file_names_the_file(tmp_path: Path) -> None:
    conf = _conf_copy(tmp_path)
    with (conf / "wind" / "calm.yaml").open("a") as f:
        f.write("nonsense: 1\n")
    with pytest.raises(ConfigError) as err:
        compose(SAMPLE, config_dir=conf)
    assert (
        str(err.value) == f"wind.nonsense: unknown key (allowed: {WIND_KEYS}) (in wind/calm.yaml)"
    )


def test_bad_type_in_a_file_names_the_file(tmp_path: Path) -> None:
    conf = _conf_copy(tmp_path)
    path = conf / "program" / "default.yaml"
    path.write_text(path.read_text().replace("dt_s: 0.05", "dt_s: fast"))
    with pytest.raises(ConfigError) as err:
        compose(SAMPLE, config_dir=conf)
    assert str(err.value) == "program.dt_s='fast': must be a number (in program/default.yaml)"


def test_broken_yaml_is_one_line(tmp_path: Path) -> None:
    conf = _conf_copy(tmp_path)
    (conf / "runway" / "default.yaml").write_text("gpip_ft: [1\n")
    with pytest.raises(ConfigError) as err:
        compose(SAMPLE, config_dir=conf)
    assert str(err.value).startswith("invalid YAML:")
    assert "\n" not in str(err.value)


def test_missing_config_dir(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as err:
        compose(config_dir=tmp_path)
    assert str(err.value) == f"config_dir={str(tmp_path)!r}: no config.yaml there"


def _list(values: list[float]) -> str:
    return "[" + ",".join(str(v) for v in values) + "]"


ELEVEN = _list([40.0 + i / 100 for i in range(11)])
GROUPS = (
    "'ground_track', 'true_attitudes', 'true_body_accel', 'airspeed', 'performance',"
    " 'body_rates', 'controls', 'measurement_errors', 'nf_state_error', 'nf_estimate',"
    " 'nf_uncertainty', 'nf_bias', 'nf_inputs', 'nf_outputs', 'nf_residuals', 'detectors',"
    " 'expanded_residuals', 'latitude_longitude'"
)
NW4 = "(NW = len(route.latitude_deg) = 4)"


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        # program
        (["program.dt_s=0"], "program.dt_s=0.0: must be in (0, 0.1]"),
        (["program.dt_s=0.5"], "program.dt_s=0.5: must be in (0, 0.1]"),
        (["program.stop_time_s=1e12"], "program.stop_time_s=1000000000000.0: must be in (0, 7200]"),
        (["runway.heading_deg=1e308"], "runway.heading_deg=1e+308: must be in [-360, 360]"),
        (["aircraft.yaw_deg=400"], "aircraft.yaw_deg=400.0: must be in [-360, 360]"),
        (["wind.direction_deg=-999"], "wind.direction_deg=-999.0: must be in [-360, 360]"),
        (["program.dt_s=nan"], "program.dt_s=nan: must be finite"),
        (["program.stop_time_s=0"], "program.stop_time_s=0.0: must be in (0, 7200]"),
        (["program.rollout_stop_ft=-1"], "program.rollout_stop_ft=-1.0: must be > 0"),
        (["program.history_every=0"], "program.history_every=0: must be >= 1"),
        (["program.print_every=-1"], "program.print_every=-1: must be >= 0"),
        (["program.print_header_every=0"], "program.print_header_every=0: must be >= 1"),
        (["program.debug_print=2"], "program.debug_print=2: must be one of 0, 1"),
        (
            ["program.guidance_source=sometimes"],
            "program.guidance_source='sometimes': must be one of 'truth', 'estimate'",
        ),
        (
            ["program.navigator=false"],
            "program.guidance_source='estimate': needs program.navigator=true"
            " (IEST=1 needs FILTER)",
        ),
        (
            ["navigator.bias_states=[accel_x,compass]"],
            "navigator.bias_states[1]='compass': must be one of 'accel_x', 'accel_y', 'accel_z',"
            " 'rate_gyro_p', 'rate_gyro_q', 'rate_gyro_r', 'mls_azimuth', 'mls_elevation',"
            " 'mls_range', 'airspeed', 'attitude_phi', 'attitude_theta', 'attitude_psi',"
            " 'radar_altimeter', 'rate_gyro_misalignment', 'accelerometer_misalignment',"
            " 'rate_gyro_scale_factor', 'accelerometer_scale_factor'",
        ),
        (
            ["navigator.initial_sd=[1,2]"],
            "navigator.initial_sd: 2 entries: must have 11 (Table 1 states (NX))",
        ),
        (
            ["program.history_groups=[ground_track,radar]"],
            f"program.history_groups[1]='radar': must be one of {GROUPS}",
        ),
        (["program.seed=-1"], "program.seed=-1: must be >= 0"),
        # aircraft
        (["aircraft.airspeed_kt=50"], "aircraft.airspeed_kt=50.0: must be in (50, 400]"),
        (["aircraft.airspeed_kt=400.5"], "aircraft.airspeed_kt=400.5: must be in (50, 400]"),
        (["aircraft.weight_lb=49999"], "aircraft.weight_lb=49999.0: must be in [50000, 130000]"),
        (
            ["aircraft.weight_lb=130001"],
            "aircraft.weight_lb=130001.0: must be in [50000, 130000]",
        ),
        (["aircraft.density_slug_ft3=0"], "aircraft.density_slug_ft3=0.0: must be > 0"),
        (["aircraft.thrust_lb=-1"], "aircraft.thrust_lb=-1.0: must be in [0, 40000]"),
        (["aircraft.thrust_lb=40001"], "aircraft.thrust_lb=40001.0: must be in [0, 40000]"),
        (
            ["aircraft.earth_radius_ft=0"],
            "aircraft.earth_radius_ft=0.0: must be in [1.99e+07, 2.19e+07]",
        ),
        (["aircraft.latitude_deg=90.5"], "aircraft.latitude_deg=90.5: must be in [-90, 90]"),
        (
            ["aircraft.longitude_deg=-180.5"],
            "aircraft.longitude_deg=-180.5: must be in [-180, 180]",
        ),
        (["aircraft.height_ft=-1"], "aircraft.height_ft=-1.0: must be >= 0"),
        (["aircraft.roll_deg=91"], "aircraft.roll_deg=91.0: must be in [-90, 90]"),
        (["aircraft.pitch_deg=-91"], "aircraft.pitch_deg=-91.0: must be in [-90, 90]"),
        (["aircraft.cg_mac_percent=51"], "aircraft.cg_mac_percent=51.0: must be in [0, 50]"),
        (["aircraft.cg_mac_percent=-1"], "aircraft.cg_mac_percent=-1.0: must be in [0, 50]"),
        # wind
        (["wind.speed_kt=-1"], "wind.speed_kt=-1.0: must be in [0, 100]"),
        (["wind.speed_kt=101"], "wind.speed_kt=101.0: must be in [0, 100]"),
        (
            ["wind.gust_kind=storm"],
            "wind.gust_kind='storm': must be one of 'clear_air', 'thunderstorm'",
        ),
        (["wind.gust_scale_ft=0"], "wind.gust_scale_ft=0.0: must be > 0"),
        (["wind.gust_sd_fps=-0.1"], "wind.gust_sd_fps=-0.1: must be in [0, 50]"),
        (["wind.gust_sd_fps=51"], "wind.gust_sd_fps=51.0: must be in [0, 50]"),
        (["wind.direction_deg=inf"], "wind.direction_deg=inf: must be finite"),
        # runway
        (["runway.gpip_ft=-1"], "runway.gpip_ft=-1.0: must be >= 0"),
        (
            ["runway.localizer_distance_ft=1000"],
            "runway.localizer_distance_ft=1000.0: must be > runway.gpip_ft=1000.0",
        ),
        (["runway.glideslope_deg=0"], "runway.glideslope_deg=0.0: must be in (0, 10]"),
        (["runway.glideslope_deg=10.5"], "runway.glideslope_deg=10.5: must be in (0, 10]"),
        # route
        (
            [f"route.latitude_deg={ELEVEN}"],
            "route.latitude_deg: 11 waypoints (NW): must be 2..10",
        ),
        (["route.latitude_deg=[40.25]"], "route.latitude_deg: 1 waypoints (NW): must be 2..10"),
        (
            ["route.longitude_deg=[-77.1,-77.0,-77.0]"],
            f"route.longitude_deg: 3 entries: must have NW=4 {NW4}",
        ),
        (["route.altitude_ft=[1,2,3]"], f"route.altitude_ft: 3 entries: must have NW=4 {NW4}"),
        (
            ["route.airspeed_kt=[145,135,125]"],
            f"route.airspeed_kt: 3 entries: must have NW=4 {NW4}",
        ),
        (
            ["route.turn_radius_ft=[7500]"],
            f"route.turn_radius_ft: 1 entries: must have NW-2=2 {NW4}",
        ),
        (["route.turn_center=[0,0,0]"], f"route.turn_center: 3 entries: must have NW-2=2 {NW4}"),
        (["route.turn_sense=[-1]"], f"route.turn_sense: 1 entries: must have NW-2=2 {NW4}"),
        (["route.turn_radius_ft=[7500,0]"], "route.turn_radius_ft[1]=0.0: must be > 0"),
        (["route.turn_center=[0,2]"], "route.turn_center[1]=2: must be one of 0, 1"),
        (["route.turn_sense=[-1,0]"], "route.turn_sense[1]=0.0: must be one of -1, 1"),
        (
            ["route.path_method=straight"],
            "route.path_method='straight': must be one of"
            " 'zero_cross_track', 'tangent', 'continued_track'",
        ),
        (["route.tangent_limit_ft=-1"], "route.tangent_limit_ft=-1.0: must be >= 0"),
        (
            ["route.airspeed_kt=[145,135,125,40]"],
            "route.airspeed_kt[3]=40.0: must be in (50, 400]",
        ),
        (
            ["route.latitude_deg=[40.3,40.2,40.2,95]"],
            "route.latitude_deg[3]=95.0: must be in [-90, 90]",
        ),
        (["route.mls_longitude_deg=190"], "route.mls_longitude_deg=190.0: must be in [-180, 180]"),
        # store
        (
            ["store.tables=[runs,plots]"],
            "store.tables[1]='plots': must be one of 'runs', 'events', 'history', 'channels',"
            " 'failures', 'sensor_params', 'navigator_params'",
        ),
        (["store.root=''"], "store.root='': must not be empty"),
        (["store.sweep_id=a/b"], "store.sweep_id='a/b': must be a non-empty name without '/'"),
    ],
)
def test_validation_message_names_key_and_value(overrides: list[str], message: str) -> None:
    with pytest.raises(ConfigError) as err:
        compose([*SAMPLE, *overrides])
    text = str(err.value)
    assert text == message
    assert "\n" not in text


def test_every_problem_is_reported_on_one_line() -> None:
    cfg = replace(
        FIG7,
        program=replace(FIG7.program, dt_s=0.0),
        wind=replace(FIG7.wind, speed_kt=200.0),
    )
    with pytest.raises(ConfigError) as err:
        validate(cfg)
    assert str(err.value) == (
        "program.dt_s=0.0: must be in (0, 0.1]; wind.speed_kt=200.0: must be in [0, 100]"
    )


def test_config_error_is_a_value_error() -> None:
    assert issubclass(ConfigError, ValueError)


def test_to_dict_is_json_and_round_trips() -> None:
    data = to_dict(FIG7)
    assert data["route"]["latitude_deg"] == list(WLA)
    assert json.loads(json.dumps(data)) == data
    assert from_omegaconf(data) == FIG7


def test_flat_items_uses_dotted_keys() -> None:
    items = flat_items(FIG7)
    assert items["program.dt_s"] == 0.05
    assert items["aircraft.earth_radius_ft"] == RE
    assert items["route.turn_center"] == list(IC)
    assert items["sensors.mls.bias_sd"][2] == 4.0  # nested sections flatten too

    def leaves(node: dict) -> int:
        return sum(leaves(v) if isinstance(v, dict) else 1 for v in node.values())

    assert len(items) == leaves(to_dict(FIG7))


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"wind": {"speed_kt": "30"}}, "wind.speed_kt='30': must be a number"),
        ({"program": {"navigator": 1}}, "program.navigator=1: must be true or false"),
        ({"route": {"turn_center": [0, True]}}, "route.turn_center[1]=True: must be an integer"),
        ({"wind": 3}, "wind=3: must be a mapping"),
        (
            {"runway": {"psir": 30}},
            "runway.psir: unknown key (allowed: gpip_ft, localizer_distance_ft, heading_deg,"
            " glideslope_deg)",
        ),
    ],
)
def test_from_plain_mapping_checks_types(data: dict, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        from_omegaconf(data)
    assert str(err.value) == message
