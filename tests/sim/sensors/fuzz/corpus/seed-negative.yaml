gyroscope_noise_density: -1
gyroscope_random_walk: 1e-5
accelerometer_noise_density: 2e-3
accelerometer_random_walk: 3e-3
