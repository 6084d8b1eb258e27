// Build, wire, validate: WorkspaceBuilder rejects bad wiring before the first cycle.
#include <algorithm>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "checks.hpp"
#include "producer_names.hpp"
#include "workspace_core.hpp"

namespace cranium {

struct WorkspaceBuilder::Spec {
  std::string name;
  const AgentClock* clock = nullptr;
  Executor* executor = nullptr;
  std::uint16_t id = 0;
  WorkspaceParams params;
  Scheduling scheduling = Scheduling::rounds;
  TraceSink* sink = nullptr;
  std::uint32_t trace_events = kTraceAll;
  std::vector<std::pair<ItemType, std::string>> accepted;
  std::optional<std::vector<ItemType>> competing;
  std::vector<std::unique_ptr<SpecializedProcessor>> processors;
};

namespace {

// A task that does nothing: submitting it tells whether an executor runs tasks by itself.
struct ProbeTaskOwner final : detail::TaskOwner {
  void run_task(std::uint32_t) override {}
};

// The types a workspace knows, in first-seen order.
class TypeTable {
 public:
  detail::TypeInfo& intern(ItemType t) {
    const auto [it, inserted] = index_.emplace(t, static_cast<std::uint32_t>(types_.size()));
    if (inserted) {
      types_.emplace_back();
      types_.back().type = t;
    }
    return types_[it->second];
  }
  const detail::TypeInfo* find(ItemType t) const {
    const auto it = index_.find(t);
    return it == index_.end() ? nullptr : &types_[it->second];
  }
  std::vector<detail::TypeInfo>& all() { return types_; }

 private:
  std::vector<detail::TypeInfo> types_;
  std::unordered_map<ItemType, std::uint32_t> index_;
};

}  // namespace

WorkspaceBuilder::WorkspaceBuilder(std::string name, const AgentClock& clock, Executor& executor)
    : spec_(std::make_unique<Spec>()) {
  spec_->name = std::move(name);
  spec_->clock = &clock;
  spec_->executor = &executor;
}

WorkspaceBuilder::~WorkspaceBuilder() = default;

namespace {
// The builder's spec, unless build() has consumed it (deduced, as the type is private).
template <class Spec>
Spec& usable(std::unique_ptr<Spec>& spec) {
  if (!spec) throw std::logic_error("WorkspaceBuilder: already built; make a new builder");
  return *spec;
}
}  // namespace

WorkspaceBuilder& WorkspaceBuilder::set_id(std::uint16_t id) {
  usable(spec_).id = id;
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::set_params(const WorkspaceParams& params) {
  detail::check_params(params, usable(spec_).name);
  spec_->params = params;
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::set_scheduling(Scheduling s) {
  usable(spec_).scheduling = s;
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::set_trace(TraceSink* sink, std::uint32_t events) {
  usable(spec_).sink = sink;
  spec_->trace_events = events;
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::accept_external(ItemType type, std::string source) {
  if (type == nullptr) {
    throw std::invalid_argument("workspace '" + usable(spec_).name + "': accept_external of a null type");
  }
  usable(spec_).accepted.emplace_back(type, std::move(source));
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::compete_over(std::vector<ItemType> types) {
  usable(spec_).competing = std::move(types);
  return *this;
}

WorkspaceBuilder& WorkspaceBuilder::add(std::unique_ptr<SpecializedProcessor> processor) {
  if (!processor) {
    throw std::invalid_argument("workspace '" + usable(spec_).name + "': add() of a null processor");
  }
  usable(spec_).processors.push_back(std::move(processor));
  return *this;
}

std::unique_ptr<Workspace> WorkspaceBuilder::build() {
  Spec& spec = usable(spec_);
  const std::string ws = "workspace '" + spec.name + "': ";

  // processor names are unique; each declares its ports once
  std::vector<Ports> ports;
  std::unordered_set<std::string_view> names;
  for (const auto& p : spec.processors) {
    if (p->name().empty()) throw WiringError(ws + "a processor has an empty name");
    if (!names.insert(p->name()).second) {
      throw WiringError(ws + "two processors are named '" + p->name() + "'");
    }
    ports.push_back(p->ports());
    for (const auto* list : {&ports.back().inputs, &ports.back().queries, &ports.back().outputs}) {
      if (std::find(list->begin(), list->end(), nullptr) != list->end()) {
        throw WiringError(ws + "processor '" + p->name() + "' declares a null type");
      }
    }
  }

  // the types: accepted from outside, written by processors, read by processors
  TypeTable types;
  for (const auto& [type, source] : spec.accepted) {
    detail::TypeInfo& info = types.intern(type);
    if (info.external_source && *info.external_source != source) {
      throw WiringError(ws + "type '" + detail::type_name(type) + "' is accepted from two sources, '" +
                        std::string(*info.external_source) + "' and '" + source + "'");
    }
    info.external_source = detail::producer_name(source);
  }
  std::unordered_set<ItemType> written;
  for (const Ports& p : ports) {
    for (const ItemType t : p.outputs) {
      types.intern(t);
      written.insert(t);
    }
  }
  for (std::uint32_t i = 0; i < ports.size(); ++i) {
    const std::string& processor = spec.processors[i]->name();
    const auto check_read = [&](ItemType t, const char* port) {
      const detail::TypeInfo* info = types.find(t);
      if (!written.contains(t) && !(info && info->external_source)) {
        throw WiringError(ws + "processor '" + processor + "' has " + port + " type '" +
                          detail::type_name(t) + "', which no processor outputs and which is not " +
                          "accepted from outside");
      }
    };
    for (const ItemType t : ports[i].inputs) {
      check_read(t, "input");
      auto& consumers = types.intern(t).consumers;
      if (std::find(consumers.begin(), consumers.end(), i) == consumers.end()) consumers.push_back(i);
    }
    for (const ItemType t : ports[i].queries) check_read(t, "query");
  }
  if (spec.competing) {
    for (detail::TypeInfo& info : types.all()) {
      info.competes = std::find(spec.competing->begin(), spec.competing->end(), info.type) !=
                      spec.competing->end();
    }
  }

  if (spec.scheduling == Scheduling::free_running) {
    static ProbeTaskOwner probe;
    if (!spec.executor->submit(Task{&probe, 0, 0.0})) {
      throw WiringError(ws + "free_running scheduling needs an executor that runs tasks by "
                        "itself (a ThreadPoolExecutor); this executor's submit() refuses tasks");
    }
  }

  detail::WorkspaceCore::Description d;
  d.name = spec.name;
  d.id = spec.id;
  d.scheduling = spec.scheduling;
  d.clock = spec.clock;
  d.executor = spec.executor;
  d.sink = spec.sink;
  d.trace_events = spec.trace_events;
  d.params = spec.params;
  d.types = std::move(types.all());
  for (std::size_t i = 0; i < spec.processors.size(); ++i) {
    d.processors.emplace_back(std::move(spec.processors[i]), std::move(ports[i]));
  }
  spec_.reset();
  return std::unique_ptr<Workspace>(new Workspace(std::make_unique<Workspace::Impl>(std::move(d))));
}

}  // namespace cranium
