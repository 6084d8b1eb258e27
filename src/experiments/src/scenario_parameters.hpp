#pragma once
// The scenario schema as one table: every parameter's element, attribute, how it is read from
// text and written back. The reader, the writer and set_parameter all use it, so a setting
// added here is at once readable, overridable by path and written to the resolved scenario.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/scenario.hpp"

namespace experiments::detail {

struct SetContext {
  std::filesystem::path base_dir;      // relative paths resolve against it
  const cera::ModelRegistry& models;
};

struct Parameter {
  std::string element;                 // element path: "run", "noise.sonar"; "scenario": the root
  std::string attribute;
  // Reads the value from text; throws std::invalid_argument saying what was expected.
  std::function<void(Scenario&, std::string_view, const SetContext&)> set;
  // The value as text; nothing when the attribute is not written (an unset start, the world
  // attribute not in use).
  std::function<std::optional<std::string>(const Scenario&)> get;

  // "run.duration_s"; the root's attributes are "scenario.<attribute>".
  std::string path() const { return element + "." + attribute; }
};

inline constexpr std::string_view kRootElement = "scenario";
// Holds the model's own parameters: any attribute, each a number.
inline constexpr std::string_view kModelParamsElement = "model.params";

const std::vector<Parameter>& parameters();  // in the order the writer emits them
const Parameter* find_parameter(std::string_view path);

// Every element path, parents before children, in file order ("world", ..., "robot",
// "robot.sonar", ..., "model.params", ...). The root is not listed.
const std::vector<std::string>& element_paths();
// The children (last path component) of an element path ("" for the root).
std::vector<std::string> child_elements(std::string_view element);
// The attributes an element accepts, in order.
std::vector<std::string> attributes_of(std::string_view element);

// A scenario name (letters, digits, '.', '_', '-') from a file name: each run of other characters
// (spaces, non-ASCII letters) becomes '_', and then a short hash of the whole file name follows
// ("my run.xml" -> "my_run-9c1185a5"), so that files whose names differ only there do not share
// a results folder.
std::string name_from_file(std::string_view stem);

// Sets one of the model's own parameters ("model.params.<name>").
void set_model_param(Scenario& s, std::string_view name, std::string_view text);

}  // namespace experiments::detail
