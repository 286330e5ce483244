# @package _global_
# The users' guide sample deck, GENERAL.INP of Fig. 7, namelist by namelist.
# Use: finds run +experiment=users_guide_sample
defaults:
  - override /route: users_guide_sample   # STARTER
  - override /failures: users_guide_el2_bias   # FPMLS: TFML(5,2)=75.0
  - override /navigator: users_guide_sample    # FILTIN

program:
  # PROGCN. Fig. 7 has FILTER=T and IEST=1: the navigator runs (with its detectors) and
  # guidance flies on its estimates. program.navigator=false program.guidance_source=truth
  # flies the sample on the truth.
  navigator: true
  guidance_source: estimate
  stop_time_s: 300.0        # TSTOP
  # PRNTPL
  cpu_check: true           # CPUCHK=T
  history: true             # PLOTS=T
  echo_config: true         # OUTPS=T
  print_header_every: 10    # IHEAD
  print_every: 0            # IPRNT: no time history printout
  history_every: 20         # NTICK: every 1 s at dt_s=0.05

aircraft:                   # ACSTAT
  pitch_deg: -2.4383        # PITCH
  roll_deg: 0.0             # ROLL
  yaw_deg: 170.0            # YAW
  latitude_deg: 40.29510787 # RINLA
  longitude_deg: -77.14320754 # RINLO
  roll_rate_dps: 0.0        # PDEG
  pitch_rate_dps: 0.0       # QDEG
  yaw_rate_dps: 0.0         # RDEG
  airspeed_kt: 145.0        # AIRSPE
  height_ft: 3106.4         # HIGHT
  weight_lb: 80000.0        # WEIGHT
  cg_mac_percent: 20.0      # CG
  thrust_lb: 13900.0        # THRUST
  earth_radius_ft: 20914003.03 # RE

wind:                       # WINDAT
  shear: false              # SHEAR=F
  gust_kind: thunderstorm   # IGUST=1
  gust_sd_fps: 2.0          # SDSUBW
  gust: false               # GUST=F
  direction_deg: 165.0      # PSIW: 30 kt toward 165 deg, a headwind on final
  speed_kt: 30.0            # WINDSS

runway:                     # GSLOC: default GS & LOC geometry
  heading_deg: 30.0         # PSIR

sensors:                    # SENSOR.INP of Fig. 7: everything else is defaulted
  rate_gyro: {replicas: 2}        # MPRG IREPRG=2
  accelerometer: {replicas: 2}    # MPLA IREPLA=2
  attitude_gyro: {replicas: 2}    # MPAG IREPAG=2
  radar_altimeter: {replicas: 2}  # MPRA IREPRA=2
  airspeed: {replicas: 2}         # MPAS IREPAS=2
  mls:                            # MPMLS IREPML=2, SDBML(3)=SDBML(6)=4.0: 4 m n.o.b. on range
    replicas: 2
    bias_sd: [0.03, 0.03, 4.0, 0.03, 0.03, 4.0, 0.03, 0.03, 14.0]
