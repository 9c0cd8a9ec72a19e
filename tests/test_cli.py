"""The ``adapark`` command."""

import json
import subprocess
import sys

import adapark
import pytest
from adapark.cli import main

KEYS = {"outcome", "steps", "min_clearance_m", "path_length_m", "final_k"}


def run_json(capsys, *args):
    assert main(["simulate", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_simulate_json_has_the_contract_keys(capsys):
    out = run_json(capsys, "--scenario", "paper-static", "--vehicle", "i20")
    assert KEYS <= set(out)
    assert out["outcome"] in ("parked", "collision", "timeout")
    assert len(out["final_k"]) == 3 and out["steps"] > 0


@pytest.mark.parametrize("vehicle", adapark.vehicle_presets()[:7])
def test_reverse_parking_on_empty_parks_every_preset(capsys, vehicle):
    """The core's guarantee (crates/adapark-core/tests/parking.rs) through the CLI."""
    out = run_json(capsys, "--scenario", "empty", "--vehicle", vehicle["name"], "--reverse")
    assert out["outcome"] == "parked"
    assert out["min_clearance_m"] > 0


@pytest.mark.parametrize("planner", ["static", "dimension-aware", "adaptive"])
@pytest.mark.parametrize("vehicle", ["city", "i20", "golf", "camry"])
def test_forward_parking_on_empty_up_to_the_d_segment(capsys, planner, vehicle):
    out = run_json(capsys, "--scenario", "empty", "--vehicle", vehicle, "--planner", planner)
    assert out["outcome"] == "parked", out


def test_cli_matches_the_python_api(capsys):
    out = run_json(capsys, "--scenario", "paper-narrow", "--vehicle", "range-rover", "--seed", "3")
    ref = adapark.simulate("paper-narrow", "range-rover", "{}", 3)
    assert out["outcome"] == ref["outcome"]
    assert out["steps"] == ref["metrics"]["steps"]
    assert out["final_k"] == ref["metrics"]["final_k"]


def test_static_planner_keeps_k_at_one(capsys):
    out = run_json(capsys, "--scenario", "paper-static", "--vehicle", "van", "--planner", "static")
    assert out["final_k"] == [1.0, 1.0, 1.0]
    out = run_json(capsys, "--vehicle", "van", "--planner", "adaptive", "--eta", "0.01")
    assert out["eta"] == [0.01] * 3 and out["final_k"] != [1.0, 1.0, 1.0]


def test_custom_dimensions(capsys):
    out = run_json(capsys, "--scenario", "empty", "--vehicle", "4.5,1.8", "--reverse")
    assert out["vehicle"]["length_m"] == 4.5 and out["vehicle"]["width_m"] == 1.8


OWN_CAR = (
    '{"width_m": 1.942, "wheelbase_m": 2.8, "rear_overhang_m": 0.929, '
    '"front_overhang_m": 0.96, "max_steer_rad": 0.75}'
)


def test_a_vehicle_given_by_its_fields_as_json(capsys):
    out = run_json(capsys, "--scenario", "empty", "--vehicle", OWN_CAR, "--seed", "3")
    assert out["vehicle"] == {"name": "custom-4.689x1.942", "length_m": 4.689, "width_m": 1.942}
    assert out["outcome"] == "parked"
    ref = adapark.simulate("empty", json.loads(OWN_CAR), "{}", 3)
    assert out["steps"] == ref["metrics"]["steps"]
    assert out["final_k"] == ref["metrics"]["final_k"]
    assert main(["simulate", "--scenario", "empty", "--vehicle", OWN_CAR]) == 0
    assert "empty · custom-4.689x1.942 · adaptive" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("vehicle", "message"),
    [
        ('{"width_m": 1.942, "wheel_base": 2.8}', "wheel_base is not a vehicle field"),
        ('{"length_m": 4.5}', "width_m is missing"),
        ('{"length_m": 4.5, "width_m": "1.8"}', "width_m must be a number"),
        ('{"length_m": 4.5, "width_m": 1.8, "max_steer_rad": 3}', "max_steer_rad must be between"),
        ('{"length_m": 4.5,', "not valid JSON"),
        ("[4.5, 1.8]", "give a preset name"),
    ],
)
def test_a_bad_vehicle_json_names_the_field(capsys, vehicle, message):
    assert main(["simulate", "--vehicle", vehicle]) == 2
    err = capsys.readouterr().err
    assert err.startswith("adapark: error:") and message in err, err


def test_plot_writes_a_png(tmp_path, capsys):
    path = tmp_path / "episode.png"
    assert main(["simulate", "--vehicle", "range-rover", "--plot", str(path)]) == 0
    assert "plot written" in capsys.readouterr().out
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000


def test_listings(capsys):
    assert main(["scenarios", "--json"]) == 0
    names = [s["name"] for s in json.loads(capsys.readouterr().out)]
    assert names == adapark.scenario_names()
    assert main(["vehicles", "--json"]) == 0
    presets = json.loads(capsys.readouterr().out)
    assert {"i20", "range-rover"} <= {v["name"] for v in presets}
    assert main(["vehicles"]) == 0
    assert "Hyundai" in capsys.readouterr().out


def test_console_script_and_module_entry_point():
    out = subprocess.run(
        [sys.executable, "-m", "adapark", "simulate", "--scenario", "empty", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert KEYS <= set(json.loads(out.stdout))


@pytest.mark.parametrize(
    ("vehicle", "planner", "outcome"),
    [
        ("i20", "static", "parked"),
        ("i20", "adaptive", "parked"),
        ("range-rover", "static", "collision"),
        ("range-rover", "adaptive", "parked"),
    ],
)
def test_paper_static_outcomes_in_reverse(capsys, vehicle, planner, outcome):
    """Paper Figs. 5-7 through the CLI: i20-tuned memberships crash the Range Rover."""
    args = ["--scenario", "paper-static", "--vehicle", vehicle, "--planner", planner]
    out = run_json(capsys, *args, "--reverse")
    assert out["outcome"] == outcome, out


#: The Range Rover forward on the paper's scenarios since the two-phase parking controller
#: (v0.2.0, work in progress): the approach hands over at about 5.2 s and the manoeuvre finds
#: no plan (outcome timeout after about 105 ticks, failure_phase "manoeuvre", failure_cause
#: "no_plan"), whatever the planner variant. Strict: these fail loudly once it parks again.
def test_paper_narrow_adaptive_takes_the_range_rover_through(capsys):
    """Paper Fig. 9 through the CLI."""
    out = run_json(
        capsys, "--scenario", "paper-narrow", "--vehicle", "range-rover", "--planner", "adaptive"
    )
    assert out["outcome"] == "parked", out


@pytest.mark.parametrize(
    "reverse",
    [
        pytest.param(False, id="forward"),
        pytest.param(True, id="reverse"),
    ],
)
def test_the_manoeuvre_parks_the_range_rover_in_few_moves(capsys, reverse):
    """Paper Figs. 6-7: the Range Rover around the road works and into the slot in at most
    six gear changes, the manoeuvre's plans made after the hand-over from the approach."""
    args = ["--scenario", "paper-static", "--vehicle", "range-rover", "--planner", "adaptive"]
    out = run_json(capsys, *args, *(["--reverse"] if reverse else []))
    assert out["outcome"] == "parked", out
    assert out["gear_changes"] <= 6 and out["plans"] >= 1, out
    assert 0 < out["handover_s"] < out["time_to_park_s"], out


def test_simulate_has_no_parking_controller_to_choose(capsys):
    """One parking controller (the planned manoeuvre): no ``--parking``, nothing in the
    summary about it."""
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", "--parking", "planned"])
    assert exit_info.value.code == 2
    assert "unrecognized arguments: --parking planned" in capsys.readouterr().err
    assert "parking" not in run_json(capsys, "--scenario", "empty")


FAILURE_CAUSES = {
    "obstacle",
    "parked_car",
    "moving_obstacle",
    "wall",
    "kerb",
    "no_plan",
    "blocked",
    "stalled",
    "timeout",
}


def test_simulate_json_says_where_and_why_an_episode_failed(capsys):
    """``failure_phase`` and ``failure_cause`` of the metrics: on u-shape the i20 hits the U
    before any hand-over (the approach; plans 0); a parked episode has neither, and its
    hand-over came before the parked stop."""
    failed = run_json(capsys, "--scenario", "u-shape", "--vehicle", "i20")
    assert failed["outcome"] == "collision", failed
    assert (failed["failure_phase"], failed["failure_cause"]) == ("approach", "obstacle")
    assert failed["collided_with"] and failed["plans"] == 0 and failed["handover_s"] is None
    parked = run_json(capsys, "--scenario", "paper-static", "--vehicle", "i20", "--reverse")
    assert parked["outcome"] == "parked", parked
    assert parked["failure_phase"] is None and parked["failure_cause"] is None
    assert parked["plans"] >= 1 and 0 < parked["handover_s"] < parked["time_to_park_s"]
    # Whatever the episode, a failure has a phase and a known cause, a park neither.
    for scenario in ("paper-narrow", "valet-oncoming"):
        for direction in ((), ("--reverse",)):
            out = run_json(capsys, "--scenario", scenario, *direction)
            if out["outcome"] == "parked":
                assert (out["failure_phase"], out["failure_cause"]) == (None, None), out
            else:
                assert out["failure_phase"] in ("approach", "manoeuvre"), out
                assert out["failure_cause"] in FAILURE_CAUSES, out


def test_simulate_text_names_the_failure(capsys):
    assert main(["simulate", "--scenario", "u-shape", "--vehicle", "i20"]) == 0
    assert ": collision (obstacle in the approach) after " in capsys.readouterr().out
