// walker_curves: the flat BipedalWalker learning curves of docs/measurements (the mean test
// return of sac_flat_walker against env steps) in one figure, the 230 threshold marked.
//   build/bench/walker_curves [--out docs/images/sac_flat_walker_curves.png]
#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flags.hpp"
#include "metaacl/plot/figure.hpp"

namespace {

struct Curve {
  const char* file;  // in docs/measurements
  const char* label;
  bool dashed;
};

// (steps, mean test return) of a sac_flat_walker CSV; throws naming the file when it is not one.
std::pair<std::vector<double>, std::vector<double>> read_curve(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind("steps,mean_test_return", 0) != 0) {
    throw std::runtime_error(path + ": not a sac_flat_walker CSV (steps,mean_test_return,...)");
  }
  std::vector<double> steps, returns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double step = 0, mean = 0;
    char comma = 0;
    if (!(row >> step >> comma >> mean) || comma != ',') {
      throw std::runtime_error(path + ": bad row '" + line + "'");
    }
    steps.push_back(step / 1e6);
    returns.push_back(mean);
  }
  return {steps, returns};
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::Flags flags(argc, argv, "usage: walker_curves [--out PNG]");
  const std::string out = flags.get(
      "--out", std::string(METAACL_SOURCE_DIR) + "/docs/images/sac_flat_walker_curves.png");
  flags.finish();
  const Curve curves[] = {
      {"sac_flat_walker.csv", "fp32 (update by hand)", false},
      {"sac_flat_walker_bf16.csv", "bf16 (update by hand)", false},
      {"sac_flat_walker_libtorch.csv", "fp32 (libtorch autograd)", true},
      {"sac_flat_walker_bf16_libtorch.csv", "bf16 (libtorch autograd)", true},
  };
  metaacl::plot::Figure figure(900, 520, "SAC on the flat BipedalWalker (seed 1)",
                               "env steps (millions)", "mean test return (10 flat tasks)");
  int color = 0;
  for (const Curve& c : curves) {
    const auto [steps, returns] =
        read_curve(std::string(METAACL_SOURCE_DIR) + "/docs/measurements/" + c.file);
    figure.line(steps, returns, metaacl::plot::palette(color++ % 2), c.label, 2.0, c.dashed);
  }
  figure.line({0.0, 1.1}, {230.0, 230.0}, {0.4, 0.4, 0.4, 1}, "230 (walking)", 1.0, true);
  const std::vector<std::uint8_t> png = figure.png();
  std::ofstream file(out, std::ios::binary);
  file.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!file.flush()) throw std::runtime_error("cannot write " + out);
  fmt::print("walker_curves: {}\n", out);
  return 0;
}
