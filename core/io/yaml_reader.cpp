#include "core/io/yaml_reader.h"

#include <cctype>
#include <fstream>
#include <sstream>

namespace caldem {

namespace {
std::string located(const std::string& file, int line, int column, const std::string& key,
                    const std::string& message) {
  std::ostringstream s;
  s << file << ':' << line << ':' << column << ": ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}
}  // namespace

ScenarioError::ScenarioError(const std::string& f, int l, int c, const std::string& k,
                             const std::string& m)
    : std::runtime_error(located(f, l, c, k, m)), file(f), key(k), message(m), line(l), column(c) {}

YamlField::YamlField(YAML::Node node, std::string path, std::string file)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {}

YamlField YamlField::load_string(const std::string& text, const std::string& file_label) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw ScenarioError(file_label, 1, 1, "", "a scenario must be a YAML map of keys");
    return YamlField(root, "", file_label);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file_label, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax: " + e.msg);
  }
}

YamlField YamlField::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file, 0, 0, "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return load_string(buffer.str(), file);
}

std::string YamlField::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlField::fail(const std::string& message) const {
  const YAML::Mark m = node_.Mark();
  const int line = m.line >= 0 ? m.line + 1 : 0;
  const int column = m.column >= 0 ? m.column + 1 : 0;
  throw ScenarioError(file_, line, column, path_, message);
}

bool YamlField::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

std::optional<YamlField> YamlField::find(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map of keys");
  // Look the key up among the entries so that the child keeps its mark.
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.as<std::string>() == key) {
      if (it->second.IsNull()) fail("'" + key + "' has no value");
      return YamlField(it->second, child_path(key), file_);
    }
  return std::nullopt;
}

YamlField YamlField::at(const std::string& key) const {
  auto f = find(key);
  if (!f) fail("missing required key '" + key + "'");
  return *f;
}

std::vector<YamlField> YamlField::items() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<YamlField> out;
  for (size_t k = 0; k < node_.size(); ++k)
    out.emplace_back(node_[k], path_ + "[" + std::to_string(k) + "]", file_);
  return out;
}

std::vector<std::pair<std::string, YamlField>> YamlField::entries() const {
  if (!node_.IsMap()) fail("expected a map of keys");
  std::vector<std::pair<std::string, YamlField>> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    out.emplace_back(key, YamlField(it->second, child_path(key), file_));
  }
  return out;
}

void YamlField::allow_only(std::initializer_list<const char*> keys) const {
  allow_only(std::vector<std::string>(keys.begin(), keys.end()));
}

void YamlField::allow_only(const std::vector<std::string>& keys) const {
  if (!node_.IsMap()) fail("expected a map of keys");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool known = false;
    for (const std::string& k : keys) known = known || key == k;
    if (!known) {
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      YamlField(it->first, child_path(key), file_).fail("unknown key '" + key + "' (known here: " + list + ")");
    }
  }
}

std::string YamlField::text() const {
  if (!node_.IsScalar()) fail("expected a single value");
  return node_.Scalar();
}

double YamlField::quantity(const Dimension& expected) const {
  try {
    return parse_value(text(), expected);
  } catch (const UnitError& e) {
    fail(e.what());
  }
}

double YamlField::quantity(const Dimension& expected, double min_exclusive) const {
  const double v = quantity(expected);
  if (!(v > min_exclusive)) {
    std::ostringstream s;
    s << "must be > " << min_exclusive << ", got " << text();
    fail(s.str());
  }
  return v;
}

int64_t YamlField::integer() const {
  const std::string t = text();
  size_t used = 0;
  int64_t v = 0;
  try {
    v = std::stoll(t, &used);
  } catch (const std::exception&) {
    fail("expected a whole number, got '" + t + "'");
  }
  if (used != t.size()) fail("expected a whole number, got '" + t + "'");
  return v;
}

bool YamlField::boolean() const {
  const std::string t = text();
  if (t == "true" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "no" || t == "off") return false;
  fail("expected true or false, got '" + t + "'");
}

double YamlField::quantity_or(const std::string& key, const Dimension& d, double fallback) const {
  auto f = find(key);
  return f ? f->quantity(d) : fallback;
}

double YamlField::unit_or(const std::string& key, const Dimension& d, double fallback) const {
  auto f = find(key);
  if (!f) return fallback;
  const std::string t = f->text();
  const bool bare_unit = !t.empty() && (std::isalpha(static_cast<unsigned char>(t[0])) || t[0] == '(');
  double v = 0.0;
  try {
    v = parse_value(bare_unit ? "1 " + t : t, d);
  } catch (const UnitError& e) {
    if (bare_unit) f->fail("'" + t + "' is not a unit of " + describe(d) + " (give one such as um, or a quantity such as 1 um)");
    f->fail(e.what());
  }
  if (!(v > 0.0)) f->fail("must be > 0, got " + t);
  return v;
}

int64_t YamlField::integer_or(const std::string& key, int64_t fallback) const {
  auto f = find(key);
  return f ? f->integer() : fallback;
}

std::string YamlField::text_or(const std::string& key, const std::string& fallback) const {
  auto f = find(key);
  return f ? f->text() : fallback;
}

}  // namespace caldem
