#include "scenario_parameters.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include "building_settings.hpp"
#include "robots/robot_config.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

// A reference to the field a parameter sets. The writer reads through the same accessor; it
// never modifies the scenario it is given.
template <class T>
using Field = T& (*)(Scenario&);

template <class T>
T& field(const Scenario& s, Field<T> f) {
  return f(const_cast<Scenario&>(s));
}

Parameter number(std::string element, std::string attribute, NumberRange range, Field<double> f) {
  return {std::move(element), std::move(attribute),
          [f, range](Scenario& s, std::string_view text, const SetContext&) { f(s) = parse_number(text, range); },
          [f](const Scenario& s) -> std::optional<std::string> { return format_number(field(s, f)); }};
}

template <class T>
Parameter integer(std::string element, std::string attribute, std::int64_t lo, std::int64_t hi, Field<T> f) {
  return {std::move(element), std::move(attribute),
          [f, lo, hi](Scenario& s, std::string_view text, const SetContext&) {
            f(s) = static_cast<T>(parse_integer(text, lo, hi));
          },
          [f](const Scenario& s) -> std::optional<std::string> { return std::to_string(field(s, f)); }};
}

// Video frames are encoded as H.264, which wants even sizes.
Parameter even_size(std::string element, std::string attribute, Field<int> f) {
  return {std::move(element), std::move(attribute),
          [f](Scenario& s, std::string_view text, const SetContext&) {
            const std::int64_t v = parse_integer(text, 16, 4096);
            if (v % 2 != 0) throw std::invalid_argument("expected an even integer in [16, 4096], got '" + std::string(text) + "'");
            f(s) = static_cast<int>(v);
          },
          [f](const Scenario& s) -> std::optional<std::string> { return std::to_string(field(s, f)); }};
}

Parameter boolean(std::string element, std::string attribute, Field<bool> f) {
  return {std::move(element), std::move(attribute),
          [f](Scenario& s, std::string_view text, const SetContext&) { f(s) = parse_bool(text); },
          [f](const Scenario& s) -> std::optional<std::string> { return format_bool(field(s, f)); }};
}

Parameter index_list(std::string element, std::string attribute, int count, std::string what,
                     Field<std::vector<int>> f) {
  return {std::move(element), std::move(attribute),
          [f, count, what](Scenario& s, std::string_view text, const SetContext&) {
            f(s) = parse_index_list(text, count, what);
          },
          [f](const Scenario& s) -> std::optional<std::string> { return format_index_list(field(s, f)); }};
}

template <class Enum>
Parameter choice(std::string element, std::string attribute, std::vector<std::string_view> names,
                 std::vector<Enum> values, Field<Enum> f) {
  return {std::move(element), std::move(attribute),
          [f, names, values](Scenario& s, std::string_view text, const SetContext&) {
            f(s) = values[parse_choice(text, names)];
          },
          [f, names, values](const Scenario& s) -> std::optional<std::string> {
            const auto it = std::find(values.begin(), values.end(), field(s, f));
            return std::string(names[static_cast<std::size_t>(it - values.begin())]);
          }};
}

// A world file: resolved against the scenario's folder, and it must exist.
Parameter world_file(std::string attribute, WorldFormat format) {
  return {"world", std::move(attribute),
          [format](Scenario& s, std::string_view text, const SetContext& ctx) {
            if (text.empty()) throw std::invalid_argument("expected a file path, got ''");
            const std::filesystem::path p = existing_file(ctx.base_dir / std::filesystem::path(text));
            s.world_format = format;
            s.world_file = p;
          },
          [format](const Scenario& s) -> std::optional<std::string> {
            if (s.world_format != format || s.world_file.empty()) return std::nullopt;
            return s.world_file.string();
          }};
}

// world.generate.<attribute>: setting any of them makes the world a generated building.
Parameter building_setting(const BuildingSetting& b) {
  return {"world.generate", b.attribute,
          [set = b.set](Scenario& s, std::string_view text, const SetContext&) {
            set(s.building, text);
            s.world_format = WorldFormat::generated;
          },
          [get = b.get](const Scenario& s) -> std::optional<std::string> {
            if (s.world_format != WorldFormat::generated) return std::nullopt;
            return get(s.building);
          }};
}

// A start coordinate: given alone, the others come from the world's default start. The writer
// gives the whole pose once an episode resolved it.
Parameter start_coordinate(std::string attribute, std::optional<double> StartSettings::*given,
                           double robots::Pose2D::*resolved) {
  return {"start", std::move(attribute),
          [given](Scenario& s, std::string_view text, const SetContext&) {
            const double value = parse_number(text, NumberRange::any());
            StartSettings& st = s.start_settings;
            if (s.start) {  // a whole pose given before: this coordinate replaces its own
              st.x = s.start->x, st.y = s.start->y, st.theta = s.start->theta;
              s.start.reset();
            }
            st.*given = value;
            if (st.x && st.y && st.theta) {  // the whole pose
              s.start = robots::Pose2D{*st.x, *st.y, *st.theta};
              st.x.reset(), st.y.reset(), st.theta.reset();
            }
          },
          [given, resolved](const Scenario& s) -> std::optional<std::string> {
            if (s.start) return format_number((*s.start).*resolved);
            const std::optional<double>& v = s.start_settings.*given;
            if (!v) return std::nullopt;
            return format_number(*v);
          }};
}

bool is_name(std::string_view text, bool allow_dots) {
  if (text.empty()) return false;
  return std::all_of(text.begin(), text.end(), [&](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || (allow_dots && c == '.');
  });
}

std::vector<Parameter> make_parameters() {
  using robots::LoopMode;
  std::vector<Parameter> p;
  p.push_back({"scenario", "name",
               [](Scenario& s, std::string_view text, const SetContext&) {
                 if (!is_name(text, true)) {
                   throw std::invalid_argument("expected a name of letters, digits, '.', '_' or '-', got '" +
                                               std::string(text) + "'");
                 }
                 s.name = text;
               },
               [](const Scenario& s) -> std::optional<std::string> { return s.name; }});

  p.push_back(world_file("mjcf", WorldFormat::mjcf));
  p.push_back(world_file("map", WorldFormat::map_yaml));
  for (const BuildingSetting& b : building_settings()) p.push_back(building_setting(b));

  p.push_back(start_coordinate("x", &StartSettings::x, &robots::Pose2D::x));
  p.push_back(start_coordinate("y", &StartSettings::y, &robots::Pose2D::y));
  p.push_back(start_coordinate("theta", &StartSettings::theta, &robots::Pose2D::theta));
  p.push_back(boolean("start", "random", [](Scenario& s) -> bool& { return s.start_settings.random; }));
  p.push_back(number("start", "clearance_m", NumberRange::closed(0, 100),
                     [](Scenario& s) -> double& { return s.start_settings.clearance_m; }));

  p.push_back(boolean("robot.sonar", "enabled", [](Scenario& s) -> bool& { return s.robot.sonar.enabled; }));
  p.push_back(integer<int>("robot.sonar", "rays_per_cone", 1, 64,
                           [](Scenario& s) -> int& { return s.robot.sonar.rays_per_cone; }));
  p.push_back(number("robot.sonar", "cone_aperture_deg", NumberRange::open(0, 180),
                     [](Scenario& s) -> double& { return s.robot.sonar.cone_aperture_deg; }));
  p.push_back(number("robot.sonar", "min_range_m", NumberRange::at_least(0),
                     [](Scenario& s) -> double& { return s.robot.sonar.min_range; }));
  p.push_back(number("robot.sonar", "max_range_m", NumberRange::above(0),
                     [](Scenario& s) -> double& { return s.robot.sonar.max_range; }));
  p.push_back(integer<cranium::TimeMs>("robot.sonar", "period_ms", 1, 60000,
                                       [](Scenario& s) -> cranium::TimeMs& { return s.robot.sonar.period_ms; }));
  p.push_back(boolean("robot.sonar", "specular_loss", [](Scenario& s) -> bool& { return s.robot.sonar.specular_loss; }));
  p.push_back(number("robot.sonar", "max_incidence_deg", NumberRange::left_open(0, 90),
                     [](Scenario& s) -> double& { return s.robot.sonar.max_incidence_deg; }));
  p.push_back(number("robot.bumper", "press_threshold_n", NumberRange::above(0),
                     [](Scenario& s) -> double& { return s.robot.bumper.press_threshold_n; }));
  p.push_back(number("robot.motor", "max_speed_mps", NumberRange::above(0),
                     [](Scenario& s) -> double& { return s.robot.motor.max_speed; }));
  p.push_back(number("robot.motor", "max_turn_rate_radps", NumberRange::above(0),
                     [](Scenario& s) -> double& { return s.robot.motor.max_turn_rate; }));

  p.push_back(number("noise.sonar", "range_sd_m", NumberRange::at_least(0),
                     [](Scenario& s) -> double& { return s.noise.sonar.range_sd_m; }));
  p.push_back(number("noise.sonar", "bias_m", NumberRange::any(),
                     [](Scenario& s) -> double& { return s.noise.sonar.bias_m; }));
  p.push_back(number("noise.sonar", "dropout_probability", NumberRange::closed(0, 1),
                     [](Scenario& s) -> double& { return s.noise.sonar.dropout_probability; }));
  p.push_back(number("noise.sonar", "spurious_max_range_probability", NumberRange::closed(0, 1),
                     [](Scenario& s) -> double& { return s.noise.sonar.spurious_max_range_probability; }));
  p.push_back(index_list("noise.sonar", "dead", robots::sonar_count, "transducer",
                         [](Scenario& s) -> std::vector<int>& { return s.noise.sonar.dead; }));
  p.push_back(index_list("noise.sonar", "stuck", robots::sonar_count, "transducer",
                         [](Scenario& s) -> std::vector<int>& { return s.noise.sonar.stuck; }));
  p.push_back(index_list("noise.bumper", "dead_panels", robots::bumper_panel_count, "bumper panel",
                         [](Scenario& s) -> std::vector<int>& { return s.noise.bumper.dead_panels; }));
  // A wheel's scale error is a fraction of its radius, and slip a fraction of its turn: past 1
  // the believed pose runs off without bound (1e15 overflowed the robot's map).
  p.push_back(number("noise.odometry", "left_scale_error", NumberRange::open(-1, 1),
                     [](Scenario& s) -> double& { return s.noise.odometry.left_scale_error; }));
  p.push_back(number("noise.odometry", "right_scale_error", NumberRange::open(-1, 1),
                     [](Scenario& s) -> double& { return s.noise.odometry.right_scale_error; }));
  p.push_back(number("noise.odometry", "slip_sd_per_sqrt_rad", NumberRange::closed(0, 1),
                     [](Scenario& s) -> double& { return s.noise.odometry.slip_sd_per_sqrt_rad; }));

  p.push_back({"model", "name",
               [](Scenario& s, std::string_view given, const SetContext& ctx) {
                 // a model named by its file (python:FILE:CLASS): the file as this scenario means it
                 const std::string text = ctx.models.rebased(given, ctx.base_dir.string());
                 if (!ctx.models.find(text)) {
                   std::string known;
                   for (const cera::ModelInfo* m : ctx.models.list()) known += (known.empty() ? "" : ", ") + m->name;
                   throw std::invalid_argument("unknown cognitive model '" + std::string(text) + "' (known: " + known + ")");
                 }
                 s.model = text;
               },
               [](const Scenario& s) -> std::optional<std::string> { return s.model; }});
  p.push_back(integer<cranium::TimeMs>("model", "period_ms", 1, 3600000,
                                       [](Scenario& s) -> cranium::TimeMs& { return s.model_period_ms; }));

  p.push_back(integer<int>("cranium", "workers", 0, 64, [](Scenario& s) -> int& { return s.workers; }));

  p.push_back(number("run", "duration_s", NumberRange::left_open(0, 1e7),
                     [](Scenario& s) -> double& { return s.duration_s; }));
  p.push_back(choice<LoopMode>("run", "mode", {"lockstep", "fast", "realtime"},
                               {LoopMode::lockstep, LoopMode::fast, LoopMode::realtime},
                               [](Scenario& s) -> LoopMode& { return s.mode; }));
  p.push_back({"run", "seed",
               [](Scenario& s, std::string_view text, const SetContext&) { s.seed = parse_unsigned(text); },
               [](const Scenario& s) -> std::optional<std::string> { return std::to_string(s.seed); }});
  p.push_back(integer<cranium::TimeMs>("run", "cycle_period_ms", 1, 10000,
                                       [](Scenario& s) -> cranium::TimeMs& { return s.cycle_period_ms; }));
  p.push_back(number("run", "realtime_factor", NumberRange::left_open(0, 1000),
                     [](Scenario& s) -> double& { return s.realtime_factor; }));

  p.push_back(integer<cranium::TimeMs>("run", "watchdog_ms", 0, 3600000,
                                       [](Scenario& s) -> cranium::TimeMs& { return s.watchdog_ms; }));

  p.push_back(boolean("video", "enabled", [](Scenario& s) -> bool& { return s.video.enabled; }));
  p.push_back(even_size("video", "width", [](Scenario& s) -> int& { return s.video.width; }));
  p.push_back(even_size("video", "height", [](Scenario& s) -> int& { return s.video.height; }));
  p.push_back(number("video", "fps", NumberRange::left_open(0, 240), [](Scenario& s) -> double& { return s.video.fps; }));

  p.push_back(choice<TraceLevel>("trace", "level", {"none", "commands", "standard", "full"},
                                 {TraceLevel::none, TraceLevel::commands, TraceLevel::standard, TraceLevel::full},
                                 [](Scenario& s) -> TraceLevel& { return s.trace; }));
  p.push_back(choice<TraceFormat>("trace", "format", {"jsonl.zst", "jsonl"}, {TraceFormat::jsonl_zst, TraceFormat::jsonl},
                                  [](Scenario& s) -> TraceFormat& { return s.trace_format; }));
  return p;
}

}  // namespace

const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> table = make_parameters();
  return table;
}

const Parameter* find_parameter(std::string_view path) {
  for (const Parameter& p : parameters()) {
    if (p.path() == path) return &p;
  }
  return nullptr;
}

const std::vector<std::string>& element_paths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> out;
    const auto add = [&](const std::string& path) {
      if (path == kRootElement || std::find(out.begin(), out.end(), path) != out.end()) return;
      // parents first: "robot" before "robot.sonar"
      for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', dot + 1)) {
        const std::string parent = path.substr(0, dot);
        if (std::find(out.begin(), out.end(), parent) == out.end()) out.push_back(parent);
      }
      out.push_back(path);
    };
    for (const Parameter& p : parameters()) {
      add(p.element);
      if (p.element == "model") add(std::string(kModelParamsElement));
    }
    return out;
  }();
  return paths;
}

std::vector<std::string> child_elements(std::string_view element) {
  std::vector<std::string> out;
  for (const std::string& path : element_paths()) {
    const std::size_t dot = path.rfind('.');
    const std::string_view parent = dot == std::string::npos ? std::string_view() : std::string_view(path).substr(0, dot);
    if (parent == element) out.push_back(dot == std::string::npos ? path : path.substr(dot + 1));
  }
  return out;
}

std::vector<std::string> attributes_of(std::string_view element) {
  std::vector<std::string> out;
  for (const Parameter& p : parameters()) {
    if (p.element == element) out.push_back(p.attribute);
  }
  return out;
}

std::string name_from_file(std::string_view stem) {
  if (is_name(stem, true)) return std::string(stem);
  std::string name;
  for (const char c : stem) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    if (plain) {
      name += c;
    } else if (name.empty() || name.back() != '_') {
      name += '_';
    }
  }
  std::uint32_t hash = 2166136261u;  // FNV-1a of the file name as given
  for (const char c : stem) hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", hash);
  return (name.empty() ? std::string("scenario") : name) + "-" + hex;
}

void set_model_param(Scenario& s, std::string_view name, std::string_view text) {
  if (!is_name(name, false)) {
    throw std::invalid_argument("expected a parameter name of letters, digits, '_' or '-', got '" +
                                std::string(name) + "'");
  }
  s.model_params[std::string(name)] = parse_number(text, NumberRange::any());
}

}  // namespace experiments::detail
