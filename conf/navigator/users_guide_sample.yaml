# FILTIN of Fig. 7: the IMU attitudes are used (IIMUF=1; Fig. 8 Table III lists them) and
# the bias filter identifies the six input biases (INOBPS=1..6); the rest is defaulted.
defaults:
  - default
  - _self_

use_imu_attitude: true         # IIMUF=1
bias_states: [accel_x, accel_y, accel_z, rate_gyro_p, rate_gyro_q, rate_gyro_r]  # INOBPS
# the detector priors and healer thresholds Fig. 8 Tables IV-V print for the sample
failure_prior: [4.6e-9, 4.6e-9, 4.6e-9, 4.6e-9, 4.6e-9, 4.6e-10, 3.5e-9, 3.5e-9, 3.5e-9,
  3.15e-8, 2.25e-8, 2.25e-8, 2.25e-9, 3.5e-10]                                  # PRIORI
dual_failure_prior: [1.225e-14, 1.225e-14, 1.225e-14]                             # PRIORJ
bias_threshold: [0.2, 0.2, 0.2, 1.2e-3, 1.2e-3, 1.2e-3, 0.06, 0.06, 12.0, 1.2, 0.2, 0.2,
  0.2, 0.61]                                                                       # BTHRSH
failure_threshold: [0.5, 0.5, 0.5, 1.2e-2, 1.2e-2, 1.2e-2, 0.15, 0.15, 20.0, 2.5, 0.5, 0.5,
  0.5, 1.5]                                                                        # FTHRSH
