"""``hilp/RobotNav-v0``: visit coloured circles in an order the robot is not told (Section 5.2)."""

from __future__ import annotations

import math
from typing import Optional, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import labels
from .layout import Layout, load_layout
from .physics import Body, RobotParams
from .placement import Placement, place
from .sensors import LIDAR_SIZE, OBS_SIZE, OBS_SLICES, Sensors

GOAL_SIZE = 3  # cos and sin of the target's bearing in the body frame, distance / arena diagonal


class RobotNavEnv(gym.Env):
    """
    ## Description
    The paper's robot navigation task (Xu & Fekri, Section 5.2 and Appendix D), a variant of Safety
    Gym on pymunk. A Point robot drives on a walled plane holding coloured circles (goal zones).
    It **visits** a circle when its centre enters it while the circle's ordering constraint holds;
    an entry that breaks the constraint is no visit. In the built-in layouts a yellow circle counts
    only after a red one was visited, a black one only after a grey one; other colours are free.
    The constraints are not observed. The episode is won once a circle of every colour present
    was visited; ``info["goal"]`` states this symbolically, as the tuple of event atoms that must all
hold (``("visited_red", "visited_yellow", ...)``; :attr:`goal` holds them as atoms).

    Circles and robot are drawn at random at every reset (``np_random``; see
    :mod:`hilp.envs.robot_nav.placement`).

    ## Action Space
    ``Box(-1, 1, (2,), float32)``: forward/backward acceleration (1 m/s^2 at 1), and turn rate
    (2.5 rad/s at 1). Drag along the heading makes the robot coast to a stop (top speed 0.5 m/s);
    sideways it grips. Actions outside [-1, 1] are clipped.

    ## Observation Space
    ``Box((119,), float32)``: a 16-bin lidar per colour (6 colours, absent ones read 0), a 16-ray
    wall lidar, accelerometer, velocimeter, gyro and magnetometer; see
    :data:`hilp.envs.robot_nav.sensors.OBS_SLICES`. :meth:`goal_observation` appends the target
    circle's bearing and distance for goal-conditioned options.

    ## Rewards
    ``step_reward`` (-0.01) per step, ``success_reward`` (10) on the step that completes the goal.

    ## Episode End
    Terminated when a circle of every colour has been visited. Truncated by the ``TimeLimit`` of the
    registration after 1000 steps (``gym.make(..., max_episode_steps=N)`` changes it).

    ## Arguments
    - ``layout`` (or ``map``, the name ``hilp/Room-v0`` uses): ``"train"`` (4 circles: red, yellow, grey, black), ``"test1"`` (8 circles in those
      colours), ``"test2"`` (6 circles: those and green, blue) or the path of a layout JSON file.
    - ``render_mode``: ``None`` or ``"rgb_array"``.
    - ``option_budget``: T_s, the steps within which ``connect(X,Y)`` says the oracle arrives (300).
    - ``step_reward``, ``success_reward``, ``params`` (:class:`RobotParams`).

    ## Symbolic interface
    :meth:`symbolic_state` gives the state's atoms (:mod:`hilp.envs.robot_nav.labels`);
    :mod:`hilp.agents.domains.robot_nav` runs ``achieve_obj(Y)`` options on this env.

    ## Version History
    - v0: initial version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        layout: Union[str, Layout] = "train",
        render_mode: Optional[str] = None,
        *,
        option_budget: int = 300,
        step_reward: float = -0.01,
        success_reward: float = 10.0,
        params: RobotParams = RobotParams(),
        map: Optional[Union[str, Layout]] = None,
    ):
        if map is not None:  # the name hilp/Room-v0 uses, as `hilp --map` is an alias of `--layout`
            layout = map
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.layout = load_layout(layout)
        self.render_mode = render_mode
        self.option_budget = int(option_budget)
        self.step_reward = float(step_reward)
        self.success_reward = float(success_reward)
        self.params = params
        lay = self.layout
        self.body = Body(lay.width, lay.height, params)
        self.sensors = Sensors(lay.circles, lay.width, lay.height)
        self.n = len(lay.circles)
        self.diagonal = math.hypot(lay.width, lay.height)
        self.goal = labels.goal(lay.circles)
        self._goal_text = tuple(str(a) for a in self.goal)
        self._colours_needed = frozenset(lay.circles)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        high = np.ones(OBS_SIZE, dtype=np.float32)
        speed = 2.0 * params.accel / params.drag  # twice the top speed
        high[OBS_SLICES["accelerometer"]] = 2.0 * speed / params.dt
        high[OBS_SLICES["velocimeter"]] = speed
        high[OBS_SLICES["gyro"]] = params.turn_rate
        low = -high
        low[:LIDAR_SIZE] = 0.0
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        glow = np.concatenate([low, np.array([-1, -1, 0], np.float32)])
        ghigh = np.concatenate([high, np.array([1, 1, 1], np.float32)])
        self.goal_observation_space = spaces.Box(glow, ghigh, dtype=np.float32)
        self.placement: Optional[Placement] = None
        self._connected = frozenset()
        self._visited: frozenset = frozenset()
        self._at = 0
        self._inside = np.zeros(self.n, dtype=bool)
        self._slack = 0.0
        self._acc = (0.0, 0.0)
        self.steps = 0

    # -- gymnasium API -------------------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self.placement = place(self.layout, self.np_random, self.option_budget)
        self._connected = self.placement.connected(self.option_budget)
        self.sensors.set_circles(self.placement.centres)
        x, y = self.placement.start
        self.body.place(float(x), float(y), self.placement.heading)
        self._visited = frozenset()
        self._at = 0
        self._check_circles(visits=False)  # the start is clear of every circle anyway
        self._acc = (0.0, 0.0)
        self.steps = 0
        return self._get_obs(), self._get_info(None)

    def step(self, action):
        reward, terminated, visit = self.advance(action)
        return self._get_obs(), reward, terminated, False, self._get_info(visit)

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        from .render import draw

        return draw(self)

    # -- physics without observations (options and the oracle use this) -------------------------

    def advance(self, action) -> tuple:
        """One step of the world: (reward, terminated, id of the circle visited or None)."""
        forward, turn = float(action[0]), float(action[1])
        forward = -1.0 if forward < -1.0 else (1.0 if forward > 1.0 else forward)
        turn = -1.0 if turn < -1.0 else (1.0 if turn > 1.0 else turn)
        body = self.body
        x, y, vx, vy = body.x, body.y, body.vx, body.vy
        body.step(forward, turn)
        inv = 1.0 / self.params.dt
        self._acc = ((body.vx - vx) * inv, (body.vy - vy) * inv)
        self.steps += 1
        # ``_slack`` is how far the robot was from the nearest rim when circles were last checked;
        # until its steps add up to that distance (triangle inequality) no circle can hold it.
        self._slack -= math.hypot(body.x - x, body.y - y)
        if self._slack > 0.0:
            return self.step_reward, False, None
        visit = self._check_circles()
        if visit is not None and self._visited >= self._colours_needed:
            return self.success_reward, True, visit
        return self.step_reward, False, visit

    def _check_circles(self, visits: bool = True) -> Optional[int]:
        """Update which circles hold the robot's centre; returns the circle visited now, if any."""
        dist = self.sensors.distances(self.body.x, self.body.y)
        radius = self.layout.circle_radius
        inside = dist < radius
        entered = inside & ~self._inside if visits else ()
        self._inside = inside
        self._slack = 0.0 if inside.any() else float(dist.min()) - radius - 1e-6
        visit = None
        for i in np.flatnonzero(entered):
            colour = self.layout.circles[i]
            if self.layout.counts(colour, self._visited):
                self._visited = self._visited | {colour}
                self._at = visit = int(i) + 1
        return visit

    # -- symbolic interface ----------------------------------------------------------------------

    @property
    def at(self) -> int:
        """The place last visited: 0 for the start, else the circle id."""
        return self._at

    @property
    def visited_colours(self) -> frozenset:
        return self._visited

    def inside(self, circle: int) -> bool:
        """Whether the robot's centre is inside circle ``circle`` (1-based) now."""
        return bool(self._inside[circle - 1])

    @property
    def solved(self) -> bool:
        return self._visited >= self._colours_needed

    def symbolic_state(self) -> frozenset:
        """The atoms of the current state (see :mod:`hilp.envs.robot_nav.labels`)."""
        return frozenset(
            {labels.subgoal(self._at)}
            | labels.properties(self.layout.circles, self._connected)
            | labels.events(self._visited)
        )

    def connected(self) -> frozenset:
        """The (source, target) pairs that ``connect`` holds for in this episode."""
        return self._connected

    def goal_observation(self, target: int, obs: Optional[np.ndarray] = None) -> np.ndarray:
        """The observation plus circle ``target``'s bearing (cos, sin, body frame) and distance / diagonal."""
        if obs is None:
            obs = self._get_obs()
        body = self.body
        cx, cy = self.placement.centres[target - 1]
        dx, dy = cx - body.x, cy - body.y
        d = math.hypot(dx, dy)
        bearing = math.atan2(dy, dx) - body.angle
        extra = np.array([math.cos(bearing), math.sin(bearing), d / self.diagonal], dtype=np.float32)
        return np.concatenate([obs, extra])

    # -- saving and restoring the world (subtask trials) ---------------------------------------

    def snapshot(self) -> tuple:
        return (self.body.snapshot(), self._visited, self._at, self._inside.copy(), self._slack, self._acc, self.steps)

    def restore(self, snap: tuple) -> None:
        body, self._visited, self._at, inside, self._slack, self._acc, self.steps = snap
        self._inside = inside.copy()
        self.body.restore(body)

    def teleport(self, x: float, y: float, angle: float) -> None:
        """Put the robot at rest at (x, y) facing ``angle``; entering a circle by teleport is no visit."""
        self.body.place(x, y, angle)
        self._check_circles(visits=False)

    # -- helpers ---------------------------------------------------------------------------------

    def _get_obs(self) -> np.ndarray:
        b = self.body
        c, s = math.cos(b.angle), math.sin(b.angle)
        vel = (b.vx * c + b.vy * s, -b.vx * s + b.vy * c)
        ax, ay = self._acc
        acc = (ax * c + ay * s, -ax * s + ay * c)
        return self.sensors.observe(b.x, b.y, b.angle, vel, acc, b.omega)

    def _get_info(self, visit: Optional[int]) -> dict:
        return {"goal": self._goal_text, "at": self._at, "visited": visit, "is_success": self.solved}
