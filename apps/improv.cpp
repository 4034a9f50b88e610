// The improv command: check, run and serve scenes.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "lang/loader.h"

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Improv: scripting interactive actors (Perlin & Goldberg, SIGGRAPH 1996)"};
  app.require_subcommand(1);

  std::vector<std::string> check_files;
  auto* check_command =
      app.add_subcommand("check", "Check scene files and print what the scene holds");
  check_command->add_option("files", check_files, "Scene files (.improv)")->required();

  CLI11_PARSE(app, argc, argv);
  if (check_command->parsed()) return check(check_files);
  return 0;
}
