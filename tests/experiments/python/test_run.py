"""armtwin.run against the CLI's files and the metrics' own numbers: the arrays have the scenario's
length, equal the truth.csv `armtwin run` writes, and their statistics recomputed with NumPy give
metrics.json's."""

import json
import math

import numpy as np
import pytest

import armtwin
from quaternion_error import total_error_rad

NODES = ("upper_arm", "forearm")
METHODS = ("before", "after")


@pytest.fixture(scope="module")
def full_run(short_scenario):
    return armtwin.run(short_scenario)


def test_given_a_3s_scenario_when_run_then_every_array_has_one_row_per_1khz_tick(full_run):
    # GIVEN the 3 s static scenario at 1 kHz  WHEN run with every tick kept
    r = full_run
    # THEN 3000 rows at t = k ms, in every array
    assert r["t_s"].shape == (3000,)
    assert np.array_equal(r["k"], np.arange(3000))
    np.testing.assert_allclose(r["t_s"], np.arange(3000) * 1e-3, rtol=0, atol=1e-12)
    for n in NODES:
        assert r["truth"][n]["q_WS"].shape == (3000, 4)
        assert r["truth"][n]["omega_S_rad_s"].shape == (3000, 3)
        for m in METHODS:
            assert r[m][n]["q_WS"].shape == (3000, 4)
            assert r[m][n]["rpy_rad"].shape == (3000, 3)
            assert r["errors"][m][n]["total_rad"].shape == (3000,)
        assert r["valid"][n].dtype == bool and r["valid"][n].any()
    assert r["joints"]["true_rad"]["elbow_flexion"].shape == (3000,)
    assert r["metrics"]["scored_samples"] == int((r["scored"]["upper_arm"] & r["scored"]["forearm"]).sum())
    assert not r["failed"]


def test_given_a_duration_override_when_run_then_the_run_is_that_long(short_scenario):
    # GIVEN the scenario  WHEN run for 2 s instead of its 3 s, keeping every 10th tick
    r = armtwin.run(short_scenario, duration="2 s", every=10)
    # THEN 200 rows, 10 ms apart, and the metrics' duration is 2 s
    assert r["t_s"].shape == (200,)
    assert np.array_equal(r["k"], np.arange(0, 2000, 10))
    assert r["metrics"]["duration_s"] == 2.0
    assert armtwin.run(short_scenario, duration=1.5, every=10)["t_s"].shape == (150,)


def test_given_the_cli_run_when_run_from_python_then_its_truth_csv_holds_the_same_numbers(short_scenario, cli, tmp_path):
    # GIVEN `armtwin run` of the scenario (truth.csv at every 10th tick)
    cli("run", short_scenario, "-o", tmp_path / "cli")
    from_cli = armtwin.read_truth(tmp_path / "cli" / "truth.csv")
    # WHEN the module runs it keeping the same ticks, and writing its own files too
    r = armtwin.run(short_scenario, every=10, out=tmp_path / "py")
    # THEN the truth is the same doubles (the CSV keeps shortest round-trip numbers)
    assert np.array_equal(r["t_s"], from_cli["t_s"])
    assert np.array_equal(r["k"], from_cli["k"])
    for n in NODES:
        for key, a in r["truth"][n].items():
            assert np.array_equal(a, from_cli[n][key]), (n, key)
    for j, a in r["joints"]["true_rad"].items():
        assert np.array_equal(a, from_cli["joints"]["true_rad"][j]), j
    # and the files it wrote are the CLI's, byte for byte (metrics: all but the wall time)
    for f in ("truth.csv", "series.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    m_cli = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    m_py = json.loads((tmp_path / "py" / "metrics.json").read_text())
    for m in (m_cli, m_py, r["metrics"]):
        for key in ("wall_s", "revision", "scenario_file"):
            m.pop(key, None)
    assert m_py == m_cli
    assert r["metrics"] == m_cli


def stats_deg(e_rad):
    """mean, rms, max |.|, population std, in degrees: docs/metrics.md's statistics."""
    e = np.degrees(e_rad)
    return e.mean(), math.sqrt((e * e).mean()), np.abs(e).max(), e.std()


def test_given_the_error_arrays_when_their_statistics_are_recomputed_then_they_are_the_metrics(full_run):
    # GIVEN a run's per-tick errors and its metrics
    r = full_run
    for n in NODES:
        mask = r["scored"][n]
        for m in METHODS:
            e = r["errors"][m][n]
            got = r["metrics"]["nodes"][n][m]
            # WHEN the statistics are taken with NumPy over the scored ticks
            # THEN they equal the runner's streaming ones (Welford's) to rounding
            for a, angle in enumerate(("roll", "pitch", "yaw")):
                mean, rms, mx, std = stats_deg(e["rpy_rad"][mask, a])
                ref = got[angle]
                assert ref["samples"] == int(mask.sum())
                assert mean == pytest.approx(ref["mean_deg"], rel=1e-9, abs=1e-12)
                assert rms == pytest.approx(ref["rms_deg"], rel=1e-9)
                assert mx == ref["max_deg"]
                assert std == pytest.approx(ref["std_deg"], rel=1e-6, abs=1e-12)
            for part in ("total", "heading", "inclination"):
                _, rms, mx, _ = stats_deg(e[f"{part}_rad"][mask])
                assert rms == pytest.approx(got[part]["rms_deg"], rel=1e-9)
                assert mx == got[part]["max_deg"]


def test_given_the_estimates_and_truth_when_errors_are_recomputed_then_they_are_the_runs(full_run):
    # GIVEN a run's estimates and truth
    r = full_run
    for n in NODES:
        v = r["valid"][n]
        for m in METHODS:
            # WHEN the errors are worked out again from them
            d = r[m][n]["rpy_rad"][v] - r["truth"][n]["rpy_rad"][v]
            wrapped = np.arctan2(np.sin(d), np.cos(d))
            total = total_error_rad(r[m][n]["q_WS"][v], r["truth"][n]["q_WS"][v])
            # THEN they are the run's, and NaN where the node had no estimate
            np.testing.assert_allclose(r["errors"][m][n]["rpy_rad"][v], wrapped, rtol=0, atol=1e-12)
            np.testing.assert_allclose(r["errors"][m][n]["total_rad"][v], total, rtol=0, atol=1e-9)
            assert np.isnan(r["errors"][m][n]["total_rad"][~v]).all()
            assert np.isnan(r[m][n]["q_WS"][~v]).all()


def test_given_a_misspelt_override_when_run_then_the_scenario_error_names_the_key(short_scenario):
    # GIVEN an override of a key the scenario reader does not know  WHEN run
    # THEN a ScenarioError (a ValueError) names the key
    with pytest.raises(armtwin.ScenarioError, match="scenario.durration"):
        armtwin.run(short_scenario, overrides={"scenario.durration": "2 s"})
    with pytest.raises(ValueError, match="every"):
        armtwin.run(short_scenario, every=0)


def test_given_a_fusion_override_when_run_then_the_estimate_changes_and_the_truth_does_not(short_scenario, full_run):
    # GIVEN the scenario with the Mahony gain raised tenfold  WHEN run
    r = armtwin.run(short_scenario, overrides={"fusion.kp": 5.0}, every=1)
    # THEN the truth is the same and the estimate is not
    assert np.array_equal(r["truth"]["forearm"]["q_WS"], full_run["truth"]["forearm"]["q_WS"])
    v = r["valid"]["forearm"] & full_run["valid"]["forearm"]
    assert not np.array_equal(r["before"]["forearm"]["q_WS"][v], full_run["before"]["forearm"]["q_WS"][v])


def test_given_the_scenario_when_its_truth_is_taken_alone_then_it_is_the_runs(short_scenario, full_run):
    # GIVEN the scenario  WHEN its physics runs alone  THEN its truth is the full run's
    t = armtwin.truth(short_scenario)
    assert np.array_equal(t["t_s"], full_run["t_s"])
    for n in NODES:
        for key, a in t["truth"][n].items():
            assert np.array_equal(a, full_run["truth"][n][key]), (n, key)
