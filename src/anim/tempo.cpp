#include "anim/tempo.h"

#include "anim/ease.h"

namespace improv::anim {

double TempoClock::phase(double t) const {
  double elapsed = t - start;
  if (elapsed <= 0) return phase0 + from * elapsed;
  if (duration <= 0 || elapsed >= duration) {
    double change = duration > 0 ? duration * (from + 0.5 * (to - from)) : 0;
    double steady = duration > 0 ? elapsed - duration : elapsed;
    return phase0 + change + to * steady;
  }
  double u = elapsed / duration;
  return phase0 + duration * (from * u + (to - from) * ease_integral(u));
}

double TempoClock::speed(double t) const {
  if (duration <= 0) return t < start ? from : to;
  return from + (to - from) * ease((t - start) / duration);
}

void TempoClock::restart(double t, double tempo) {
  start = t;
  phase0 = 0;
  from = to = tempo;
  duration = 0;
}

void TempoClock::retarget(double t, double tempo, double seconds) {
  double p = phase(t), s = speed(t);
  start = t;
  phase0 = p;
  from = s;
  to = tempo;
  duration = seconds > 0 ? seconds : 0;
}

}  // namespace improv::anim
