// Extending the language from C++: this program adds an interpolant signal, a condition and a
// command, loads a scene that uses them by name, and runs it headless, writing the trace.
//
//   build/improv_extension_example examples/extending/heartbeat.improv 10

#include <improv/extensions.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "lang/loader.h"
#include "world/stage.h"
#include "world/trace.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE [SECONDS]\n", argv[0]);
    return 2;
  }
  double seconds = argc > 2 ? std::stod(argv[2]) : 10;

  improv::Extensions extensions;
  // A heartbeat: a quick double pulse every second, as an interpolant in [0, 1].
  extensions.add_signal("heartbeat", 1, [](std::span<const double> x) {
    double phase = x[0] - std::floor(x[0]);
    double beat = std::exp(-std::pow((phase - 0.1) / 0.04, 2)) +
                  0.6 * std::exp(-std::pow((phase - 0.3) / 0.05, 2));
    return std::min(1.0, beat);
  });
  // The crowd grows restless every ten seconds, for two.
  extensions.add_condition("the crowd is restless", [](const improv::Actor& actor) {
    return std::fmod(actor.time(), 10.0) > 8.0 ? 1.0 : 0.0;
  });
  // Stretching counts itself and plays the "Stretch" action.
  extensions.add_command("stretch", [](improv::Actor& actor) {
    actor.set("stretches", actor.number("stretches") + 1);
    actor.run("Stretch");
  });

  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene = improv::lang::load_scene({argv[1]}, sources, diagnostics, &extensions.natives());
  std::fputs(diagnostics.render(sources).c_str(), stderr);
  if (!scene) return 1;

  improv::world::StageOptions options;
  options.extensions = &extensions;
  improv::world::Stage stage(*scene, options);
  improv::world::Trace trace(stdout, false);
  stage.observe(&trace);
  stage.start();
  for (long i = 0, n = std::lround(seconds * stage.rate()); i < n; ++i) stage.step();
  return 0;
}
