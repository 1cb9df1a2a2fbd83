"""The fusion filters as Python classes: attitude at rest against a hand-built one, pure gyro
integration against its closed form, the batch call against per-sample updates bit for bit, and
the parameter keywords."""

import math

import numpy as np
import pytest

import armtwin

G = 9.80665
M_W_UT = np.array([0.0, 20.0, -40.0])  # north (+y), pointing down: a northern field, declination 0
FILTERS = (armtwin.MahonyEkf, armtwin.Mahony, armtwin.Madgwick, armtwin.Vqf)


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hamilton(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def angle_between(q1, q2):
    """The rotation angle between two attitudes [rad] (sign-invariant)."""
    d = min(1.0, abs(float(np.dot(q1, q2))) / (np.linalg.norm(q1) * np.linalg.norm(q2)))
    return 2.0 * math.acos(d)


def resting_samples(roll, pitch, yaw, n):
    """A sensor at rest in q_WS = Rz(yaw) Ry(pitch) Rx(roll): f_S = R^T (0, 0, g), m_S = R^T m_W."""
    r = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
    return np.zeros((n, 3)), np.tile(r.T @ [0.0, 0.0, G], (n, 1)), np.tile(r.T @ M_W_UT, (n, 1))


def test_given_a_sensor_rolled_30deg_at_rest_when_each_filter_starts_then_it_reads_cos15_sin15():
    # GIVEN a level field and gravity seen by a sensor rolled 30 deg about x
    # WHEN each filter takes one sample
    # THEN its attitude is q = (cos 15 deg, sin 15 deg, 0, 0) and its Euler angles (30, 0, 0) deg
    expected = np.array([math.cos(math.radians(15)), math.sin(math.radians(15)), 0.0, 0.0])
    gyr, acc, mag = resting_samples(math.radians(30), 0.0, 0.0, 1)
    for cls in (armtwin.MahonyEkf, armtwin.Mahony, armtwin.Madgwick):
        f = cls()
        f.update(gyr[0], acc[0], mag[0])
        assert f.initialised, cls.__name__
        assert angle_between(f.q_WS, expected) < 1e-5, cls.__name__
        np.testing.assert_allclose(f.rpy_rad, [math.radians(30), 0.0, 0.0], atol=1e-5)


@pytest.mark.parametrize("cls, tol_rad", [
    (armtwin.MahonyEkf, 1e-5), (armtwin.Mahony, 1e-5),
    # Madgwick moves by a fixed-length gradient step of beta * dt each sample: at rest it circles
    # its fixed point within a few such steps.
    (armtwin.Madgwick, 3 * 0.041 * 0.01),
    (armtwin.Vqf, 1e-4),
])
def test_given_60s_at_rest_in_a_general_attitude_when_filtered_then_the_attitude_is_the_hand_built_one(cls, tol_rad):
    # GIVEN 60 s at 100 Hz at rest in roll 30, pitch -20, yaw 40 deg (z-y-x)
    roll, pitch, yaw = map(math.radians, (30.0, -20.0, 40.0))
    gyr, acc, mag = resting_samples(roll, pitch, yaw, 6000)
    # WHEN the filter runs over them
    out = cls(dt_s=0.01).update_batch(gyr, acc, mag)
    # THEN its last attitude is qz(yaw) * qy(pitch) * qx(roll), and its Euler angles those three
    qx = [math.cos(roll / 2), math.sin(roll / 2), 0, 0]
    qy = [math.cos(pitch / 2), 0, math.sin(pitch / 2), 0]
    qz = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
    expected = hamilton(hamilton(qz, qy), qx)
    assert out["q_WS"].shape == (6000, 4) and out["rpy_rad"].shape == (6000, 3)
    assert angle_between(out["q_WS"][-1], expected) < tol_rad
    np.testing.assert_allclose(out["rpy_rad"][-1], [roll, pitch, yaw], atol=2 * tol_rad)


def test_given_no_corrections_when_turning_at_a_constant_rate_then_the_yaw_is_rate_times_time():
    # GIVEN Mahony with both gains 0 and no magnetometer: the gyro alone
    f = armtwin.Mahony(kp=0.0, ki=0.0, use_magnetometer=False, dt_s=0.01)
    gyr = np.tile([0.0, 0.0, 0.5], (101, 1))
    acc = np.tile([0.0, 0.0, G], (101, 1))
    # WHEN it turns at 0.5 rad/s about z for 100 steps of 10 ms (the first sample initialises)
    out = f.update_batch(gyr, acc)
    # THEN the yaw is 0.5 rad/s * 1 s, and the tilt stays 0
    np.testing.assert_allclose(out["rpy_rad"][-1], [0.0, 0.0, 0.5], atol=2e-6)


def moving_samples(n, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.005
    gyr = np.column_stack([0.8 * np.sin(2.1 * t), 0.5 * np.cos(1.3 * t), 0.3 * np.sin(0.7 * t)])
    gyr += rng.normal(0.0, 0.01, (n, 3))
    acc = np.array([0.0, 0.0, G]) + rng.normal(0.0, 0.3, (n, 3))
    mag = M_W_UT + rng.normal(0.0, 0.5, (n, 3))
    dt = 0.005 + rng.uniform(-1e-4, 1e-4, n)
    return gyr, acc, mag, dt


@pytest.mark.parametrize("cls", FILTERS)
def test_given_the_same_samples_when_run_as_a_batch_or_one_by_one_then_the_estimates_are_bit_identical(cls):
    # GIVEN 2000 noisy moving samples with uneven time steps, the magnetometer missing (NaN) on
    # every fifth
    gyr, acc, mag, dt = moving_samples(2000, seed=3)
    mag[::5] = np.nan
    # WHEN one filter takes them as a batch and another one sample at a time
    batch = cls(dt_s=0.005).update_batch(gyr, acc, mag, dt)
    single = cls(dt_s=0.005)
    q, rpy, init = [], [], []
    for k in range(len(gyr)):
        single.update(gyr[k], acc[k], mag[k], dt[k])
        q.append(single.q_WS)
        rpy.append(single.rpy_rad)
        init.append(single.initialised)
    # THEN every output is the same, bit for bit
    assert np.array_equal(batch["q_WS"], np.array(q))
    assert np.array_equal(batch["rpy_rad"], np.array(rpy))
    assert np.array_equal(batch["initialised"], np.array(init))
    if cls is armtwin.MahonyEkf:
        assert np.array_equal(batch["q_after_WS"], batch["q_WS"])
        assert batch["q_before_WS"].shape == (2000, 4)
    # and a batch continues from the state the filter is in
    second = cls(dt_s=0.005)
    second.update_batch(gyr[:700], acc[:700], mag[:700], dt[:700])
    rest = second.update_batch(gyr[700:], acc[700:], mag[700:], dt[700:])
    assert np.array_equal(rest["q_WS"], batch["q_WS"][700:])


def test_given_keywords_when_a_filter_is_built_then_its_params_hold_them_as_floats():
    # GIVEN the Mahony-EKF's gain by its [fusion] key and a covariance by its member path
    f = armtwin.MahonyEkf(kp=1.25, ekf_r0_rad2=[1e-3, 2e-3, 3e-3])
    # THEN the parameters hold the float values
    p = f.params
    assert p["mahony_kp"] == 1.25
    assert p["ekf_r0_rad2"] == [float(np.float32(1e-3)), float(np.float32(2e-3)), float(np.float32(3e-3))]
    assert armtwin.Madgwick(beta_rad_s=0.1).params["beta_rad_s"] == float(np.float32(0.1))
    assert armtwin.Vqf(tau_acc_s=2.0).params["tau_acc_s"] == 2.0
    # and the paper's preset is the paper's gains (kp = 1, ki = kp * 0.1)
    paper = armtwin.MahonyEkf(preset="paper").params
    assert paper["mahony_kp"] == 1.0 and paper["mahony_ki"] == float(np.float32(0.1))


def test_given_bad_keywords_when_a_filter_is_built_then_the_error_names_them():
    with pytest.raises(TypeError, match="unknown parameter 'kq'"):
        armtwin.MahonyEkf(kq=1.0)
    with pytest.raises(ValueError, match="mahony_kp"):
        armtwin.MahonyEkf(kp=-1.0)
    with pytest.raises(TypeError, match="set the same parameter"):
        armtwin.MahonyEkf(kp=1.0, mahony_kp=2.0)
    with pytest.raises(ValueError, match="three values"):
        armtwin.MahonyEkf().update([0, 0], [0, 0, G])


def test_given_a_fusion_file_when_a_filter_reads_it_then_its_values_are_the_files(tmp_path):
    # GIVEN a [fusion] file with a gain, a quantity with its unit and Madgwick's beta
    p = tmp_path / "best.toml"
    p.write_text('[fusion]\nkp = 0.9\nrest_time = "2500 ms"\nmadgwick_beta = "0.1 rad/s"\n')
    # WHEN the filters and the reader take it
    mekf = armtwin.MahonyEkf(fusion=p.as_posix())
    read = armtwin.read_fusion_file(p.as_posix())
    # THEN the values are the file's, in SI units
    assert mekf.params["mahony_kp"] == float(np.float32(0.9))
    assert mekf.params["mahony_rest_min_s"] == 2.5
    assert armtwin.Madgwick(fusion=p.as_posix()).params["beta_rad_s"] == float(np.float32(0.1))
    assert read["mahony_ekf"] == mekf.params
    assert read["algorithm"] == "mahony_ekf"
