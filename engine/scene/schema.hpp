#pragma once
// The scene format, declared once. The reader validates against this table,
// `quakerail schema` prints it as docs/scene-format.md, and the tests check
// both against each other. Adding an attribute means adding one row here.
#include <string>
#include <string_view>
#include <vector>

#include "common/units.hpp"

namespace quakerail::scene {

enum class ValueType {
  Quantity,  ///< a number with a unit of the attribute's dimension ("300 km/h")
  Integer,   ///< a whole number
  Boolean,   ///< true | false
  String,    ///< free text or a name
  Path,      ///< a file path, relative to the file that names it
  Choice,    ///< one of a fixed set of words
};

struct AttributeSpec {
  std::string_view name;
  ValueType type = ValueType::Quantity;
  Dimension dimension{};          ///< for Quantity
  std::string_view default_value; ///< as written in a scene; empty: no default
  bool required = false;
  double minimum = -1e300;        ///< SI, inclusive
  double maximum = 1e300;         ///< SI, inclusive
  bool exclusive_minimum = false; ///< value must be > minimum
  std::string_view choices;       ///< for Choice: "a|b|c"
  std::string_view doc;
};

struct ChildSpec {
  std::string_view element;
  int min_count = 0;
  int max_count = 1;  ///< -1: any number
};

struct ElementSpec {
  std::string_view name;
  std::string_view doc;
  std::vector<AttributeSpec> attributes;
  std::vector<ChildSpec> children;
  const AttributeSpec* find_attribute(std::string_view name) const;
  const ChildSpec* find_child(std::string_view name) const;
};

/// The whole scene schema; the root element is "scene".
const std::vector<ElementSpec>& scene_schema();
const ElementSpec* find_element(std::string_view name);
/// The same lookup in another format declared the same way (study files).
const ElementSpec* find_element(const std::vector<ElementSpec>& elements, std::string_view name);
inline constexpr std::string_view kRootElement = "scene";
/// Any element may contain <include file="..."/>, replaced by the root element
/// of the named file (which must be an element allowed at that place).
inline constexpr std::string_view kIncludeElement = "include";

/// The format reference (Markdown), generated from the schema.
std::string schema_markdown();
/// One section per element (attributes table, children), as in schema_markdown.
std::string elements_markdown(const std::vector<ElementSpec>& elements);

}  // namespace quakerail::scene
