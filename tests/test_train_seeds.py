"""``adapark train --seeds``: the seed ranges, the table, the kept seed."""

import json

import pytest
from adapark import InvalidConfigError, policy
from adapark.cli import main
from adapark.train.seeds import markdown, parse_seeds


@pytest.mark.parametrize(
    ("text", "seeds"),
    [("0-4", [0, 1, 2, 3, 4]), ("0,2,5", [0, 2, 5]), ("3", [3]), ("0-2, 7", [0, 1, 2, 7])],
)
def test_seed_ranges_and_lists(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("4-0", "runs backwards"),
        ("a", "not a seed"),
        ("", "empty"),
        ("-1", "negative"),
        ("0,,2", "empty"),
        ("1-a", "not a seed"),
        ("0-2,2", "given twice"),
        ("1.5", "not a seed"),
        ("0-1000000000", "more than 1000 seeds"),
        ("0-999,1000", "more than 1000 seeds"),
    ],
)
def test_bad_seed_ranges_name_the_flag(text, why):
    with pytest.raises(InvalidConfigError, match=f"--seeds .*{why}"):
        parse_seeds(text)


@pytest.mark.parametrize("text", ["4-0", "a", "", "-2"])
def test_bad_seed_ranges_are_a_cli_error(text, capsys):
    assert main(["train", "--seeds", text, "--timesteps", "64"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("adapark: error: --seeds must be seeds >= 0")


def test_seed_only_options_and_seed_with_seeds_are_errors(capsys):
    assert main(["train", "--jobs", "2", "--timesteps", "64"]) == 2
    assert "--jobs applies to --seeds only" in capsys.readouterr().err
    assert main(["train", "--seeds", "0-1", "--seed", "3", "--timesteps", "64"]) == 2
    assert "leave out --seed" in capsys.readouterr().err
    assert main(["train", "--seeds", "0-1", "--validation", "nope.json"]) == 2
    assert "--validation: no suite file 'nope.json'" in capsys.readouterr().err


def _suite(path, name, start):
    spec = {"version": 1, "name": name, "generator": {}, "seeds": {"start": start, "count": 2}}
    path.write_text(json.dumps({**spec, "vehicles": ["i20"], "directions": ["forward"]}))
    return str(path)


def _seed_args(tmp_path, timesteps, num_envs, *extra):
    """``adapark train`` arguments of a tiny ``delta_k`` run over seeds, benched on a
    two-episode validation suite (``val-tiny``) and a reported one (``rep-tiny``)."""
    val = _suite(tmp_path / "val.json", "val-tiny", 4_000_000)
    rep = _suite(tmp_path / "rep.json", "rep-tiny", 3_000_000)
    out = tmp_path / "run"
    args = ["train", "--kind", "delta_k", "--timesteps", str(timesteps)]
    args += ["--num-envs", str(num_envs), "--eval-freq", "0", "--checkpoint-freq", "0"]
    args += ["--name", "m", "--out", str(out), *extra, "--validation", val]
    args += ["--report-suites", "none", "--report-suite-file", rep, "--no-progress"]
    return args, out


def test_seeds_train_bench_write_the_table_and_keep_the_best(tmp_path, capsys):
    """Two tiny seeds in two processes: each trains and is benched on the validation suite
    and a reported one; the table has both, the mean and spread; the best is kept."""
    args, out = _seed_args(tmp_path, 256, 4, "--seeds", "0,1", "--jobs", "2")
    assert main(args) == 0
    printed = capsys.readouterr().out
    table = json.loads((out / "seeds.json").read_text())
    assert table["seeds"] == [0, 1] and [r["seed"] for r in table["rows"]] == [0, 1]
    assert table["suites"] == ["val-tiny", "rep-tiny"]
    for row in table["rows"]:
        assert row["val-tiny"]["n"] == 2 and row["rep-tiny"]["n"] == 2
        meta = json.loads((out / f"seed{row['seed']}" / f"m_seed{row['seed']}.json").read_text())
        assert meta["seed"] == row["seed"]
    best = max(table["rows"], key=lambda r: (r["val-tiny"]["parked"], -r["seed"]))
    assert table["kept"]["seed"] == best["seed"]
    kept = json.loads((out / "m.json").read_text())
    assert kept["seed"] == best["seed"] and kept["name"] == f"m_seed{best['seed']}"
    assert policy.load_policy(out / "m.zip").kind == "delta_k"
    summary = table["summary"]["rep-tiny"]
    values = [100 * r["rep-tiny"]["parked"] for r in table["rows"]]
    assert summary["mean"] == pytest.approx(sum(values) / 2)
    assert (summary["min"], summary["max"]) == (min(values), max(values))
    assert printed.startswith(markdown(table))
    assert (out / "seeds.md").read_text().strip() == markdown(table)
    assert "| mean |" in printed and "(kept)" in printed


def test_seeds_run_as_ray_tasks(tmp_path, capsys):
    """``--ray local``: the seeds train as tasks of a new local Ray instance."""
    ray = pytest.importorskip("ray")
    ray.shutdown()
    args, out = _seed_args(tmp_path, 128, 2, "--seeds", "3-4", "--ray", "local")
    try:
        assert main(args) == 0
    finally:
        ray.shutdown()
    assert "as Ray tasks" in capsys.readouterr().err
    table = json.loads((out / "seeds.json").read_text())
    assert [r["seed"] for r in table["rows"]] == [3, 4]
    assert (out / "m.zip").is_file()
