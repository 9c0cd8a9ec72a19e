"""The Gymnasium environments: checkers, spaces, determinism, pickling, rendering."""

import copy
import pickle

import adapark
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

MODES = ["eta", "delta_k", "steer"]


def make(mode="eta", **kwargs):
    return gym.make("adapark/Parking-v0", action_mode=mode, **kwargs)


@pytest.mark.parametrize("mode", MODES)
def test_gymnasium_check_env_parking(mode):
    check_env(make(mode).unwrapped, skip_render_check=False)


def test_gymnasium_check_env_initial_k():
    check_env(gym.make("adapark/InitialK-v0").unwrapped, skip_render_check=False)


def test_make_without_import_prefix():
    env = gym.make("adapark:adapark/Parking-v0")
    assert isinstance(env.unwrapped, adapark.ParkingEnv)
    assert env.spec.max_episode_steps == adapark.PARKING_MAX_EPISODE_STEPS


@pytest.mark.parametrize(("mode", "dim"), [("eta", 3), ("delta_k", 3), ("steer", 2)])
def test_spaces(mode, dim):
    env = make(mode)
    assert env.action_space.shape == (dim,)
    assert env.observation_space.shape == (adapark.OBS_SIZE,)
    assert env.observation_space.dtype == np.float32
    obs, info = env.reset(seed=1)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    assert info["outcome"] == "running"
    assert obs[23] == pytest.approx(3.996) and obs[24] == pytest.approx(1.734)
    for _ in range(30):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        assert set(info["reward_terms"]) == set(adapark.REWARD_TERM_NAMES)
        assert reward == pytest.approx(sum(info["reward_terms"].values()), abs=1e-5)
        if terminated or truncated:
            assert "metrics" in info
            break


def rollout(env, seed, steps=200):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(0)
    out = [obs]
    for _ in range(steps):
        a = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        obs, reward, terminated, truncated, _info = env.step(a)
        out.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("mode", MODES)
def test_same_seed_same_episode_bit_for_bit(mode):
    kwargs = {"scenario": "random", "vehicle": "random", "sensor_noise": 0.05}
    a = rollout(make(mode, **kwargs), seed=42)
    b = rollout(make(mode, **kwargs), seed=42)
    assert len(a) == len(b)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    c = rollout(make(mode, **kwargs), seed=43)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=False))


def test_paper_planner_through_eta_equals_configured_planner():
    env = make("eta", scenario="empty", vehicle="i20", reverse=True)
    env.reset(seed=0)
    eta = np.full(3, adapark.DEFAULT_ETA, dtype=np.float32)
    while True:
        _, _, terminated, truncated, info = env.step(eta)
        if terminated or truncated:
            break
    ref = adapark.simulate("empty", "i20", '{"reverse": true}', 0)
    # float32 η differs from the f64 default in the last bits only.
    assert info["outcome"] == ref["outcome"] == "parked"
    assert info["metrics"]["steps"] == pytest.approx(ref["metrics"]["steps"], abs=2)


@pytest.mark.parametrize("copier", [copy.deepcopy, lambda e: pickle.loads(pickle.dumps(e))])
@pytest.mark.parametrize("env_id", ["adapark/Parking-v0", "adapark/InitialK-v0"])
def test_pickle_and_deepcopy_round_trip(copier, env_id):
    env = gym.make(env_id, vehicle="random", sensor_noise=0.02)
    env.reset(seed=7)
    if env_id.endswith("Parking-v0"):
        for _ in range(25):
            env.step(np.full(3, 0.003, dtype=np.float32))
    twin = copier(env)
    a = env.action_space.sample()
    r1 = env.step(a)
    r2 = twin.step(a)
    assert np.array_equal(r1[0], r2[0])
    assert r1[1:4] == r2[1:4]
    assert r1[4]["reward_terms"] == r2[4]["reward_terms"]


def test_out_of_range_actions_are_clipped():
    a = make("delta_k", scenario="empty")
    b = make("delta_k", scenario="empty")
    a.reset(seed=3)
    b.reset(seed=3)
    oa = a.step(np.array([5.0, -5.0, 0.01], dtype=np.float32))[0]
    ob = b.step(np.array([0.05, -0.05, 0.01], dtype=np.float32))[0]
    assert np.array_equal(oa, ob)


def test_initial_k_runs_the_whole_episode_in_one_step():
    env = gym.make("adapark/InitialK-v0", scenario="empty", vehicle="camry")
    env.reset(seed=0)
    action = np.array([1.0, 1.0, 1.0, adapark.DEFAULT_ETA, adapark.DEFAULT_ETA, 0.0], np.float32)
    _obs, _reward, terminated, truncated, info = env.step(action)
    assert terminated or truncated
    assert info["metrics"]["steps"] > 10
    assert info["outcome"] in ("parked", "collision", "timeout")
    assert terminated == (info["outcome"] in ("parked", "collision"))
    with pytest.raises(adapark.CallOrderError):
        env.unwrapped.step(action)
    # Different initial factors give a different run.
    env.reset(seed=0)
    other = env.step(np.array([3.0, 3.0, 3.0, 0.0, 0.0, 0.0], np.float32))
    assert other[4]["metrics"] != info["metrics"]


def test_planner_keyword_selects_the_variant():
    static = make("eta", planner="static", vehicle="range-rover", scenario="empty")
    static.reset(seed=0)
    obs = static.step(np.full(3, 0.009, np.float32))[0]
    assert np.allclose(obs[15:18], 1.0), "static keeps Ki = 1 whatever η"
    adaptive = make("eta", planner="adaptive", vehicle="range-rover", scenario="empty")
    adaptive.reset(seed=0)
    obs = adaptive.step(np.full(3, 0.009, np.float32))[0]
    assert not np.allclose(obs[15:18], 1.0)


def test_vehicle_keyword_forms():
    env = make(vehicle=(4.5, 1.8))
    obs, info = env.reset(seed=0)
    assert obs[23] == pytest.approx(4.5) and obs[24] == pytest.approx(1.8)
    env = make(vehicle=["city", "van"])
    seen = {env.reset(seed=s)[1]["vehicle"]["name"] for s in range(12)}
    assert seen == {"city", "van"}
    obs, info = make().reset(seed=0, options={"vehicle": "golf"})
    assert info["vehicle"]["name"] == "golf"


def test_scenario_keyword_forms(tmp_path):
    text = adapark.scenario_json("paper-narrow")
    path = tmp_path / "narrow.json"
    path.write_text(text)
    from_file = make(scenario=str(path))
    from_name = make(scenario="paper-narrow")
    assert np.array_equal(from_file.reset(seed=1)[0], from_name.reset(seed=1)[0])
    import json

    from_dict = make(scenario=json.loads(text))
    assert np.array_equal(from_dict.reset(seed=1)[0], from_name.reset(seed=1)[0])
    gen = make(scenario={"obstacle_count": [2, 2], "moving_probability": 0.0})
    assert gen.reset(seed=5)[0].shape == (26,)


def test_bounded_slots_lie_between_parked_cars_sized_for_the_car():
    import json

    from adapark import _adapark

    bounded = {"parked_cars_probability": 1.0}
    env = adapark.ParkingEnv(scenario=bounded, vehicle="van")
    length = _adapark.vehicle_spec("van")["length_m"]
    widths = []
    for seed in range(5):
        env.reset(seed=seed)
        sc = json.loads(env.native.scenario_json(0))
        names = [o["name"] for o in sc["obstacles"]]
        assert names[-2:] == ["parked car behind", "parked car ahead"]
        slot = sc["slot"]["x_max_m"] - sc["slot"]["x_min_m"]
        assert length + 1.0 - 1e-9 <= slot <= 2 * length + 1e-9
        widths.append(sc["world"]["width_m"])
    # The goal-distance bound covers the longest road the generator makes.
    world = _adapark.generator_world_size(json.dumps(bounded))
    assert max(widths) <= world[0]
    assert env.observation_space.high[18] == pytest.approx(np.hypot(*world), rel=1e-6)
    # Without parked cars the road and the bound are as before.
    assert _adapark.generator_world_size("{}") == (20.0, 20.0)
    text = _adapark.generate_scenario("{}", 4)
    assert text == _adapark.generate_scenario("{}", 4, car_length_m=6.0)
    with pytest.raises(adapark.InvalidScenarioError, match="parked_cars_probability"):
        adapark.ParkingEnv(scenario={"parked_cars_probability": 2})
    with pytest.raises(adapark.AdaparkError, match="car_length_m"):
        _adapark.generate_scenario(json.dumps(bounded), 0, car_length_m=-1.0)


def test_ticks_per_step_advances_several_ticks():
    env = make(ticks_per_step=5, scenario="empty")
    env.reset(seed=0)
    env.step(np.zeros(3, np.float32))
    assert env.unwrapped.native.lane_info(0)["ticks"] == 5
    assert env.unwrapped.metadata["render_fps"] == 4


def test_rgb_array_frames():
    env = make(render_mode="rgb_array", scenario="paper-static")
    env.reset(seed=0)
    first = env.render()
    for _ in range(40):
        env.step(np.zeros(3, np.float32))
    later = env.render()
    assert first.shape == (600, 600, 3) and first.dtype == np.uint8
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 5
    assert not np.array_equal(first, later), "the car moved and the path grew"


def test_human_mode_runs_headless():
    env = make(render_mode="human")
    env.reset(seed=0)
    env.step(np.zeros(3, np.float32))
    assert env.unwrapped._window.last_frame.shape == (600, 600, 3)
    env.close()


def test_native_batch_lanes_match_single_envs():
    batch = adapark.NativeBatch(3, "paper-static", "golf", "{}", "eta", [0.0] * 3, [0.01] * 3)
    batch.reset([10, 11, 12])
    actions = np.full((3, 3), 0.002, np.float32)
    for _ in range(20):
        obs, rewards, _, _ = batch.step(actions)
    for lane, seed in enumerate([10, 11, 12]):
        single = adapark.NativeBatch(1, "paper-static", "golf", "{}", "eta", [0.0] * 3, [0.01] * 3)
        single.reset([seed])
        for _ in range(20):
            o, r, _, _ = single.step(actions[:1])
        assert np.array_equal(o[0], obs[lane]) and r[0] == rewards[lane]
    batch.reset([99], lanes=[1])
    assert batch.lane_info(1)["steps"] == 0 and batch.lane_info(0)["steps"] == 20


def test_run_to_end_and_trace():
    cfg = '{"reverse": true, "record_trace": true}'
    batch = adapark.NativeBatch(2, "empty", "i20", cfg, "planner")
    batch.reset([0, 1])
    _, _, terminated, truncated = batch.run_to_end()
    assert all(terminated | truncated)
    assert batch.outcomes() == ["parked", "parked"]
    trace = batch.trace(0)
    assert trace["k"].shape == (len(trace["x_m"]), 3)
    assert batch.metrics(0)["steps"] == len(trace["x_m"]) - 1


def test_paper_outcomes_through_gymnasium():
    """Paper Figs. 5-7 through gymnasium.make with the baselines' planners."""

    def outcome(planner, eta):
        env = gym.make(
            "adapark/Parking-v0",
            scenario="paper-static",
            vehicle="range-rover",
            reverse=True,
            planner=planner,
        )
        env.reset(seed=0)
        done = False
        info = {}
        while not done:
            _, _, terminated, truncated, info = env.step(np.full(3, eta, dtype=np.float32))
            done = terminated or truncated
        env.close()
        return info["outcome"]

    assert outcome("static", 0.0) == "collision"
    assert outcome("adaptive", adapark.DEFAULT_ETA) == "parked"


def test_the_planned_manoeuvre_is_the_parking_controller_and_reactive_is_refused():
    """The planned manoeuvre parks the pickup on an empty road in at most three gear changes
    (the metrics carry ``gear_changes``, ``time_to_park_s``, ``plans``, ``handover_s`` and no
    failure); ``config={"planner": {"parking": "planned"}}`` of configs from before v0.2.0
    changes nothing, and the removed reactive controller, or a controller that never existed,
    is an error that names the key."""

    def run(config=None):
        env = gym.make(
            "adapark/Parking-v0",
            scenario="empty",
            vehicle="pickup",
            planner="adaptive",
            **({} if config is None else {"config": config}),
        )
        env.reset(seed=0)
        done = False
        while not done:
            _, _, terminated, truncated, info = env.step(
                np.full(3, adapark.DEFAULT_ETA, dtype=np.float32)
            )
            done = terminated or truncated
        env.close()
        return info

    info = run()
    assert info["outcome"] == "parked", info
    m = info["metrics"]
    assert m["gear_changes"] <= 3 and m["time_to_park_s"] <= 30.0, m
    assert m["plans"] >= 1 and 0 < m["handover_s"] < m["time_to_park_s"], m
    assert (m["failure_phase"], m["failure_cause"]) == (None, None), m
    assert run({"planner": {"parking": "planned"}})["metrics"] == m
    removed = r"planner\.parking: the reactive parking controller was removed in v0\.2\.0"
    with pytest.raises(adapark.InvalidConfigError, match=removed):
        run({"planner": {"parking": "reactive"}})
    with pytest.raises(adapark.InvalidConfigError, match=r"planner\.parking must be \"planned\""):
        run({"planner": {"parking": "plan"}})
