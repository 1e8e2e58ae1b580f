#include "metaacl/teachers/currot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }
TaskSpace line() { return TaskSpace({{"x", 0.0, 10.0}}); }

// Draws given by functions of their index (0, 1, ...).
class ScriptedDraws : public CurrotDraws {
 public:
  ScriptedDraws(std::function<double(int)> u, std::function<double(int)> z)
      : u_(std::move(u)), z_(std::move(z)) {}
  double uniform() override { return u_(uniforms++); }
  double normal() override { return z_(normals++); }
  int uniforms = 0, normals = 0;

 private:
  std::function<double(int)> u_, z_;
};

// Batches on the line: context x = 10 r for each return r, unless given.
Eigen::MatrixXd contexts_of(const std::vector<double>& r) {
  Eigen::MatrixXd c(r.size(), 1);
  for (std::size_t i = 0; i < r.size(); ++i) c(i, 0) = 10.0 * r[i];
  return c;
}
Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
}
std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
const Eigen::MatrixXd kNoTargets(0, 1);
RngCurrotDraws unused_draws(0);

void offer(CurrotSuccessBuffer& b, const std::vector<double>& r, std::vector<char> failed = {}) {
  const std::vector<char> got = b.update(contexts_of(r), vec(r), kNoTargets, unused_draws);
  if (!failed.empty()) {
    EXPECT_EQ(got, failed);
  }
}

// Rule: before δ, the batch's contexts at or above the buffer's median return enter, as many of
// the lowest entries leave (at most up to the median), the buffer is sorted by return, and the
// contexts that did not enter are reported failed.
TEST(CurrotBuffer, BeforeDeltaKeepsReturnsAboveTheMedianSorted) {
  CurrotSuccessBuffer b(line(), {.delta = 0.9, .size = 5, .epsilon = 1.0});
  offer(b, {0.3, 0.1, 0.2}, {0, 0, 0});  // the initial −∞ entry gives way
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.1, 0.2, 0.3}));
  offer(b, {0.15, 0.25, 0.05, 0.4}, {1, 0, 1, 0});  // median 0.2: two enter, 0.1 and 0.2 leave
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.25, 0.3, 0.4}));
  EXPECT_DOUBLE_EQ(b.contexts()(0, 0), 2.5);
  EXPECT_FALSE(b.delta_reached());
}

// Rule: before δ, a buffer over n keeps its n best returns; a new context cut so is failed.
TEST(CurrotBuffer, BeforeDeltaCutsToTheBestN) {
  CurrotSuccessBuffer b(line(), {.delta = 0.99, .size = 5, .epsilon = 1.0});
  offer(b, {0.1, 0.2, 0.3, 0.4});
  offer(b, {0.5, 0.6, 0.7, 0.8});
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.4, 0.5, 0.6, 0.7, 0.8}));
  offer(b, {0.9, 0.95, 0.65, 0.99}, {0, 0, 1, 0});
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.7, 0.8, 0.9, 0.95, 0.99}));
}

// Rule: δ counts as reached once the median return of the buffer before a batch is above δ;
// from then on a context whose return is >= δ enters in place of the entries below δ, and one
// below δ does not enter.
TEST(CurrotBuffer, AfterDeltaSuccessesReplaceEntriesBelowDelta) {
  CurrotSuccessBuffer b(line(), {.delta = 0.5, .size = 5, .epsilon = 1.0});
  offer(b, {0.1, 0.2, 0.3, 0.4});
  offer(b, {0.6, 0.7, 0.8, 0.9});  // the median before it was 0.3
  EXPECT_FALSE(b.delta_reached());
  offer(b, {0.01, 0.02, 0.03, 0.04}, {1, 1, 1, 1});  // before it 0.7 > δ
  EXPECT_TRUE(b.delta_reached());
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.4, 0.6, 0.7, 0.8, 0.9}));
  offer(b, {0.55, 0.3}, {0, 1});
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.55, 0.6, 0.7, 0.8, 0.9}));
}

// Rule: a full buffer without entries below δ keeps, of its contexts and the batch's
// successes, those an optimal assignment to the target draws matches (in their order).
TEST(CurrotBuffer, FullOfSuccessesKeepsTheAssignedContexts) {
  CurrotSuccessBuffer b(line(), {.delta = 0.5, .size = 5, .epsilon = 1.0});
  offer(b, {0.1, 0.2, 0.3, 0.4});
  offer(b, {0.6, 0.7, 0.8, 0.9});
  offer(b, {0.01, 0.02, 0.03, 0.04});
  offer(b, {0.55});
  Eigen::MatrixXd targets(5, 1);
  targets << 0.4, 6.0, 7.0, 8.0, 9.0;
  Eigen::MatrixXd c(1, 1);
  c << 0.5;  // a success far from every entry, next to the target at 0.4
  EXPECT_EQ(b.update(c, vec({0.95}), targets, unused_draws), (std::vector<char>{0}));
  EXPECT_EQ(values(b.contexts().col(0)), (std::vector<double>{6.0, 7.0, 8.0, 9.0, 0.5}));
  EXPECT_EQ(values(b.returns()), (std::vector<double>{0.6, 0.7, 0.8, 0.9, 0.95}));
}

// Rule: before δ the refill draws from the upper half ∝ R − R(offset − 1) and adds noise of std
// 0.005 ε + max(δ − R, 0) / (δ − R_min) · extent / 4 (normals of 1 show the std itself).
TEST(CurrotBuffer, RefillNoiseScalesWithTheShortfallBelowDelta) {
  CurrotSuccessBuffer b(line(), {.delta = 0.5, .size = 5, .epsilon = 1.0});
  offer(b, {0.1, 0.2, 0.3, 0.4});  // R_min 0.1
  ScriptedDraws draws([](int i) { return i % 2 ? 0.5 : 0.2; }, [](int) { return 1.0; });
  const Eigen::MatrixXd out = b.read_update(draws);
  ASSERT_EQ(out.rows(), 5);
  // p = (0.1, 0.2) / 0.3 over the entries 0.3 and 0.4: u = 0.2 picks 0.3, u = 0.5 picks 0.4.
  const double std3 = 0.005 + (0.2 / 0.4) * 2.5, std4 = 0.005 + (0.1 / 0.4) * 2.5;
  EXPECT_DOUBLE_EQ(out(0, 0), 3.0 + std3);
  EXPECT_DOUBLE_EQ(out(1, 0), 4.0 + std4);
  EXPECT_EQ(draws.uniforms, 5);
  EXPECT_EQ(draws.normals, 5);
}

// Rule: noise that leaves the space is redrawn, at most 10 times, then clipped.
TEST(CurrotBuffer, RefillRedrawsNoiseOutsideTheSpace) {
  CurrotSuccessBuffer b(line(), {.delta = 0.5, .size = 5, .epsilon = 1.0});
  offer(b, {0.1, 0.2, 0.3, 0.4});
  ScriptedDraws once([](int) { return 0.9; }, [](int i) { return i < 5 ? 100.0 : 0.0; });
  EXPECT_DOUBLE_EQ(b.read_update(once)(0, 0), 4.0);  // redrawn once, to 0 noise
  EXPECT_EQ(once.normals, 10);
  ScriptedDraws never([](int) { return 0.9; }, [](int) { return 100.0; });
  EXPECT_DOUBLE_EQ(b.read_update(never)(0, 0), 10.0);  // clipped after 10 redraws
  EXPECT_EQ(never.normals, 5 * 11);
}

// Rule: the model is the kernel-weighted mean of the returns within 3 bandwidths.
TEST(CurrotModel, KernelMeanInsideTheRadius) {
  Eigen::MatrixXd c(3, 1);
  c << 0.0, 0.1, 5.0;
  const CurrotNadarayaWatson model(c, vec({1.0, 0.0, 7.0}), 0.1, 10);
  const double x0 = 0.05, x1 = 0.0;
  EXPECT_DOUBLE_EQ(model.predict(&x0), 0.5);
  const double w = std::exp(-0.01 / 0.02);
  EXPECT_NEAR(model.predict(&x1), 1.0 / (1.0 + w), 1e-15);
  EXPECT_EQ(model.subsampled(), 0);
}

// Rule: with no context within 3 bandwidths, the model averages over the 10 nearest.
TEST(CurrotModel, TenNearestWhenNoneInTheRadius) {
  Eigen::MatrixXd c(12, 1);
  std::vector<double> r;
  for (int i = 0; i < 12; ++i) {
    c(i, 0) = 10.0 + i;
    r.push_back(i);
  }
  const double bw = 3.0, x = 0.0;
  const CurrotNadarayaWatson model(c, vec(r), bw, 100);
  const auto kernel_mean = [&](int k) {
    double num = 0.0, den = 0.0;
    for (int i = 0; i < k; ++i) {
      const double w = std::exp(-(c(i, 0) * c(i, 0) - 100.0) / (2 * bw * bw));
      num += w * r[i];
      den += w;
    }
    return num / den;
  };
  EXPECT_NEAR(model.predict(&x), kernel_mean(10), 1e-12);
  EXPECT_GT(std::abs(kernel_mean(12) - kernel_mean(10)), 1e-8);  // the cut is visible
}

// Rule: with more than n_max contexts in the radius the model averages n_max of them.
TEST(CurrotModel, SubsamplesNMaxContexts) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(20, 1);  // equal weights: the mean of the kept
  std::vector<double> r;
  for (int i = 0; i < 20; ++i) r.push_back(std::pow(2.0, i));
  const CurrotNadarayaWatson model(c, vec(r), 1.0, 5);
  const double x = 0.0;
  const double prediction = model.predict(&x);
  const double sum = 5.0 * prediction;
  EXPECT_EQ(model.subsampled(), 1);
  int kept = 0;  // the returns are powers of two: the sum's bits are the kept contexts
  for (int i = 0; i < 20; ++i) kept += (static_cast<long long>(std::llround(sum)) >> i) & 1;
  EXPECT_EQ(kept, 5);
  EXPECT_EQ(model.predict(&x), prediction);  // the same sample every time
}

// Rule: in one dimension the sliced-Wasserstein step is the sorted matching to the target.
TEST(CurrotInterpolation, OneDimensionalStepIsTheSortedMatching) {
  Eigen::MatrixXd s(3, 1), t(3, 1);
  s << 0.0, 0.5, 0.2;
  t << 0.9, 0.1, 0.4;
  RngCurrotDraws draws(4);
  const Eigen::MatrixXd step = sliced_wasserstein_step(s, t, draws);
  EXPECT_NEAR(step(0, 0), 0.1, 1e-12);
  EXPECT_NEAR(step(1, 0), 0.4, 1e-12);
  EXPECT_NEAR(step(2, 0), 0.2, 1e-12);
}

// Rule: points that already are the target (in another order) do not move.
TEST(CurrotInterpolation, NoStepOnTheTarget) {
  RngCurrotDraws draws(5);
  const Eigen::MatrixXd s = uniform_points(unit_square(), 30, draws);
  const Eigen::MatrixXd t = s.colwise().reverse();
  EXPECT_LT(sliced_wasserstein_step(s, t, draws).cwiseAbs().maxCoeff(), 1e-15);
}

// --- the teacher --------------------------------------------------------------------------

CurrotOptions small_options() { return CurrotOptions{.n_samples = 60, .episodes_per_update = 20}; }

// Runs `episodes` episodes with the returns of `reward`; returns the tasks.
std::vector<Task> run(CurrotTeacher& teacher, int episodes,
                      const std::function<double(const Task&)>& reward) {
  std::vector<Task> tasks;
  for (int e = 0; e < episodes; ++e) {
    tasks.push_back(teacher.sample());
    teacher.update(tasks.back(), reward(tasks.back()));
  }
  return tasks;
}

double left_solved(const Task& t) { return t[0] < 0.3 ? 1.0 : 0.0; }

// Rule: the tasks are a function of the seed and the returns: same seed, same tasks; another
// seed, other tasks.
TEST(CurrotTeacher, SameSeedSameTasks) {
  CurrotTeacher a(unit_square(), small_options(), 3), b(unit_square(), small_options(), 3);
  CurrotTeacher c(unit_square(), small_options(), 4);
  const auto ta = run(a, 200, left_solved), tb = run(b, 200, left_solved);
  const auto tc = run(c, 200, left_solved);
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
  EXPECT_EQ(a.particles(), b.particles());
}

// Rule: a task is a particle plus uniform noise of at most 0.001 of the extent, clipped.
TEST(CurrotTeacher, TaskIsAParticlePlusSmallNoise) {
  const TaskSpace space({{"x", 0.0, 1.0}, {"y", -4.0, 4.0}});
  CurrotTeacher teacher(space, small_options(), 5);
  for (int k = 0; k < 100; ++k) {
    const Task t = teacher.sample();
    double nearest = 1e9;
    for (int i = 0; i < teacher.particles().rows(); ++i) {
      const Eigen::RowVectorXd d = t.transpose() - teacher.particles().row(i);
      nearest = std::min(nearest, std::max(std::abs(d[0]) / 1.0, std::abs(d[1]) / 8.0));
    }
    EXPECT_LE(nearest, 1e-3 + 1e-15);
    EXPECT_TRUE(space.contains(t));
  }
}

// Rule: each update moves a particle by at most √ε (every return 1: no particle is replaced),
// and the batch of episodes_per_update episodes is what triggers it.
TEST(CurrotTeacher, ParticlesMoveAtMostSqrtEpsilon) {
  CurrotTeacher teacher(unit_square(), small_options(), 6);
  const double radius = std::sqrt(teacher.epsilon());
  EXPECT_DOUBLE_EQ(teacher.epsilon(), 0.05 * std::sqrt(2.0));  // 0.05 ‖high − low‖
  double moved = 0.0;
  for (int batch = 0; batch < 5; ++batch) {
    const Eigen::MatrixXd before = teacher.particles();
    run(teacher, 19, [](const Task&) { return 1.0; });
    EXPECT_EQ(teacher.particles(), before);
    run(teacher, 1, [](const Task&) { return 1.0; });
    const double step = (teacher.particles() - before).rowwise().norm().maxCoeff();
    EXPECT_LE(step, radius + 1e-12);
    moved = std::max(moved, step);
  }
  EXPECT_GT(moved, 0.0);
  EXPECT_EQ(teacher.batches(), 5);
}

// Rule: particles go where the returns reach δ: with only x < 0.3 solved, after 40 updates
// nearly all particles lie within one model bandwidth of it (a third did at the start).
TEST(CurrotTeacher, ParticlesGatherWhereReturnsReachDelta) {
  for (std::uint64_t seed : {7, 8, 9}) {
    CurrotTeacher teacher(unit_square(), small_options(), seed);
    const auto share_left = [&] {
      return (teacher.particles().col(0).array() < 0.4).cast<double>().mean();
    };
    EXPECT_LT(share_left(), 0.6);
    run(teacher, 800, left_solved);
    EXPECT_GT(share_left(), 0.9) << "seed " << seed;
    EXPECT_TRUE(teacher.threshold_reached());
  }
}

// Rule: with wait_until_threshold the particles stay while the model predicts less than δ on
// average; without it they move from the first update.
TEST(CurrotTeacher, WaitUntilThresholdHoldsTheParticles) {
  CurrotOptions o = small_options();
  o.wait_until_threshold = true;
  CurrotTeacher waiting(unit_square(), o, 8);
  const Eigen::MatrixXd start = waiting.particles();
  run(waiting, 100, [](const Task&) { return 0.2; });
  EXPECT_EQ(waiting.particles(), start);
  EXPECT_FALSE(waiting.threshold_reached());
  EXPECT_NEAR(waiting.last_mean_performance(), 0.2, 1e-12);
  CurrotTeacher moving(unit_square(), small_options(), 8);
  run(moving, 20, [](const Task&) { return 0.2; });
  EXPECT_NE(moving.particles(), start);
}

// Rule: failed tasks enter the model's data only once δ was reached, the last n of them.
TEST(CurrotTeacher, FailedTasksKeptOnceThresholdReached) {
  CurrotTeacher teacher(unit_square(), small_options(), 9);
  run(teacher, 20, [](const Task&) { return 0.0; });
  EXPECT_EQ(teacher.fail_contexts().rows(), 0);
  run(teacher, 400, left_solved);
  ASSERT_TRUE(teacher.threshold_reached());
  EXPECT_GT(teacher.fail_contexts().rows(), 0);
  EXPECT_LE(teacher.fail_contexts().rows(), 60);
}

// Rule: the registry builds it by name; a batch not smaller than the buffer is refused naming
// the option.
TEST(CurrotTeacher, RegistryBuildsAndRefusesABatchAsLargeAsTheBuffer) {
  const TaskSpace space = unit_square();
  auto built = make_teacher(TeacherOptions("currot"), {.space = space, .seed = 1});
  EXPECT_EQ(built->name(), "currot");
  EXPECT_EQ(dynamic_cast<CurrotTeacher&>(*built).particles().rows(), 500);
  TeacherOptions options("currot");
  options.set("currot_episodes_per_update", 500, "test");
  try {
    make_teacher(options, {.space = space, .seed = 1});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("currot_episodes_per_update = 500"), std::string::npos);
  }
}

}  // namespace
}  // namespace metaacl
