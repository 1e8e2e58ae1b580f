#include "metaacl/teachers/factory.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

// Priors with one niche at (0.8, 0.8), chosen before training or at the pre-test.
class FixedPriors : public PriorSource {
 public:
  explicit FixedPriors(bool at_pretest, bool empty = false)
      : at_pretest_(at_pretest), empty_(empty) {}
  bool selects_at_pretest() const override { return at_pretest_; }
  std::optional<CurriculumPriors> priors_before_training() override {
    if (empty_) return std::nullopt;
    return priors();
  }
  CurriculumPriors priors_for(const KcVector& kc) override {
    seen = kc;
    return priors();
  }
  KcVector seen;

 private:
  static CurriculumPriors priors() {
    Niche niche{Eigen::Vector3d(0.8, 0.8, 0.5), Eigen::Matrix3d::Identity() * 1e-4, 0.5};
    return CurriculumPriors{{CurriculumStep{250, {niche}, 0.5}}};
  }
  bool at_pretest_, empty_;
};

TEST(TeacherFactory, EveryNameParsesToItsKindAndBack) {
  for (const std::string& name : teacher_kind_names())
    EXPECT_EQ(to_string(parse_teacher_kind(name)), name);
  EXPECT_EQ(teacher_kind_names().size(), 6u);
  try {
    parse_teacher_kind("alpgmm");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("known teachers: random, alp-gmm, adr"),
              std::string::npos);
  }
  EXPECT_TRUE(uses_history(TeacherKind::kAgain));
  EXPECT_TRUE(uses_history(TeacherKind::kIn));
  EXPECT_FALSE(uses_history(TeacherKind::kAdr));
}

TEST(TeacherFactory, BuildsEachKindWithItsOptions) {
  TeacherOptions options;
  options.kind = TeacherKind::kRandom;
  EXPECT_EQ(make_teacher(options, unit_square(), 1)->name(), "random");
  options.kind = TeacherKind::kAlpGmm;
  EXPECT_EQ(make_teacher(options, unit_square(), 1)->name(), "alp-gmm");
  options.kind = TeacherKind::kOracle;
  EXPECT_EQ(make_teacher(options, unit_square(), 1)->name(), "oracle");
  // ADR with no initial task starts at a corner drawn from the seed, and moves from there.
  options.kind = TeacherKind::kAdr;
  auto adr = make_teacher(options, unit_square(), 3);
  const Task first = adr->sample();
  for (int d = 0; d < 2; ++d) EXPECT_TRUE(first[d] == 0.0 || first[d] == 1.0) << first.transpose();
  EXPECT_EQ(adr->last_origin(), TaskOrigin::kRandom);
}

TEST(TeacherFactory, AgainAndInTakeTheirPriorsFromTheSource) {
  TeacherOptions options;
  options.kind = TeacherKind::kIn;
  EXPECT_THROW(make_teacher(options, unit_square(), 1), InvalidArgument);  // no history

  FixedPriors before(false);
  auto in = make_teacher(options, unit_square(), 1, &before);
  EXPECT_EQ(in->name(), "in-R");
  EXPECT_FALSE(in->awaits_pretest());
  const Task task = in->sample();
  EXPECT_EQ(in->last_origin(), TaskOrigin::kNiche);
  EXPECT_NEAR(task[0], 0.8, 0.05);

  options.kind = TeacherKind::kAgain;
  FixedPriors at_pretest(true);
  auto again = make_teacher(options, unit_square(), 1, &at_pretest);
  EXPECT_EQ(again->name(), "again-R");
  EXPECT_TRUE(again->awaits_pretest());
  again->observe_kc(KcVector::Constant(3, 2.0));
  EXPECT_FALSE(again->awaits_pretest());
  EXPECT_EQ(at_pretest.seen, KcVector::Constant(3, 2.0));

  // A selection that found no Gaussian falls back to ALP-GMM alone.
  FixedPriors none(false, true);
  EXPECT_EQ(make_teacher(options, unit_square(), 1, &none)->name(), "alp-gmm");
}

}  // namespace
}  // namespace metaacl
