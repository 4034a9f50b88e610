// The improv command: check, run and serve scenes.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "lang/loader.h"
#include "plot.h"
#include "world/directives.h"
#include "world/stage.h"
#include "world/trace.h"

namespace {

int check(const std::vector<std::string>& files) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene = improv::lang::load_scene(files, sources, diagnostics);
  std::string report = diagnostics.render(sources);
  std::fputs(report.c_str(), stderr);
  if (!scene) {
    fmt::print(stderr, "{} error{}\n", diagnostics.error_count(),
               diagnostics.error_count() == 1 ? "" : "s");
    return 1;
  }
  fmt::print("{}\n", scene->summary());
  return 0;
}

struct RunOptions {
  std::vector<std::string> files;
  double seconds = 10;
  double rate = 60;
  std::uint64_t seed = 0;
  std::string trace = "-";
  bool dofs = false;
  std::string directives;
};

int run(const RunOptions& options) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene = improv::lang::load_scene(options.files, sources, diagnostics);
  std::vector<improv::world::Directive> directives;
  if (scene && !options.directives.empty()) {
    std::ifstream in(options.directives, std::ios::binary);
    if (!in) {
      diagnostics.error({}, fmt::format("cannot read {}: no such file", options.directives));
    } else {
      std::ostringstream text;
      text << in.rdbuf();
      auto parsed = improv::world::parse_directives(options.directives, std::move(text).str(),
                                                    *scene, sources, diagnostics);
      if (parsed) directives = std::move(*parsed);
    }
  }
  std::fputs(diagnostics.render(sources).c_str(), stderr);
  if (!scene || diagnostics.has_errors()) {
    fmt::print(stderr, "{} error{}\n", diagnostics.error_count(),
               diagnostics.error_count() == 1 ? "" : "s");
    return 1;
  }
  std::FILE* out = stdout;
  if (options.trace != "-") {
    out = std::fopen(options.trace.c_str(), "wb");
    if (!out) {
      fmt::print(stderr, "error: cannot write {}\n", options.trace);
      return 1;
    }
  }
  improv::world::Stage stage(*scene, {options.rate, options.seed, true});
  improv::world::Trace trace(out, options.dofs);
  stage.observe(&trace);
  for (auto& d : directives) stage.direct(d);
  stage.start();
  auto steps = static_cast<std::uint64_t>(std::llround(options.seconds * stage.rate()));
  for (std::uint64_t i = 0; i < steps; ++i) stage.step();
  if (out != stdout) std::fclose(out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Improv: scripting interactive actors (Perlin & Goldberg, SIGGRAPH 1996)"};
  app.require_subcommand(1);

  std::vector<std::string> check_files;
  auto* check_command =
      app.add_subcommand("check", "Check scene files and print what the scene holds");
  check_command->add_option("files", check_files, "Scene files (.improv)")->required();

  RunOptions run_options;
  auto* run_command = app.add_subcommand("run", "Run a scene headless and write its trace");
  run_command->add_option("files", run_options.files, "Scene files (.improv)")->required();
  run_command->add_option("--seconds", run_options.seconds, "Stage seconds to run (default 10)")
      ->check(CLI::NonNegativeNumber);
  run_command->add_option("--rate", run_options.rate, "Steps per second (default 60)")
      ->check(CLI::PositiveNumber);
  run_command->add_option("--seed", run_options.seed, "Seed of every random choice (default 0)");
  run_command->add_option("--trace", run_options.trace,
                          "Where the trace goes: a file, or - (default)");
  run_command->add_flag("--dofs", run_options.dofs, "Also trace every actor's pose every step");
  run_command->add_option("--directives", run_options.directives,
                          "A file of lines TIME ACTOR COMMAND to direct actors");

  improv::apps::PlotOptions plot_options;
  auto* plot_command =
      app.add_subcommand("plot", "Draw an actor's DOFs and group weights over time as an SVG");
  plot_command->add_option("files", plot_options.files, "Scene files (.improv)")->required();
  plot_command->add_option("--actor", plot_options.actor,
                           "The actor (default: the first with a body)");
  plot_command->add_option("--dof", plot_options.dofs,
                           "A DOF to draw, like R_UP_ARM.pitch (repeatable)");
  plot_command->add_option("--group", plot_options.groups,
                           "An action group whose weights to draw (repeatable)");
  plot_command->add_option("--seconds", plot_options.seconds, "Stage seconds (default 10)")
      ->check(CLI::NonNegativeNumber);
  plot_command->add_option("--rate", plot_options.rate, "Steps per second (default 60)")
      ->check(CLI::PositiveNumber);
  plot_command->add_option("--seed", plot_options.seed, "Seed (default 0)");
  plot_command->add_option("--directives", plot_options.directives,
                           "A file of lines TIME ACTOR COMMAND");
  plot_command->add_option("--out", plot_options.out, "The SVG file to write (default curves.svg)");

  CLI11_PARSE(app, argc, argv);
  if (plot_command->parsed()) return improv::apps::plot(plot_options);
  if (check_command->parsed()) return check(check_files);
  if (run_command->parsed()) return run(run_options);
  return 0;
}
