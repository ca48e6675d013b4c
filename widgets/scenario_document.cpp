#include "widgets/scenario_document.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"

namespace caldem::widgets {

namespace fs = std::filesystem;

std::string path_text(const YamlPath& path) {
  std::string out;
  for (const YamlKey& k : path) {
    if (const auto* key = std::get_if<std::string>(&k)) out += (out.empty() ? "" : ".") + *key;
    else out += "[" + std::to_string(std::get<int>(k)) + "]";
  }
  return out;
}

ScenarioDocument::ScenarioDocument() : root_(YAML::Load(default_scenario_text())) {}

ScenarioDocument ScenarioDocument::open(const std::string& file) {
  load_scenario_file(file);  // the loader's verdict first: a bad file changes nothing
  ScenarioDocument doc;
  doc.root_ = YAML::LoadFile(file);
  doc.file_ = file;
  doc.label_ = file;
  doc.base_dir_ = fs::path(file).has_parent_path() ? fs::path(file).parent_path().string() : ".";
  return doc;
}

ScenarioDocument ScenarioDocument::from_text(const std::string& text, const std::string& label,
                                             const std::string& base_dir) {
  load_scenario_text(text, label, base_dir);
  ScenarioDocument doc;
  doc.root_ = YAML::Load(text);
  doc.label_ = label;
  doc.base_dir_ = base_dir;
  return doc;
}

std::string ScenarioDocument::text() const {
  YAML::Emitter out;
  out << root_;
  return std::string(out.c_str()) + "\n";
}

void ScenarioDocument::save_as(const std::string& file) {
  write_file_atomically(file, text());
  file_ = file;
  label_ = file;
  base_dir_ = fs::path(file).has_parent_path() ? fs::path(file).parent_path().string() : ".";
  modified_ = false;
}

Scenario ScenarioDocument::resolve() const { return load_scenario_text(text(), label_, base_dir_); }

YAML::Node ScenarioDocument::walk(const YamlPath& path, bool create) {
  // yaml-cpp nodes are handles: reassigning a local Node rebinds it (reset),
  // while operator= on a subscript writes into the document.
  YAML::Node node;
  node.reset(root_);
  for (const YamlKey& k : path) {
    YAML::Node next;
    if (const auto* key = std::get_if<std::string>(&k)) {
      if (!create && (!node.IsMap() || !node[*key])) return YAML::Node(YAML::NodeType::Undefined);
      next.reset(node[*key]);
    } else {
      const int i = std::get<int>(k);
      if (!node.IsSequence() || i < 0 || static_cast<size_t>(i) >= node.size())
        return YAML::Node(YAML::NodeType::Undefined);
      next.reset(node[i]);
    }
    node.reset(next);
  }
  return node;
}

bool ScenarioDocument::has(const YamlPath& path) const {
  const YAML::Node n = const_cast<ScenarioDocument*>(this)->walk(path, false);
  return n.IsDefined() && !n.IsNull();
}

std::string ScenarioDocument::scalar(const YamlPath& path, const std::string& fallback) const {
  const YAML::Node n = const_cast<ScenarioDocument*>(this)->walk(path, false);
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : fallback;
}

size_t ScenarioDocument::sequence_size(const YamlPath& path) const {
  const YAML::Node n = const_cast<ScenarioDocument*>(this)->walk(path, false);
  return n.IsDefined() && n.IsSequence() ? n.size() : 0;
}

void ScenarioDocument::set_scalar(const YamlPath& path, const std::string& text) {
  if (scalar(path, "\x01") == text) return;  // unchanged: the document stays as it was
  YAML::Node n = walk(path, true);
  if (!n.IsDefined()) throw std::runtime_error("no such key in the scenario: " + path_text(path));
  n = text;
  modified_ = true;
}

void ScenarioDocument::set_node(const YamlPath& path, const YAML::Node& node) {
  // One past the end of a sequence (or of a missing one) appends.
  if (!path.empty() && std::holds_alternative<int>(path.back())) {
    const YamlPath parent(path.begin(), path.end() - 1);
    YAML::Node seq = walk(parent, true);
    if (seq.IsDefined() && (seq.IsNull() || seq.IsSequence()) &&
        static_cast<size_t>(std::get<int>(path.back())) == (seq.IsSequence() ? seq.size() : 0)) {
      seq.push_back(node);
      modified_ = true;
      return;
    }
  }
  YAML::Node n = walk(path, true);
  if (!n.IsDefined()) throw std::runtime_error("no such key in the scenario: " + path_text(path));
  n = node;
  modified_ = true;
}

void ScenarioDocument::remove(const YamlPath& path) {
  if (path.empty() || !has(path)) return;
  YamlPath parent(path.begin(), path.end() - 1);
  YAML::Node p = walk(parent, false);
  if (const auto* key = std::get_if<std::string>(&path.back())) p.remove(*key);
  else p.remove(std::get<int>(path.back()));
  modified_ = true;
}

}  // namespace caldem::widgets
