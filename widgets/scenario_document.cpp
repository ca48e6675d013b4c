#include "widgets/scenario_document.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"

namespace caldem::widgets {

namespace fs = std::filesystem;

namespace {

// The node at `path` below `root`; with `create`, maps on the way are made.
// yaml-cpp nodes are handles: reassigning a local Node rebinds it (reset),
// while operator= on a subscript writes into the document.
YAML::Node walk(const YAML::Node& root, const YamlPath& path, bool create) {
  YAML::Node node;
  node.reset(root);
  for (const YamlKey& k : path) {
    YAML::Node next;
    if (const auto* key = std::get_if<std::string>(&k)) {
      const bool there = node.IsMap() && node[*key];
      if (!there && !create) return YAML::Node(YAML::NodeType::Undefined);
      if (!there && !(node.IsMap() || node.IsNull())) return YAML::Node(YAML::NodeType::Undefined);
      if (!there) node[*key] = YAML::Node(YAML::NodeType::Null);  // a null node becomes a map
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

std::string file_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

ScenarioDocument::ScenarioDocument() : root_(YAML::Load(default_scenario_text())), text_(default_scenario_text()) {}

ScenarioDocument ScenarioDocument::open(const std::string& file) {
  load_scenario_file(file);  // the loader's verdict first: a bad file changes nothing
  ScenarioDocument doc;
  doc.text_ = file_text(file);
  doc.root_.reset(YAML::Load(doc.text_));
  doc.file_ = file;
  doc.label_ = file;
  doc.base_dir_ = fs::path(file).has_parent_path() ? fs::path(file).parent_path().string() : ".";
  return doc;
}

ScenarioDocument ScenarioDocument::from_text(const std::string& text, const std::string& label,
                                             const std::string& base_dir) {
  load_scenario_text(text, label, base_dir);
  ScenarioDocument doc;
  doc.text_ = text;
  doc.root_.reset(YAML::Load(text));
  doc.label_ = label;
  doc.base_dir_ = base_dir;
  return doc;
}

void ScenarioDocument::save_as(const std::string& file) {
  write_file_atomically(file, text_);
  file_ = file;
  label_ = file;
  base_dir_ = fs::path(file).has_parent_path() ? fs::path(file).parent_path().string() : ".";
  modified_ = false;
}

Scenario ScenarioDocument::resolve() const { return load_scenario_text(text_, label_, base_dir_); }

bool ScenarioDocument::has(const YamlPath& path) const {
  const YAML::Node n = walk(root_, path, false);
  return n.IsDefined() && !n.IsNull();
}

std::string ScenarioDocument::scalar(const YamlPath& path, const std::string& fallback) const {
  const YAML::Node n = walk(root_, path, false);
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : fallback;
}

size_t ScenarioDocument::sequence_size(const YamlPath& path) const {
  const YAML::Node n = walk(root_, path, false);
  return n.IsDefined() && n.IsSequence() ? n.size() : 0;
}

void ScenarioDocument::commit(const YAML::Node& expected, const std::optional<std::string>& spliced) {
  modified_ = true;
  if (spliced) {
    try {
      const YAML::Node parsed = YAML::Load(*spliced);
      if (yaml_splice::same(parsed, expected)) {
        text_ = *spliced;
        root_.reset(parsed);
        return;
      }
    } catch (const YAML::Exception&) {
      // a splice that does not parse: written out whole below
    }
  }
  ++rewrites_;
  YAML::Emitter out;
  out << expected;
  text_ = std::string(out.c_str()) + "\n";
  root_.reset(YAML::Load(text_));
}

void ScenarioDocument::replace_text(const std::string& text) {
  root_.reset(YAML::Load(text));
  text_ = text;
  modified_ = true;
}

void ScenarioDocument::set_scalar(const YamlPath& path, const std::string& text) {
  if (scalar(path, "\x01") == text) return;  // unchanged: the document stays as it was
  YAML::Node expected = YAML::Clone(root_);
  YAML::Node n = walk(expected, path, true);
  if (!n.IsDefined()) throw std::runtime_error("no such key in the scenario: " + path_text(path));
  n = text;
  commit(expected, yaml_splice::set_value(text_, root_, path, YAML::Node(text)));
}

void ScenarioDocument::set_node(const YamlPath& path, const YAML::Node& node) {
  YAML::Node expected = YAML::Clone(root_);
  bool appended = false;
  // One past the end of a sequence (or of a missing one) appends.
  if (!path.empty() && std::holds_alternative<int>(path.back())) {
    const YamlPath parent(path.begin(), path.end() - 1);
    YAML::Node seq = walk(expected, parent, true);
    if (seq.IsDefined() && (seq.IsNull() || seq.IsSequence()) &&
        static_cast<size_t>(std::get<int>(path.back())) == (seq.IsSequence() ? seq.size() : 0)) {
      seq.push_back(YAML::Clone(node));
      appended = true;
    }
  }
  if (!appended) {
    YAML::Node n = walk(expected, path, true);
    if (!n.IsDefined()) throw std::runtime_error("no such key in the scenario: " + path_text(path));
    n = YAML::Clone(node);
  }
  commit(expected, yaml_splice::set_value(text_, root_, path, node));
}

void ScenarioDocument::remove(const YamlPath& path) {
  if (path.empty() || !walk(root_, path, false).IsDefined()) return;
  YAML::Node expected = YAML::Clone(root_);
  YamlPath parent(path.begin(), path.end() - 1);
  YAML::Node p = walk(expected, parent, false);
  if (const auto* key = std::get_if<std::string>(&path.back())) p.remove(*key);
  else p.remove(std::get<int>(path.back()));
  commit(expected, yaml_splice::remove(text_, root_, path));
}

}  // namespace caldem::widgets
