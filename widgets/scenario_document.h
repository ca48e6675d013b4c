// The scenario file as the user edits it: the YAML document of the file
// (yaml-cpp keeps the order of keys and the flow/block style of each node), in
// which an editor changes only the keys the user touched, so a file opened and
// saved without changes is the same scenario (comments may go). The resolved
// Scenario is always re-read through the core loader, which stays the only
// judge of what a file means.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/io/scenario.h"

namespace caldem::widgets {

// A key path into the document: map keys and sequence indices,
// e.g. {"contacts", 0, "friction"}.
using YamlKey = std::variant<std::string, int>;
using YamlPath = std::vector<YamlKey>;
std::string path_text(const YamlPath& path);  // "contacts[0].friction"

class ScenarioDocument {
 public:
  // The built-in default scenario, not yet saved anywhere.
  ScenarioDocument();

  // Validates with the core loader first: throws ScenarioError (file, line,
  // key) and leaves nothing half-read.
  static ScenarioDocument open(const std::string& file);
  static ScenarioDocument from_text(const std::string& text, const std::string& label, const std::string& base_dir);

  const std::string& file() const { return file_; }  // empty until saved
  bool modified() const { return modified_; }
  std::string text() const;  // the document as it would be saved
  void save_as(const std::string& file);  // atomically; throws naming the path

  // Re-reads the document through the core loader (ScenarioError on a bad value).
  Scenario resolve() const;

  const YAML::Node& root() const { return root_; }
  bool has(const YamlPath& path) const;
  std::string scalar(const YamlPath& path, const std::string& fallback = "") const;
  // Sets a scalar, creating the maps on the way when they are missing.
  void set_scalar(const YamlPath& path, const std::string& text);
  void remove(const YamlPath& path);
  // Replaces (or creates) a node, e.g. a motion stage map.
  void set_node(const YamlPath& path, const YAML::Node& node);
  size_t sequence_size(const YamlPath& path) const;

 private:
  YAML::Node root_;
  std::string file_;
  std::string label_ = "untitled.yaml";
  std::string base_dir_ = ".";
  bool modified_ = false;

  YAML::Node walk(const YamlPath& path, bool create);
};

}  // namespace caldem::widgets
