#include "scenario_lists.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiments/metrics.hpp"
#include "robots/robot_config.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

// --- attribute kinds, for either list -------------------------------------------------------

template <class Item>
ListAttribute<Item> number(std::string name, bool required, NumberRange range, double Item::*field) {
  return {std::move(name), required,
          [field, range](Item& item, std::string_view text) { item.*field = parse_number(text, range); },
          [field](const Item& item) -> std::optional<std::string> { return format_number(item.*field); }};
}

template <class Item>
ListAttribute<Item> optional_number(std::string name, NumberRange range, std::optional<double> Item::*field) {
  return {std::move(name), false,
          [field, range](Item& item, std::string_view text) { item.*field = parse_number(text, range); },
          [field](const Item& item) -> std::optional<std::string> {
            if (!(item.*field)) return std::nullopt;
            return format_number(*(item.*field));
          }};
}

template <class Item>
ListAttribute<Item> text(std::string name, bool required, std::string Item::*field) {
  return {std::move(name), required, [field](Item& item, std::string_view t) { item.*field = t; },
          [field](const Item& item) -> std::optional<std::string> {
            if ((item.*field).empty()) return std::nullopt;
            return item.*field;
          }};
}

// Seconds in the file, whole milliseconds inside (the clocks count milliseconds).
template <class Item>
ListAttribute<Item> milliseconds(std::string name, bool required, double scale, cranium::TimeMs Item::*field) {
  return {std::move(name), required,
          [field, scale](Item& item, std::string_view t) {
            const double ms = parse_number(t, NumberRange::closed(0, 1e10)) * scale;
            if (std::abs(ms - std::round(ms)) > 1e-6) {
              throw std::invalid_argument("expected a whole number of milliseconds, got '" + std::string(t) + "'");
            }
            item.*field = static_cast<cranium::TimeMs>(std::llround(ms));
          },
          [field, scale](const Item& item) -> std::optional<std::string> {
            return format_number(static_cast<double>(item.*field) / scale);
          }};
}

// --- events -----------------------------------------------------------------------------------

ListAttribute<ScriptedEvent> at_s() { return milliseconds<ScriptedEvent>("at_s", true, 1000.0, &ScriptedEvent::at_ms); }

ListAttribute<ScriptedEvent> index(int count, std::string what) {
  return {"index", true,
          [count, what](ScriptedEvent& e, std::string_view t) {
            try {
              e.index = static_cast<int>(parse_integer(t, 0, count - 1));
            } catch (const std::invalid_argument&) {
              throw std::invalid_argument("expected a " + what + " index in [0, " + std::to_string(count - 1) +
                                          "], got '" + std::string(t) + "'");
            }
          },
          [](const ScriptedEvent& e) -> std::optional<std::string> { return std::to_string(e.index); }};
}

ListAttribute<ScriptedEvent> pose_coordinate(std::string name, bool required, double robots::Pose2D::*c) {
  return {std::move(name), required,
          [c](ScriptedEvent& e, std::string_view t) { e.pose.*c = parse_number(t, NumberRange::any()); },
          [c](const ScriptedEvent& e) -> std::optional<std::string> { return format_number(e.pose.*c); }};
}

constexpr std::string_view kNoisePrefix = "noise.";
constexpr std::string_view kModelParamsPrefix = "model.params.";

// A set event's path may name a noise setting or one of the model's parameters: what can
// change while the episode runs. The value is read as the file would read it.
void check_set(const ScriptedEvent& e, const SetContext& ctx) {
  Scenario scratch;
  if (e.path.starts_with(kModelParamsPrefix)) {
    set_model_param(scratch, std::string_view(e.path).substr(kModelParamsPrefix.size()), e.value);
    return;
  }
  const Parameter* p = e.path.starts_with(kNoisePrefix) ? find_parameter(e.path) : nullptr;
  if (!p) {
    throw std::invalid_argument("path: expected a noise.* parameter or model.params.<name> (what can change "
                                "during an episode), got '" + e.path + "'");
  }
  try {
    p->set(scratch, e.value, ctx);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("value: " + e.path + ": " + error.what());
  }
}

ListElement<ScriptedEvent> event(EventAction action, std::vector<ListAttribute<ScriptedEvent>> attributes,
                                 std::function<void(const ScriptedEvent&, const SetContext&)> check = {}) {
  attributes.insert(attributes.begin(), at_s());
  return {to_string(action), [action](ScriptedEvent& e) { e.action = action; },
          [action](const ScriptedEvent& e) { return e.action == action; }, std::move(attributes), std::move(check)};
}

// Obstacles: the worlds carry obstacle0..3 (how many a world has is checked when it loads).
constexpr int kMaxObstacles = 16;

ListSchema<ScriptedEvent> make_event_schema() {
  using E = ScriptedEvent;
  using A = EventAction;
  ListSchema<E> s;
  s.container = "events";
  s.elements.push_back(event(A::set, {text<E>("path", true, &E::path), text<E>("value", true, &E::value)}, check_set));
  s.elements.push_back(event(A::kill_sonar, {index(robots::sonar_count, "transducer")}));
  s.elements.push_back(event(A::stick_sonar, {index(robots::sonar_count, "transducer")}));
  s.elements.push_back(event(A::revive_sonar, {index(robots::sonar_count, "transducer")}));
  s.elements.push_back(event(A::kill_bumper, {index(robots::bumper_panel_count, "bumper panel")}));
  s.elements.push_back(event(A::revive_bumper, {index(robots::bumper_panel_count, "bumper panel")}));
  s.elements.push_back(event(A::drop_obstacle, {index(kMaxObstacles, "obstacle"),
                                                pose_coordinate("x", true, &robots::Pose2D::x),
                                                pose_coordinate("y", true, &robots::Pose2D::y),
                                                pose_coordinate("theta", false, &robots::Pose2D::theta)}));
  s.elements.push_back(event(A::park_obstacle, {index(kMaxObstacles, "obstacle")}));
  s.elements.push_back(event(A::push, {number<E>("fx", true, NumberRange::closed(-1e5, 1e5), &E::fx),
                                       number<E>("fy", true, NumberRange::closed(-1e5, 1e5), &E::fy),
                                       milliseconds<E>("duration_ms", true, 1.0, &E::duration_ms)}));
  return s;
}

// --- expectations -----------------------------------------------------------------------------

void check_metric(const Expectation& x, const SetContext&) {
  const std::vector<std::string> paths = metric_paths();
  if (std::find(paths.begin(), paths.end(), x.path) == paths.end()) {
    std::string known;
    for (const std::string& p : paths) known += (known.empty() ? "" : ", ") + p;
    throw std::invalid_argument("path: expected a number of metrics.json (one of: " + known + "), got '" + x.path + "'");
  }
  if (!x.min && !x.max) throw std::invalid_argument("expected attribute 'min' or 'max' (or both)");
  if (x.min && x.max && *x.min > *x.max) throw std::invalid_argument("expected min <= max");
}

void check_bump_reflex(const Expectation& x, const SetContext&) {
  if (x.before_s && *x.before_s <= x.after_s) throw std::invalid_argument("expected before_s > after_s");
}

void check_post(const Expectation& x, const SetContext&) {
  if (x.type.empty() && x.signal.empty()) throw std::invalid_argument("expected attribute 'type' or 'signal' (or both)");
  if (!x.signal.empty() && x.signal != "match" && x.signal != "mismatch" && x.signal != "novelty") {
    throw std::invalid_argument("signal: expected match, mismatch or novelty, got '" + x.signal + "'");
  }
  if (!x.workspace.empty() && x.workspace != "physical" && x.workspace != "mission") {
    throw std::invalid_argument("ws: expected physical or mission, got '" + x.workspace + "'");
  }
}

ListElement<Expectation> expectation(ExpectationKind kind, std::vector<ListAttribute<Expectation>> attributes,
                                     std::function<void(const Expectation&, const SetContext&)> check = {}) {
  return {to_string(kind), [kind](Expectation& x) { x.kind = kind; },
          [kind](const Expectation& x) { return x.kind == kind; }, std::move(attributes), std::move(check)};
}

ListSchema<Expectation> make_expectation_schema() {
  using X = Expectation;
  using K = ExpectationKind;
  const NumberRange seconds = NumberRange::at_least(0);
  ListSchema<X> s;
  s.container = "expectations";
  s.elements.push_back(expectation(K::metric, {text<X>("path", true, &X::path),
                                               optional_number<X>("min", NumberRange::any(), &X::min),
                                               optional_number<X>("max", NumberRange::any(), &X::max)},
                                   check_metric));
  s.elements.push_back(expectation(K::coverage, {number<X>("at_least", true, NumberRange::closed(0, 1), &X::at_least),
                                                 optional_number<X>("by_s", seconds, &X::by_s)}));
  s.elements.push_back(expectation(K::bump_reflex, {number<X>("within_ms", false, NumberRange::at_least(0), &X::within_ms),
                                                    number<X>("after_s", false, seconds, &X::after_s),
                                                    optional_number<X>("before_s", seconds, &X::before_s)},
                                   check_bump_reflex));
  s.elements.push_back(expectation(K::post, {text<X>("type", false, &X::type), text<X>("signal", false, &X::signal),
                                             text<X>("ws", false, &X::workspace), text<X>("by", false, &X::by),
                                             number<X>("after_s", false, seconds, &X::after_s),
                                             optional_number<X>("within_s", seconds, &X::within_s)},
                                   check_post));
  return s;
}

template <class Item>
ListItemXml item_of(const ListSchema<Item>& schema, const Item& item) {
  const ListElement<Item>& element = schema.element_of(item);
  ListItemXml x{element.name, {}};
  for (const ListAttribute<Item>& a : element.attributes) {
    if (const std::optional<std::string> v = a.get(item)) x.attributes.emplace_back(a.name, *v);
  }
  return x;
}

template <class Item>
std::vector<ListItemXml> items_of(const ListSchema<Item>& schema, const std::vector<Item>& items) {
  std::vector<ListItemXml> out;
  for (const Item& item : items) out.push_back(item_of(schema, item));
  return out;
}

std::string seconds_text(double s) { return format_number(s) + " s"; }

}  // namespace

const ListSchema<ScriptedEvent>& event_schema() {
  static const ListSchema<ScriptedEvent> schema = make_event_schema();
  return schema;
}

const ListSchema<Expectation>& expectation_schema() {
  static const ListSchema<Expectation> schema = make_expectation_schema();
  return schema;
}

ListItemXml event_item(const ScriptedEvent& e) { return item_of(event_schema(), e); }
std::vector<ListItemXml> event_items(const Scenario& s) { return items_of(event_schema(), s.events); }
std::vector<ListItemXml> expectation_items(const Scenario& s) { return items_of(expectation_schema(), s.expectations); }

std::string describe(const Expectation& x) {
  switch (x.kind) {
    case ExpectationKind::metric:
      if (x.min && x.max) return format_number(*x.min) + " <= " + x.path + " <= " + format_number(*x.max);
      return x.path + (x.min ? " >= " + format_number(*x.min) : " <= " + format_number(*x.max));
    case ExpectationKind::coverage:
      return "coverage >= " + format_number(x.at_least) + (x.by_s ? " by t = " + seconds_text(*x.by_s) : " at the end");
    case ExpectationKind::bump_reflex:
      return "every bumper press from t = " + seconds_text(x.after_s) +
             (x.before_s ? " to " + seconds_text(*x.before_s) : "") + " answered by a reflex within " +
             format_number(x.within_ms) + " ms";
    case ExpectationKind::post: {
      std::string what = "a post";
      if (!x.type.empty()) what += " of type " + x.type;
      if (!x.signal.empty()) what += " with signal " + x.signal;
      if (!x.workspace.empty()) what += " in " + x.workspace;
      if (!x.by.empty()) what += " by " + x.by;
      return what + " " + (x.within_s ? "within " + seconds_text(*x.within_s) + " of" : "after") + " t = " +
             seconds_text(x.after_s);
    }
  }
  return "?";
}

}  // namespace experiments::detail
