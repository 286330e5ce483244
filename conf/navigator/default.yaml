# FILTIN: the no-fail filter (users' guide §3.4) with the guide's defaults. Vectors in
# Table 1 order use the guide's units per element; docs/glossary.md lists them.
use_imu_attitude: false        # IIMUF
bias_states: []                # INOBPS (sensor names, e.g. [accel_x, rate_gyro_p])
input_noise_sd_mps2: []        # SIG(1..3); [] = SDNLA of replica 1
input_noise_sd_dps: []         # SIG(4..6); [] = SDNRG of replica 1
wind_noise_sd_mps: [0.0, 0.0]  # SIG(7..8), per square-root second
measurement_noise_sd: []       # SIG(9..16); [] = 2·SDNML, SDMNAS·AIRSPE, SDNAG, SDNRA
bias_sd: [0.3048, 0.3048, 0.3048, 0.256, 0.256, 0.256, 0.09, 0.09, 90.0, 1.5, 0.8, 0.8, 2.4, 1.0]  # PBF0I
initial_error_sd: [15.0, 15.0, 5.0, 1.5, 1.5, 1.5, 0.1, 0.1, 0.2, 0.5, 0.5]    # SDXIC
initial_sd: [40.0, 40.0, 30.0, 4.0, 4.0, 1.25, 0.5, 0.5, 1.5, 0.75, 0.75]      # SDPIC
position_bound_m: 200.0        # POSBND
velocity_bound_mps: 30.0       # VELBND
angle_bound_deg: 10.0          # ANGBND
radar_height_m: 30.48          # HRADAR
# failure detection, isolation and healing (docs/detection.md)
detectors: true                # ICNTRL=0: detectors run with the filter (false: ICNTRL=1)
detector: glr                  # glr (FINDS' bank) | innovation_gate (the PX4/ArduPilot baseline)
gate_sigmas: 5.0               # the baseline's innovation gate (σ)
detect_inputs: false           # accelerometer and rate-gyro detectors (need navigator=matched)
detect_ramps: false            # single MLS and RA replicas' ramp hypothesis (need navigator=matched)
simultaneous_mls: false        # the PRIORJ hypotheses (docs/detection.md: their limits)
max_redundancy: 3              # replicas per type the navigator uses (2: FINDS 3.0)
window_s: 1.0                  # WINDOW: decision window (s)
estimation_windows: [3, 3, 3, 3, 3, 3, 1, 1, 1, 1, 1, 1, 1, 1]   # KMXEWH (WINDOWs)
healing_windows: 3             # KMXHLR (WINDOWs)
# PRIORI = 1e-5/22 per sensor type, PRIORJ = (1e-5/22)^2
failure_prior: [4.5454545454545457e-07, 4.5454545454545457e-07, 4.5454545454545457e-07,
  4.5454545454545457e-07, 4.5454545454545457e-07, 4.5454545454545457e-07,
  4.5454545454545457e-07, 4.5454545454545457e-07, 4.5454545454545457e-07,
  4.5454545454545457e-07, 4.5454545454545457e-07, 4.5454545454545457e-07,
  4.5454545454545457e-07, 4.5454545454545457e-07]
dual_failure_prior: [2.066115702479339e-13, 2.066115702479339e-13, 2.066115702479339e-13]
bias_threshold: [0.3, 0.3, 0.3, 8.34e-5, 8.34e-5, 8.34e-5, 0.09, 0.09, 9.0, 1.7, 0.3, 0.3,
  0.3, 0.6]                    # BTHRSH (Table 1 units)
failure_threshold: [0.5, 0.5, 0.5, 0.1, 0.1, 0.1, 0.1, 0.1, 30.0, 3.0, 0.5, 0.5, 0.5, 1.0]  # FTHRSH
