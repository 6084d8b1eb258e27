#include "producer_names.hpp"

#include <mutex>
#include <string>
#include <unordered_set>

namespace cranium::detail {

std::string_view producer_name(std::string_view name) {
  static std::mutex mutex;
  // never destroyed: an item still held while static objects are destroyed keeps its name; the
  // set's nodes never move, so a view stays valid as the set grows
  static auto* const names = new std::unordered_set<std::string>();
  std::lock_guard lock(mutex);
  return *names->emplace(name).first;
}

}  // namespace cranium::detail
