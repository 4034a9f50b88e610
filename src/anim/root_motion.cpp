#include "anim/root_motion.h"

#include <cmath>

namespace improv::anim {

void RootMotion::stop_travelling(double t) {
  location = location_at(t);
  travelling = false;
  traveller = kNone;
}

void RootMotion::stop_carrying(double t) {
  location = location_at(t);
  carrier = kNone;
}

void RootMotion::stop_turning(double t) {
  double h = heading_at(t);
  turn = Turn{t, 0, h, h};
  turner = kNone;
}

void RootMotion::let_go(std::uint32_t slot, double t) {
  if (traveller == slot) stop_travelling(t);
  if (carrier == slot) stop_carrying(t);
  if (turner == slot) turner = kNone;
}

void RootMotion::settle(double t) {
  stop_travelling(t);
  stop_carrying(t);
  stop_turning(t);
  steered = Steered{};
}

void RootMotion::steer(double t, double speed, double turn_rate) {
  settle(t);
  steered = Steered{t, location, turn.to, speed, turn_rate};
}

void RootMotion::walk(std::uint32_t slot, double t, lang::Vec3 target, double speed, double ramp) {
  lang::Vec3 here = location_at(t);
  if (carrier != kNone) stop_carrying(t);
  travel = travel_to(t, here, target, speed, ramp);
  travelling = true;
  traveller = slot;
  turn = turn_toward(t, heading_at(t), here, target, -1);
}

void RootMotion::carry(std::uint32_t slot, double t, const motion::RootTravel& travel,
                       double clock_start, const TempoClock* beats, double ramp) {
  if (steered.moving()) {
    settle(t);
  } else {
    stop_travelling(t);
    stop_carrying(t);
  }
  const double heading = heading_at(t);
  carried =
      Carried{&travel, t,        clock_start,       beats != nullptr, beats ? *beats : TempoClock{},
              ramp,    location, std::sin(heading), std::cos(heading)};
  carrier = slot;
}

void RootMotion::turn_to(std::uint32_t slot, double t, lang::Vec3 target, double seconds) {
  turn = turn_toward(t, heading_at(t), location_at(t), target, seconds);
  turner = slot;
}

}  // namespace improv::anim
