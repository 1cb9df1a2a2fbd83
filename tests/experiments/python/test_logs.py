"""Recorded logs from Python against the CLI: armtwin.log's scores are `armtwin log --json`'s, its
per-row errors give those scores, a filter class run over a trial's arrays reproduces the log
scorer, and the BROAD table is the one `armtwin broad` prints."""

import json

import numpy as np
import pytest

import armtwin
from quaternion_error import total_error_rad

TRIAL = "24_disturbed_tapping_A.csv"


@pytest.mark.parametrize("algorithm", ["mahony_ekf", "mahony", "vqf"])
def test_given_a_broad_trial_when_scored_from_python_then_the_scores_are_the_clis(algorithm, broad_dir, cli, tmp_path):
    # GIVEN `armtwin log TRIAL --algorithm A --json FILE`
    cli("log", broad_dir / TRIAL, "--algorithm", algorithm, "--json", tmp_path / "log.json")
    expected = json.loads((tmp_path / "log.json").read_text())
    # WHEN the module scores the same trial with the same filter
    r = armtwin.log(broad_dir / TRIAL, algorithm=algorithm)
    # THEN its scores are the same numbers
    assert r["scores"] == expected
    assert r["algorithm"] == algorithm
    # and the RMS of its per-row errors are those scores
    est = expected["estimate"]
    e = r["errors"]
    assert e["t_s"].shape == e["total_deg"].shape
    for part in ("total", "heading", "inclination"):
        rms = float(np.sqrt(np.mean(e[f"{part}_deg"] ** 2)))
        assert rms == pytest.approx(est[f"{part}_rms_deg"], rel=1e-9)
    after = r["mahony_ekf"]["after"]["total_deg"]
    assert len(after) == expected["scored_samples"]
    assert float(np.sqrt(np.mean(after ** 2))) == pytest.approx(
        expected["after_correction_mahony_ekf"]["total_rms_deg"], rel=1e-9)


def total_error_deg(q_est, q_ref):
    """2 atan2(|v|, |w|) of q_est * conj(q_ref) [deg]."""
    return np.degrees(total_error_rad(q_est, q_ref))


@pytest.mark.parametrize("cls, algorithm", [(armtwin.Madgwick, "madgwick"), (armtwin.Vqf, "vqf")])
def test_given_a_trials_arrays_when_a_filter_class_runs_over_them_then_it_scores_as_the_log_scorer(cls, algorithm, broad_dir):
    # GIVEN a trial's samples as arrays
    trial = armtwin.read_trial(broad_dir / TRIAL)
    t = trial["t_s"]
    assert trial["gyr_rad_s"].shape == (len(t), 3) and trial["q_ref_WS"].shape == (len(t), 4)
    # WHEN the filter runs over them with the log scorer's steps (the first one nominal, then the
    # rows' own) and is scored where a row counts and has a reference
    dt = np.diff(t, prepend=t[0] - (t[1] - t[0]))
    out = cls(dt_s=t[1] - t[0]).update_batch(trial["gyr_rad_s"], trial["acc_m_s2"], trial["mag_uT"], dt)
    counts = trial["scored"] & ~np.isnan(trial["q_ref_WS"][:, 0]) & out["initialised"]
    err = total_error_deg(out["q_WS"][counts], trial["q_ref_WS"][counts])
    # THEN the errors, row for row, are armtwin.log's for that filter
    r = armtwin.log(broad_dir / TRIAL, algorithm=algorithm)
    assert np.array_equal(t[counts], r["errors"]["t_s"])
    np.testing.assert_allclose(err, r["errors"]["total_deg"], rtol=0, atol=1e-9)


def test_given_the_shipped_trials_when_the_broad_table_is_made_then_it_is_what_the_cli_prints(broad_dir, cli, tmp_path):
    # GIVEN `armtwin broad`'s printed table and its --json
    printed = cli("broad", "--data", broad_dir, "--json", tmp_path / "broad.json")
    expected = json.loads((tmp_path / "broad.json").read_text())
    # WHEN the module scores the six trials
    table = armtwin.broad_table(broad_dir)
    # THEN its object is the CLI's
    assert armtwin.broad(broad_dir) == expected
    # and every printed cell (two decimals, as printf rounds) is its table's
    rows = {ln.split()[0]: ln for ln in printed.splitlines()[2:]}
    for trial, values in list(table["trials"].items()) + [("mean", table["mean"])]:
        cells = [x for x in rows[trial[:2] if trial != "mean" else trial].split()[1:] if x != "/"]
        assert [f"{v:.2f}" for v in values.ravel()] == cells, trial
    assert len(table["columns"]) == 8


def test_given_a_directory_of_trials_when_logged_then_the_mean_is_the_clis(broad_dir, cli, tmp_path):
    # GIVEN two trials in a directory and `armtwin log DIR --json`
    d = tmp_path / "two"
    d.mkdir()
    for f in (TRIAL, "02_undisturbed_slow_rotation_B.csv"):
        (d / f).symlink_to(broad_dir / f)
    cli("log", d, "--algorithm", "madgwick", "--json", tmp_path / "two.json")
    expected = json.loads((tmp_path / "two.json").read_text())
    # WHEN the module logs the directory
    r = armtwin.log(d, algorithm="madgwick")
    # THEN one result per trial, in name order, and the CLI's mean
    assert [x["path"] for x in r["logs"]] == sorted(str(d / f) for f in (TRIAL, "02_undisturbed_slow_rotation_B.csv"))
    assert r["mean"] == expected["mean"]["estimate"]


def test_given_a_missing_trial_when_logged_then_the_error_names_it(tmp_path):
    with pytest.raises(Exception, match="nope.csv"):
        armtwin.log(tmp_path / "nope.csv")
