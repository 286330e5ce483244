# A no-fail filter whose error model covers the sensor models' (docs/navigator.md): every
# normal operating bias the filter sees is a bias state with the prior σ the sensor models
# draw it from, the input triads' misalignments and scale factors are estimated, and the
# initial covariance is the distribution the initial error is drawn from.
# It keeps the sample's detector priors and healer thresholds. Use: navigator=matched
defaults:
  - users_guide_sample
  - _self_

use_imu_attitude: true
bias_states: [accel_x, accel_y, accel_z, rate_gyro_p, rate_gyro_q, rate_gyro_r,
  mls_azimuth, mls_elevation, mls_range, airspeed, attitude_phi, attitude_theta,
  attitude_psi, radar_altimeter, rate_gyro_misalignment, accelerometer_misalignment,
  rate_gyro_scale_factor, accelerometer_scale_factor]
bias_sd: []                     # from the sensor models (SDBLA ... SDBRA)
initial_sd: [15.0, 15.0, 5.0, 1.5, 1.5, 1.5, 0.1, 0.1, 0.2, 0.5, 0.5]   # = SDXIC
detect_inputs: true              # the error model covers the triads': input detectors on
detect_ramps: true               # and the single outputs' ramp hypothesis
