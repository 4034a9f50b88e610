#include "anim/locomotion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "anim/ease.h"

namespace improv::anim {

double Turn::heading(double t) const {
  double u = duration > 0 ? (t - start) / duration : 1;
  return from + (to - from) * ease(u);
}

double bearing(lang::Vec3 position, lang::Vec3 target, double fallback) {
  double dx = target.x - position.x, dz = target.z - position.z;
  if (dx * dx + dz * dz < 1e-12) return fallback;
  return std::atan2(dx, dz);  // 0 faces +z, π/2 faces +x
}

Turn turn_toward(double t, double from, lang::Vec3 position, lang::Vec3 target, double seconds) {
  double to = bearing(position, target, from);
  double delta = std::remainder(to - from, 2 * std::numbers::pi);
  Turn turn;
  turn.start = t;
  turn.from = from;
  turn.to = from + delta;
  turn.duration =
      seconds >= 0 ? seconds : std::max(kMinTurnSeconds, std::fabs(delta) / kTurnRadiansPerSecond);
  return turn;
}

lang::Vec3 Travel::position(double t) const {
  if (distance <= 0 || t >= arrival) return t >= start ? to : from;
  double elapsed = t - start;
  if (elapsed <= 0) return from;
  double covered = ramp > 0 ? speed * ramp * ease_integral(elapsed / ramp) : speed * elapsed;
  double f = std::min(1.0, covered / distance);
  return {from.x + (to.x - from.x) * f, from.y + (to.y - from.y) * f, from.z + (to.z - from.z) * f};
}

lang::Vec3 Steered::position(double t) const {
  double elapsed = std::max(0.0, t - start);
  double h = heading_at(start + elapsed);
  double dx, dz;
  if (std::abs(turn_rate) < 1e-9) {
    dx = speed * elapsed * std::sin(heading);
    dz = speed * elapsed * std::cos(heading);
  } else {  // d/dt of these is speed · (sin h, cos h)
    double r = speed / turn_rate;
    dx = r * (std::cos(heading) - std::cos(h));
    dz = r * (std::sin(h) - std::sin(heading));
  }
  return {from.x + dx, from.y, from.z + dz};
}

lang::Vec3 Carried::position(double t) const {
  const double elapsed = std::max(0.0, t - start);
  const double eased = ramp > 0 ? ramp * ease_integral(elapsed / ramp) : elapsed;
  const auto clock = [&](double when) { return rhythmic ? beats.phase(when) : when - clock_start; };
  const motion::Vec3 a = travel->at(clock(start)), b = travel->at(clock(start + eased));
  const double dx = b.x - a.x, dz = b.z - a.z;  // in the actor's frame: x its left, z ahead
  return {from.x + cos_heading * dx + sin_heading * dz, from.y,
          from.z - sin_heading * dx + cos_heading * dz};
}

Travel travel_to(double t, lang::Vec3 from, lang::Vec3 to, double speed, double ramp) {
  Travel travel;
  travel.start = t;
  travel.speed = speed > 0 ? speed : 1.2;
  travel.ramp = std::max(0.0, ramp);
  travel.from = from;
  travel.to = {to.x, from.y, to.z};  // walking stays on the ground the actor stands on
  double dx = travel.to.x - from.x, dz = travel.to.z - from.z;
  travel.distance = std::sqrt(dx * dx + dz * dz);
  // When does the eased distance reach `distance`? Past the ramp it is linear; within it,
  // solve speed·ramp·E(u) = distance by bisection (E is increasing).
  double ramp_distance = travel.speed * travel.ramp * 0.5;
  if (travel.distance >= ramp_distance) {
    travel.arrival = t + travel.ramp + (travel.distance - ramp_distance) / travel.speed;
  } else {
    double lo = 0, hi = 1, goal = travel.distance / (travel.speed * travel.ramp);
    for (int i = 0; i < 60; ++i) {
      double mid = 0.5 * (lo + hi);
      (ease_integral(mid) < goal ? lo : hi) = mid;
    }
    travel.arrival = t + hi * travel.ramp;
  }
  return travel;
}

}  // namespace improv::anim
