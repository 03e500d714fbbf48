// SPDX-License-Identifier: Apache-2.0
// The JSON Schemas an editor uses (tools/schema, installed under share/cellnet/schema) agree with cellnet: every
// net and cell file the project ships is valid, and every wrong file of the corpus (tests/schema/wrong) that
// cellnet refuses is refused by the schema too, except the differences listed here on purpose.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "cellnet/net/load.hpp"
#include "cellnet/runtime/cell_config.hpp"

namespace cellnet::test {
namespace {

namespace fs = std::filesystem;

/// A plain YAML scalar as a YAML 1.2 core-schema language server reads it: null, boolean, integer, float or
/// string; a quoted one is always a string.
nlohmann::json scalar_to_json(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() != "?") return text;
  static const std::regex null_word("~|null|Null|NULL|");
  static const std::regex true_word("true|True|TRUE");
  static const std::regex false_word("false|False|FALSE");
  static const std::regex integer("[-+]?[0-9]+");
  static const std::regex real("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  if (std::regex_match(text, null_word)) return nullptr;
  if (std::regex_match(text, true_word)) return true;
  if (std::regex_match(text, false_word)) return false;
  if (std::regex_match(text, integer)) return std::stoll(text);
  if (std::regex_match(text, real)) return std::stod(text);
  return text;
}

/// A YAML document as the JSON an editor's schema validation sees.
nlohmann::json yaml_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      auto out = nlohmann::json::array();
      for (const auto& item : node) out.push_back(yaml_to_json(item));
      return out;
    }
    case YAML::NodeType::Map: {
      auto out = nlohmann::json::object();
      for (const auto& kv : node) out[kv.first.Scalar()] = yaml_to_json(kv.second);
      return out;
    }
    case YAML::NodeType::Scalar:
      return scalar_to_json(node);
    default:
      return nullptr;
  }
}

/// One schema, parsed by valijson as a draft-07 schema.
class SchemaCheck {
 public:
  explicit SchemaCheck(const std::string& file) {
    std::ifstream in(std::string(CELLNET_SCHEMA_DIR) + "/" + file);
    document_ = nlohmann::json::parse(in);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(document_);
    parser.populateSchema(adapter, schema_);
  }
  /// The schema's complaints about the YAML file at `path`: empty when it is valid.
  [[nodiscard]] std::string problems(const fs::path& path) const {
    const nlohmann::json document = yaml_to_json(YAML::LoadFile(path.string()));
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    if (validator.validate(schema_, adapter, &results)) return {};
    std::string out;
    valijson::ValidationResults::Error error;
    while (results.popError(error)) {
      std::string where;
      for (const auto& part : error.context) where += part;
      out += where + ": " + error.description + "\n";
    }
    return out.empty() ? std::string("invalid\n") : out;
  }

 private:
  nlohmann::json document_;
  valijson::Schema schema_;
};

const SchemaCheck& net_schema() {
  static const SchemaCheck schema("net.schema.json");
  return schema;
}
const SchemaCheck& cell_schema() {
  static const SchemaCheck schema("cell.schema.json");
  return schema;
}

std::vector<fs::path> yaml_files(const fs::path& dir, const std::string& prefix = {}) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const auto name = entry.path().filename().string();
    if (entry.path().extension() == ".yaml" && name.rfind(prefix, 0) == 0) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// What cellnet says of a wrong file: its diagnostics, empty when it takes the file.
std::string cellnet_refusal(const fs::path& file) {
  if (file.filename().string().rfind("cell_", 0) == 0) {
    const auto loaded = runtime::load_cell_config(file.string());
    return loaded.ok() ? std::string() : loaded.diagnostics.to_string();
  }
  const auto loaded = net::load_net(file.string());
  return loaded.ok() ? std::string() : loaded.diagnostics.to_string();
}

/// Wrong files only cellnet refuses, and why a schema cannot.
const std::map<std::string, std::string> ONLY_CELLNET_REFUSES = {
    {"net_unknown_place_in_arc.yaml", "a schema cannot know which places the file declares"},
};

TEST(Schemas, EveryShippedNetFileIsValidAgainstTheNetSchema) {
  auto files = yaml_files(std::string(CELLNET_SOURCE_DIR) + "/nets");
  const auto subnets = yaml_files(std::string(CELLNET_SOURCE_DIR) + "/nets/subnets");
  files.insert(files.end(), subnets.begin(), subnets.end());
  ASSERT_GT(files.size(), 20U);
  for (const auto& file : files) EXPECT_EQ(net_schema().problems(file), "") << file;
}

TEST(Schemas, EveryShippedCellFileIsValidAgainstTheCellSchema) {
  const auto files = yaml_files(std::string(CELLNET_SOURCE_DIR) + "/configs");
  ASSERT_GT(files.size(), 5U);
  for (const auto& file : files) EXPECT_EQ(cell_schema().problems(file), "") << file;
}

TEST(Schemas, EveryWrongFileCellnetRefusesIsRefusedByItsSchemaOrListedAsADifference) {
  const auto files = yaml_files(CELLNET_WRONG_DIR);
  ASSERT_GT(files.size(), 15U);
  for (const auto& file : files) {
    const auto name = file.filename().string();
    const bool is_cell = name.rfind("cell_", 0) == 0;
    ASSERT_TRUE(is_cell || name.rfind("net_", 0) == 0) << name << ": the corpus names start net_ or cell_";
    EXPECT_NE(cellnet_refusal(file), "") << name << ": cellnet takes it, so it does not belong in the corpus";
    const std::string schema_says = (is_cell ? cell_schema() : net_schema()).problems(file);
    if (ONLY_CELLNET_REFUSES.count(name) != 0) {
      EXPECT_EQ(schema_says, "") << name << " is listed as a difference, but the schema refuses it now";
    } else {
      EXPECT_NE(schema_says, "") << name << ": cellnet refuses it, the schema takes it";
    }
  }
}

TEST(Schemas, QuotedScalarStaysAStringAndPlainOnesAreTyped) {
  const auto sut = yaml_to_json(YAML::Load("{a: 1, b: '1', c: 0.5, d: true, e: x, f: ~}"));
  EXPECT_EQ(sut, nlohmann::json::parse(R"({"a": 1, "b": "1", "c": 0.5, "d": true, "e": "x", "f": null})"));
}

}  // namespace
}  // namespace cellnet::test
