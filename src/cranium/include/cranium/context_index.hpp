#pragma once
// Context indexes (the paper's J, CJ, I and CI indexes) and context commands.
//
// A context index is an n-dimensional record: up to kMaxReferents j-referent vectors (the
// first is the primary referent j; the others give the extent, e.g. left and right), an
// optional timestamp, and up to kMaxDimensions further named scalar dimensions. Storage is
// inline: building and copying an index never allocates, and a copy writes only the
// entries in use (most indexes use one or two referents of the room for ten entries).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "cranium/clock.hpp"

namespace cranium {

struct Referent {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  friend bool operator==(const Referent&, const Referent&) = default;
};

// A named dimension of a context index. Identity is a hash of the name, so two
// Dimension("range") values made anywhere are the same dimension.
class Dimension {
 public:
  constexpr explicit Dimension(std::string_view name)
      : name_(name.data()), size_(static_cast<std::uint32_t>(name.size())), id_(hash(name)) {}
  constexpr std::string_view name() const { return {name_, size_}; }
  constexpr std::uint32_t id() const { return id_; }
  friend constexpr bool operator==(Dimension a, Dimension b) { return a.id_ == b.id_; }

 private:
  static constexpr std::uint32_t hash(std::string_view s) {
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
    return h;
  }
  const char* name_;  // a pointer and a 32-bit size: an index stores six of them
  std::uint32_t size_;
  std::uint32_t id_;
};

class ContextIndex {
 public:
  static constexpr std::size_t kMaxReferents = 4;
  static constexpr std::size_t kMaxDimensions = 6;

  ContextIndex() = default;
  ContextIndex(const ContextIndex& other) noexcept { copy_from(other); }
  ContextIndex& operator=(const ContextIndex& other) noexcept {
    copy_from(other);
    return *this;
  }

  // Appends a j-referent; the first one added is the primary referent.
  // Throws std::length_error past kMaxReferents.
  ContextIndex& add_referent(Referent r);
  std::span<const Referent> referents() const { return {referents_.at, referent_count_}; }
  const Referent* primary() const { return referent_count_ ? &referents_.at[0] : nullptr; }

  ContextIndex& set_time(TimeMs t) { time_ = t; has_time_ = true; return *this; }
  std::optional<TimeMs> time() const { return has_time_ ? std::optional<TimeMs>(time_) : std::nullopt; }

  // Sets (or replaces) a named dimension. Throws std::length_error past kMaxDimensions.
  ContextIndex& set(Dimension d, double value);
  std::optional<double> get(Dimension d) const;
  std::size_t dimension_count() const { return dimension_count_; }
  // The i-th named dimension, in the order they were first set.
  std::pair<Dimension, double> dimension(std::size_t i) const;

 private:
  struct NamedValue {
    Dimension dim{""};
    double value = 0.0;
  };
  // Storage for up to N values of which only the first `count` are ever read: building an
  // index does not fill the unused entries (an index is built for every post), and copying
  // copies the bytes as they are.
  template <class T, std::size_t N>
  union Slots {
    Slots() {}
    T at[N];
  };
  void copy_from(const ContextIndex& other) noexcept {
    referent_count_ = other.referent_count_;
    dimension_count_ = other.dimension_count_;
    has_time_ = other.has_time_;
    time_ = other.time_;
    for (std::size_t i = 0; i < referent_count_; ++i) referents_.at[i] = other.referents_.at[i];
    for (std::size_t i = 0; i < dimension_count_; ++i) dimensions_.at[i] = other.dimensions_.at[i];
  }
  // the counts first: an index with a referent or two is read and written in one cache line
  std::uint8_t referent_count_ = 0;
  std::uint8_t dimension_count_ = 0;
  bool has_time_ = false;
  TimeMs time_ = 0;
  Slots<Referent, kMaxReferents> referents_;
  Slots<NamedValue, kMaxDimensions> dimensions_;
};

// How distance turns into contextual relevance in [0, 1]; relevance falls as distance grows.
struct Kernel {
  enum class Shape {
    inverse,   // 1 / (1 + d / scale): the paper's "inversely proportional"
    gaussian,  // exp(-(d / scale)^2 / 2)
    linear,    // max(0, 1 - d / scale)
  };
  Shape shape = Shape::inverse;
  double scale = 1.0;  // must be > 0
  double operator()(double distance) const;
};

// How the location term compares referents.
enum class LocationMetric {
  euclidean,  // metres (or the referents' unit) between points
  bearing,    // radians between directions seen from the origin (e.g. a field-of-view segment)
};

// Per-dimension weights of a context command. A term is used only when its weight is > 0 and
// both the item's index and the command's target have that dimension.
struct ContextWeights {
  double location = 1.0;  // against the target's primary referent
  double time = 0.0;      // per second of difference
  std::vector<std::pair<Dimension, double>> dimensions{};
};

// A context command: the contextual J-index that the workspace must activate.
struct ContextCommand {
  ContextIndex target{};
  ContextWeights weights{};
  LocationMetric metric = LocationMetric::euclidean;
  Kernel kernel{};
};

// The weighted distance between an item's index and a command's target:
//   sqrt(w_loc * d_loc^2 + w_time * d_time^2 + sum_k w_k * d_k^2)
// where d_loc is the smallest distance from the target's primary referent to any of the
// item's referents, d_time is in seconds and d_k = |item_k - target_k|.
// Terms the item or the target lacks are left out. With no term left the command says nothing
// about the item: the result is empty and the workspace gives it the neutral relevance.
std::optional<double> context_distance(const ContextIndex& item, const ContextCommand& command);

}  // namespace cranium
