"""Trained stable-baselines3 policies as planners: load, normalise, rescale, ``predict``.

A model saved by ``adapark train`` is three files side by side::

    NAME.zip                 the SB3 model (PPO or SAC)
    NAME.vecnormalize.pkl    VecNormalize's observation statistics (if it was trained with them)
    NAME.json                what it was trained on and how (the run's config and provenance)

:func:`load_policy` reads them into a :class:`LearnedPolicy`, whose ``predict`` takes raw
observations of the env named in the JSON and returns actions in that env's action space, so a
learned planner and the baselines of :mod:`adapark.baselines` go through one benchmark loop.

The package ships five such models, :data:`SHIPPED_MODELS`: ``learned-eta`` (η every 4 ticks),
``learned-initial-k`` (Ki and η once per episode), ``learned-delta-k`` (ΔK every tick, trained
on random car sizes),
``rl-steer`` (steering and speed directly, no fuzzy planner: the pure-RL baseline), all trained
before v0.2.0 with the reactive parking controller (removed in v0.2.0: they run on the planned
manoeuvre now, which they never saw in training), and ``learned-delta-k-planned`` (ΔK every
tick, trained with the planned manoeuvre on random car sizes and a reward without the time
penalty, the seed chosen on ``docs/suites/validation.json``).

Since v0.2.0 there is one parking controller, the planned manoeuvre: a model's JSON written
before then may name the controller in ``env_kwargs`` (``config={"planner": {"parking": ...}}``),
which :func:`load_policy` drops, and :func:`trained_on_reactive` tells the models trained on the
removed reactive controller.

A model trained with ``frame_stack`` N > 1 (``NAME.json``) sees its last N normalised
observations, as SB3's ``VecFrameStack`` built them in training. Its ``predict`` takes and
returns that stack as the ``state`` of SB3's recurrent interface: pass back the state of the
previous call and ``episode_start`` (True for a lane whose observation is its episode's first);
``state=None`` starts every lane. The other models return None, and every model can be run
that way, here on an SB3 VecEnv (ended lanes come back reset)::

    state, start = None, None
    while running:
        actions, state = policy.predict(obs, state=state, episode_start=start)
        obs, _, start, _ = venv.step(actions)

Needs stable-baselines3 (``pip install adapark[sb3]``).
"""

from __future__ import annotations

import json
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from adapark._adapark import ACTION_MODES, OBS_SIZE, InvalidActionError, InvalidConfigError
from adapark._rescale import from_unit
from adapark.baselines import observation_batch

#: Directory of the models that ship with the package.
MODELS_DIR = Path(__file__).parent / "models"

#: Planner names of ``adapark bench`` with the model that ships for them (stem in MODELS_DIR).
SHIPPED_MODELS: dict[str, str] = {
    "learned-eta": "learned_eta",
    "learned-initial-k": "learned_initial_k",
    "learned-delta-k": "learned_delta_k_sizes",
    # Trained with the planned manoeuvre (the only parking controller since v0.2.0).
    "learned-delta-k-planned": "learned_delta_k_planned_sizes_notime",
    "rl-steer": "rl_steer_ppo",
}

#: What a model's ``kind`` (from its JSON) means: env id and action mode. The kinds are the
#: agents' action modes of the core (``ACTION_MODES``); ``initial_k`` is ``InitialK-v0``'s.
KINDS: dict[str, tuple[str, str]] = {
    name: ("adapark/InitialK-v0" if name == "initial_k" else "adapark/Parking-v0", name)
    for name, mode in ACTION_MODES.items()
    if mode["agent"]
}


#: The format of the ``NAME.json`` that ``adapark train`` writes. ``"adapark-model/2"`` (v0.2.0):
#: trained with the one parking controller, the planned manoeuvre. ``"adapark-model/1"``:
#: trained with the controller its ``config["parking"]`` names, the reactive one (removed in
#: v0.2.0) when it names none.
MODEL_FORMAT = "adapark-model/2"


def trained_on_reactive(meta: dict[str, Any]) -> bool:
    """Whether the model whose ``NAME.json`` is ``meta`` was trained with the reactive parking
    controller, removed in v0.2.0: its JSON says ``"parking": "reactive"`` (training config or
    env keywords), or it comes from before v0.2.0 (format ``"adapark-model/1"``, or no JSON)
    and names no parking controller."""
    parking = _mapping(meta.get("config")).get("parking")
    if parking is None:
        env_config = _mapping(_mapping(meta.get("env_kwargs")).get("config"))
        parking = _mapping(env_config.get("planner")).get("parking")
    if parking is not None:
        return parking == "reactive"
    return meta.get("format", "adapark-model/1") == "adapark-model/1"


def _mapping(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _without_parking(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """``env_kwargs`` without ``config["planner"]["parking"]`` (the parking controller of
    models from before v0.2.0; the core refuses ``"reactive"`` now), and without the tables
    that leaves empty."""
    planner = _mapping(_mapping(env_kwargs.get("config")).get("planner"))
    if "parking" not in planner:
        return env_kwargs
    planner = {k: v for k, v in planner.items() if k != "parking"}
    config = {k: v for k, v in env_kwargs["config"].items() if k != "planner"}
    if planner:
        config["planner"] = planner
    out = {k: v for k, v in env_kwargs.items() if k != "config"}
    if config:
        out["config"] = config
    return out


def sidecar(model_path: Path, suffix: str) -> Path:
    """The file beside ``NAME.zip`` with ``suffix`` (``".json"``, ``".vecnormalize.pkl"``)."""
    name = model_path.name
    stem = name[: -len(".zip")] if name.endswith(".zip") else name
    return model_path.with_name(stem + suffix)


def shipped_model(planner: str) -> Path | None:
    """The shipped model of ``planner`` (``"learned-eta"``...), or None if none ships."""
    stem = SHIPPED_MODELS.get(planner)
    if stem is None:
        return None
    path = MODELS_DIR / f"{stem}.zip"
    return path if path.is_file() else None


@dataclass
class LearnedPolicy:
    """A trained SB3 model with the normalisation and action scaling it was trained under.

    ``predict(obs)`` takes raw observations (26,) or (n, 26) of ``env_kwargs``'s env and
    returns actions in its action space (``rescale``: the model acts in [-1, 1], mapped
    affinely onto ``[action_low, action_high]``). With ``frame_stack`` > 1 the model sees the
    last ``frame_stack`` observations (see :meth:`stack`), carried from call to call as the
    returned state.
    """

    model: Any
    kind: str
    env_kwargs: dict[str, Any]
    action_low: np.ndarray
    action_high: np.ndarray
    rescale: bool
    obs_mean: np.ndarray | None = None
    obs_var: np.ndarray | None = None
    clip_obs: float = 10.0
    epsilon: float = 1e-8
    provenance: dict[str, Any] = field(default_factory=dict)
    path: Path | None = None
    #: Observations the model sees at once (``VecFrameStack``'s ``n_stack``; 1: no stacking).
    frame_stack: int = 1

    @property
    def env_id(self) -> str:
        return KINDS[self.kind][0]

    @property
    def action_mode(self) -> str:
        return KINDS[self.kind][1]

    @property
    def trained_on_reactive(self) -> bool:
        """Trained with the reactive parking controller, removed in v0.2.0 (its JSON, see
        :func:`trained_on_reactive`): it runs on the planned manoeuvre now. Never for a
        ``steer`` model, which steers the car itself and runs no parking controller."""
        return self.action_mode != "steer" and trained_on_reactive(self.provenance)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """Observations as the model saw them in training (VecNormalize's statistics)."""
        if self.obs_mean is None or self.obs_var is None:
            return obs.astype(np.float32)
        z = (obs - self.obs_mean) / np.sqrt(self.obs_var + self.epsilon)
        return np.clip(z, -self.clip_obs, self.clip_obs).astype(np.float32)

    def stack(
        self, normalized: np.ndarray, state: Any = None, episode_start: Any = None
    ) -> np.ndarray:
        """The model's input (n, frame_stack × 26) for normalised observations (n, 26), as
        ``VecFrameStack`` builds it: the previous stack ``state`` shifted one observation
        left (the oldest dropped), zeroed on lanes where ``episode_start`` is true, and the new
        observation last. ``state=None``: every lane starts (zeros, then the observation)."""
        n, size = normalized.shape
        width = self.frame_stack * size
        if state is None:
            stacked = np.zeros((n, width), dtype=np.float32)
        else:
            prev = np.asarray(state, dtype=np.float32)
            if prev.shape != (n, width):
                raise InvalidActionError(
                    f"state must be the stack returned by the previous predict, shape "
                    f"({n}, {width}), got {prev.shape}"
                )
            stacked = np.roll(prev, -size, axis=-1)
            if episode_start is not None:
                starts = np.broadcast_to(np.asarray(episode_start, dtype=bool).reshape(-1), (n,))
                stacked[starts] = 0.0
        stacked[:, -size:] = normalized
        return stacked

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Actions for one observation (26,) or a batch (n, 26), and the state to pass to the
        next call: the stack of observations with ``frame_stack`` > 1, else None."""
        batch, single = observation_batch(observation, np.float64)
        seen = self.normalize(batch)
        stacked = self.stack(seen, state, episode_start) if self.frame_stack > 1 else None
        raw, _ = self.model.predict(
            seen if stacked is None else stacked, deterministic=deterministic
        )
        raw = np.asarray(raw, dtype=np.float32).reshape(len(batch), -1)
        if self.rescale:
            raw = from_unit(raw, self.action_low, self.action_high)
        actions = np.clip(raw, self.action_low, self.action_high).astype(np.float32)
        return (actions[0] if single else actions), stacked

    def __repr__(self) -> str:
        stack = f", frame_stack={self.frame_stack}" if self.frame_stack > 1 else ""
        return f"LearnedPolicy(kind={self.kind!r}, path={str(self.path)!r}{stack})"


def load_policy(path: str | Path, device: str = "cpu") -> LearnedPolicy:
    """Loads ``NAME.zip`` with its ``NAME.json`` and ``NAME.vecnormalize.pkl`` (if present).

    Load only files you trust: an SB3 zip and a VecNormalize pickle can run code when they are
    loaded (they are unpickled), as any pickle can."""
    model_path = Path(path)
    if not model_path.is_file():
        raise InvalidConfigError(f"model {str(model_path)!r}: no such file")
    meta_path = sidecar(model_path, ".json")
    meta: dict[str, Any] = {}
    if meta_path.is_file():
        try:
            meta = json.loads(meta_path.read_text())
        except json.JSONDecodeError as e:
            raise InvalidConfigError(f"{meta_path}: not valid JSON ({e})") from None
    try:
        from stable_baselines3 import PPO, SAC
    except ImportError as e:  # pragma: no cover - exercised only without the extra
        raise InvalidConfigError(
            "learned planners need stable-baselines3: pip install 'adapark[sb3]'"
        ) from e
    algo = str(meta.get("algo", "ppo")).lower()
    cls = {"ppo": PPO, "sac": SAC}.get(algo)
    if cls is None:
        raise InvalidConfigError(f"{meta_path}: algo must be 'ppo' or 'sac', got {algo!r}")
    try:
        model = cls.load(str(model_path), device=device)
    except Exception as e:
        raise InvalidConfigError(f"model {str(model_path)!r} cannot be loaded: {e}") from e
    kind = meta.get("kind") or _kind_from_space(model.action_space)
    if kind not in KINDS:
        raise InvalidConfigError(f"{meta_path}: kind must be one of {sorted(KINDS)}, got {kind!r}")
    env_kwargs = _without_parking(dict(meta.get("env_kwargs", {})))
    low, high = _env_action_bounds(kind, env_kwargs)
    rescale = bool(meta.get("rescale_actions", False))
    if not rescale and model.action_space.shape != low.shape:
        raise InvalidConfigError(
            f"model {str(model_path)!r}: action shape {model.action_space.shape} does not fit "
            f"kind {kind!r} {low.shape}"
        )
    frame_stack = _frame_stack(meta, model.observation_space, model_path)
    policy = LearnedPolicy(
        model=model,
        kind=kind,
        env_kwargs=env_kwargs,
        action_low=low,
        action_high=high,
        rescale=rescale,
        provenance=meta,
        path=model_path,
        frame_stack=frame_stack,
    )
    norm_path = sidecar(model_path, ".vecnormalize.pkl")
    if norm_path.is_file():
        with norm_path.open("rb") as f:
            norm = pickle.load(f)
        if getattr(norm, "norm_obs", False):
            policy.obs_mean = np.asarray(norm.obs_rms.mean, dtype=np.float64)
            policy.obs_var = np.asarray(norm.obs_rms.var, dtype=np.float64)
            policy.clip_obs = float(norm.clip_obs)
            policy.epsilon = float(norm.epsilon)
    return policy


def _frame_stack(meta: dict[str, Any], space: Any, model_path: Path) -> int:
    """The ``frame_stack`` a model was trained with: its JSON's, or (no JSON, or one written
    before the field) the number of observations its input holds; checked against that."""
    shape = tuple(space.shape)
    if len(shape) != 1 or shape[0] % OBS_SIZE != 0:
        raise InvalidConfigError(
            f"model {str(model_path)!r}: observation shape {shape} is not a stack of "
            f"({OBS_SIZE},) observations"
        )
    seen = shape[0] // OBS_SIZE
    n = meta.get("frame_stack", seen)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1 or n != seen:
        raise InvalidConfigError(
            f"model {str(model_path)!r}: frame_stack {n!r} of its JSON does not fit its "
            f"observation shape {shape} ({seen} × {OBS_SIZE})"
        )
    return n


def _kind_from_space(space: Any) -> str:
    """The kind of a model without a JSON, from its action space: the kind of that dimension
    (of those with one, the one whose bounds' sign matches: ``delta_k``'s go below 0)."""
    shape = tuple(space.shape)
    fits = [k for k in KINDS if (ACTION_MODES[k]["dim"],) == shape]
    if len(fits) > 1:
        negative = float(np.min(space.low)) < 0.0
        fits = [k for k in fits if (min(ACTION_MODES[k]["low"]) < 0.0) == negative]
    if len(fits) == 1:
        return fits[0]
    raise InvalidConfigError(f"cannot tell what a model with action shape {shape} controls")


def _env_action_bounds(kind: str, env_kwargs: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    from adapark import _config
    from adapark.envs import initial_k, parking

    eta_max = float(env_kwargs.get("eta_max", _config.DEFAULT_ETA_MAX))
    if kind == "initial_k":
        low, high = initial_k.action_bounds(eta_max, {})
    else:
        low, high = parking.action_bounds(kind, eta_max)
    return np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32)
