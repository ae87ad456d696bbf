"""Wrappers for praxis envs: :class:`RerunRecorder` logs what an env shows to Rerun.

The recorder logs the same entity paths as the Rust ``praxis-viewer`` crate (the CLI's
``--view`` and ``--rrd``; docs/viewer.md): the robot's link meshes once and every link's
frame each step under ``world/robot/<link>``, the items of the env's view (``world/target``,
``world/object/0``, ``world/goal/0``, ``world/table``, ``world/board/3``, ``world/ball``), paths
(``world/ball_flight``), the end effector and its trail (``world/end_effector``), the joints
(``joints/<joint>``), the reward and every number and flag of ``info`` (``reward``,
``info/<key>``) and, in ``rgb_array`` mode, the frame (``camera/image``), on the ``step``
timeline (one place per reset and step) and the ``episode`` timeline. It needs Rerun's Python SDK: ``pip install "praxis[viewer]"``.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np

#: The Rerun SDK version the logging is written for (the ``viewer`` extra pins it).
RERUN_VERSION = "0.36"

_TRAIL_POINTS = 2000
_EE_COLOR = (0.85, 0.2, 0.75, 1.0)


def _import_rerun():
    try:
        import rerun as rr
    except ImportError as e:  # pragma: no cover - exercised where rerun is absent
        raise ImportError(
            f"praxis's viewer needs Rerun's Python SDK: pip install \"praxis[viewer]\" (rerun-sdk=={RERUN_VERSION}.*)"
        ) from e
    return rr


def _rgba(color) -> list[int]:
    return [int(round(min(max(float(c), 0.0), 1.0) * 255)) for c in color]


class SceneLogger:
    """Logs an env's views (``praxis._praxis.Env.view``) to a Rerun recording stream.

    Args:
        recording: a ``rerun.RecordingStream``; ``None`` logs to Rerun's global recording
            (``rr.init`` first).
    """

    def __init__(self, recording: Any = None) -> None:
        self._rr = _import_rerun()
        self._rec = recording
        self._robot_logged = False
        self._items: dict[str, int] = {}
        self._trail: list[list[float]] = []
        self._log("world", self._rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)

    def _log(self, path: str, value: Any, static: bool = False) -> None:
        if self._rec is None:
            self._rr.log(path, value, static=static)
        else:
            self._rec.log(path, value, static=static)

    def set_time(self, step: int, episode: int) -> None:
        """Set the ``step`` and ``episode`` timelines of what follows."""
        target = self._rec if self._rec is not None else self._rr
        target.set_time("step", sequence=int(step))
        target.set_time("episode", sequence=int(episode))

    def new_episode(self, text: str) -> None:
        """Start an episode: the trail starts again; ``text`` goes to ``events``."""
        self._trail = []
        self._log("events", self._rr.TextLog(text))

    def _mesh(self, d: dict) -> Any:
        return self._rr.Mesh3D(
            vertex_positions=d["vertices"],
            triangle_indices=d["triangles"],
            albedo_factor=_rgba(d["color"]),
        )

    def _pose(self, d: dict) -> Any:
        return self._rr.Transform3D(translation=d["translation"], quaternion=self._rr.Quaternion(xyzw=d["quaternion"]))

    def needs_meshes(self, view: Optional[dict]) -> bool:
        """Whether ``view`` (fetched without meshes) holds a shape not logged yet."""
        if view is None:
            return False
        if view["robot"] is not None and not self._robot_logged:
            return True
        return any(self._items.get(i["name"]) != i["shape_id"] for i in view["items"])

    def log_view(self, view: dict) -> None:
        """Log a view at the current time (meshes only where they are new or changed)."""
        rr = self._rr
        robot = view["robot"]
        if robot is not None:
            if not self._robot_logged and "shapes" in robot:
                for s in robot["shapes"]:
                    path = f"world/robot/{s['link']}/{s['index']}"
                    self._log(path, self._pose(s), static=True)
                    self._log(path, self._mesh(s), static=True)
                self._robot_logged = True
            for name, t, q in zip(robot["links"], robot["translations"], robot["quaternions"]):
                self._log(f"world/robot/{name}", rr.Transform3D(translation=t, quaternion=rr.Quaternion(xyzw=q)))
            for name, q in zip(robot["joint_names"], robot["joints"]):
                self._log(f"joints/{name}", rr.Scalars(float(q)))
        for item in view["items"]:
            path = f"world/{item['name']}"
            if self._items.get(item["name"]) != item["shape_id"] and "vertices" in item:
                self._log(path, self._mesh(item))
                self._items[item["name"]] = item["shape_id"]
            self._log(path, self._pose(item))
        for line in view["paths"]:
            self._log(
                f"world/{line['name']}",
                rr.LineStrips3D([line["points"]], radii=[line["radius"]], colors=[_rgba(line["color"])]),
            )
        ee = view["end_effector"]
        if ee is not None:
            self._log("world/end_effector", rr.Points3D([ee], radii=[0.008], colors=[_rgba(_EE_COLOR)]))
            self._trail = (self._trail + [list(ee)])[-_TRAIL_POINTS:]
            if len(self._trail) > 1:
                self._log(
                    "world/end_effector/trail",
                    rr.LineStrips3D([self._trail], radii=[0.002], colors=[_rgba(_EE_COLOR)]),
                )

    def log_numbers(self, reward: Optional[float], info: dict) -> None:
        """Log the reward (none at a reset) and every finite number and flag of ``info``."""
        if reward is not None:
            self._log("reward", self._rr.Scalars(float(reward)))
        for key, value in info.items():
            if isinstance(value, (bool, np.bool_)):
                v = float(bool(value))
            elif isinstance(value, (int, float, np.integer, np.floating)):
                v = float(value)
            else:
                continue
            if np.isfinite(v):
                self._log(f"info/{key}", self._rr.Scalars(v))

    def log_image(self, frame: np.ndarray) -> None:
        """Log a rendered frame at ``camera/image``."""
        self._log("camera/image", self._rr.Image(frame))

    def flush(self) -> None:
        """Write out what the stream holds."""
        if self._rec is not None:
            self._rec.flush()


class _Logged:
    """An env being logged: its logger, the next place on the ``step`` timeline (every
    reset and step has its own) and the episode count."""

    def __init__(self, native: Any, logger: SceneLogger) -> None:
        self.native = native
        self.logger = logger
        self.tick = 0
        self.episode = -1

    def _view(self) -> None:
        view = self.native.view()
        if self.logger.needs_meshes(view):
            view = self.native.view(meshes=True)
        if view is not None:
            self.logger.log_view(view)

    def reset(self, env_id: str, seed: Optional[int], info: dict, frame: Optional[np.ndarray]) -> None:
        self.episode += 1
        self.logger.set_time(self.tick, self.episode)
        self.tick += 1
        seeded = f" (seed {seed})" if seed is not None else ""
        self.logger.new_episode(f"{env_id}: episode {self.episode}{seeded}")
        self._view()
        self.logger.log_numbers(None, info)
        if frame is not None:
            self.logger.log_image(frame)

    def stepped(self, reward: float, info: dict, frame: Optional[np.ndarray]) -> None:
        self.logger.set_time(self.tick, max(self.episode, 0))
        self.tick += 1
        self._view()
        self.logger.log_numbers(reward, info)
        if frame is not None:
            self.logger.log_image(frame)


def _native(env: gym.Env) -> Any:
    native = getattr(env.unwrapped, "_env", None)
    if native is None or not hasattr(native, "view"):
        raise TypeError(f"RerunRecorder wraps praxis envs; {env.unwrapped!r} is not one")
    return native


class RerunRecorder(gym.Wrapper):
    """Log a praxis env to Rerun after every reset and step; results pass through.

    Args:
        env: a praxis env (``gymnasium.make("praxis/…")``), with any wrappers.
        recording: a ``rerun.RecordingStream`` to log into; by default a new one for
            application ``praxis``, saved to ``save`` or else sent to a spawned viewer.
        save: write an ``.rrd`` file here (when ``recording`` is not given).
        spawn: start (or connect to) a live viewer (when ``recording`` is not given and
            ``save`` is not).

    In ``rgb_array`` mode each rendered frame is logged at ``camera/image`` too.
    """

    def __init__(self, env: gym.Env, recording: Any = None, *, save: Optional[str] = None, spawn: bool = False) -> None:
        super().__init__(env)
        rr = _import_rerun()
        native = _native(env)
        if recording is None:
            recording = rr.RecordingStream("praxis")
            recording.send_recording_name(env.unwrapped.spec.id if env.unwrapped.spec else native.id)
            if save is not None:
                recording.save(str(save))
            elif spawn:
                recording.spawn()
            else:
                raise ValueError("RerunRecorder: give a recording, save=PATH or spawn=True")
        self.recording = recording
        self._logged = _Logged(native, SceneLogger(recording))

    def _frame(self) -> Optional[np.ndarray]:
        return self.env.render() if self.env.render_mode == "rgb_array" else None

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        obs, info = self.env.reset(seed=seed, options=options)
        self._logged.reset(self._logged.native.id, seed, info, self._frame())
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._logged.stepped(float(reward), info, self._frame())
        return obs, reward, terminated, truncated, info

    def close(self) -> None:
        self._logged.logger.flush()
        super().close()
