import os
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
from stable_baselines3.common.callbacks import BaseCallback

__all__ = ["write_experiment", "ExportError", "TeacherLogger", "task_sampling_image",
           "encode_png", "main"]

IMAGE_PLOT_SIZE: int

class ExportError(Exception): ...

def task_sampling_image(x: npt.ArrayLike, y: npt.ArrayLike, episodes: npt.ArrayLike,
                        origins: npt.ArrayLike, low: Sequence[float], high: Sequence[float],
                        size: int = ...) -> npt.NDArray[np.uint8]: ...
def encode_png(image: npt.NDArray[np.uint8]) -> bytes: ...
def write_experiment(dir: Union[str, os.PathLike], logdir: Union[str, os.PathLike], *,
                     overwrite: bool = False, fits: bool = True,
                     cli: Optional[Union[str, os.PathLike]] = None,
                     quiet: bool = True) -> Any: ...
def main(argv: Optional[List[str]] = None) -> int: ...

class TeacherLogger(BaseCallback):
    teacher: Any
    log_every: Optional[int]
    def __init__(self, teacher_or_wrapper: Any, log_every: Optional[int] = 1000, *,
                 window: int = 100, dump: bool = True, prefix: str = "teacher",
                 verbose: int = 0) -> None: ...
    def _on_step(self) -> bool: ...
    def values(self) -> Dict[str, float]: ...
    def record(self) -> None: ...
