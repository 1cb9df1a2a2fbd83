gyroscope_noise_density: "1e-4"
gyroscope_noise_density: .nan
[unclosed
