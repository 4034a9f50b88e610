#include "anim/ease.h"

#include <algorithm>

namespace improv::anim {

double ease(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return u * u * (3 - 2 * u);
}

double ease_integral(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 0.5 + (u - 1);
  return u * u * u - 0.5 * u * u * u * u;
}

double WeightCurve::at(double t) const {
  double u = duration > 0 ? (t - start) / duration : 1;
  if (u >= 1) return to;
  if (u <= 0) return from;
  double u2 = u * u, u3 = u2 * u;
  double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2;
  return std::clamp(h00 * from + h10 * duration * slope + h01 * to, 0.0, 1.0);
}

double WeightCurve::rate(double t) const {
  double u = duration > 0 ? (t - start) / duration : 1;
  if (u >= 1 || u < 0) return u < 0 ? slope : 0;
  double u2 = u * u;
  double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u;
  return (d00 * from + d01 * to) / duration + d10 * slope;
}

WeightCurve retarget(const WeightCurve& current, double t, double to, double duration) {
  WeightCurve next;
  next.start = t;
  next.duration = duration > 0 ? duration : 0;
  next.from = current.at(t);
  next.slope = next.duration > 0 ? current.rate(t) : 0;
  next.to = to;
  return next;
}

}  // namespace improv::anim
