// The improv command: check, run and serve scenes.

#include <fmt/format.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "lang/loader.h"
#include "plot.h"
#include "server/viewer_server.h"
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

struct ServeCommand {
  std::vector<std::string> files;
  std::uint16_t port = 8080;
  std::uint64_t seed = 0;
  double rate = 60;
};

int serve(const ServeCommand& options) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  auto scene = improv::lang::load_scene(options.files, sources, diagnostics);
  std::fputs(diagnostics.render(sources).c_str(), stderr);
  if (!scene) {
    fmt::print(stderr, "{} error{}\n", diagnostics.error_count(),
               diagnostics.error_count() == 1 ? "" : "s");
    return 1;
  }
  // Ctrl-C and SIGTERM stop the server cleanly: a thread waits for them (a signal handler may
  // not touch the server itself).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  improv::server::ServeOptions serve_options;
  serve_options.port = options.port;
  serve_options.seed = options.seed;
  serve_options.rate = options.rate;
  serve_options.web_root = IMPROV_WEB_ROOT;
  serve_options.sources = &sources;
  std::unique_ptr<improv::server::ViewerServer> server;
  try {
    server = std::make_unique<improv::server::ViewerServer>(*scene, serve_options);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: cannot serve on 127.0.0.1:{}: {}\n", options.port, e.what());
    return 1;
  }
  fmt::print("Improv is serving {} at http://127.0.0.1:{}/ (Ctrl-C stops it)\n",
             options.files.front(), server->port());
  std::fflush(stdout);
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    server->stop();
  });
  server->run();
  pthread_kill(waiter.native_handle(), SIGTERM);  // if run() ended otherwise, end the waiter
  waiter.join();
  fmt::print("stopped\n");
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

  ServeCommand serve_options;
  auto* serve_command =
      app.add_subcommand("serve", "Run a scene in real time and serve it to browsers");
  serve_command->add_option("files", serve_options.files, "Scene files (.improv)")->required();
  serve_command->add_option("--port", serve_options.port,
                            "Port on 127.0.0.1 (default 8080; 0: any free port)");
  serve_command->add_option("--seed", serve_options.seed, "Seed (default 0)");
  serve_command->add_option("--rate", serve_options.rate, "Steps per second (default 60)")
      ->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  if (serve_command->parsed()) return serve(serve_options);
  if (plot_command->parsed()) return improv::apps::plot(plot_options);
  if (check_command->parsed()) return check(check_files);
  if (run_command->parsed()) return run(run_options);
  return 0;
}
