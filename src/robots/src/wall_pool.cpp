#include "wall_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace robots::detail {

WallPool::WallPool(mjModel* model, const MapPhysics& physics, const mjModel* full)
    : m_(model), physics_(physics), full_(full) {}

void WallPool::fill(int slot, std::size_t wall) {
  const StaticWall& w = physics_.walls[wall];
  const int g = physics_.first_slot + slot, src = w.geom;
  std::copy(w.pos.begin(), w.pos.end(), m_->geom_pos + 3 * g);
  std::copy(w.quat.begin(), w.quat.end(), m_->geom_quat + 4 * g);
  std::copy(w.size.begin(), w.size.end(), m_->geom_size + 3 * g);
  m_->geom_type[g] = full_->geom_type[src];
  m_->geom_rbound[g] = full_->geom_rbound[src];
  m_->geom_contype[g] = full_->geom_contype[src];
  m_->geom_conaffinity[g] = full_->geom_conaffinity[src];
  m_->geom_condim[g] = full_->geom_condim[src];
  m_->geom_priority[g] = full_->geom_priority[src];
  m_->geom_solmix[g] = full_->geom_solmix[src];
  m_->geom_margin[g] = full_->geom_margin[src];
  m_->geom_gap[g] = full_->geom_gap[src];
  std::copy_n(full_->geom_friction + 3 * src, 3, m_->geom_friction + 3 * g);
  std::copy_n(full_->geom_solref + mjNREF * src, mjNREF, m_->geom_solref + mjNREF * g);
  std::copy_n(full_->geom_solimp + mjNIMP * src, mjNIMP, m_->geom_solimp + mjNIMP * g);
}

void WallPool::clear(int slot) {
  const int g = physics_.first_slot + slot;
  m_->geom_contype[g] = 0;
  m_->geom_conaffinity[g] = 0;
  m_->geom_pos[3 * g] = 0.0;
  m_->geom_pos[3 * g + 1] = 0.0;
  m_->geom_pos[3 * g + 2] = -10.0;
}

void WallPool::update(double x, double y) {
  physics_.walls.near(x, y, physics_.reach, near_);
  if (started_ && near_ == held_) return;
  if (near_.size() > static_cast<std::size_t>(physics_.slots)) {
    throw std::logic_error("WallPool: " + std::to_string(near_.size()) + " walls near the robot, more than its " +
                           std::to_string(physics_.slots) + " slots");
  }
  for (int slot = 0; slot < physics_.slots; ++slot) {
    const std::size_t i = static_cast<std::size_t>(slot);
    if (i < near_.size()) {
      if (!started_ || i >= held_.size() || held_[i] != near_[i]) fill(slot, near_[i]);
    } else if (physics_.world_body_window) {
      break;  // outside the world body: no slot to turn off
    } else if (!started_ || i < held_.size()) {
      clear(slot);
    }
  }
  if (physics_.world_body_window) {
    m_->body_geomnum[0] = physics_.first_slot - m_->body_geomadr[0] + static_cast<int>(near_.size());
  }
  held_.swap(near_);
  started_ = true;
}

}  // namespace robots::detail
