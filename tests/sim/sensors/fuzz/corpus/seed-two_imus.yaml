imu0:
  gyroscope_noise_density: 1e-4
imu1:
  gyroscope_noise_density: 1e-4
