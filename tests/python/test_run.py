"""dssdem.run, resume, open_run and Run: the CLI's run bit for bit, progress, Ctrl-C, failures."""

import filecmp
import json
import math
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import dssdem
from conftest import TINY_CASE, run_program


@pytest.fixture(scope="module")
def cli_and_python_runs(tmp_path_factory):
    """The tiny case run by the program and by Python, at 2 threads each."""
    base = tmp_path_factory.mktemp("runs")
    cli_dir, py_dir = str(base / "cli"), str(base / "python")
    code, stderr = run_program("run", TINY_CASE, "--out", cli_dir, "--threads", "2", "--quiet")
    assert code == 0, stderr
    reports = []
    run = dssdem.run(dssdem.read_case(TINY_CASE), out=py_dir, threads=2, quiet=True,
                     progress=reports.append)
    return cli_dir, run, reports


def test_same_bits_as_the_program(cli_and_python_runs):
    cli_dir, run, _ = cli_and_python_runs
    for name in ("history.csv", "case.toml", os.path.join("forcechains",
                                                          "contacts_gamma_0.25pct.csv")):
        assert filecmp.cmp(os.path.join(cli_dir, name), os.path.join(run.dir, name),
                           shallow=False), name


def test_run_results(cli_and_python_runs):
    _, run, _ = cli_and_python_runs
    assert run.exit_code == 0 and run.finished
    s = run.summary
    assert s["case_id"] == "reliability-tiny" and s["n_balls"] == 180
    h = run.history
    assert set(h["stage"]) == {"generate", "consolidate", "shear"}
    assert h["step"].dtype == np.int64 and np.all(np.diff(h["step"]) >= 0)
    shear = h.stage_rows("shear")
    assert shear["gamma_pct"][-1] == pytest.approx(0.5, abs=0.03)
    # The summary's e_c is the sphere's void ratio at the end of consolidation (the last
    # consolidation row).
    assert s["e_c"] == pytest.approx(h.stage_rows("consolidate")["void_ratio"][-1], rel=1e-4)
    frame = run.history_frame()
    assert list(frame.columns) == h.columns
    assert np.array_equal(frame["tau_xz_kPa"].to_numpy(), h["tau_xz_kPa"])
    assert run.case.id == "reliability-tiny"
    assert "done in" in run.log


def test_progress_reports(cli_and_python_runs):
    _, _, reports = cli_and_python_runs
    assert reports, "no progress report"
    stages = [r["stage"] for r in reports]
    assert stages[0] == "generate" and "shear" in stages
    for r in reports:
        assert 0.0 <= r["percent"] <= 100.0
        assert set(r) >= {"stage", "percent", "step", "detail", "steps_per_s", "values"}
        assert "sigma_zz_kPa" in r["values"]
        # A rate is measured or unknown (NaN at a stage's first report), never a zero.
        assert math.isnan(r["steps_per_s"]) or r["steps_per_s"] > 0.0
    # Each stage's first report has no rate yet: no step of the stage has been timed.
    firsts = [r for k, r in enumerate(reports) if k == 0 or reports[k - 1]["stage"] != r["stage"]]
    assert all(math.isnan(r["steps_per_s"]) for r in firsts)


def test_snapshot_and_figures(cli_and_python_runs):
    _, run, _ = cli_and_python_runs
    assert run.snapshot_strains() == [0.0, 0.25]
    snap = run.snapshot(0.25)
    assert not snap.has_balls  # the tiny case writes no VTK
    assert len(snap.contacts["fn_N"]) > 0 and np.all(snap.contacts["fn_N"] >= 0)
    with pytest.raises(KeyError, match="0.25"):
        run.snapshot(3.0)
    figures = run.figures()
    assert any(f.endswith("report.html") for f in figures)
    assert any(f.endswith("stress_ratio.png") for f in figures)


def test_snapshot_balls_from_vtk(tmp_path):
    case = dssdem.read_case(TINY_CASE)
    case["output"]["vtk"] = True
    case["shear"]["gamma_max_pct"] = 0.25
    run = dssdem.run(case, out=str(tmp_path / "vtk"), threads=1, quiet=True)
    snap = run.snapshot(0.25)
    assert snap.positions_m.shape == (180, 3) and snap.radii_m.shape == (180,)
    assert np.allclose(snap.radii_m, 1e-3)
    assert np.all(np.abs(snap.positions_m[:, 2]) < 4e-3)  # inside the 8 mm high specimen
    assert run.summary["n_balls"] == len(snap.ids)


def test_an_existing_results_folder_is_not_written_over(cli_and_python_runs):
    cli_dir, _, _ = cli_and_python_runs
    with pytest.raises(dssdem.InputError, match="--force"):
        dssdem.run(TINY_CASE, out=cli_dir, quiet=True)
    assert dssdem.open_run(cli_dir).finished


def test_open_run_and_report(cli_and_python_runs):
    cli_dir, _, _ = cli_and_python_runs
    run = dssdem.open_run(cli_dir)
    assert run.finished
    html = run.report()
    assert html.endswith("report.html") and os.path.isfile(html)
    with pytest.raises(FileNotFoundError):
        dssdem.open_run(os.path.dirname(cli_dir) + "/absent")


def test_edited_case_runs_and_scale_override(tmp_path):
    case = dssdem.read_case(TINY_CASE)
    case["contact"]["friction"] = 0.3
    run = dssdem.run(case, out=str(tmp_path / "edited"), threads=1, quiet=True, gamma_max=0.1,
                     stop_after=None)
    assert run.finished
    written = dssdem.read_case(os.path.join(run.dir, "case.toml"))
    assert written["contact"]["friction"] == 0.3
    assert written["shear"]["gamma_max_pct"] == pytest.approx(0.1)


def test_out_none_makes_a_folder(tmp_path):
    case = dssdem.read_case(TINY_CASE)
    run = dssdem.run(case, threads=1, quiet=True, stop_after="generate")
    try:
        assert os.path.isdir(run.dir) and not run.finished
        assert "stopped after the generate stage" in run.summary["status"]
        resumed = dssdem.resume(run.dir, threads=1, quiet=True)
        assert resumed.finished
    finally:
        import shutil
        shutil.rmtree(run.dir)


def test_bad_options_and_existing_folder(tmp_path):
    case = dssdem.read_case(TINY_CASE)
    with pytest.raises(dssdem.InputError, match="--scale"):
        dssdem.run(case, out=str(tmp_path / "a"), scale=-1, quiet=True)
    with pytest.raises(ValueError, match="stop_after"):
        dssdem.run(case, out=str(tmp_path / "b"), stop_after="shear", quiet=True)
    with pytest.raises(ValueError, match="threads"):
        dssdem.run(case, out=str(tmp_path / "c"), threads=-2, quiet=True)
    with pytest.raises(TypeError):
        dssdem.run(42)
    with pytest.raises(TypeError, match="progress"):
        dssdem.run(case, out=str(tmp_path / "d"), progress="yes", quiet=True)
    with pytest.raises(dssdem.InputError):
        dssdem.resume(str(tmp_path / "no-such-run"), quiet=True)


def test_progress_exception_stops_with_a_checkpoint(tmp_path):
    out = str(tmp_path / "stopped")

    def stop_in_consolidation(report):
        if report["stage"] == "consolidate":
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        dssdem.run(dssdem.read_case(TINY_CASE), out=out, threads=1, quiet=True,
                   progress=stop_in_consolidation)
    run = dssdem.open_run(out)
    assert not run.finished and "interrupted" in run.summary["status"]
    assert os.listdir(os.path.join(out, "checkpoint"))
    assert dssdem.resume(out, threads=1, quiet=True).finished


def test_ctrl_c_checkpoints_and_resume_gives_the_same_bits(tmp_path, cli_and_python_runs):
    """SIGINT in the middle of a run, in a child interpreter as a user's Ctrl-C would be."""
    cli_dir, _, _ = cli_and_python_runs
    out = str(tmp_path / "ctrl-c")
    script = textwrap.dedent(f"""
        import os, signal, dssdem
        def press_ctrl_c(report):
            if report["stage"] == "consolidate":
                os.kill(os.getpid(), signal.SIGINT)
        try:
            dssdem.run(dssdem.read_case({TINY_CASE!r}), out={out!r}, threads=2, quiet=True,
                       progress=press_ctrl_c)
        except KeyboardInterrupt:
            print("KeyboardInterrupt")
    """)
    done = subprocess.run([sys.executable, "-c", script], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "KeyboardInterrupt"
    with open(os.path.join(out, "summary.json")) as f:
        assert "interrupted" in json.load(f)["status"]
    resumed = dssdem.resume(out, threads=2, quiet=True)
    assert resumed.finished
    assert filecmp.cmp(os.path.join(cli_dir, "history.csv"),
                       os.path.join(out, "history.csv"), shallow=False)


def test_ctrl_c_while_the_engine_steps(tmp_path):
    """SIGINT from outside, while the GIL is released: the run stops within a few steps."""
    out = str(tmp_path / "sigint")
    script = textwrap.dedent(f"""
        import dssdem
        try:
            dssdem.run(dssdem.read_case({TINY_CASE!r}), out={out!r}, threads=1, quiet=True)
            print("finished")
        except KeyboardInterrupt:
            print("KeyboardInterrupt")
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    # Wait for the run to be stepping (its log has its first line), then press Ctrl-C.
    import time
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.isfile(os.path.join(out, "history.csv")):
        time.sleep(0.02)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert child.returncode == 0, stderr
    if stdout.strip() == "finished":
        pytest.skip("the run ended before the signal came")
    assert stdout.strip() == "KeyboardInterrupt"
    assert os.listdir(os.path.join(out, "checkpoint"))


def test_messages_go_to_sys_stderr_and_never_stop_a_run(tmp_path, monkeypatch):
    import io
    shown = io.StringIO()
    monkeypatch.setattr(sys, "stderr", shown)
    run = dssdem.run(TINY_CASE, out=str(tmp_path / "shown"), threads=1, gamma_max=0.05)
    assert "done in" in shown.getvalue() and run.finished
    closed = io.StringIO()
    closed.close()  # writing to it raises ValueError
    monkeypatch.setattr(sys, "stderr", closed)
    run = dssdem.run(TINY_CASE, out=str(tmp_path / "closed"), threads=1, gamma_max=0.05)
    assert run.finished
