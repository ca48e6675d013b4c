// Edits of a YAML file's text that touch only the bytes of the edited node, so
// that the rest of the file (comments, blank lines, the flow or block style and
// the spelling of every other value) stays as the user wrote it. The nodes are
// found by the positions yaml-cpp records when it parses (Node::Mark); a node
// ends where its scalar, its flow bracket or its block's last child ends.
// Handled: plain and quoted scalars, flow and block maps and sequences.
// Anything else (block scalars, anchors, multi-line plain scalars, a key on
// the line of a "- ") returns nullopt, and the caller writes the tree out
// instead; the caller also checks that the result parses to the tree it
// expects (ScenarioDocument::commit), so a splice is never trusted blindly.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace caldem::widgets {

// A key path into a document: map keys and sequence indices,
// e.g. {"contacts", 0, "friction"}.
using YamlKey = std::variant<std::string, int>;
using YamlPath = std::vector<YamlKey>;
std::string path_text(const YamlPath& path);  // "contacts[0].friction"

namespace yaml_splice {

// `text` with the node at `path` of `root` (parsed from `text`) set to `value`:
// replaced when it is there, added to its map when the key is missing (with
// the maps on the way), appended when the path ends one past a sequence.
std::optional<std::string> set_value(const std::string& text, const YAML::Node& root, const YamlPath& path,
                                     const YAML::Node& value);

// `text` without the map entry or sequence item at `path` (unchanged when it is not there).
std::optional<std::string> remove(const std::string& text, const YAML::Node& root, const YamlPath& path);

// Same content: types, scalars' text, map entries in order, items; styles,
// tags and positions aside.
bool same(const YAML::Node& a, const YAML::Node& b);

}  // namespace yaml_splice
}  // namespace caldem::widgets
