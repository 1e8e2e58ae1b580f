from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import _metaacl

class Box:
    low: npt.NDArray[Any]
    high: npt.NDArray[Any]
    shape: Tuple[int, ...]
    dtype: np.dtype
    def __init__(self, low: npt.ArrayLike, high: npt.ArrayLike, dtype: Any = ...) -> None: ...
    def contains(self, x: npt.ArrayLike) -> bool: ...

class Toy(_metaacl.ToyStudent):
    def __init__(self, variant: str = "v1", student_type: int = 0) -> None: ...

class _Box2d:
    observation_space: Any
    action_space: Any
    body: str
    leg_scale: float
    observation_names: list
    reward_range: Tuple[float, float]
    max_episode_steps: int
    @property
    def task_space(self) -> Dict[str, Any]: ...
    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[npt.NDArray[np.float32], Dict[str, Any]]: ...
    def step(self, action: npt.ArrayLike
             ) -> Tuple[npt.NDArray[np.float32], float, bool, bool, Dict[str, Any]]: ...
    def render(self) -> npt.NDArray[np.uint8]: ...
    def close(self) -> None: ...

class Parkour(_Box2d):
    def __init__(self, body: str = "walker", leg_scale: float = 1.0) -> None: ...

class BipedalWalker(_Box2d):
    def __init__(self, body: str = "walker") -> None: ...
