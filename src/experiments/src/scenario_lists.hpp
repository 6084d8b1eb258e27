#pragma once
// The scenario's lists, <events> and <expectations>, as tables like the parameter table: each
// item's element name and its attributes (how each is read from text and written back). The
// reader, the writer and the schema checks all use them, so an attribute is one entry here.
//
//   <events>        <set at_s="" path="" value=""/>  <kill_sonar at_s="" index=""/> ...
//   <expectations>  <metric path="" min="" max=""/>  <coverage at_least="" by_s=""/> ...
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/scenario.hpp"
#include "scenario_parameters.hpp"

namespace experiments::detail {

template <class Item>
struct ListAttribute {
  std::string name;
  bool required = false;
  // Reads the value; throws std::invalid_argument saying what was expected.
  std::function<void(Item&, std::string_view)> set;
  // The value as text; nothing when it is not set (an optional bound).
  std::function<std::optional<std::string>(const Item&)> get;
};

template <class Item>
struct ListElement {
  std::string name;                                  // the element, e.g. "kill_sonar"
  std::function<void(Item&)> start;                  // gives a fresh item its kind
  std::function<bool(const Item&)> is;               // this element writes the item
  std::vector<ListAttribute<Item>> attributes;       // in the order they are written
  // Checks across attributes once all are read; throws std::invalid_argument.
  std::function<void(const Item&, const SetContext&)> check;
};

template <class Item>
struct ListSchema {
  std::string container;                             // "events"
  std::vector<ListElement<Item>> elements;
  const ListElement<Item>* find(std::string_view name) const {
    for (const ListElement<Item>& e : elements) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  const ListElement<Item>& element_of(const Item& item) const {
    for (const ListElement<Item>& e : elements) {
      if (e.is(item)) return e;
    }
    return elements.front();
  }
  std::string names() const {
    std::string out;
    for (const ListElement<Item>& e : elements) out += (out.empty() ? "" : ", ") + e.name;
    return out;
  }
};

const ListSchema<ScriptedEvent>& event_schema();
const ListSchema<Expectation>& expectation_schema();

// The two lists' items in `scenario`, for the writer: each item's element name and its
// attributes, in schema order.
struct ListItemXml {
  std::string element;
  std::vector<std::pair<std::string, std::string>> attributes;
};
ListItemXml event_item(const ScriptedEvent& event);
std::vector<ListItemXml> event_items(const Scenario& scenario);
std::vector<ListItemXml> expectation_items(const Scenario& scenario);

// A one-line description of an expectation ("coverage >= 0.6 by t = 200 s"), for metrics.json.
std::string describe(const Expectation& expectation);

}  // namespace experiments::detail
