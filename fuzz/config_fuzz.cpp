// The experiment file parser, as `metaacl run FILE --set K=V ...` calls it: the input is the
// YAML text, then the --set assignments, separated by NUL bytes.
// Properties: the parser either returns a configuration or throws InvalidArgument (any other
// exception escapes and is reported: a raw library message would reach the user); a parsed
// configuration survives the round trip through its saved JSON unchanged.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace metaacl;
  auto parts = fuzz::split_at_nul(data, size);
  const std::string yaml = parts[0];
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());
  ExperimentConfig config;
  try {
    config = parse_experiment_config(yaml, "fuzz.yaml", overrides);
  } catch (const InvalidArgument&) {
    return 0;
  }
  const nlohmann::json saved = to_json(config);
  ExperimentConfig read_back;
  try {
    read_back = parse_saved_config(saved.dump(), "saved");
  } catch (const InvalidArgument& error) {
    __builtin_printf("%s\n", error.what());
    fuzz::property_failed("a parsed configuration's saved JSON does not parse");
  }
  if (to_json(read_back) != saved) fuzz::property_failed("the saved JSON does not round-trip");
  return 0;
}
