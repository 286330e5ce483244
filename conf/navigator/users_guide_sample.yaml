# FILTIN of Fig. 7: the IMU attitudes are used (IIMUF=1; Fig. 8 Table III lists them) and
# the bias filter identifies the six input biases (INOBPS=1..6); the rest is defaulted.
defaults:
  - default
  - _self_

use_imu_attitude: true         # IIMUF=1
bias_states: [accel_x, accel_y, accel_z, rate_gyro_p, rate_gyro_q, rate_gyro_r]  # INOBPS
