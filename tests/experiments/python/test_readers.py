"""The readers of armtwin's files (armtwin.io) on files the CLI writes: a run's series, a tune's
trace, best.toml, journal and scores, a twin recording and its raw log; and on hand-made files
for the edge cases."""

import struct

import numpy as np
import pytest

import armtwin

TRIAL = "24_disturbed_tapping_A.csv"


def test_given_a_csv_with_text_and_empty_cells_when_read_then_columns_are_typed_by_content(tmp_path):
    # GIVEN a CSV with a text column and an empty number (scores.csv's seed of a log)
    p = tmp_path / "t.csv"
    p.write_text("set,seed,objective_s\ntrain,6,1.5\nheld_out,,2.25\n")
    # WHEN read
    t = armtwin.read_csv(p)
    # THEN text stays text, numbers are floats and the empty cell NaN; lookups take a unit suffix
    assert list(t) == ["set", "seed", "objective_s"]
    assert t["set"].tolist() == ["train", "held_out"]
    assert t["seed"][0] == 6.0 and np.isnan(t["seed"][1])
    assert armtwin.column(t, "objective").tolist() == [1.5, 2.25]
    with pytest.raises(KeyError, match="no column 'worst'"):
        armtwin.column(t, "worst")
    # a unit suffix wins over a longer name that shares the prefix; two other names are ambiguous
    assert armtwin.column({"q_elbow_rad": 1, "q_elbow_flexion_rad": 2}, "q_elbow") == 1
    with pytest.raises(KeyError, match="ambiguous"):
        armtwin.column({"kp_a": 1, "kp_b": 2}, "kp")


def test_given_a_cli_run_when_its_series_is_read_then_it_holds_the_runs_angles_in_degrees(short_scenario, cli, tmp_path):
    # GIVEN `armtwin run` (series.csv at every 10th tick, angles to 1e-5 deg) and the same run here
    cli("run", short_scenario, "-o", tmp_path / "run")
    r = armtwin.run(short_scenario, every=10)
    # WHEN the run directory is read
    d = armtwin.read(tmp_path / "run")
    s = d["series"]
    # THEN the series' times and angles are the run's, to the file's five decimals
    assert set(d) == {"metrics", "series", "truth", "scenario"}
    np.testing.assert_allclose(s["t_s"], r["t_s"], rtol=0, atol=5e-4)
    for n in ("upper_arm", "forearm"):
        both = r["valid"]["upper_arm"] & r["valid"]["forearm"]  # series.csv: both nodes running
        np.testing.assert_allclose(s[n]["true_rpy_deg"], np.degrees(r["truth"][n]["rpy_rad"]), rtol=0, atol=5.1e-6)
        np.testing.assert_allclose(s[n]["after_rpy_deg"][both], np.degrees(r["after"][n]["rpy_rad"][both]),
                                   rtol=0, atol=5.1e-6)
        np.testing.assert_allclose(s[n]["before_q_WS"][both], r["before"][n]["q_WS"][both], rtol=0, atol=5.1e-8)
        assert np.isnan(s[n]["after_rpy_deg"][~both]).all()
    assert d["metrics"]["scenario"] == "py_static"
    assert d["scenario"]["scenario"]["duration"] == "3 s"


@pytest.fixture(scope="module")
def tuned(broad_dir, cli, tmp_path_factory):
    """A small tune of kp on one BROAD trial (about a second)."""
    d = tmp_path_factory.mktemp("tune")
    (d / "def.toml").write_text(
        '[tune]\nname = "py_small"\nsensitivity_points = 3\n\n[search]\ngrid = 3\nmax_evals = 6\n\n'
        '[[param]]\nkey = "kp"\nmin = 0.1\nmax = 2.0\nlog = true\n\n'
        f'[[train]]\nlog = "{(broad_dir / TRIAL).as_posix()}"\n')
    cli("tune", d / "def.toml", "-o", d / "out", "--no-plot", "-j", "2")
    return d / "out"


def test_given_a_tune_when_its_outputs_are_read_then_best_trace_and_journal_agree(tuned):
    # GIVEN a tune's best.toml, trace.csv and journal.tsv  WHEN read
    best = armtwin.read(tuned / "best.toml")
    trace = armtwin.read_trace(tuned / "trace.csv")
    journal = armtwin.read_journal(tuned / "journal.tsv")
    # THEN best.toml's kp is the trace's point of lowest objective (trace: 9 digits)
    kp_best = best["params"]["mahony_ekf"]["mahony_kp"]
    assert kp_best == float(np.float32(best["fusion"]["kp"]))
    i = int(np.argmin(trace["objective"]))
    assert armtwin.column(trace, "kp")[i] == pytest.approx(kp_best, rel=1e-6)
    assert trace["phase"][0] == "grid"
    assert np.array_equal(trace["index"], np.arange(len(trace["index"])))
    assert any("objective" in c for c in best["comments"])
    # and the journal holds every point of the trace (and the sensitivity probes) with the same
    # objectives, and the objective's parts (the trace's last four columns) beside each
    n = len(journal["objective"])
    assert journal["u"].shape == (n, 1) and journal["extra"].shape == (n, 4)
    for obj in trace["objective"]:
        assert np.min(np.abs(journal["objective"] - obj) / obj) < 1e-8, obj


def test_given_best_toml_when_the_trial_is_logged_with_it_then_the_score_is_scores_csvs(tuned, broad_dir):
    # GIVEN the tune's scores.csv (the objective with best.toml on the trial: total RMS after the EKF)
    scores = armtwin.read(tuned / "scores.csv")
    assert scores["set"].tolist() == ["train"]
    # WHEN the trial is logged with best.toml  THEN its total RMS is objective_best (9 digits)
    r = armtwin.log(broad_dir / TRIAL, fusion=tuned / "best.toml")
    assert r["scores"]["estimate"]["total_rms_deg"] == pytest.approx(scores["objective_best"][0], rel=1e-8)
    sens = armtwin.read_csv(tuned / "sensitivity.csv")
    assert sens["is_optimum"].sum() == 1


def raw_log(chunks):
    blob = b"ATWINRAW" + struct.pack("<II", 1, 0)
    for t_ns, data in chunks:
        blob += struct.pack("<qI", t_ns, len(data)) + data
    return blob


def test_given_a_raw_log_with_a_cut_last_chunk_when_read_then_the_whole_chunks_are_returned(tmp_path):
    # GIVEN docs/twin.md's layout: two chunks and a third cut short (a dead session's .part)
    p = tmp_path / "raw.atwr.part"
    p.write_bytes(raw_log([(5, b"ab"), (-7, b"cde"), (9, b"fghij")])[:-2])
    # WHEN read  THEN the first two chunks with their times
    r = armtwin.read(p)
    assert r["rx_ns"].tolist() == [5, -7]
    assert r["chunks"] == [b"ab", b"cde"] and r["data"] == b"abcde"
    (tmp_path / "bad.atwr").write_bytes(b"NOTARAW!" + bytes(8))
    with pytest.raises(ValueError, match="ATWINRAW"):
        armtwin.read_raw(tmp_path / "bad.atwr")


def test_given_a_twin_recording_when_read_then_frames_mirror_stats_and_raw_bytes_are_the_sessions(short_scenario, cli, tmp_path):
    # GIVEN the simulated device's byte stream in a file, replayed by the twin into a recording
    cap = tmp_path / "capture.bin"
    cli("device", short_scenario, "--file", cap, "--speed", "0", "-o", tmp_path / "dev")
    cli("twin", "--replay", cap, "--speed", "0", "--no-http", "-q", "-o", tmp_path / "rec",
        "--scenario", short_scenario)
    # WHEN the recording is read
    rec = armtwin.read(tmp_path / "rec")
    # THEN the raw log holds every byte of the capture, the frames are the accepted ones with
    # their quaternions, and the mirror reads as a truth with the arm's joints
    assert rec["raw"]["data"] == cap.read_bytes()
    frames = rec["frames"]
    assert len(frames["seq"]) == rec["stats"]["frames"]["accepted"] > 0
    q = np.column_stack([frames[f"after_fa_q{c}"] for c in "wxyz"])
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
    assert np.all(np.diff(frames["t_s"]) > 0)
    assert "elbow_flexion" in rec["mirror"]["joints"]["names"]
    assert rec["mirror"]["forearm"]["q_WS"].shape[1] == 4
    # and the device's truth reads as the run's truth does
    dev = armtwin.read(tmp_path / "dev" / "truth.csv")
    assert dev["upper_arm"]["f_S_m_s2"].shape[1] == 3
