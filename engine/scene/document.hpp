#pragma once
// A scene file read and validated against the schema: a tree of elements whose
// attribute values are already converted to SI, each remembering the file and
// line it came from, so that errors found later (compile phase) still point at
// the input.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.hpp"
#include "scene/schema.hpp"

namespace quakerail::scene {

struct AttributeValue {
  std::string name;
  std::string text;   ///< as written (or the default)
  double number = 0;  ///< SI value for Quantity/Integer/Boolean
  bool is_default = false;
  SourceLocation where;
};

class Node {
 public:
  const std::string& name() const { return name_; }
  const SourceLocation& where() const { return where_; }
  const ElementSpec& spec() const { return *spec_; }

  /// Value accessors (the schema guarantees presence of required/defaulted values).
  bool has(std::string_view attribute) const;  ///< given in the file or by default
  bool given(std::string_view attribute) const;  ///< written in the file (not a default)
  double number(std::string_view attribute) const;
  int integer(std::string_view attribute) const;
  bool boolean(std::string_view attribute) const;
  const std::string& text(std::string_view attribute) const;
  /// Path attribute resolved against the directory of the file that wrote it.
  std::string path(std::string_view attribute) const;
  const AttributeValue& attribute(std::string_view attribute) const;
  /// Location of an attribute (falls back to the element's).
  SourceLocation where(std::string_view attribute) const;
  /// An InputError at this attribute: "file:line: error: <element> attribute 'x': message".
  InputError error(std::string_view attribute, const std::string& message) const;
  InputError error(const std::string& message) const;

  const Node* child(std::string_view element) const;  ///< first child of that name, or null
  std::vector<const Node*> children(std::string_view element) const;
  const std::vector<Node>& all_children() const { return children_; }

 private:
  friend class DocumentBuilder;
  std::string name_;
  SourceLocation where_;
  const ElementSpec* spec_ = nullptr;
  std::vector<AttributeValue> attributes_;
  std::vector<Node> children_;
};

/// An element with every attribute at its default, for optional elements a
/// scene leaves out (the schema stays the one place defaults live).
Node default_node(std::string_view element);

/// One override from the command line: PATH=VALUE.
struct Override {
  std::string path;
  std::string value;
};
/// Parses "PATH=VALUE"; throws InputError.
Override parse_override(std::string_view text);
/// Splits an override path at the dots outside selectors
/// ("car[2].bogie.kz" → car[2], bogie, kz). A valid path has at least two
/// parts (an element and its attribute); the caller reports where it came from.
std::vector<std::string> split_override_path(std::string_view path);

/// Reads, includes, applies overrides, validates and converts to SI.
/// Throws InputError for any problem in the input.
Node read_scene(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from text in memory (`name` stands for the file in messages;
/// includes are resolved relative to `base_directory`).
Node read_scene_text(const std::string& xml, const std::string& name,
                     const std::vector<Override>& overrides = {},
                     const std::string& base_directory = ".");

/// Reads and validates a file of another format declared like the scene schema
/// (e.g. a study file): same includes, units, ranges and file:line errors; no
/// overrides. `what` names the file in "not found" messages.
Node read_document(const std::string& path, const std::vector<ElementSpec>& elements, std::string_view root,
                   const std::string& what);

}  // namespace quakerail::scene
