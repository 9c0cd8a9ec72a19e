"""The RLlib EnvRunner of the rllib backend (imports RLlib: imported only by that backend)."""

from __future__ import annotations

from typing import Any

from ray.rllib.env.single_agent_env_runner import SingleAgentEnvRunner


class GroupEnvRunner(SingleAgentEnvRunner):
    """RLlib's single-agent EnvRunner whose native batch is the config's scenario × direction
    number ``worker_index - 1`` (mod their count): runner 0, the driver's, and evaluation
    runners take the first. RLlib hands env creators a plain dict without the runner's index,
    so the index is put into ``env_config`` here."""

    def __init__(self, *, config: Any, **kwargs: Any) -> None:
        groups = config.env_config["groups"]
        index = max(0, int(kwargs.get("worker_index") or 0) - 1) % len(groups)
        config = config.copy(copy_frozen=False)
        config.env_config = dict(config.env_config, group=index)
        config.freeze()
        super().__init__(config=config, **kwargs)
