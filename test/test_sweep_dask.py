"""``rotor-sim sweep`` on Dask: a 2-worker local cluster, a scheduler and workers started as
separate processes on the loopback address, resuming, Ctrl-C, and runs that fail in a worker.

The runs are 20 ms of the jeffcott rotor, so a sweep of 8 takes a few seconds; most of a test's
time is starting the cluster.
"""

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rclpy")
pytest.importorskip("distributed")

from rosutil import NodeProcess, wait_until  # noqa: E402

from rotor_sim_ros.sweep.execute import run_sweep  # noqa: E402
from rotor_sim_ros.sweep.index import (  # noqa: E402
    PART_SUFFIX,
    read_index,
    result_from_bag,
    write_index,
)
from rotor_sim_ros.sweep.runs import RunInputs, build, plan  # noqa: E402
from rotor_sim_ros.sweep.spec import load_sweep  # noqa: E402
from rotor_sim_ros.tools import cli  # noqa: E402
from rotor_sim_ros.tools.bag import read_streams  # noqa: E402
from rotor_sim_ros.tools.simulate import OfflineSimulator  # noqa: E402
from rotor_sim_ros.tools.sweep_run import PARAMETERS_TOPIC, run_task  # noqa: E402

BIN = Path(sys.executable).parent
ROTOR_SIM = BIN / "rotor-sim"
GRAVITY_FAILS = 1.0e4  # m/s²: the jeffcott's static equilibrium does not converge
SPEC = """\
format: rotor_sim_ros/sweep/1
name: quick
model: jeffcott
run: {{duration: {duration}, sample_rate: 10240.0}}
set: {{model.sensor_noise: 1.0e-7}}
factors:
  - {{name: unbalance, path: "model.unbalance[0].magnitude", values: [1.0e-4, 3.0e-4]}}
  - {{name: seed, path: run.seed, values: {seeds}}}
  - {{name: gravity, path: model.operating.gravity, values: [9.80665, {gravity}]}}
"""
STARTUP = 180.0  # s: cluster start and the workers' first kernel load, on a loaded machine


def write_spec(folder: Path, duration: float = 0.02, seeds=(0, 1),
               gravity: float = GRAVITY_FAILS) -> Path:
    path = folder / "quick.yaml"
    path.write_text(SPEC.format(duration=duration, seeds=list(seeds), gravity=gravity))
    return path


def check_index_matches_bags(out: Path, spec_path: Path) -> list[dict]:
    """Every planned run has one row; rows with a bag agree with it; no other file is left."""
    spec = load_sweep(spec_path)
    runs, _ = plan(spec)
    rows = {r["run_id"]: r for r in read_index(out)}
    assert set(rows) == {r.run_id for r in runs}
    bags = {p.stem for p in (out / "runs").iterdir()}
    assert bags == {rid for rid, r in rows.items() if r["bag"]}
    assert not list(out.rglob(f"*{PART_SUFFIX}"))
    for run in runs:
        row = rows[run.run_id]
        assert {k: row[k] for k in run.factors} == run.factors
        if not row["bag"]:
            continue
        assert row["bag"] == f"runs/{run.run_id}.mcap"
        back = result_from_bag(out / row["bag"])
        for key in ("outcome", "message", "failure_kind", "sim_time", "duration"):
            assert back[key] == row[key], key
        rec = read_streams(out / row["bag"])
        params = json.loads(rec.texts[PARAMETERS_TOPIC])
        assert params["run_id"] == run.run_id and params["factors"] == run.factors
        inputs = {k: v for k, v in params["inputs"].items() if k != "format"}
        assert RunInputs(**inputs).run_id == run.run_id  # the bag carries the full inputs
        assert row["real_time_factor"] == pytest.approx(row["sim_time"] / row["run_time"])
    return list(rows.values())


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweep")
    spec_path = write_spec(folder)
    spec = load_sweep(spec_path)
    runs, _ = plan(spec)
    out = folder / "out"
    result = run_sweep(spec.name, runs, [f.name for f in spec.factors], out, run_task,
                       workers=2)
    return spec_path, out, result


def test_local_cluster_sweep_writes_an_index_that_matches_its_bags(local_sweep):
    spec_path, out, result = local_sweep
    assert result.total == 8 and result.before == 0 and result.workers == 2
    assert result.counts == {"completed": 4, "failed": 4} and not result.interrupted
    rows = check_index_matches_bags(out, spec_path)
    assert {r["worker"] for r in rows} == {socket.gethostname()}
    completed = [r for r in rows if r["outcome"] == "completed"]
    assert len(completed) == 4 and all(r["gravity"] == 9.80665 for r in completed)
    assert all(r["sim_time"] == pytest.approx(0.02, abs=1e-9) for r in completed)
    # the ground-truth labels: these runs have no faults
    assert all(r["truth_healthy_fraction"] == 1.0 for r in completed)
    assert all(r["truth_healthy_fraction"] is None for r in rows if r["outcome"] == "failed")


def test_a_run_that_fails_inside_a_worker_is_recorded_and_the_sweep_goes_on(local_sweep):
    _, out, _ = local_sweep
    failed = [r for r in read_index(out) if r["gravity"] == GRAVITY_FAILS]
    assert len(failed) == 4
    for row in failed:
        assert row["outcome"] == "failed" and row["failure_kind"] == "error"
        assert row["message"].startswith("cannot set up the run: EquilibriumError: static "
                                         "equilibrium did not converge")
        assert row["bag"] == "" and row["sim_time"] == 0.0 and row["wall_time"] > 0


def test_each_bag_is_the_run_of_its_inputs(local_sweep, tmp_path):
    """A bag equals the same run computed here; the noise seed changes the probes only."""
    spec_path, out, _ = local_sweep
    runs, _ = plan(load_sweep(spec_path))
    done = [r for r in runs if r.factors["gravity"] != GRAVITY_FAILS
            and r.factors["unbalance"] == 3.0e-4]
    model, scenario, run = build(done[0].inputs)
    runner = OfflineSimulator(model, scenario, method=run["method"], dt=run["dt"],
                              sample_rate=run["sample_rate"],
                              chunk_duration=run["chunk_duration"], seed=run["seed"])
    runner.run(tmp_path / "here.mcap", run["duration"])
    here = read_streams(tmp_path / "here.mcap")
    seed0, seed1 = (read_streams(out / "runs" / f"{r.run_id}.mcap") for r in done)
    assert done[0].factors["seed"] != done[1].factors["seed"]
    for topic in ("probes", "journal", "pads"):
        np.testing.assert_array_equal(seed0.stream(topic).data, here.stream(topic).data)
    np.testing.assert_array_equal(seed0.stream("journal").data, seed1.stream("journal").data)
    noise = seed0.stream("probes").data - seed1.stream("probes").data
    # the difference of two independent white noises of 0.1 µm RMS each: sqrt(2) · 0.1 µm
    assert np.std(noise) == pytest.approx(math.sqrt(2) * 1.0e-7, rel=0.15)


def test_a_resumed_sweep_skips_the_runs_that_have_a_bag(local_sweep):
    spec_path, out, _ = local_sweep
    spec = load_sweep(spec_path)
    runs, _ = plan(spec)
    rows = {r["run_id"]: r for r in read_index(out)}
    with_bag = sorted(rid for rid, r in rows.items() if r["bag"])
    removed, unlisted = with_bag[:2]
    (out / rows[removed]["bag"]).unlink()
    # a bag whose row was lost, and a temporary file of a session killed outright
    write_index(out, [r for rid, r in rows.items() if rid != unlisted], ["unbalance"], "t")
    (out / "runs" / f".{removed}.killed{PART_SUFFIX}").write_bytes(b"partial")
    kept = {rid: (out / rows[rid]["bag"]).stat().st_mtime_ns for rid in with_bag[1:]}
    result = run_sweep(spec.name, runs, [f.name for f in spec.factors], out, run_task,
                       workers=2)
    # the removed bag's run and the four failed ones (no bag) run again; three are skipped
    assert result.before == 3 and result.counts == {"completed": 1, "failed": 4}
    assert {rid: (out / rows[rid]["bag"]).stat().st_mtime_ns for rid in kept} == kept
    again = {r["run_id"]: r for r in check_index_matches_bags(out, spec_path)}
    for rid in kept:  # the skipped runs keep their rows, times included
        if rid != unlisted:
            assert again[rid]["wall_time"] == rows[rid]["wall_time"]
            assert again[rid]["truth_healthy_fraction"] == 1.0  # the labels are kept
    assert again[removed]["outcome"] == "completed"
    # the unlisted run's row comes back from its bag: its result, not the worker's timings
    assert again[unlisted]["run_time"] == pytest.approx(rows[unlisted]["run_time"], abs=1e-3)
    assert again[unlisted]["sim_time"] == rows[unlisted]["sim_time"]
    assert math.isnan(again[unlisted]["setup_time"]) and again[unlisted]["worker"] == ""


def test_the_cli_refuses_bad_arguments_with_status_2(tmp_path, capsys):
    spec = write_spec(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text(spec.read_text().replace("1.0e-4, 3.0e-4", "1.0e-4, -3.0e-4"))
    cases = [
        ([str(spec), "--out", str(tmp_path / "o"), "--workers", "2", "--scheduler",
          "tcp://127.0.0.1:1"], "--workers sets the size of the local cluster"),
        ([str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "o")],
         "missing.yaml: cannot read the file"),
        ([str(spec), "--out", str(spec)], "is a file; give a directory"),
        ([str(bad), "--out", str(tmp_path / "o")],
         "run 4 of 8 (unbalance = -0.0003, seed = 0, gravity = 9.80665): "),
        ([str(spec), "--out", str(tmp_path / "o"), "--workers", "0"], "'0' must be >= 1"),
    ]
    for argv, message in cases:
        assert cli.main(["sweep", *argv]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--dry-run"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert len(listing) == 8 and all(" to run " in line for line in listing)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_the_same_sweep_on_a_scheduler_and_workers_on_loopback(local_sweep, tmp_path):
    """`dask scheduler` and `dask worker` as processes; the bags come back to the client."""
    from distributed import Client

    spec_path, local_out, _ = local_sweep
    address = f"tcp://127.0.0.1:{free_port()}"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    with NodeProcess([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                      address.rsplit(":", 1)[1], "--no-dashboard"], env) as scheduler, \
            NodeProcess([str(BIN / "dask"), "worker", address, "--nworkers", "2",
                         "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard"],
                        env) as workers:
        def two_workers():
            try:
                with Client(address, timeout=5) as client:
                    return len(client.nthreads()) == 2
            except OSError:
                return False

        wait_until("two dask workers on the scheduler", two_workers, STARTUP, scheduler)
        assert workers.alive(), workers.output()
        out = tmp_path / "remote"
        proc = subprocess.run([str(ROTOR_SIM), "sweep", str(spec_path), "--out", str(out),
                               "--scheduler", address], capture_output=True, text=True,
                              timeout=STARTUP)
        assert proc.returncode == 0, proc.stderr
        assert "(client)" in proc.stderr and "0 done before" in proc.stdout
    remote = {r["run_id"]: r for r in check_index_matches_bags(out, spec_path)}
    local = {r["run_id"]: r for r in read_index(local_out)}
    assert {k: r["outcome"] for k, r in remote.items()} == \
        {k: r["outcome"] for k, r in local.items()}
    for row in remote.values():  # same inputs, same data, whichever cluster ran them
        if row["bag"]:
            a, b = read_streams(out / row["bag"]), read_streams(local_out / row["bag"])
            np.testing.assert_array_equal(a.stream("probes").data, b.stream("probes").data)


@pytest.mark.slow
def test_ctrl_c_leaves_complete_bags_and_a_consistent_index_then_resumes(tmp_path):
    spec_path = write_spec(tmp_path, duration=0.3, seeds=list(range(6)), gravity=9.0)
    out = tmp_path / "out"
    argv = [str(ROTOR_SIM), "sweep", str(spec_path), "--out", str(out), "--workers", "2"]
    # a new session, signalled as a whole: what a terminal's Ctrl-C does to the process group
    with NodeProcess(argv, dict(os.environ), new_session=True) as sweep:
        wait_until("the first bag", lambda: any((out / "runs").glob("*.mcap"))
                   if (out / "runs").is_dir() else False, STARTUP, sweep)
        os.killpg(sweep.pid, signal.SIGINT)
        status = sweep.wait(STARTUP)
        output = sweep.output()
    assert status == 130, output
    assert "interrupted by SIGINT" in output and "Traceback" not in output
    rows = read_index(out)
    assert 0 < len(rows) < 24
    assert {p.name for p in (out / "runs").iterdir()} == {Path(r["bag"]).name for r in rows}
    assert all(r["outcome"] == "completed" for r in rows)
    time.sleep(0.5)  # the workers are gone with their cluster: nothing else is written
    assert not list(out.rglob(f"*{PART_SUFFIX}"))
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=STARTUP)
    assert proc.returncode == 0, proc.stderr
    assert f"{len(rows)} done before" in proc.stdout
    assert len(check_index_matches_bags(out, spec_path)) == 24
