"""The scripts in examples/ run as a user runs them (a subprocess each), on small budgets."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(script: str, *args: str, cwd: Path) -> str:
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, f"{script} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> Path:
    pytest.importorskip("stable_baselines3")
    out = tmp_path_factory.mktemp("train")
    stdout = run("train_ppo.py", "--timesteps", "1024", "--num-envs", "8", "--out", "run", cwd=out)
    assert "trained" in stdout
    return out / "run" / "ppo_eta.zip"


def test_train_ppo_saves_a_model_load_policy_reads(trained: Path) -> None:
    from adapark.policy import load_policy

    for suffix in (".zip", ".vecnormalize.pkl", ".json"):
        assert (trained.parent / f"{trained.stem}{suffix}").is_file()
    assert json.loads(trained.with_suffix(".json").read_text())["kind"] == "eta"
    policy = load_policy(trained)
    assert policy.rescale and policy.obs_mean is not None
    assert policy.env_kwargs == {"action_mode": "eta", "ticks_per_step": 4}


def test_evaluate_prints_a_row_per_planner(trained: Path, tmp_path: Path) -> None:
    stdout = run("evaluate.py", "--episodes", "1", "--model", str(trained), cwd=tmp_path)
    lines = stdout.splitlines()
    assert lines[0].split()[:2] == ["planner", "parked"]
    names = [line.split()[0] for line in lines[1:-1]]
    assert names[:3] == ["static", "dimension-aware", "paper-adaptive"]
    assert names[-1] == "ppo_eta"
    for line in lines[1:-1]:
        shares = [float(cell.rstrip("%")) for cell in line.split()[1:4]]
        assert sum(shares) == pytest.approx(100.0, abs=1.0)


def test_record_video_writes_a_gif(tmp_path: Path) -> None:
    image = pytest.importorskip("PIL.Image")
    stdout = run("record_video.py", "--max-frames", "6", "--size", "200", cwd=tmp_path)
    gif = tmp_path / "episode.gif"
    assert "6 frames" in stdout and gif.is_file()
    with image.open(gif) as im:
        assert im.n_frames == 6 and im.size == (200, 200)
        colours = im.convert("RGB").getcolors(maxcolors=100_000)
        assert colours is not None and len(colours) > 3, "a blank frame"
