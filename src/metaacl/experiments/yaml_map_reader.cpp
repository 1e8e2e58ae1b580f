#include "metaacl/experiments/yaml_map_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <vector>

#include "metaacl/core/parse_integer.hpp"

namespace metaacl {

MapReader::MapReader(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
  if (!node_.IsMap()) fail(path_.empty() ? "the file" : path_, "must be a mapping");
  std::set<std::string> keys;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      fail(path_.empty() ? "the file" : path_,
           fmt::format("has a key that is not a plain name ({})", YAML::Dump(entry.first)));
    }
    const auto key = entry.first.Scalar();
    if (!keys.insert(key).second) fail(key_path(key), "is given twice");
  }
}

YAML::Node MapReader::child(const std::string& key) {
  seen_.insert(key);
  return lookup(key);
}

void MapReader::finish() const {
  for (const auto& entry : node_) {
    const auto key = entry.first.Scalar();
    if (!seen_.count(key)) fail(key_path(key), "is not a known key");
  }
}

// Well-formed UTF-8 (RFC 3629): the saved configuration is JSON, which holds nothing else.
bool MapReader::valid_utf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80           ? 1
                       : (byte >> 5) == 0x6  ? 2
                       : (byte >> 4) == 0xe  ? 3
                       : (byte >> 3) == 0x1e ? 4
                                             : 0;
    if (length == 0 || i + length > text.size()) return false;
    std::uint32_t code = length == 1 ? byte : byte & (0x7f >> length);
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next >> 6) != 0x2) return false;
      code = (code << 6) | (next & 0x3f);
    }
    const std::uint32_t smallest[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff))
      return false;
    i += length;
  }
  return true;
}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& what) const {
  throw InvalidArgument(fmt::format("{}: {} {}", source_, key, what));
}

void MapReader::fail_value(const std::string& key, const YAML::Node& value,
                           const std::string& what) const {
  if (const std::string* assignment = OverriddenValues::assignment_of(value))
    throw InvalidArgument(fmt::format("--set {}: {} {}", *assignment, key_path(key), what));
  fail(key_path(key), what);
}

std::string describe(const YAML::Exception& error) {
  if (error.mark.is_null()) return error.msg;
  return fmt::format("line {}, column {}: {}", error.mark.line + 1, error.mark.column + 1,
                     error.msg);
}

namespace {
thread_local const OverriddenValues* current_overrides = nullptr;
}  // namespace

OverriddenValues::OverriddenValues(std::vector<YAML::Node> values,
                                   std::vector<std::string> assignments)
    : values_(std::move(values)),
      assignments_(std::move(assignments)),
      previous_(current_overrides) {
  current_overrides = this;
}

OverriddenValues::~OverriddenValues() { current_overrides = previous_; }

const std::string* OverriddenValues::assignment_of(const YAML::Node& value) {
  if (current_overrides == nullptr) return nullptr;
  const auto& values = current_overrides->values_;
  for (std::size_t i = values.size(); i-- > 0;)  // the last --set of a key is the one kept
    if (values[i].is(value)) return &current_overrides->assignments_[i];
  return nullptr;
}

namespace {

// Sets parts[i..] below `node` to `value`; a condition is found by its name. Recursive because
// assigning one YAML::Node to another rebinds the tree, not the variable.
// A list element is addressed by its index: sac.hidden_sizes.0=256.
std::optional<std::size_t> list_index(const YAML::Node& node, const std::string& part,
                                      const std::string& key) {
  if (!node.IsSequence()) return std::nullopt;
  const auto index = parse_integer<std::size_t>(part);
  if (!index || *index >= node.size()) {
    throw InvalidArgument(fmt::format("--set {}: '{}' is not an index of that list (0 to {})", key,
                                      part, node.size() == 0 ? 0 : node.size() - 1));
  }
  return index;
}

YAML::Node set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
                    const YAML::Node& value, const std::string& key, const std::string& source) {
  if (const auto index = list_index(node, parts[i], key)) {
    if (i + 1 == parts.size()) {
      node[*index] = value;
      return node[*index];
    }
    return set_path(node[*index], parts, i + 1, value, key, source);
  }
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return node[parts[i]];
  }
  if (parts[i] == "conditions" && node["conditions"].IsSequence()) {
    YAML::Node conditions = node["conditions"];
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      const YAML::Node condition = conditions[c];
      if (condition.IsMap() && condition["name"] && condition["name"].IsScalar() &&
          condition["name"].Scalar() == parts[i + 1]) {
        if (i + 2 >= parts.size()) {
          throw InvalidArgument(
              fmt::format("--set {}: name a key of the condition (conditions.{}.KEY=VALUE)", key,
                          parts[i + 1]));
        }
        return set_path(conditions[c], parts, i + 2, value, key, source);
      }
    }
    throw InvalidArgument(
        fmt::format("--set {}: {} has no condition named '{}'", key, source, parts[i + 1]));
  }
  if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  if (!node[parts[i]].IsMap() && !node[parts[i]].IsSequence()) {
    throw InvalidArgument(fmt::format("--set {}: '{}' holds the value '{}', which has no keys", key,
                                      parts[i], YAML::Dump(node[parts[i]])));
  }
  return set_path(node[parts[i]], parts, i + 1, value, key, source);
}

// Counts the documents of a YAML stream without building them. yaml-cpp 0.7's LoadAll loops
// forever on a stream such as "," (its parser keeps reporting an empty document: yaml-cpp issue
// 1040); a document of nothing but a null ends the count here.
class DocumentCounter : public YAML::EventHandler {
 public:
  bool empty() const { return empty_; }
  void OnDocumentStart(const YAML::Mark&) override { empty_ = true; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { empty_ = false; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {
    empty_ = false;
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    empty_ = false;
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    empty_ = false;
  }
  void OnMapEnd() override {}

 private:
  bool empty_ = true;
};

int count_documents(const std::string& yaml_text) {
  std::istringstream in(yaml_text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  int documents = 0;
  while (parser.HandleNextDocument(counter) && !counter.empty()) ++documents;
  return documents;
}

// Whether a line starts with a document marker, --- or ....
bool starts_a_document(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) return true;
  return false;
}

// Whether any line holds more than blanks and a comment.
bool has_content(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') return true;
  }
  return false;
}

}  // namespace

YAML::Node load_yaml_document(const std::string& yaml_text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(yaml_text);  // the first document
    // Only a line starting with --- or ... can begin another one: count them then.
    const int documents = starts_a_document(yaml_text) ? count_documents(yaml_text) : 1;
    if (documents > 1) {
      throw InvalidArgument(
          fmt::format("{}: holds {} YAML documents (separated by ---); an "
                      "experiment file is one",
                      source, documents));
    }
    if ((!root || root.IsNull()) && has_content(yaml_text))
      throw InvalidArgument(fmt::format("{}: not valid YAML (no document in it)", source));
    return root;
  } catch (const YAML::Exception& error) {
    throw InvalidArgument(fmt::format("{}: not valid YAML at {}", source, describe(error)));
  }
}

YAML::Node apply_override(YAML::Node root, const std::string& assignment,
                          const std::string& source) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InvalidArgument(fmt::format("--set '{}': expected key=value", assignment));
  }
  const std::string key = assignment.substr(0, equals);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(equals + 1));
  } catch (const YAML::Exception& error) {
    throw InvalidArgument(
        fmt::format("--set {}: the value is not valid YAML ({})", assignment, error.msg));
  }
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  if (key.back() == '.' || std::find(parts.begin(), parts.end(), "") != parts.end())
    throw InvalidArgument(fmt::format("--set {}: a key has an empty part", assignment));
  return set_path(root, parts, 0, value, key, source);
}

}  // namespace metaacl
