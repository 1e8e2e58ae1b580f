"""The curriculum wrappers of metaacl.gym: one env, gymnasium's vector envs (sync, async; both
autoreset modes and the disabled one) and Stable-Baselines3's VecEnvs. What they must do:
every episode runs a task the teacher sampled, and every finished episode gives the teacher
exactly one update(task it ran, its return)."""
import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import metaacl  # noqa: E402
from metaacl import teachers  # noqa: E402
from metaacl.gym import CurriculumVectorWrapper, CurriculumWrapper, TaskSlot  # noqa: E402

AutoresetMode = gym.vector.AutoresetMode


class Countdown(gym.Env):
    """Episodes of 1 + floor(5 task[0]) steps, so sub-envs end at different times; a step's
    reward is task[1] + t / 1000; an episode with task[0] > 0.8 ends truncated, the others
    terminated. The task comes through reset(options={"task": ...}) or the attribute `pending`."""

    observation_space = gym.spaces.Box(0.0, 1.0, (2,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self):
        self.pending = None
        self.tasks_run = []

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        task = options.get("task") if options and "task" in options else self.pending
        self.task = np.asarray(task, dtype=np.float64)
        self.tasks_run.append(self.task.copy())
        self.t, self.length = 0, 1 + int(5 * self.task[0])
        return self.task.astype(np.float32), {}

    def step(self, action):
        self.t += 1
        end = self.t >= self.length
        long = self.task[0] > 0.8
        return (self.task.astype(np.float32), float(self.task[1]) + self.t / 1000,
                end and not long, end and long, {})


def episode_return(task):
    length = 1 + int(5 * task[0])
    return sum(float(task[1]) + t / 1000 for t in range(1, length + 1))


class Recording:
    """A metaacl teacher and the log of the calls made to it."""

    def __init__(self, seed=1):
        self.inner = teachers.Random([0, 0], [1, 1], seed=seed)
        self.calls = []

    def sample(self):
        task = self.inner.sample()
        self.calls.append(("sample", tuple(task)))
        return task

    def update(self, task, reward):
        self.calls.append(("update", tuple(task), reward))
        self.inner.update(task, min(max(reward, 0.0), 1.0))

    def updates(self):
        return [call[1:] for call in self.calls if call[0] == "update"]

    def sampled(self):
        return [call[1] for call in self.calls if call[0] == "sample"]


def test_one_env_hears_each_finished_episode_once_with_its_return():
    teacher = Recording()
    env = CurriculumWrapper(Countdown(), teacher)
    finished = 0
    for _ in range(30):
        obs, info = env.reset(seed=None)
        assert np.array_equal(info["task"], env.task)
        done = False
        while not done:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            done = terminated or truncated
        finished += 1
        assert info["metaacl_return"] == pytest.approx(episode_return(env.task))
    updates = teacher.updates()
    assert len(updates) == finished == 30
    assert [u[0] for u in updates] == teacher.sampled()  # each sampled task ran, in order
    for task, ret in updates:
        assert ret == pytest.approx(episode_return(task))


def test_one_env_drops_an_episode_reset_before_its_end_and_takes_a_set_task_function():
    teacher = Recording()
    env = CurriculumWrapper(Countdown(), teacher, set_task=lambda e, task: setattr(e, "pending", task))
    env.reset()
    while env.task[0] < 0.2:  # find a task whose episode lasts more than one step
        env.reset()
    env.step(env.action_space.sample())
    env.reset()  # the unfinished episode is dropped
    assert teacher.updates() == []
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        done = terminated or truncated
    assert len(teacher.updates()) == 1
    assert np.array_equal(env.unwrapped.tasks_run[-1], env.task)  # the task reached the env


def run_vector(kind, mode, num_envs, steps, seed=3):
    teacher = Recording()
    fns = [lambda: TaskSlot(Countdown()) for _ in range(num_envs)]
    vector = (gym.vector.SyncVectorEnv if kind == "sync" else gym.vector.AsyncVectorEnv)(
        fns, autoreset_mode=mode)
    envs = CurriculumVectorWrapper(vector, teacher)
    envs.reset(seed=seed)
    rng = np.random.default_rng(seed)
    ends = 0
    for _ in range(steps):
        _, _, terminations, truncations, _ = envs.step(rng.uniform(-1, 1, (num_envs, 1)))
        ends += int(np.sum(terminations | truncations))
    tasks_run = [list(map(tuple, t)) for t in envs.env.get_attr("tasks_run")] if kind == "sync" else None
    envs.close()
    return teacher, ends, tasks_run


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("kind", ["sync", "async"])
@pytest.mark.parametrize("num_envs", [1, 8])
def test_vector_env_gives_one_update_per_finished_episode(kind, mode, num_envs):
    teacher, ends, tasks_run = run_vector(kind, mode, num_envs, steps=60)
    updates = teacher.updates()
    assert len(updates) == ends > 0
    sampled = teacher.sampled()
    for task, ret in updates:
        assert ret == pytest.approx(episode_return(task))  # the return of that task's episode
        assert task in sampled
    assert len(set(u[0] for u in updates)) == len(updates)  # no episode heard twice
    if tasks_run is not None:  # every task an env ran was sampled, none twice
        ran = [task for env_tasks in tasks_run for task in env_tasks]
        assert len(set(ran)) == len(ran) and set(ran) <= set(sampled)
        assert set(u[0] for u in updates) <= set(ran)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_async_calls_the_teacher_exactly_as_sync(mode):
    sync, _, _ = run_vector("sync", mode, 8, steps=50)
    asynchronous, _, _ = run_vector("async", mode, 8, steps=50)
    assert sync.calls == asynchronous.calls


def test_next_step_mode_with_one_env_calls_the_teacher_as_the_single_env_wrapper():
    vector, _, _ = run_vector("sync", AutoresetMode.NEXT_STEP, 1, steps=40)
    teacher = Recording()
    env = CurriculumWrapper(Countdown(), teacher)
    env.reset(seed=3)
    for _ in range(40):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    # The vector env's last reset samples a task without its step; compare what both heard.
    assert vector.updates() == teacher.updates()[:len(vector.updates())]
    assert len(vector.updates()) >= 10


def test_disabled_autoreset_gives_tasks_to_the_masked_sub_envs():
    teacher = Recording()
    vector = gym.vector.SyncVectorEnv([lambda: TaskSlot(Countdown()) for _ in range(3)],
                                      autoreset_mode=AutoresetMode.DISABLED)
    envs = CurriculumVectorWrapper(vector, teacher)
    envs.reset(seed=0)
    finished = 0
    for _ in range(40):
        _, _, terminations, truncations, _ = envs.step(np.zeros((3, 1)))
        done = terminations | truncations
        finished += int(done.sum())
        if done.any():
            assert all(envs.tasks[i] is None for i in np.flatnonzero(done))
            envs.reset(options={"reset_mask": done})
    assert len(teacher.updates()) == finished > 0
    assert len(teacher.sampled()) == 3 + finished


def test_sub_envs_without_a_task_slot_are_refused_by_name():
    vector = gym.vector.SyncVectorEnv([Countdown])
    with pytest.raises(ValueError, match="TaskSlot"):
        CurriculumVectorWrapper(vector, Recording())
    with pytest.raises(RuntimeError, match="no task assigned"):
        TaskSlot(Countdown()).reset()


sb3 = pytest.importorskip("stable_baselines3")


def make_monitored():
    from stable_baselines3.common.monitor import Monitor
    return Monitor(TaskSlot(Countdown()))


@pytest.mark.parametrize("kind", ["dummy", "subproc"])
def test_sb3_vec_envs_teacher_hears_what_monitor_records(kind):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    from metaacl.gym import CurriculumVecEnv
    teacher = Recording()
    cls = DummyVecEnv if kind == "dummy" else SubprocVecEnv
    venv = CurriculumVecEnv(cls([make_monitored for _ in range(4)]), teacher)
    venv.seed(5)
    venv.reset()
    for _ in range(50):
        venv.step(np.zeros((4, 1), dtype=np.float32))
    monitored = venv.env_method("get_episode_rewards")
    tasks_run = venv.get_attr("tasks_run")
    venv.close()
    # Per sub-env, the returns Monitor recorded are those the teacher heard, in order.
    heard = teacher.updates()
    assert sum(len(r) for r in monitored) == len(heard) > 0
    for env_returns, env_tasks in zip(monitored, tasks_run):
        for ret, task in zip(env_returns, env_tasks):
            assert (tuple(task), pytest.approx(ret, abs=1e-6)) in [(t, r) for t, r in heard]


def test_sb3_dummy_and_subproc_call_the_teacher_alike():
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    from metaacl.gym import CurriculumVecEnv
    logs = []
    for cls in (DummyVecEnv, SubprocVecEnv):
        teacher = Recording()
        venv = CurriculumVecEnv(cls([make_monitored for _ in range(4)]), teacher)
        venv.reset()
        for _ in range(40):
            venv.step(np.zeros((4, 1), dtype=np.float32))
        venv.close()
        logs.append(teacher.calls)
    assert logs[0] == logs[1]


def test_pretest_kc_maps_each_tasks_return_onto_the_unit_interval():
    from metaacl.gym import pretest_kc, test_returns, test_score
    tasks = [[0.0, 0.5], [0.5, 0.9], [0.95, 0.1]]
    expected = np.array([episode_return(t) for t in tasks])
    env = Countdown()
    returns = test_returns(lambda obs: np.zeros(1), env, tasks, seed=7)
    assert np.allclose(returns, expected)
    assert [list(t) for t in env.tasks_run] == tasks  # each task ran once, in order
    kc = pretest_kc(lambda obs: np.zeros(1), Countdown(), tasks, reward_range=(0.0, 2.0))
    assert np.allclose(kc, np.clip(expected / 2.0, 0, 1)) and kc.max() == 1.0  # clipped
    assert test_score(lambda obs: np.zeros(1), Countdown(), tasks, threshold=1.0) == \
        pytest.approx(100 * np.mean(expected > 1.0))
    with pytest.raises(ValueError, match="reward_range"):
        pretest_kc(lambda obs: np.zeros(1), Countdown(), tasks, reward_range=(1, 1))
    with pytest.raises(ValueError, match="pretest_tasks"):
        pretest_kc(lambda obs: np.zeros(1), Countdown())


def test_the_box2d_envs_carry_the_experiments_task_sets():
    from metaacl import envs
    climber = envs.Parkour("climber")
    gate_y, spacing = np.linspace(2.5, 7.5, 15), np.linspace(0, 6, 15)
    grid = [[g, s] for s in spacing for g in gate_y]  # gate_y varies fastest
    assert np.allclose(climber.pretest_tasks, grid) and np.allclose(climber.test_tasks, grid)
    walker = envs.Parkour("walker")
    assert len(walker.test_tasks) == 100 and max(t[0] for t in walker.test_tasks) == pytest.approx(3.6)
    bipedal = envs.BipedalWalker()
    assert len(bipedal.test_tasks) == 100 and bipedal.pretest_tasks == bipedal.test_tasks
    low, high = bipedal.task_space["low"], bipedal.task_space["high"]
    assert all(np.all(np.asarray(t) >= low) and np.all(np.asarray(t) <= high)
               for t in bipedal.test_tasks)


def test_the_teachers_fits_follow_the_finished_episodes_not_how_samples_interleave():
    # With 8 sub-envs the teacher samples several tasks between two updates; with one, one. Given
    # the same sequence of finished episodes its GMM fits are the same: they draw on a random
    # stream of their own, not on the sampling one.
    rng = np.random.default_rng(0)
    finished = [(rng.uniform(0, 1, 2), rng.uniform()) for _ in range(600)]

    def fits(batch):
        teacher = teachers.AlpGmm([0, 0], [1, 1], seed=3, fit_rate=100, bootstrap=100)
        for start in range(0, len(finished), batch):
            for _ in range(batch):
                teacher.sample()
            for task, reward in finished[start:start + batch]:
                teacher.update(task, reward)
        return teacher.fits

    one, eight = fits(1), fits(8)
    assert len(one) == len(eight) == 6  # a fit every 100 episodes
    for a, b in zip(one, eight):
        for key in ("weights", "means", "covariances", "mean_alps"):
            assert np.array_equal(np.asarray(a[key]), np.asarray(b[key]))
