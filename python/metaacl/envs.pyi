from typing import Any, ClassVar, Dict, List, Optional, Sequence, Tuple, Union

import gymnasium
import numpy as np
import numpy.typing as npt

from . import _metaacl

__all__ = ["Box", "Toy", "ToyEnv", "Parkour", "BipedalWalker"]

_Seed = Union[int, np.random.Generator, None]

class Box:
    low: npt.NDArray[Any]
    high: npt.NDArray[Any]
    shape: Tuple[int, ...]
    dtype: np.dtype
    def __init__(self, low: npt.ArrayLike, high: npt.ArrayLike, dtype: Any = ...,
                 seed: _Seed = None) -> None: ...
    @property
    def np_random(self) -> np.random.Generator: ...
    def seed(self, seed: _Seed = None) -> List[Any]: ...
    def sample(self) -> npt.NDArray[Any]: ...
    def contains(self, x: npt.ArrayLike) -> bool: ...
    def __contains__(self, x: npt.ArrayLike) -> bool: ...

class Toy(_metaacl.ToyStudent):
    def __init__(self, variant: str = "v1", student_type: int = 0) -> None: ...

class _TaskEnv(gymnasium.Env):
    # A gymnasium.Env when gymnasium is importable (the spaces are then gymnasium Boxes); without
    # it a stand-in with the same metadata, render_mode, spec, np_random and unwrapped.
    observation_space: Any
    action_space: Any
    reward_range: Tuple[float, float]
    max_episode_steps: int
    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[npt.NDArray[np.float32], Dict[str, Any]]: ...
    def step(self, action: npt.ArrayLike
             ) -> Tuple[npt.NDArray[np.float32], float, bool, bool, Dict[str, Any]]: ...
    def close(self) -> None: ...

class ToyEnv(_TaskEnv):
    student: Toy
    variant: str
    student_type: int
    def __init__(self, variant: str = "v1", student_type: int = 0,
                 render_mode: None = None) -> None: ...
    @property
    def task_space(self) -> Dict[str, Any]: ...
    def render(self) -> None: ...

class _Box2d(_TaskEnv):
    body: str
    leg_scale: float
    observation_names: List[str]
    def __init__(self, body: str = "walker", leg_scale: float = 1.0,
                 render_mode: Optional[str] = None) -> None: ...
    @property
    def task_space(self) -> Dict[str, Any]: ...
    @property
    def test_tasks(self) -> List[List[float]]: ...
    @property
    def pretest_tasks(self) -> List[List[float]]: ...
    def render(self) -> Optional[npt.NDArray[np.uint8]]: ...

class Parkour(_Box2d):
    def __init__(self, body: str = "walker", leg_scale: float = 1.0,
                 render_mode: Optional[str] = None) -> None: ...

class BipedalWalker(_Box2d):
    def __init__(self, body: str = "walker", render_mode: Optional[str] = None) -> None: ...
