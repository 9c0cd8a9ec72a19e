"""Record an episode as an animated GIF from ``render_mode="rgb_array"`` frames.

    python examples/record_video.py                           # paper-static, Range Rover, reverse
    python examples/record_video.py --planner static          # the i20's memberships: it crashes
    python examples/record_video.py --max-frames 20 --out /tmp/short.gif

The frames are top-down uint8 images drawn in Rust; Pillow (installed with matplotlib, the
plot extra) writes the GIF, so nothing else is needed. Gymnasium's ``RecordVideo`` wrapper
writes MP4 instead but needs moviepy (``pip install "gymnasium[other]"``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import adapark
import gymnasium as gym
from PIL import Image


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="paper-static")
    p.add_argument("--vehicle", default="range-rover")
    p.add_argument("--forward", action="store_true", help="forward parking (default reverse)")
    p.add_argument("--planner", default="adaptive", help="adaptive, dimension-aware or static")
    p.add_argument("--every", type=int, default=8, help="keep one frame in this many steps")
    p.add_argument("--max-frames", type=int, default=None, help="stop after this many frames")
    p.add_argument("--size", type=int, default=400, help="frame width and height, pixels")
    p.add_argument("--out", type=Path, default=Path("episode.gif"))
    args = p.parse_args()

    env = gym.make(
        "adapark/Parking-v0",
        scenario=args.scenario,
        vehicle=args.vehicle,
        reverse=not args.forward,
        planner=args.planner,
        render_mode="rgb_array",
        frame_size=(args.size, args.size),
    )
    env.reset(seed=0)
    frames = [env.render()]
    step, done = 0, False
    while not done and (args.max_frames is None or len(frames) < args.max_frames):
        # η of eq. (12) each step: DEFAULT_ETA is the paper's adaptive planner.
        _obs, _reward, terminated, truncated, info = env.step([adapark.DEFAULT_ETA] * 3)
        done = terminated or truncated
        step += 1
        if step % args.every == 0 or done:
            frames.append(env.render())
    env.close()

    images = [Image.fromarray(f) for f in frames]
    ms = round(1000 * args.every / env.metadata["render_fps"])  # real time
    images[0].save(args.out, save_all=True, append_images=images[1:], duration=ms, loop=0)
    print(f"{args.out}: {len(images)} frames, {step} steps, outcome {info['outcome']}")


if __name__ == "__main__":
    main()
