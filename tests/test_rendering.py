"""Rendering: frames of the envs, and Gymnasium's ``RecordVideo`` (the ``video`` extra)."""

from pathlib import Path

import adapark  # noqa: F401  (registers the envs)
import gymnasium as gym
import numpy as np
import pytest


def test_record_video_writes_an_mp4_of_the_episode(tmp_path: Path) -> None:
    pytest.importorskip("moviepy", reason="the video extra: pip install 'adapark[video]'")
    env = gym.make("adapark/Parking-v0", render_mode="rgb_array", frame_size=(200, 200))
    env = gym.wrappers.RecordVideo(
        env,
        str(tmp_path / "videos"),
        episode_trigger=lambda e: e == 0,
        video_length=30,
        disable_logger=True,
    )
    env.reset(seed=0)
    for _ in range(40):
        env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    env.close()
    (video,) = (tmp_path / "videos").glob("*.mp4")
    assert video.stat().st_size > 1000
    # The file holds the 30 frames asked for, 200 x 200 pixels.
    from moviepy import VideoFileClip

    with VideoFileClip(str(video)) as clip:
        assert tuple(clip.size) == (200, 200)
        assert abs(clip.duration * clip.fps - 30) <= 1
