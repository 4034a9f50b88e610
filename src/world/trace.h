#pragma once
// The trace: JSON Lines, one object per event, in step order; every object has "t" (stage
// seconds), "actor" and "event". A contract other tools rely on: see docs/TRACE.md.

#include <cstdio>
#include <string>

#include "world/stage.h"

namespace improv::world {

class Trace final : public Observer {
 public:
  // Writes to `out` (not owned). With `poses`, also a `pose` event per actor with a body every
  // step.
  Trace(std::FILE* out, bool poses) : out_(out), poses_(poses) {}

  void on_event(const Stage& stage, const mind::Event& event) override;
  void on_step(const Stage& stage) override;

  // The JSON line of one event, without its newline (for tests and the viewer).
  static std::string line(const Stage& stage, const mind::Event& event);

  // 0 while every write succeeded; else the errno of the first that failed (a full disk, a
  // closed pipe). Writes are buffered by `out`: flush it, then ask, to know all went out.
  int write_error() const { return write_error_; }
  // Flushes `out` and returns write_error(), which now covers everything written.
  int flush();

 private:
  void write(std::string_view text);

  std::FILE* out_;
  bool poses_;
  std::string buffer_;
  int write_error_ = 0;
};

}  // namespace improv::world
