"""``adapark train``: configs, vehicle draws, and a run end to end."""

import dataclasses
import json
import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest
from adapark import InvalidConfigError, policy, train
from adapark._files import read_table
from adapark._sizes import random_sizes
from adapark.cli import main

PNG = b"\x89PNG\r\n\x1a\n"
TRAINING = Path(__file__).resolve().parents[1] / "training"
#: The training configs (the sweep file is not one).
TRAINING_FILES = sorted(
    f.name for f in TRAINING.iterdir() if f.suffix in (".json", ".toml") and "sweep" not in f.name
)


def test_config_from_json_and_toml_with_overrides(tmp_path):
    j = tmp_path / "run.json"
    j.write_text(json.dumps({"name": "a", "timesteps": 1000, "num_envs": 8}))
    c = train.load_config(j, {"seed": 3})
    assert (c.name, c.timesteps, c.num_envs, c.seed) == ("a", 1000, 8, 3)
    assert c.out_dir.endswith("a")
    t = tmp_path / "run.toml"
    t.write_text('name = "b"\nkind = "initial_k"\nnum_envs = 12\n')
    assert train.load_config(t).kind == "initial_k"


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"kind": "fly"}, "kind"),
        ({"algo": "dqn"}, "algo"),
        ({"timesteps": 0}, "timesteps"),
        ({"num_envs": 1}, "num_envs"),
        ({"directions": ["up"]}, "directions"),
        ({"sensor_noise": -1.0}, "sensor_noise"),
        ({"frame_stack": 0}, "frame_stack must be an integer >= 1"),
        ({"frame_stack": 2.0}, "frame_stack must be an integer >= 1"),
        ({"frame_stack": True}, "frame_stack must be an integer >= 1"),
        ({"kind": "initial_k", "frame_stack": 4}, "frame_stack does not apply to initial_k"),
        ({"whatever": 1}, "unknown fields"),
        ({"reward": "sparse"}, r"train config: reward must be one of \['shaped', 'success'\]"),
        ({"reward": {"succes": 1.0}}, r"train config: reward: unknown weights \['succes'\]"),
        ({"reward": {"success": -1}}, r"train config: reward\.success must be"),
        (
            {"hyperparams": {"policy_kwargs": {"activation_fn": "gelu"}}},
            r"hyperparams\.policy_kwargs\.activation_fn must be one of \['relu', 'tanh'\]",
        ),
        ({"hyperparams": {"policy_kwargs": [64]}}, "hyperparams.policy_kwargs must be a table"),
    ],
)
def test_bad_configs_name_the_field(fields, message):
    with pytest.raises(InvalidConfigError, match=message):
        train.load_config(None, fields)


def test_unreadable_config_file_is_an_error(tmp_path):
    with pytest.raises(InvalidConfigError, match="no-such"):
        train.load_config(tmp_path / "no-such.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    with pytest.raises(InvalidConfigError, match=r"bad\.json"):
        train.load_config(bad)


def test_vehicles_dict_draws_sizes_from_the_seed():
    spec = {"length_m": [3.5, 5.9], "width_m": [1.6, 2.2], "count": 5}
    sizes = train.vehicle_choices(spec, seed=1)
    assert sizes == random_sizes(5, ((3.5, 5.9), (1.6, 2.2)), 1)
    assert all(3.5 <= length <= 5.9 and 1.6 <= width <= 2.2 for length, width in sizes)
    assert train.vehicle_choices("presets", 0) == "random"
    assert train.vehicle_choices(["van", [4.0, 1.8]], 0) == ["van", (4.0, 1.8)]
    with pytest.raises(InvalidConfigError, match="vehicles dict"):
        train.vehicle_choices({"length_m": 4.0}, 0)


def test_train_save_load_and_bench_the_model(tmp_path, capsys):
    """The issue's end-to-end: train → save → load → bench --quick on the saved model."""
    out = tmp_path / "run"
    args = [
        "train",
        "--kind",
        "eta",
        "--timesteps",
        "1024",
        "--num-envs",
        "8",
        "--eval-freq",
        "512",
        "--checkpoint-freq",
        "512",
        "--n-eval-episodes",
        "16",
        "--out",
        str(out),
        "--name",
        "tiny",
        "--no-progress",
    ]
    assert main(args) == 0
    assert "tiny.zip" in capsys.readouterr().out
    for suffix in (".zip", ".vecnormalize.pkl", ".json", ".curve.csv"):
        assert (out / f"tiny{suffix}").stat().st_size > 0
    meta = json.loads((out / "tiny.json").read_text())
    assert meta["kind"] == "eta" and meta["seed"] == 0 and meta["timesteps"] >= 1024
    assert meta["command"].startswith("adapark train") and meta["curve"]
    assert meta["config"]["n_eval_episodes"] == 16 and meta["config"]["reward"] is None
    assert all(row["episodes"] == 16 and "success_rate" in row for row in meta["curve"])
    header = (out / "tiny.curve.csv").read_text().splitlines()[0]
    assert header == "timesteps,mean_return,success_rate,episodes"
    assert list((out / "checkpoints").glob("*.zip"))
    pol = policy.load_policy(out / "tiny.zip")
    obs = np.zeros((4, 26), dtype=np.float32)
    actions, _ = pol.predict(obs)
    assert actions.shape == (4, 3)
    assert np.all(actions >= pol.action_low) and np.all(actions <= pol.action_high)
    bench_out = tmp_path / "bench"
    args = [
        "bench",
        "--quick",
        "--suites",
        "paper",
        "--planners",
        f"static,tiny={out / 'tiny.zip'}",
        "--out",
        str(bench_out),
        "--no-progress",
        "--json",
    ]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert {r["planner"] for r in report["rows"]} == {"static", "tiny"}
    assert (bench_out / "training_curves.png").read_bytes()[:8] == PNG


@pytest.mark.parametrize(
    ("kind", "algo", "dim"), [("delta_k", "ppo", 3), ("steer", "sac", 2), ("steer", "ppo", 2)]
)
def test_delta_k_and_steer_models_save_load_and_bench(kind, algo, dim, tmp_path, capsys):
    """The kinds of the learned-delta-k and rl-steer models: trained, loaded as the kind they
    were trained on, and benched through ``--planners NAME=PATH.zip``."""
    cfg = train.load_config(
        None,
        {
            "name": "m",
            "kind": kind,
            "algo": algo,
            "timesteps": 256,
            "num_envs": 4,
            "scenarios": ["random"],
            "ticks_per_step": 4,
            "eval_freq": 128,
            "n_eval_episodes": 4,
            "eval_envs": 4,
            "checkpoint_freq": 0,
            "out_dir": str(tmp_path),
            "progress_bar": False,
            "hyperparams": {"n_steps": 32, "batch_size": 64}
            if algo == "ppo"
            else {"learning_starts": 32, "batch_size": 32},
        },
    )
    meta = train.train(cfg)
    assert (meta["kind"], meta["algo"], meta["env_kwargs"]["action_mode"]) == (kind, algo, kind)
    assert meta["curve"] and all(row["episodes"] == 4 for row in meta["curve"])
    pol = policy.load_policy(tmp_path / "m.zip")
    assert (pol.kind, pol.action_mode, pol.env_kwargs["ticks_per_step"]) == (kind, kind, 4)
    obs = np.random.default_rng(0).uniform(0, 5, (8, 26)).astype(np.float32)
    actions, _ = pol.predict(obs)
    assert actions.shape == (8, dim)
    assert np.all(actions >= pol.action_low) and np.all(actions <= pol.action_high)
    args = ["bench", "--suites", "held-out", "--random-vehicles", "2", "--no-plots"]
    args += ["--planners", f"static,mine={tmp_path / 'm.zip'}", "--out", str(tmp_path / "b")]
    assert main([*args, "--no-progress", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    (described,) = [p for p in report["planners"] if p["name"] == "mine"]
    assert described["kind"] == kind and described["trained"]["timesteps"] == meta["timesteps"]
    assert {r["planner"] for r in report["rows"]} == {"static", "mine"}


def test_relu_policy_trains_records_its_name_loads_and_predicts(tmp_path, tiny_delta_k):
    """``"activation_fn": "relu"`` in a config's ``policy_kwargs``: the model's MLPs use ReLU,
    the run's JSON records the name (not a torch class), and ``load_policy`` loads it."""
    kwargs = {"net_arch": [16, 16], "activation_fn": "relu"}
    cfg = tiny_delta_k(
        tmp_path,
        eval_freq=0,
        checkpoint_freq=0,
        hyperparams={"n_steps": 32, "batch_size": 64, "policy_kwargs": kwargs},
    )
    meta = train.train(cfg)
    assert meta["hyperparams"]["policy_kwargs"] == kwargs
    assert json.loads((tmp_path / "m.json").read_text())["hyperparams"]["policy_kwargs"] == kwargs
    pol = policy.load_policy(tmp_path / "m.zip")
    layers = {type(m).__name__ for m in pol.model.policy.mlp_extractor.modules()}
    assert "ReLU" in layers and "Tanh" not in layers
    obs = np.random.default_rng(0).uniform(0, 5, (8, 26)).astype(np.float32)
    actions, _ = pol.predict(obs)
    assert actions.shape == (8, 3) and np.all(np.isfinite(actions))


def tiny_initial_k(tmp_path, **fields):
    """A seconds-long InitialK-v0 run's config writing into ``tmp_path``."""
    return train.load_config(
        None,
        {
            "kind": "initial_k",
            "num_envs": 8,
            "checkpoint_freq": 0,
            "out_dir": str(tmp_path),
            "progress_bar": False,
            "hyperparams": {"n_steps": 4, "batch_size": 32},
            **fields,
        },
    )


def test_initial_k_training_run(tmp_path):
    cfg = tiny_initial_k(tmp_path, name="ik", timesteps=96, eval_freq=0)
    meta = train.train(cfg)
    assert meta["env_id"] == "adapark/InitialK-v0"
    pol = policy.load_policy(tmp_path / "ik.zip")
    assert pol.action_mode == "initial_k"
    a, _ = pol.predict(np.zeros(26, dtype=np.float32))
    assert a.shape == (6,)


def test_reward_field_defaults_to_the_envs_and_reaches_the_env_kwargs():
    cfg = train.load_config(None, {})
    assert cfg.reward is None and "reward" not in train.env_kwargs(cfg)
    assert cfg.n_eval_episodes >= 500
    cfg = train.load_config(None, {"kind": "initial_k", "reward": "shaped"})
    assert train.env_kwargs(cfg)["reward"] == "shaped"
    cfg = train.load_config(None, {"reward": {"success": 1.0, "collision": 0.1}})
    assert train.env_kwargs(cfg)["reward"] == {"success": 1.0, "collision": 0.1}


@pytest.mark.filterwarnings("ignore:train config. parking is deprecated:DeprecationWarning")
def test_shipped_configs_evaluate_on_at_least_500_episodes():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "training"
    files = [f for f in root.iterdir() if f.suffix in (".json", ".toml") and "sweep" not in f.name]
    assert files
    for f in files:
        cfg = train.load_config(f)
        assert cfg.n_eval_episodes >= 500, f.name
    # The shipped learned-initial-k model was trained on the shaped return: its file says so.
    assert train.load_config(root / "initial_k_ppo.json").reward == "shaped"
    assert train.load_config(root / "initial_k_success_ppo.json").reward == "success"


def test_initial_k_success_run_logs_a_return_equal_to_its_success_rate(tmp_path):
    cfg = tiny_initial_k(
        tmp_path, name="iks", timesteps=64, eval_freq=32, n_eval_episodes=24, eval_envs=8
    )
    meta = train.train(cfg)
    assert meta["curve"]
    for row in meta["curve"]:
        assert row["episodes"] == 24
        assert row["mean_return"] == pytest.approx(row["success_rate"], abs=1e-6)


def test_training_curve_plot_draws_intervals_when_the_curve_has_episodes(tmp_path):
    pytest.importorskip("matplotlib")
    from adapark import plot

    curve = [
        {"timesteps": 100, "mean_return": 0.5, "success_rate": 0.5, "episodes": 512},
        {"timesteps": 200, "mean_return": 0.6, "success_rate": 0.6, "episodes": 512},
    ]
    old = [{k: v for k, v in row.items() if k != "episodes"} for row in curve]
    plot.plot_training_curves([("new", curve), ("old", old)], tmp_path / "c.png")
    assert (tmp_path / "c.png").read_bytes()[:8] == PNG


def test_training_curve_plot_keeps_the_untrained_evaluation_on_a_log_axis(tmp_path, monkeypatch):
    """Budgets 100× apart put the steps on a log axis; the evaluation at step 0 is drawn as a
    marker at half the first step (and in the legend), not dropped."""
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt
    from adapark import plot

    long = [
        {"timesteps": t, "mean_return": r, "success_rate": r, "episodes": 512}
        for t, r in ((0, 0.4), (10_000, 0.6), (100_000, 0.7))
    ]
    short = [{"timesteps": 1_000, "mean_return": 0.5, "success_rate": 0.5}]
    saved = []
    real_savefig = plt.Figure.savefig

    def savefig(fig, *args, **kwargs):
        saved.append(fig)
        return real_savefig(fig, *args, **kwargs)

    monkeypatch.setattr(plt.Figure, "savefig", savefig)
    plot.plot_training_curves([("long", long), ("short", short)], tmp_path / "c.png")
    assert (tmp_path / "c.png").read_bytes()[:8] == PNG
    success_axis = saved[0].axes[0]
    assert success_axis.get_xscale() == "log"
    markers = [ln for ln in success_axis.lines if ln.get_marker() == "o" and len(ln.get_xdata())]
    assert [(ln.get_xdata()[0], ln.get_ydata()[0]) for ln in markers] == [(5_000, 40.0)]
    labels = success_axis.get_legend_handles_labels()[1]
    assert "untrained (step 0)" in labels


def test_frame_stack_defaults_to_one_and_is_recorded(tmp_path):
    assert train.load_config(None, {}).frame_stack == 1
    (tmp_path / "c.json").write_text(json.dumps({"name": "c", "frame_stack": 3}))
    assert train.load_config(tmp_path / "c.json").frame_stack == 3


def test_frame_stacked_delta_k_trains_saves_and_benches(tmp_path, capsys, tiny_delta_k):
    """``frame_stack`` 4: the model sees 4 × 26 observations, the JSON says so, evaluations
    and checkpoints run on the stacked envs, and ``--planners NAME=PATH.zip`` runs it stacked
    (an unstacked run would not fit the model's input)."""
    meta = train.train(tiny_delta_k(tmp_path, frame_stack=4))
    assert meta["frame_stack"] == 4 and meta["config"]["frame_stack"] == 4
    assert meta["curve"] and all(row["episodes"] == 4 for row in meta["curve"])
    # The statistics are those of one observation (VecNormalize under VecFrameStack).
    with (tmp_path / "m.vecnormalize.pkl").open("rb") as f:
        assert pickle.load(f).obs_rms.mean.shape == (26,)
    assert list((tmp_path / "checkpoints").glob("*.zip"))
    pol = policy.load_policy(tmp_path / "m.zip")
    assert pol.frame_stack == 4 and pol.model.observation_space.shape == (104,)
    obs = np.random.default_rng(0).uniform(0, 5, (8, 26)).astype(np.float32)
    actions, state = pol.predict(obs)
    assert actions.shape == (8, 3) and state.shape == (8, 104)
    assert np.all(state[:, :78] == 0.0)
    actions, state = pol.predict(obs, state=state, episode_start=np.zeros(8, dtype=bool))
    assert np.all(state[:, :52] == 0.0) and np.all(state[:, 52:78] == state[:, 78:])
    assert np.all(actions >= pol.action_low) and np.all(actions <= pol.action_high)
    args = ["bench", "--suites", "held-out", "--random-vehicles", "2", "--no-plots"]
    args += ["--planners", f"static,stacked={tmp_path / 'm.zip'}", "--out", str(tmp_path / "b")]
    assert main([*args, "--no-progress", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    (described,) = [p for p in report["planners"] if p["name"] == "stacked"]
    assert described["kind"] == "delta_k" and described["frame_stack"] == 4
    assert {r["planner"] for r in report["rows"]} == {"static", "stacked"}


def test_parking_of_old_configs_is_accepted_as_planned_and_refused_as_reactive():
    """``parking`` (the parking controller of configs from before v0.2.0): ``"planned"``, the
    only controller now, is deprecated and ignored; ``"reactive"``, the removed one, and
    anything else are refused naming the key. No TrainConfig field, no env keyword."""
    assert "parking" not in {f.name for f in dataclasses.fields(train.TrainConfig)}
    with pytest.warns(DeprecationWarning, match="train config: parking is deprecated"):
        config = train.load_config(None, {"parking": "planned", "kind": "delta_k"})
    assert config == train.load_config(None, {"kind": "delta_k"})
    assert "config" not in train.env_kwargs(config)
    with pytest.raises(
        InvalidConfigError,
        match=r"train config: parking: the reactive parking controller was removed in v0\.2\.0",
    ):
        train.load_config(None, {"parking": "reactive"})
    with pytest.raises(InvalidConfigError, match='train config: parking must be "planned"'):
        train.load_config(None, {"parking": "valet"})


def test_parking_option_of_adapark_train_is_gone(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["train", "--parking", "planned"])
    assert exit_info.value.code == 2
    assert "unrecognized arguments: --parking planned" in capsys.readouterr().err


@pytest.mark.parametrize("name", TRAINING_FILES)
def test_every_training_config_loads_and_its_envs_run(name):
    """``adapark train --config training/NAME`` up to the training: every file loads (those
    with ``"parking": "planned"`` with a deprecation warning) and its env steps."""
    from adapark.train.loop import build_vec_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        config = train.load_config(TRAINING / name)
    says_planned = read_table(TRAINING / name, name).get("parking") == "planned"
    assert [w.category for w in caught] == ([DeprecationWarning] if says_planned else [])
    venv = build_vec_env(config, len(config.scenarios) * len(config.directions), 0)
    venv.reset()
    venv.step(np.zeros((venv.num_envs, *venv.action_space.shape), dtype=np.float32))
    venv.close()


def test_train_cli_runs_a_config_that_names_the_planned_controller(tmp_path, capsys):
    """A shipped config with ``"parking": "planned"`` trains through ``adapark train`` (tiny
    budget); its model's record names no parking controller and the bench notes nothing."""
    args = ["train", "--config", str(TRAINING / "delta_k_ppo_planned.json"), "--name", "m"]
    args += ["--timesteps", "64", "--num-envs", "8", "--eval-freq", "0"]
    args += ["--checkpoint-freq", "0", "--out", str(tmp_path), "--no-progress"]
    with pytest.warns(DeprecationWarning, match="parking is deprecated"):
        assert main(args) == 0
    assert "trained ppo (delta_k)" in capsys.readouterr().out
    meta = json.loads((tmp_path / "m.json").read_text())
    assert meta["format"] == policy.MODEL_FORMAT == "adapark-model/2"
    assert "parking" not in meta["config"] and "config" not in meta["env_kwargs"]
    assert not policy.load_policy(tmp_path / "m.zip").trained_on_reactive
    bench = ["bench", "--suites", "held-out", "--random-vehicles", "1", "--no-plots"]
    bench += ["--planners", f"mine={tmp_path / 'm.zip'}", "--out", str(tmp_path / "b")]
    assert main([*bench, "--no-progress", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["notes"] == [] and "parking" not in report["config"]
    (described,) = report["planners"]
    assert "trained_parking" not in described
