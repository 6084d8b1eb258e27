#include "cera/cognitive_model.hpp"

namespace cera {

double ModelParams::get(const std::string& name, double default_value) {
  read_[name] = true;
  const auto it = values_.find(name);
  const double value = it == values_.end() ? default_value : it->second;
  used_[name] = value;
  return value;
}

std::vector<std::string> ModelParams::unread() const {
  std::vector<std::string> names;
  for (const auto& [name, value] : values_) {
    if (!read_.contains(name)) names.push_back(name);
  }
  return names;
}

}  // namespace cera
