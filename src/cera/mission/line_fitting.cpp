#include "mission/line_fitting.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdint>
#include <utility>

namespace cera::mission {

namespace {

constexpr int kThetaBins = 180;  // 1 degree
constexpr int kMaxLines = 16;    // proposals per fit, accepted or not

// Echo points merged on a grid of inlier_distance cells: repeated echoes from one spot (a robot
// standing still) count once, so support means spread, not repetition.
struct Spot {
  Vec2 position{0, 0};
  std::vector<cranium::ItemId> sources;
};

std::vector<Spot> merge_spots(std::span<const EchoPoint> points, double cell) {
  struct Keyed {
    std::int64_t kx, ky;
    std::size_t i;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2& p = points[i].position;
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    keyed.push_back({static_cast<std::int64_t>(std::floor(p.x() / cell)),
                     static_cast<std::int64_t>(std::floor(p.y() / cell)), i});
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.kx != b.kx ? a.kx < b.kx : (a.ky != b.ky ? a.ky < b.ky : a.i < b.i);
  });
  std::vector<Spot> spots;
  for (std::size_t j = 0; j < keyed.size();) {
    std::size_t k = j;
    Spot spot;
    Vec2 sum{0, 0};
    while (k < keyed.size() && keyed[k].kx == keyed[j].kx && keyed[k].ky == keyed[j].ky) {
      sum += points[keyed[k].i].position;
      spot.sources.push_back(points[keyed[k].i].source);
      ++k;
    }
    spot.position = sum / static_cast<double>(k - j);
    std::sort(spot.sources.begin(), spot.sources.end());
    spot.sources.erase(std::unique(spot.sources.begin(), spot.sources.end()), spot.sources.end());
    spots.push_back(std::move(spot));
    j = k;
  }
  return spots;
}

std::vector<Vec2> positions(const std::vector<Spot>& spots, const std::vector<std::size_t>& which) {
  std::vector<Vec2> out;
  out.reserve(which.size());
  for (std::size_t i : which) out.push_back(spots[i].position);
  return out;
}

// The active spots within `tolerance` of the line.
std::vector<std::size_t> inliers_of(const std::vector<Spot>& spots, const std::vector<std::uint8_t>& active,
                                    const Line& line, double tolerance) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < spots.size(); ++i) {
    if (active[i] && line.distance(spots[i].position) <= tolerance) out.push_back(i);
  }
  return out;
}

}  // namespace

Line fit_line(std::span<const Vec2> points) {
  Line line;
  if (points.empty()) return line;
  Vec2 c{0, 0};
  for (const Vec2& p : points) c += p;
  c /= static_cast<double>(points.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const Vec2& p : points) {
    const Vec2 d = p - c;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  // The principal axis of the scatter (the larger eigenvalue's eigenvector).
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  line.point = c;
  line.direction = unit(angle);
  return line;
}

std::vector<FittedSegment> fit_segments(std::span<const EchoPoint> points, const LineFitParams& params,
                                        const Vec2& origin) {
  const double tol = params.inlier_distance_m;
  std::vector<Spot> spots = merge_spots(points, tol);
  std::vector<FittedSegment> segments;
  if (spots.size() < static_cast<std::size_t>(std::max(params.min_support, 2))) return segments;

  const double rho_bin = 2.0 * tol;
  double extent = 0.0;
  for (const Spot& s : spots) extent = std::max(extent, (s.position - origin).norm());
  const int rho_bins = static_cast<int>(std::ceil(2.0 * extent / rho_bin)) + 2;
  std::vector<Vec2> normals(kThetaBins);
  std::array<double, kThetaBins> nx{}, ny{};  // the same, component by component, for the vote loop
  for (int k = 0; k < kThetaBins; ++k) {
    normals[k] = unit(kPi * k / kThetaBins);
    nx[k] = normals[k].x();
    ny[k] = normals[k].y();
  }
  // The rho cell of a spot at each angle: floor(((p - origin) . n_k + extent) / rho_bin), clipped
  // to the accumulator. Truncating is flooring for the quotients at or above 0, and those below
  // clip to cell 0 either way: the same cells, in a loop the compiler vectorises.
  std::array<int, kThetaBins> rho{};
  const auto rho_cells = [&](const Vec2& p) {
    const double qx = p.x() - origin.x(), qy = p.y() - origin.y();
    for (int k = 0; k < kThetaBins; ++k) {
      rho[k] = std::clamp(static_cast<int>((qx * nx[k] + qy * ny[k] + extent) / rho_bin), 0, rho_bins - 1);
    }
  };

  // Vote once; spent spots take their votes back, so each proposal costs one scan for the peak.
  std::vector<std::uint8_t> active(spots.size(), 1);
  std::vector<int> votes(static_cast<std::size_t>(kThetaBins) * rho_bins, 0);
  // Each spot's rho cells, kept from its vote for taking the vote back.
  std::vector<std::array<int, kThetaBins>> spot_rho(spots.size());
  for (std::size_t i = 0; i < spots.size(); ++i) {
    rho_cells(spots[i].position);
    spot_rho[i] = rho;
    for (int k = 0; k < kThetaBins; ++k) ++votes[static_cast<std::size_t>(k) * rho_bins + rho[k]];
  }
  // The most votes in each angle's row. Votes only fall after the first count, so a row's
  // maximum changes only where a vote is taken from a cell that held it: such a row is
  // marked stale and counted again before the next peak search.
  std::array<int, kThetaBins> row_most{};
  std::array<std::uint8_t, kThetaBins> stale{};
  stale.fill(1);
  const auto unvote = [&](std::size_t i) {
    for (int k = 0; k < kThetaBins; ++k) {
      int& v = votes[static_cast<std::size_t>(k) * rho_bins + spot_rho[i][k]];
      if (v == row_most[k]) stale[k] = 1;
      --v;
    }
  };
  for (int proposal = 0; proposal < kMaxLines; ++proposal) {
    // The strongest cell (ties: the lowest angle, then the lowest rho): the first one holding the
    // most votes in row-major order. The first row holding the largest row maximum, then the
    // first cell of that row holding it.
    int most = std::numeric_limits<int>::min();
    int best_row = 0;
    for (int k = 0; k < kThetaBins; ++k) {
      if (stale[k]) {
        const auto row = votes.begin() + static_cast<std::ptrdiff_t>(k) * rho_bins;
        int m = *row;
        for (auto v = row; v != row + rho_bins; ++v) m = std::max(m, *v);
        row_most[k] = m;
        stale[k] = 0;
      }
      if (row_most[k] > most) {
        most = row_most[k];
        best_row = k;
      }
    }
    const auto row = votes.begin() + static_cast<std::ptrdiff_t>(best_row) * rho_bins;
    const auto best = std::find(row, row + rho_bins, most);
    if (*best < params.min_support) break;
    const std::size_t cell = static_cast<std::size_t>(best - votes.begin());
    const int k = static_cast<int>(cell / rho_bins), r = static_cast<int>(cell % rho_bins);
    Line line;
    line.direction = {-normals[k].y(), normals[k].x()};
    line.point = origin + normals[k] * ((r + 0.5) * rho_bin - extent);

    // Refine by total least squares: first on the vote's wide band, then on the true inliers.
    std::vector<std::size_t> members = inliers_of(spots, active, line, rho_bin);
    for (int pass = 0; pass < 2 && members.size() >= 2; ++pass) {
      const std::vector<Vec2> ps = positions(spots, members);
      line = fit_line(ps);
      members = inliers_of(spots, active, line, tol);
    }
    if (members.empty()) members = inliers_of(spots, active, line, rho_bin);
    for (std::size_t i : members) {  // whatever happens, this line is spent
      active[i] = 0;
      unvote(i);
    }
    if (members.empty()) break;

    // Split along the line at gaps; each long, well-supported run is a segment.
    std::vector<std::pair<double, std::size_t>> along;
    for (std::size_t i : members) along.push_back({line.direction.dot(spots[i].position - line.point), i});
    std::sort(along.begin(), along.end());
    for (std::size_t j = 0; j < along.size();) {
      std::size_t e = j + 1;
      while (e < along.size() && along[e].first - along[e - 1].first <= params.max_gap_m) ++e;
      if (static_cast<int>(e - j) >= params.min_support) {
        std::vector<std::size_t> run;
        for (std::size_t q = j; q < e; ++q) run.push_back(along[q].second);
        const std::vector<Vec2> ps = positions(spots, run);
        const Line fit = fit_line(ps);
        double lo = 0.0, hi = 0.0;
        bool first = true;
        for (const Vec2& p : ps) {
          const double t = fit.direction.dot(p - fit.point);
          lo = first ? t : std::min(lo, t);
          hi = first ? t : std::max(hi, t);
          first = false;
        }
        if (hi - lo >= params.min_length_m) {
          FittedSegment seg;
          seg.a = fit.point + lo * fit.direction;
          seg.b = fit.point + hi * fit.direction;
          seg.support = static_cast<int>(run.size());
          for (std::size_t i : run) seg.sources.insert(seg.sources.end(), spots[i].sources.begin(), spots[i].sources.end());
          std::sort(seg.sources.begin(), seg.sources.end());
          seg.sources.erase(std::unique(seg.sources.begin(), seg.sources.end()), seg.sources.end());
          segments.push_back(std::move(seg));
        }
      }
      j = e;
    }
  }
  return segments;
}

}  // namespace cera::mission
