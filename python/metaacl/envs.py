"""The paper's environments.

* `Toy(variant, student_type)`: the 400-cell toy environment as a student, for a teacher to
  teach from Python: `train_episode(task) -> reward`, `score()`, `kc()`.
* `Parkour(body, leg_scale)` and `BipedalWalker(body)`: the Box2D worlds with gymnasium's API,
  `reset(seed=None, options={"task": ...}) -> (obs, info)` and
  `step(action) -> (obs, reward, terminated, truncated, info)`. When gymnasium is importable
  their spaces are gymnasium Boxes and `gymnasium.make("metaacl/Parkour-v0", body="climber")`
  works; without it they are `metaacl.envs.Box`.
"""
import numpy as _np

from . import _metaacl

try:  # optional: gymnasium is not in Debian
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None


class Box:
    """A box of `shape` between `low` and `high` (gymnasium.spaces.Box's fields)."""

    def __init__(self, low, high, dtype=_np.float32):
        self.low = _np.asarray(low, dtype=dtype)
        self.high = _np.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = _np.dtype(dtype)

    def contains(self, x):
        x = _np.asarray(x)
        return x.shape == self.shape and bool(_np.all(x >= self.low) and _np.all(x <= self.high))

    def __repr__(self):
        return "Box(%s, %s, %s, %s)" % (self.low.min(), self.high.max(), self.shape, self.dtype)


def _box(low, high, dtype=_np.float32):
    if _gym is not None:
        return _gym.spaces.Box(_np.asarray(low, dtype=dtype), _np.asarray(high, dtype=dtype),
                               dtype=dtype)
    return Box(low, high, dtype)


class Toy(_metaacl.ToyStudent):
    """The toy environment (paper section 4.1) as a student. `variant` "v1" has 4 student types
    (rotations of the learnable corner), "v2" has 400 (any start cell)."""

    def __init__(self, variant="v1", student_type=0):
        super().__init__(variant, int(student_type))


class _Box2d(object if _gym is None else _gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}
    render_mode = "rgb_array"
    _world = None

    def __init__(self, body="walker", leg_scale=1.0):
        self._env = _metaacl.Box2dEnv(self._world, body, float(leg_scale))
        bounds = self._env.observation_bounds
        self.observation_space = _box(bounds["low"], bounds["high"])
        size = self._env.action_size
        self.action_space = _box(-_np.ones(size), _np.ones(size))
        self.body = body
        self.leg_scale = float(leg_scale)
        self.observation_names = list(bounds["names"])
        self.reward_range = self._env.reward_range
        self.max_episode_steps = self._env.max_episode_steps

    @property
    def task_space(self):
        """{"low", "high", "names"} of the task vector."""
        return self._env.task_space

    def reset(self, *, seed=None, options=None):
        """Starts an episode; options={"task": [...]} sets the task (kept for later resets);
        `seed` restarts the stream the episodes' terrain seeds are drawn from."""
        task = None if not options or options.get("task") is None else list(options["task"])
        return self._env.reset(seed, task)

    def step(self, action):
        """(observation, reward, terminated, truncated, info); truncated at the step limit."""
        return self._env.step(_np.asarray(action, dtype=_np.float32).ravel().tolist())

    def render(self):
        """The current view, an RGB uint8 array of shape (height, width, 3)."""
        return self._env.render()

    def close(self):
        pass

    def __repr__(self):
        return "metaacl.envs.%s(body=%r)" % (type(self).__name__, self.body)


class Parkour(_Box2d):
    """Parkour (paper section 4.2): walls with gates, task [gate_y, wall_spacing]; bodies
    "walker" and "climber"; leg_scale in [0.5, 1] scales the legs' (arms') length."""

    _world = "parkour"


class BipedalWalker(_Box2d):
    """The parametric BipedalWalker with stumps, task [stump_height, stump_spacing]; bodies
    "walker" and "short-walker"."""

    _world = "bipedal-walker"

    def __init__(self, body="walker"):
        super().__init__(body, 1.0)


def _register():
    if _gym is None:
        return
    for name, cls in (("Parkour", Parkour), ("BipedalWalker", BipedalWalker)):
        env_id = "metaacl/%s-v0" % name
        if env_id not in _gym.registry:
            _gym.register(id=env_id, entry_point=cls, max_episode_steps=None)


_register()

__all__ = ["Box", "Toy", "Parkour", "BipedalWalker"]
