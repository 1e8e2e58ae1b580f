"""A metaacl teacher inside gymnasium and Stable-Baselines3 training code.

Every episode runs a task the teacher sampled, and every finished episode (terminated or
truncated) gives the teacher exactly one `update(task, return)`, the return being the sum of the
env's own rewards over the episode (before any reward wrapper placed outside these wrappers).

One env, teacher and env in the same process::

    env = metaacl.gym.CurriculumWrapper(gymnasium.make("metaacl/BipedalWalker-v0"), teacher)

Vector envs, whose sub-envs may live in worker processes: each sub-env is wrapped in `TaskSlot`
(in the worker), and the vector env in the main process gets the wrapper that owns the teacher::

    make = lambda: metaacl.gym.TaskSlot(gymnasium.make("metaacl/BipedalWalker-v0"))
    envs = metaacl.gym.CurriculumVectorWrapper(gymnasium.vector.AsyncVectorEnv([make] * 8), teacher)
    venv = metaacl.gym.CurriculumVecEnv(SubprocVecEnv([make] * 8), teacher)      # SB3

All teacher calls happen in the main process, in sub-env index order, from what each step
returned: with deterministic envs and seeds, a run is the same with `SyncVectorEnv` as with
`AsyncVectorEnv` (and with SB3's `DummyVecEnv` as with `SubprocVecEnv`), whatever the timing of
the workers. How a task reaches a worker (docs/decisions.md, "Curricula in vector envs"): the
main process writes it into the sub-env's `TaskSlot.next_task` (`set_attr`) before that sub-env
resets. Where the vector env resets a sub-env inside the step that ended its episode
(gymnasium's same-step autoreset, every SB3 VecEnv), the next task must be there beforehand: it
is sampled when the sub-env's previous episode starts, so the teacher chooses it one episode
earlier than with a single env. With gymnasium's default next-step autoreset the task is
sampled right after the update of the episode that ended, as with one env.

The env takes its task through `reset(options={"task": task})` (metaacl's envs do), or through
`set_task(env, task)`, a function you give, called before each `reset`.
"""
import numpy as _np

try:
    import gymnasium as _gym
except ImportError as _error:  # pragma: no cover - gymnasium is a dependency of this module
    raise ImportError("metaacl.gym needs gymnasium (pip install gymnasium)") from _error

RETURN_KEY = "metaacl_return"  # info key of a finished episode's return (TaskSlot)
TASK_KEY = "metaacl_task"      # info key of the task the episode ran (TaskSlot)


def _reset_on_task(env, task, set_task, seed, options):
    """Resets `env` on `task`: through set_task(env, task), or options["task"]."""
    if set_task is not None:
        set_task(env, task)
        return env.reset(seed=seed, options=options)
    options = dict(options or {})
    options["task"] = task
    return env.reset(seed=seed, options=options)


class _TaskEpisodes(_gym.Wrapper):
    """Runs each episode on one task and sums its return from the env's rewards; the step that
    ends the episode adds `info["metaacl_return"]` and `info["metaacl_task"]` and calls
    `_episode_ended(task, return)`."""

    def __init__(self, env, set_task):
        super().__init__(env)
        self._set_task = set_task
        self.task = None  # the task of the episode in progress
        self._return = 0.0
        self._running = False

    def _reset_on(self, task, seed, options):
        self.task = _np.asarray(task, dtype=_np.float64)
        self._return, self._running = 0.0, True
        obs, info = _reset_on_task(self.env, self.task, self._set_task, seed, options)
        info = dict(info)
        info["task"] = self.task
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if self._running:
            self._return += float(reward)
            if terminated or truncated:
                self._running = False
                self._episode_ended(self.task, self._return)
                info = dict(info)
                info[RETURN_KEY], info[TASK_KEY] = self._return, self.task
        return obs, reward, terminated, truncated, info

    def _episode_ended(self, task, episode_return):
        pass


class CurriculumWrapper(_TaskEpisodes):
    """One env taught by `teacher` in the same process: each `reset()` starts an episode on
    `teacher.sample()`, and the step that ends it (terminated or truncated) calls
    `teacher.update(task, episode_return)` once. A `reset()` before the episode ended drops that
    episode: the teacher hears nothing of it. `info["task"]` holds the episode's task after
    `reset()`, and the step that ends it adds `info["metaacl_return"]` and `info["metaacl_task"]`.

    `set_task(env, task)`: how the task reaches the env when it is not `reset(options={"task"})`.
    The teacher's `reward_range=` maps the raw return to its [0, 1] (a metaacl teacher refuses
    a NaN return, naming it).
    """

    def __init__(self, env, teacher, *, set_task=None):
        super().__init__(env, set_task)
        self.teacher = teacher

    def reset(self, *, seed=None, options=None):
        return self._reset_on(self.teacher.sample(), seed, options)

    def _episode_ended(self, task, episode_return):
        self.teacher.update(task, episode_return)


class TaskSlot(_TaskEpisodes):
    """A sub-env of a vector env whose tasks come from the main process: each reset runs the
    episode on `next_task` (written by `CurriculumVectorWrapper` or `CurriculumVecEnv`, and used
    up by the reset), and the step that ends the episode reports `info["metaacl_return"]` (the
    sum of this env's rewards) and `info["metaacl_task"]`. `set_task(env, task)` as for
    `CurriculumWrapper`."""

    metaacl_task_slot = True  # what the main-process wrappers look for

    def __init__(self, env, *, set_task=None):
        super().__init__(env, set_task)
        self.next_task = None

    def metaacl_assign(self, task):
        """Sets the task of the next episode (what the main-process wrappers call)."""
        self.next_task = task

    def reset(self, *, seed=None, options=None):
        if self.next_task is None:
            raise RuntimeError(
                "TaskSlot: reset() with no task assigned: a TaskSlot gets its tasks from "
                "metaacl.gym.CurriculumVectorWrapper or CurriculumVecEnv around its vector env")
        task, self.next_task = self.next_task, None
        return self._reset_on(task, seed, options)


class _Classroom:
    """The main process's side of a vector env taught by one teacher: the task of each
    sub-env's episode in progress, the teacher's calls in sub-env order, and the check of what
    the sub-envs report. `assign(i, task)` writes a task into sub-env i's TaskSlot."""

    def __init__(self, teacher, num_envs, assign):
        self.teacher = teacher
        self.tasks = [None] * num_envs      # the task of each sub-env's episode in progress
        self.upcoming = [None] * num_envs   # the task written into its slot, not yet used
        self._assign = assign

    def assign_new(self, indices):
        """A new task from the teacher into the slot of each sub-env of `indices`."""
        for i in indices:
            self.upcoming[i] = _np.asarray(self.teacher.sample(), dtype=_np.float64)
            self._assign(i, self.upcoming[i])

    def started(self, indices):
        """Sub-envs `indices` reset: their episodes run on the tasks of their slots."""
        for i in indices:
            self.tasks[i], self.upcoming[i] = self.upcoming[i], None

    def finish(self, i, task, episode_return):
        """Sub-env i reported the end of an episode: one update, after checking its task."""
        if self.tasks[i] is None or not _np.array_equal(_np.asarray(task), self.tasks[i]):
            raise RuntimeError(
                "metaacl.gym: sub-env %d finished an episode on task %s, but was given %s: "
                "something else reset it (the curriculum wrapper must be the only one to reset "
                "the vector env's sub-envs)" % (i, task, self.tasks[i]))
        self.teacher.update(self.tasks[i], float(episode_return))
        self.tasks[i] = None


class _TeachesClassroom:
    """`teacher` and `tasks` of the main-process wrappers, read from their `_classroom`."""

    @property
    def teacher(self):
        return self._classroom.teacher

    @property
    def tasks(self):
        """The task of each sub-env's episode in progress (None where none runs)."""
        return list(self._classroom.tasks)


def _check_slots(get_attr, where):
    try:
        slots = get_attr("metaacl_task_slot")
    except AttributeError:
        slots = [False]
    if not all(slots):
        raise ValueError(
            "%s: every sub-env must be wrapped in metaacl.gym.TaskSlot (inside the function "
            "that makes it, so that it lives in the worker process)" % where)


class CurriculumVectorWrapper(_TeachesClassroom, _gym.vector.VectorWrapper):
    """A gymnasium 1.x vector env (`SyncVectorEnv`, `AsyncVectorEnv`) whose sub-envs are
    `TaskSlot`s, taught by one `teacher` in this process. Works in the three autoreset modes:
    next-step (the default), same-step, and disabled (reset sub-envs with
    `reset(options={"reset_mask": mask})`; each gets a new task). `tasks` is the task of each
    sub-env's episode in progress (None between an episode's end and its sub-env's reset).
    One `set_attr` round trip to the workers per step in which an episode ended."""

    def __init__(self, env, teacher):
        super().__init__(env)
        _check_slots(self.env.get_attr, "CurriculumVectorWrapper")
        mode = self.env.metadata.get("autoreset_mode", _gym.vector.AutoresetMode.NEXT_STEP)
        self.autoreset_mode = _gym.vector.AutoresetMode(mode)
        self._classroom = _Classroom(teacher, self.num_envs, lambda i, task: None)
        self._resets_next_step = []  # next-step mode: the sub-envs that reset at the next step

    def _write_slots(self):
        # The slots hold exactly the main process's `upcoming` tasks: one set_attr writes all.
        self.env.set_attr("next_task", list(self._classroom.upcoming))

    def reset(self, *, seed=None, options=None):
        mask = None if options is None else options.get("reset_mask")
        indices = range(self.num_envs) if mask is None else _np.flatnonzero(mask)
        classroom = self._classroom
        classroom.assign_new(indices)
        self._write_slots()
        obs, info = self.env.reset(seed=seed, options=options)
        classroom.started(indices)
        self._resets_next_step = []
        if self.autoreset_mode == _gym.vector.AutoresetMode.SAME_STEP:
            classroom.assign_new(indices)  # the sub-env resets inside the step that ends it
            self._write_slots()
        return obs, info

    def step(self, actions):
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        classroom = self._classroom
        classroom.started(self._resets_next_step)  # they reset in this step, on their slot's task
        self._resets_next_step = []
        ended = _np.flatnonzero(_np.logical_or(terminations, truncations))
        if ended.size:
            same_step = self.autoreset_mode == _gym.vector.AutoresetMode.SAME_STEP
            final = infos["final_info"] if same_step else infos
            for i in ended:
                classroom.finish(i, final[TASK_KEY][i], final[RETURN_KEY][i])
            if same_step:
                classroom.started(ended)  # already reset, on the task written beforehand
                classroom.assign_new(ended)
            elif self.autoreset_mode == _gym.vector.AutoresetMode.NEXT_STEP:
                classroom.assign_new(ended)  # right after their update, as with one env
                self._resets_next_step = list(ended)
            self._write_slots()
        return obs, rewards, terminations, truncations, infos


def test_returns(policy, env, tasks, *, seed=0, set_task=None):
    """The return of one episode per task of `tasks`, each started with `reset(seed=seed + i)`
    (give an env of its own: the reset reseeds it), acting with `policy(observation) -> action`,
    e.g. `lambda obs: model.predict(obs, deterministic=True)[0]` for an SB3 model. A numpy
    float64 array, one entry per task."""
    returns = _np.empty(len(tasks))
    for i, task in enumerate(tasks):
        obs, _ = _reset_on_task(env, _np.asarray(task, dtype=_np.float64), set_task, seed + i, None)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total += float(reward)
            done = terminated or truncated
        returns[i] = total
    return returns


def pretest_kc(policy, env, tasks=None, *, reward_range=(-150.0, 350.0), seed=0, set_task=None):
    """A KC vector for AGAIN's and IN's pre-test (`teacher.observe_kc(kc)` once
    `teacher.awaits_pretest`): the policy's returns on `tasks` (default: the env's
    `pretest_tasks`, the experiments' KC set), each mapped linearly from `reward_range` onto
    [0, 1] and clipped, as metaacl's SAC students give it. The history H must have been recorded
    on the same tasks in the same order."""
    if tasks is None:
        tasks = _unwrapped_attr(env, "pretest_tasks", "pretest_kc")
    low, high = map(float, reward_range)
    if not high > low:
        raise ValueError("pretest_kc: reward_range=%r must be (low, high) with low < high"
                         % (reward_range,))
    returns = test_returns(policy, env, tasks, seed=seed, set_task=set_task)
    return _np.clip((returns - low) / (high - low), 0.0, 1.0)


def test_score(policy, env, tasks=None, *, threshold=230.0, seed=0, set_task=None):
    """The paper's score: the % of `tasks` (default: the env's `test_tasks`) on which one
    deterministic-policy episode returns more than `threshold`."""
    if tasks is None:
        tasks = _unwrapped_attr(env, "test_tasks", "test_score")
    returns = test_returns(policy, env, tasks, seed=seed, set_task=set_task)
    return 100.0 * float(_np.mean(returns > threshold))


for _f in (test_returns, test_score):
    setattr(_f, "__test__", False)  # not pytest tests, when imported into a test module


def _unwrapped_attr(env, name, where):
    value = getattr(env.unwrapped, name, None)
    if value is None:
        raise ValueError("%s: %r has no %s: give tasks=" % (where, env, name))
    return value


def _sb3_vec_env_wrapper():
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class CurriculumVecEnv(_TeachesClassroom, VecEnvWrapper):
        """Stable-Baselines3's `DummyVecEnv` or `SubprocVecEnv` of `TaskSlot` sub-envs, taught
        by one `teacher` in this process. SB3 resets a sub-env inside the step that ended its
        episode, so each sub-env's next task is sampled when its current episode starts. Put it
        directly on the VecEnv, below `VecNormalize` and the like. `tasks`: the task of each
        sub-env's episode in progress."""

        def __init__(self, venv, teacher):
            super().__init__(venv)
            _check_slots(venv.get_attr, "CurriculumVecEnv")
            # env_method finds the TaskSlot under other wrappers (SB3's set_attr does not).
            self._classroom = _Classroom(
                teacher, venv.num_envs,
                lambda i, task: self.venv.env_method("metaacl_assign", task, indices=[int(i)]))

        def reset(self):
            everyone = range(self.num_envs)
            self._classroom.assign_new(everyone)
            obs = self.venv.reset()
            self._classroom.started(everyone)
            self._classroom.assign_new(everyone)  # SB3 resets inside the step that ends
            return obs

        def step_wait(self):
            obs, rewards, dones, infos = self.venv.step_wait()
            ended = _np.flatnonzero(dones)
            classroom = self._classroom
            for i in ended:
                classroom.finish(i, infos[i][TASK_KEY], infos[i][RETURN_KEY])
            classroom.started(ended)
            classroom.assign_new(ended)
            return obs, rewards, dones, infos

    return CurriculumVecEnv


def __getattr__(name):
    # CurriculumVecEnv needs stable_baselines3, imported only when it is asked for.
    if name == "CurriculumVecEnv":
        cls = _sb3_vec_env_wrapper()
        globals()[name] = cls
        return cls
    raise AttributeError("module 'metaacl.gym' has no attribute %r" % name)


__all__ = ["CurriculumWrapper", "TaskSlot", "CurriculumVectorWrapper", "CurriculumVecEnv",
           "test_returns", "pretest_kc", "test_score", "RETURN_KEY", "TASK_KEY"]
