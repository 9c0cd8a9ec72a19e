"""The ``"human"`` render mode: the Rust-drawn frame shown in a matplotlib window.

Without a display matplotlib falls back to a non-interactive backend and the window is never
shown; frames are then only kept in memory (``Window.last_frame``), so ``"human"`` stays safe
to use in scripts that run headless.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class Window:
    """One figure updated in place with each frame."""

    def __init__(self, fps: int) -> None:
        self.fps = max(1, int(fps))
        self.last_frame: np.ndarray | None = None
        self._figure: Any = None
        self._image: Any = None

    def show(self, frame: np.ndarray) -> None:
        """Draws ``frame`` (height × width × 3 uint8) and lets the GUI run for one frame time."""
        self.last_frame = frame
        try:
            import matplotlib.pyplot as plt
        except ImportError:  # matplotlib is optional: without it "human" draws nothing
            return
        if self._figure is None:
            plt.ion()
            self._figure, ax = plt.subplots(figsize=(6, 6))
            ax.set_axis_off()
            self._image = ax.imshow(frame)
            self._figure.tight_layout()
        else:
            self._image.set_data(frame)
        if plt.get_backend().lower() != "agg":
            plt.pause(1.0 / self.fps)

    def close(self) -> None:
        """Closes the figure."""
        if self._figure is not None:
            import matplotlib.pyplot as plt

            plt.close(self._figure)
            self._figure = None
            self._image = None
