"""adapark.distributed: the bench on Ray (local instance, two-node cluster, a worker killed),
RLlib training, a Tune sweep, and the errors of a missing Ray, cluster or package."""

from __future__ import annotations

import builtins
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from adapark import bench
from adapark._adapark import InvalidConfigError
from adapark.bench import jobs
from adapark.distributed import LocalExecutor

# -- without Ray ---------------------------------------------------------------------------


def test_heuristic_groups_split_and_learned_ones_in_whole_blocks() -> None:
    config = bench.BenchConfig(suites=("held-out",), random_vehicles=10)
    groups = bench.build_suites(config)
    made = jobs.make_jobs(groups, [False, True], 0.0, size=4)
    heuristic = [j for j in made if j.planner == 0]
    learned = [j for j in made if j.planner == 1]
    assert [len(j.lanes) for j in heuristic] == [4, 4, 2] * len(groups)
    # A learned planner's chunks are whole prediction blocks (128 lanes): 10 lanes stay one job.
    assert [len(j.lanes) for j in learned] == [10] * len(groups)
    assert made == heuristic + learned
    blocks = jobs.make_jobs(groups, [True], 0.0, size=300)
    assert [len(j.lanes) for j in blocks] == [10] * len(groups)


def test_chunks_cover_the_lanes_in_order() -> None:
    assert jobs.chunks(0, 4) == []
    assert jobs.chunks(3, 4) == [(0, 1, 2)]
    parts = jobs.chunks(450, 128)
    assert [i for c in parts for i in c] == list(range(450))
    assert [len(c) for c in parts] == [128, 128, 128, 66]
    with pytest.raises(ValueError, match="chunk size"):
        jobs.chunks(5, 0)


def _small_config(out: Path, **kw: Any) -> bench.BenchConfig:
    base: dict[str, Any] = {
        "planners": ("static", "paper-adaptive"),
        "suites": ("held-out",),
        "random_vehicles": 10,
        "tuning_episodes": 2,
        "out_dir": str(out),
        "plots": False,
        "progress": False,
        "extra": {"eta": str(_shipped("learned-eta"))},
    }
    base.update(kw)
    return bench.BenchConfig(**base)


def _shipped(name: str) -> Path:
    from adapark.policy import shipped_model

    path = shipped_model(name)
    assert path is not None
    return path


def _comparable(report: dict[str, Any]) -> str:
    r = dict(report)
    r.pop("wall_time_s")
    r["config"] = {k: v for k, v in r["config"].items() if k != "out_dir"}
    return json.dumps(r, sort_keys=True)


def test_chunked_jobs_give_the_report_of_whole_groups(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from adapark.bench import episodes

    # Blocks of 4 rows: the 10-lane groups of the learned planner split into 4 + 4 + 2.
    monkeypatch.setattr(episodes, "PREDICT_BLOCK", 4)
    monkeypatch.setattr(jobs, "LANES_PER_JOB", 10**6)
    whole = bench.run(_small_config(tmp_path / "whole"))
    monkeypatch.setattr(jobs, "LANES_PER_JOB", 4)
    chunked = bench.run(_small_config(tmp_path / "chunked"), executor=LocalExecutor())
    assert _comparable(whole) == _comparable(chunked)
    assert whole["episodes"] == 3 * 2 * 10


def test_a_learned_planner_travels_as_bytes_and_loads_once(tmp_path: Path) -> None:
    planners, _ = bench.resolve_planners(("static",), None, {"eta": str(_shipped("learned-eta"))})
    portable = [jobs.PortablePlanner.of(p) for p in planners]
    assert portable[0].model_files is None
    assert set(portable[1].model_files or {}) == {".zip", ".json", ".vecnormalize.pkl"}
    first, second = portable[1].planner(), portable[1].planner()
    assert first.policy is second.policy
    assert first.policy.action_mode == planners[1].policy.action_mode


def test_without_ray_the_error_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    real_import = builtins.__import__

    def no_ray(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "ray" or name.startswith("ray."):
            raise ImportError("No module named 'ray'")
        return real_import(name, *args, **kwargs)

    monkeypatch.delitem(sys.modules, "ray", raising=False)
    monkeypatch.setattr(builtins, "__import__", no_ray)
    from adapark.distributed import RayExecutor

    with pytest.raises(InvalidConfigError, match=r"pip install 'adapark\[ray\]'"):
        RayExecutor()


# -- on Ray --------------------------------------------------------------------------------

ray = pytest.importorskip("ray")


@pytest.fixture
def no_ray_running() -> Any:
    ray.shutdown()
    yield
    ray.shutdown()


def test_unreachable_or_bad_address_is_one_clear_error(no_ray_running: None, capsys: Any) -> None:
    from adapark import cli
    from adapark.distributed import RayExecutor, connect

    with pytest.raises(InvalidConfigError, match=r"cannot reach a Ray cluster at 127\.0\.0\.1:1"):
        RayExecutor("127.0.0.1:1")
    assert not ray.is_initialized()
    with pytest.raises(InvalidConfigError, match="is not HOST:PORT"):
        connect("nowhere")
    rc = cli.main(["bench", "--quick", "--ray", "127.0.0.1:1", "--no-plots", "--no-progress"])
    assert rc == 2
    assert "adapark: error: cannot reach a Ray cluster" in capsys.readouterr().err


def test_a_cluster_whose_workers_lack_the_package(tmp_path: Path, no_ray_running: None) -> None:
    from adapark.distributed import connect

    stub = tmp_path / "stub" / "adapark"
    stub.mkdir(parents=True)
    (stub / "__init__.py").write_text("raise ImportError('adapark is not installed here')\n")
    ray.init(
        address="local",
        num_cpus=1,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": str(stub.parent)}},
    )
    with pytest.raises(InvalidConfigError, match=r"cannot import adapark .*install the same"):
        connect()


def test_bench_on_a_local_ray_instance_equals_the_local_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_ray_running: None
) -> None:
    from adapark.distributed import RayExecutor

    # A dead cluster's address (as a killed `ray start` leaves it) is not joined: no address
    # means a new local instance.
    monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:1")

    monkeypatch.setattr(jobs, "LANES_PER_JOB", 4)
    local = bench.run(_small_config(tmp_path / "local", planners=("static", "tuned-adaptive")))
    ticks: list[int] = []
    executor = RayExecutor(num_cpus=2)
    assert executor.cluster_cpus == 2
    config = _small_config(tmp_path / "ray", planners=("static", "tuned-adaptive"))
    remote = bench.run(config, executor=executor)
    assert _comparable(local) == _comparable(remote)
    # The progress bar counts finished tasks: one tick per job, results in the jobs' order.
    some = jobs.make_jobs(bench.build_suites(config), [False], 0.0)[:3]
    static = [jobs.PortablePlanner("static", "static")]
    results = executor.map(jobs.run_job, some, static, lambda: ticks.append(1))
    assert len(ticks) == 3
    assert results == LocalExecutor().map(jobs.run_job, some, static)


def _ray_task_pids() -> list[int]:
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes()
        except OSError:
            continue
        if cmd.startswith(b"ray::_call"):
            pids.append(int(d.name))
    return pids


def test_bench_on_a_two_node_cluster_with_a_worker_killed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_ray_running: None
) -> None:
    from adapark.bench import episodes
    from adapark.distributed import RayExecutor
    from ray.cluster_utils import Cluster

    monkeypatch.setattr(jobs, "LANES_PER_JOB", 2)
    monkeypatch.setattr(episodes, "PREDICT_BLOCK", 2)
    local = bench.run(_small_config(tmp_path / "local"))
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    try:
        cluster.add_node(num_cpus=1)
        cluster.wait_for_nodes()
        executor = RayExecutor(cluster.address)
        assert len([n for n in ray.nodes() if n["Alive"]]) == 2
        assert executor.cluster_cpus == 2
        clean = bench.run(_small_config(tmp_path / "clean"), executor=executor)
        assert _comparable(local) == _comparable(clean)

        killed: list[int] = []

        def killer() -> None:
            deadline = time.monotonic() + 60
            while not killed and time.monotonic() < deadline:
                for pid in _ray_task_pids():
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except ProcessLookupError:
                        continue
                    killed.append(pid)
                    break
                time.sleep(0.005)

        thread = threading.Thread(target=killer, daemon=True)
        thread.start()
        after_kill = bench.run(_small_config(tmp_path / "killed"), executor=executor)
        thread.join(timeout=1)
        assert killed, "no Ray task process was found to kill"
        assert _comparable(local) == _comparable(after_kill)
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_one_rllib_iteration_on_the_native_vector_env(tmp_path: Path, no_ray_running: None) -> None:
    pytest.importorskip("ray.rllib")
    from adapark.distributed.rllib import ppo_config, train_rllib
    from adapark.train.config import TrainConfig

    config = TrainConfig(
        name="rl",
        timesteps=256,
        num_envs=8,
        directions=["forward"],
        eval_freq=256,
        n_eval_episodes=4,
        out_dir=str(tmp_path),
        hyperparams={"n_steps": 32, "batch_size": 128, "n_epochs": 1},
    )
    cfg = ppo_config(config)
    assert cfg.gym_env_vectorize_mode in ("vector_entry_point", "VECTOR_ENTRY_POINT") or str(
        cfg.gym_env_vectorize_mode
    ).endswith("VECTOR_ENTRY_POINT")
    prov = train_rllib(config)
    assert prov["timesteps"] >= 256
    assert Path(prov["checkpoint"]).is_dir()
    assert prov["curve"] and 0.0 <= prov["curve"][-1]["success_rate"] <= 1.0
    saved = json.loads((tmp_path / "rl.json").read_text())
    assert saved["backend"] == "rllib" and saved["config"]["num_envs"] == 8


def test_rllib_runners_step_the_native_batch(no_ray_running: None) -> None:
    pytest.importorskip("ray.rllib")
    from adapark.distributed.rllib import _make_env
    from adapark.envs.vector import ParkingVectorEnv

    ctx = {
        "groups": [("paper-static", False)],
        "env_id": "adapark/Parking-v0",
        "env_kwargs": {"action_mode": "eta", "ticks_per_step": 1, "sensor_noise": 0.0},
        "vehicle": "random",
        "num_envs": 4,
    }
    env = _make_env(ctx)
    assert isinstance(env.unwrapped, ParkingVectorEnv) and env.num_envs == 4
    env.close()


def test_rllib_refuses_sac_unknown_hyperparameters_and_frame_stack() -> None:
    pytest.importorskip("ray.rllib")
    from adapark.distributed.rllib import ppo_config
    from adapark.train.config import TrainConfig

    with pytest.raises(InvalidConfigError, match="PPO only"):
        ppo_config(TrainConfig(algo="sac"))
    with pytest.raises(InvalidConfigError, match="'use_sde' has no RLlib PPO counterpart"):
        ppo_config(TrainConfig(hyperparams={"use_sde": True}))
    with pytest.raises(InvalidConfigError, match="frame_stack: the rllib backend"):
        ppo_config(TrainConfig(frame_stack=4))


def test_a_two_trial_tune_sweep_writes_its_table(tmp_path: Path, no_ray_running: None) -> None:
    pytest.importorskip("ray.tune")
    from adapark.distributed.sweep import run_sweep

    spec = {
        "overrides": {
            "name": "s",
            "timesteps": 256,
            "num_envs": 8,
            "eval_freq": 128,
            "n_eval_episodes": 8,
            "eval_envs": 8,
            "checkpoint_freq": 0,
            "directions": ["forward"],
            "hyperparams": {"n_steps": 32, "batch_size": 128, "n_epochs": 1},
        },
        "grid": {"seed": [0, 1]},
        "out_dir": str(tmp_path / "out"),
    }
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps(spec))
    rows = run_sweep(path)
    assert [r["seed"] for r in rows] == [0, 1]
    for r in rows:
        assert r["timesteps"] >= 256 and 0.0 <= r["success_rate"] <= 1.0
    table = (tmp_path / "out" / "sweep.md").read_text()
    assert table.splitlines()[0].startswith("| trial | seed | timesteps | success_rate")
    assert (tmp_path / "out" / "trial-001" / "s.zip").is_file()


def test_sweep_file_errors_name_the_field(tmp_path: Path) -> None:
    from adapark.distributed.sweep import load_sweep

    def write(spec: dict[str, Any]) -> Path:
        p = tmp_path / "s.json"
        p.write_text(json.dumps(spec))
        return p

    with pytest.raises(InvalidConfigError, match=r"unknown fields \['grids'\]"):
        load_sweep(write({"grids": {}}))
    with pytest.raises(InvalidConfigError, match="grid must be a non-empty table"):
        load_sweep(write({"grid": {}}))
    with pytest.raises(InvalidConfigError, match="grid: unknown field 'sed'"):
        load_sweep(write({"grid": {"sed": [0]}}))
    with pytest.raises(InvalidConfigError, match=r"trial 0 .*num_envs"):
        load_sweep(write({"grid": {"num_envs": [0]}}))
    sweep = load_sweep(write({"grid": {"hyperparams.learning_rate": [1e-4, 3e-4]}}))
    assert [c.hyperparams["learning_rate"] for _, c in sweep.trials] == [1e-4, 3e-4]


def test_the_shipped_sweep_file_loads() -> None:
    from adapark.distributed.sweep import load_sweep

    sweep = load_sweep(Path(__file__).parent.parent / "training" / "sweep_seeds.json")
    assert [params["seed"] for params, _ in sweep.trials] == [0, 1, 2, 3]
    assert {c.timesteps for _, c in sweep.trials} == {200_000}
    assert {c.name for _, c in sweep.trials} == {"learned_eta"}
