#include "navigation/way_on.h"

#include <cmath>

#include "geometry/rigid3.h"

namespace omninav {

void WayOn::follow(double taken_rad, const Eigen::Vector2d& position_m, double retry_m) {
  if (std::abs(wrap_angle(taken_rad - heading_rad)) <= M_PI_2) {
    heading_rad = taken_rad;
  } else if (turned_away_at && (position_m - *turned_away_at).norm() < retry_m) {
    heading_rad = taken_rad;  // turned away there again: this way is the way on now
    turned_away_at.reset();
  } else {
    turned_away_at = position_m;
  }
}

double WayOn::bearing_rad(double robot_heading_rad) const {
  return wrap_angle(heading_rad - robot_heading_rad);
}

}  // namespace omninav
