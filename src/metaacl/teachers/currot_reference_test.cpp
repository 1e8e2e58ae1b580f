// CURROT against its reference. MatchesCurrotOnTheGoldenRun checks ours against figures
// psclklnk/currot's code computed (bench/currot_reference.py writes and checks them).
// ReplaysTheBenchInput is an extra test (for the bench), not a check of its own: with
// METAACL_CURROT_INPUT naming a JSON file and METAACL_CURROT_OUTPUT a file to write, it runs a
// CurrotTeacher on the random numbers and the returns psclklnk/currot's CurrOT was run on, and
// writes what ours did: the task of every episode, and after every batch the particles, the
// success buffer and whether δ was reached. Skipped without them. The input:
//   {"low": [...], "high": [...], "options": {"delta": ..., "epsilon": ..., "n_samples": ...,
//    "episodes_per_update": ..., "wait_until_threshold": false},
//    "uniform_seed": 1, "normal_seed": 2, "rewards": [...], "keep_all_in_radius": false}
// The random numbers are two splitmix64 streams both sides compute: value i of a stream is
// U(i) = (mix64(seed + i · 0x9E3779B97F4A7C15) >> 11) · 2⁻⁵³; uniform i is U(i) of
// uniform_seed, normal i is sqrt(−2 ln(1 − U(2i))) · cos(2π U(2i + 1)) of normal_seed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "metaacl/core/rng.hpp"
#include "metaacl/teachers/currot.hpp"

namespace metaacl {
namespace {

using nlohmann::json;

constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;

double stream_value(std::uint64_t seed, std::uint64_t i) {
  return static_cast<double>(mix64(seed + i * kGoldenGamma) >> 11) * 0x1.0p-53;
}

class StreamDraws : public CurrotDraws {
 public:
  StreamDraws(std::uint64_t uniform_seed, std::uint64_t normal_seed)
      : uniform_seed_(uniform_seed), normal_seed_(normal_seed) {}
  double uniform() override { return stream_value(uniform_seed_, uniforms_++); }
  double normal() override {
    const double a = stream_value(normal_seed_, 2 * normals_);
    const double b = stream_value(normal_seed_, 2 * normals_ + 1);
    ++normals_;
    return std::sqrt(-2.0 * std::log(1.0 - a)) * std::cos(2.0 * std::numbers::pi * b);
  }

 private:
  std::uint64_t uniform_seed_, normal_seed_;

 public:
  std::uint64_t uniforms_ = 0, normals_ = 0;  // consumed so far
};

json rows(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (int d = 0; d < m.cols(); ++d) row.push_back(m(i, d));
    out.push_back(row);
  }
  return out;
}

// The golden run of bench/currot_reference.py (which writes and checks these figures): the
// returns it gave currot's CurrOT and the reference's particles after each update.
struct CurrotGolden {
  std::vector<double> rewards;
  std::vector<std::vector<double>> particles;  // per update, row by row
};

const CurrotGolden kGoldenRun = {
    // currot-golden: begin (bench/currot_reference.py --emit)
    // uniform_seed 11, normal_seed 12
    {0.013526576807691227, 0.03522388772900964,   0.0085451693720735803, 0.037186872887849227,
     0.019915154188102458, 0.029009514015878889,  0.062776055527487162,  0.068776512089241612,
     0.012362520735269021, 0.0090513856899361728, 0.081746882604419924,  0.036876735708253075,
     0.11562813808769663,  0.16820856838472428,   0.96234739480719167,   0.95695980990851681,
     0.95210184173732371,  0.95941208927998756,   0.97801121495560295,   0.9179548094753166,
     0.98190128857796999,  0.96715447599326043,   0.93537473293211437,   0.94589169427795172,
     0.97145059029365077,  0.96548475161254355,   0.96210367038993183,   0.99814877046028228,
     0.99835516366112975,  0.96748040881521891,   0.95735338792734315,   0.9680977862871214,
     0.98749844209198001,  0.9911689235017368,    0.96091294840970287,   0.98212784746026172,
     0.9600084010001354,   0.98061523391187277,   0.98556594414379939,   0.99935890785258574},
    {
        {0.0011707210524400311, 0.082231387346219362, 0.9640735170995447,  0.4213178765670903,
         0.38963925879899741,   0.722493932532564,    0.28238696185582657, 0.74022166535243317,
         0.70117829609187632,   0.6594608261977245,   0.20378978648117443, 0.53986772799077698,
         0.57186439727122729,   0.72901975458499879,  0.99724661421524341, 0.24300618770895452,
         0.61675097592537598,   0.79723402937804588,  0.50116670452863066, 0.78700959266434545,
         0.52879619681886902,   0.56804860636090571,  0.70472265845924731, 0.76509742054092811,
         0.35386914832343286,   0.77503947905053361,  0.73547817214557709, 0.89999469720868697,
         0.53177766069073018,   0.76979778782357744,  0.62072830571555571, 0.62535651792569802,
         0.77095100889171231,   0.658912766018798,    0.70866121627878131, 0.87941187715216396},
        {0.085335571865461771, 0.37480125593249258, 0.66078362149315595, 0.41947708846784904,
         0.41122346975342633,  0.50822802168953107, 0.3080784255041088,  0.43816210934533201,
         0.47237882340784249,  0.5607533215484638,  0.33928843744947229, 0.60020905706819727,
         0.41765647626092967,  0.58503583817883342, 0.83716473102612221, 0.205038155666732,
         0.32225452906272811,  0.48428969336417776, 0.34679332894752524, 0.91274723143057757,
         0.25684865310269878,  0.43783145986575789, 0.39943051456933454, 0.81751113216291516,
         0.4397328139882169,   0.58784884379602653, 0.77966956620713956, 0.75988692696717497,
         0.3988447746575548,   0.47409666366854336, 0.59874689320137897, 0.36301446836718398,
         0.83483616764979807,  0.72339371211819214, 0.5364089920754469,  0.84027183276951845},
        {0.073051423510951063, 0.42333806107515781, 0.71058220020221774, 0.20199600151096089,
         0.34915598351698207,  0.42721388638920771, 0.37006755587414264, 0.4651998308349713,
         0.45607738572372075,  0.26808560321393471, 0.29787276493103171, 0.47933082466320703,
         0.16453951422173357,  0.37661659815391652, 0.46177641341617232, 0.26703700484415827,
         0.31421569326217819,  0.5169655939734592,  0.18761338791598869, 0.37748030237716584,
         0.45532560394216259,  0.20839060424438058, 0.2871150713033162,  0.5208427655255734,
         0.2261290118063112,   0.29583969385914571, 0.46994443341961162, 0.22392098403105007,
         0.33635724088509983,  0.41772510808322777, 0.25454687479417815, 0.29970590285118376,
         0.5229001874354704,   0.23595550308113766, 0.38476865305002961, 0.48639809496744008},
        {0.083141367852435616, 0.45692040961130426, 0.74901261845852507, 0.22015485210674984,
         0.38538998510667261,  0.38615748286899915, 0.4231970474985533,  0.4973647888050125,
         0.48791917658033207,  0.3309285580691107,  0.2820143603309237,  0.50091809232601703,
         0.15511488530178114,  0.44055894668311724, 0.46308966951463099, 0.3256647757597278,
         0.31258417699860419,  0.54331215768533314, 0.20556659659249549, 0.4405242553581239,
         0.44090265550287228,  0.25806412846826182, 0.26026380745706401, 0.56016460956281178,
         0.28362769926889048,  0.26483290109979263, 0.4499640470520917,  0.26343035235516299,
         0.33079627189363386,  0.36391695328154844, 0.30422039901805936, 0.27285463900493157,
         0.56222203147270877,  0.26178382701573499, 0.44707543355815516, 0.48746876556484997},
        {0.082344972498455002, 0.51421453394140104, 0.77701061941810101, 0.26017531277362271,
         0.40642180060221955,  0.3396248884140799,  0.47624947012338714, 0.53391450737326962,
         0.49558829699604101,  0.39228228878061266, 0.2531667672064008,  0.51658268706704424,
         0.13212316706367469,  0.50115722962871367, 0.45961036915813197, 0.38359441344139805,
         0.32114659267464479,  0.57372120183545339, 0.23094996439000071, 0.49523178870949575,
         0.41691001145660489,  0.3073212891744474,  0.22827742448597718, 0.59456598701563801,
         0.33945799437466384,  0.24429873249142897, 0.43291392265706768, 0.31495734282174442,
         0.32705563267723298,  0.31936404312703698, 0.35120542991989201, 0.24884209906587007,
         0.60660912411667345,  0.29880833362862924, 0.49920892472983208, 0.50809097766714739},
        {0.066943612479938422, 0.53287028630791111, 0.7903891733508327,  0.29955977119453303,
         0.42401804845817298,  0.28559781146256225, 0.52180434863294878, 0.55372208576792314,
         0.4504396903390544,   0.43908554462821731, 0.24599570330295747, 0.46570325179578026,
         0.12364617181765961,  0.54966388230110619, 0.4136202636497327,  0.42914929195095969,
         0.34095417106929832,  0.52857259517846678, 0.26696809533911331, 0.5207570698324937,
         0.36470649271182848,  0.32976628708252648, 0.17973310941248458, 0.54975441603923236,
         0.37967191689166319,  0.23405960759380365, 0.37963740874128771, 0.35517126533874377,
         0.31681650777960763,  0.266087529211257,   0.39312762290557618, 0.2171939226399911,
         0.57247676725004681,  0.33419616990959949, 0.53934050879522955, 0.48116278657265493},
        {0.085286708862065422, 0.53689372495750964, 0.85770192327480776, 0.35903734678453625,
         0.41922042292304651,  0.24989821749766053, 0.57323880152052353, 0.59000225247497573,
         0.48073030184616888,  0.47903288913006037, 0.22267972841238548, 0.51804682415919356,
         0.12891743777152331,  0.57518362910809773, 0.44733273422177633, 0.45912327731281832,
         0.34431357687166236,  0.59157695359748996, 0.32104890246419854, 0.54955082899426244,
         0.33914349468528349,  0.37332725084130208, 0.15965593194671313, 0.60031754899109957,
         0.44573750912817833,  0.21821858174775297, 0.38162216504140933, 0.4071079251124971,
         0.29904983298107096,  0.22288795486429103, 0.45316681210745474, 0.22291842810556778,
         0.60740250030819831,  0.38735270960385815, 0.53655070506047753, 0.51035072382292379},
        {0.10666656581232672,  0.5888518461056016,  0.88150427682735688, 0.37284858264336307,
         0.40898261439971062,  0.18411499450735874, 0.63698779924312232, 0.60761684975592978,
         0.49346321288391032,  0.5318788913433834,  0.20974392772218547, 0.49413525215920617,
         0.080151733158589977, 0.60836047176075603, 0.43403018138671706, 0.52050270001469789,
         0.36574312809299059,  0.60396126528702065, 0.3480724007269505,  0.57332280936288793,
         0.28536665314338544,  0.37594686071946742, 0.13948314232624665, 0.57589260210690929,
         0.46302459502228965,  0.19303642011481503, 0.34102731907472472, 0.41289110930848788,
         0.25451535512063689,  0.16896619804625215, 0.5020656500631886,  0.20787750346373457,
         0.61140089912775553,  0.41052033669420362, 0.59285353149539788, 0.5361434151520057},
    },
    // currot-golden: end
};

// Rule: ours is currot's CurrOT step for step: on the bench's golden run (3-D unit cube, n = 12,
// 5 episodes per update, δ 0.5, ε 0.005, no waiting; a run whose model never subsamples), fed
// the same random streams and returns, the particles after each of its 8 updates are the
// reference's within 1e-12.
TEST(CurrotReference, MatchesCurrotOnTheGoldenRun) {
  const TaskSpace space({{"a", 0.0, 1.0}, {"b", 0.0, 1.0}, {"c", 0.0, 1.0}});
  CurrotTeacher teacher(
      space,
      CurrotOptions{.delta = 0.5, .epsilon = 0.005, .n_samples = 12, .episodes_per_update = 5},
      std::make_unique<StreamDraws>(11, 12));
  std::size_t update = 0;
  for (double reward : kGoldenRun.rewards) {
    const long long before = teacher.batches();
    teacher.update(teacher.sample(), reward);
    if (teacher.batches() == before) continue;
    ASSERT_LT(update, kGoldenRun.particles.size());
    const std::vector<double>& want = kGoldenRun.particles[update];
    ASSERT_EQ(want.size(), 36u);
    for (int i = 0; i < 12; ++i) {
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(teacher.particles()(i, d), want[i * 3 + d], 1e-12)
            << "update " << update << ", particle " << i << ", dimension " << d;
      }
    }
    ++update;
  }
  EXPECT_EQ(update, kGoldenRun.particles.size());
}

TEST(CurrotReference, ReplaysTheBenchInput) {
  const char* input = std::getenv("METAACL_CURROT_INPUT");
  const char* output = std::getenv("METAACL_CURROT_OUTPUT");
  if (input == nullptr || output == nullptr) {
    GTEST_SKIP() << "METAACL_CURROT_INPUT and METAACL_CURROT_OUTPUT not set";
  }
  std::ifstream in(input);
  const json spec = json::parse(in);
  const auto low = spec["low"].get<std::vector<double>>();
  const auto high = spec["high"].get<std::vector<double>>();
  std::vector<TaskDimension> dims;
  for (std::size_t d = 0; d < low.size(); ++d) {
    dims.push_back({fmt::format("c{}", d), low[d], high[d]});
  }
  const TaskSpace space(dims);
  const json& o = spec["options"];
  const CurrotOptions settings{.delta = o["delta"].get<double>(),
                               .epsilon = o["epsilon"].get<double>(),
                               .n_samples = o["n_samples"].get<int>(),
                               .episodes_per_update = o["episodes_per_update"].get<int>(),
                               .wait_until_threshold = o["wait_until_threshold"].get<bool>()};
  auto owned = std::make_unique<StreamDraws>(spec["uniform_seed"].get<std::uint64_t>(),
                                             spec["normal_seed"].get<std::uint64_t>());
  const StreamDraws& draws = *owned;
  CurrotTeacher teacher(space, settings, std::move(owned));
  if (spec.value("keep_all_in_radius", false)) teacher.TEST_keep_all_in_radius();
  json tasks = json::array(), batches = json::array();
  for (double reward : spec["rewards"].get<std::vector<double>>()) {
    const Task task = teacher.sample();
    tasks.push_back(std::vector<double>(task.data(), task.data() + task.size()));
    const long long before = teacher.batches();
    teacher.update(task, reward);
    if (teacher.batches() == before) continue;
    const auto& buffer = teacher.success_buffer();
    batches.push_back(
        {{"particles", rows(teacher.particles())},
         {"buffer_contexts", rows(buffer.contexts())},
         {"buffer_returns", std::vector<double>(buffer.returns().data(),
                                                buffer.returns().data() + buffer.returns().size())},
         {"threshold_reached", teacher.threshold_reached()},
         {"delta_reached", buffer.delta_reached()},
         {"draws", {draws.uniforms_, draws.normals_}}});
  }
  std::ofstream(output) << json{{"tasks", tasks}, {"batches", batches}}.dump();
}

}  // namespace
}  // namespace metaacl
