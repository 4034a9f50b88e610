// The improv command: check, run and serve scenes, and serve editors (lsp).

#include <fmt/format.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>

#include "base/read_file.h"
#include "creds.h"
#include "import.h"
#include "io/motion_files.h"
#include "lang/aliasing.h"
#include "lang/loader.h"
#include "live_reload.h"
#include "lsp.h"
#include "net/permissions.h"
#include "net/stage_keys.h"
#include "net/stage_node.h"
#include "plot.h"
#include "report.h"
#include "server/viewer_server.h"
#include "share.h"
#include "speech.h"
#include "speech/soundtrack.h"
#include "world/directives.h"
#include "world/live_stage.h"
#include "world/stage.h"
#include "world/trace.h"

namespace {

// Bounds of the numbers the command line takes: a run ends, and a step is not absurdly short.
constexpr double kMaxSeconds = 1e6;
constexpr double kMaxRate = 10000;
// More threads than this would only wait for each other (a stage cuts each phase into a few
// pieces a thread).
constexpr int kMaxThreads = 256;

// A check that an option is a finite number from `low` to `high` (above `low` when `above`),
// so that "nan", "inf" or "1e300" is an error naming the option, not a run without end.
CLI::Validator number_from(double low, double high, bool above) {
  std::string range = above ? fmt::format("above {} and at most {}", low, high)
                            : fmt::format("from {} to {}", low, high);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0;
        auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        bool number = error == std::errc() && end == text.data() + text.size();
        if (number && std::isfinite(value) && (above ? value > low : value >= low) && value <= high)
          return "";
        return fmt::format("must be a number {}, not {}", range, text);
      },
      "", "");
}

// A check that an option is a whole number from 0 to `high`, written in digits only (so that
// "-1" or a seed past 2^64 is an error, not silently another number).
template <typename Integer>
CLI::Validator whole_number(Integer high = std::numeric_limits<Integer>::max()) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        Integer value = 0;
        auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        bool whole = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (whole && error == std::errc() && end == text.data() + text.size() && value <= high)
          return "";
        return fmt::format("must be a whole number from 0 to {}, not {}", high, text);
      },
      "", "");
}

int check(const std::vector<std::string>& files, double rate, int max_errors) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  improv::io::MotionFiles motion(sources);
  auto scene = improv::lang::load_scene(files, sources, diagnostics, nullptr, &motion);
  if (scene) improv::lang::warn_signals_faster_than_steps(*scene, rate, diagnostics);
  if (improv::apps::report(diagnostics, sources, max_errors) || !scene) return 1;
  fmt::print("{}\n", scene->summary());
  return 0;
}

// Where a trace goes: standard output for "-", else the file, created or emptied.
struct TraceFile {
  std::FILE* out = nullptr;
  std::string where;

  bool open(const std::string& path) {
    if (path == "-") {
      out = stdout, where = "standard output";
      return true;
    }
    where = path;
    out = std::fopen(path.c_str(), "wb");
    if (!out) fmt::print(stderr, "error: cannot write {}: {}\n", where, std::strerror(errno));
    return out != nullptr;
  }
  // Flushes and closes it; false, with the reason on standard error, when anything written was
  // lost.
  bool close(improv::world::Trace& trace) {
    int error = trace.flush();
    if (out != stdout && std::fclose(out) != 0 && error == 0) error = errno;
    out = nullptr;
    if (error == 0) return true;
    fmt::print(stderr, "error: cannot write the trace to {}: {}\n", where, std::strerror(error));
    return false;
  }
};

struct RunOptions {
  std::vector<std::string> files;
  double seconds = 10;
  double rate = 60;
  std::uint64_t seed = 0;
  std::string trace = "-";
  bool dofs = false;
  std::string directives;
  std::string audio;  // a WAV file for the run's sound track; "" for none
  int max_errors = improv::apps::kDefaultMaxErrors;
  int threads = 0;  // the stage's threads; 0: the machine's cores
};

int run(const RunOptions& options) {
  improv::SourceSet sources;
  improv::Diagnostics diagnostics;
  improv::io::MotionFiles motion(sources);
  auto scene = improv::lang::load_scene(options.files, sources, diagnostics, nullptr, &motion);
  if (scene) improv::lang::warn_signals_faster_than_steps(*scene, options.rate, diagnostics);
  std::vector<improv::world::Directive> directives;
  if (scene && !options.directives.empty()) {
    if (auto text = improv::read_file(options.directives, {}, diagnostics)) {
      auto parsed = improv::world::parse_directives(options.directives, std::move(*text), *scene,
                                                    sources, diagnostics);
      if (parsed) directives = std::move(*parsed);
    }
  }
  if (improv::apps::report(diagnostics, sources, options.max_errors) || !scene) return 1;
  TraceFile file;
  if (!file.open(options.trace)) return 1;
  // The sound track's file is opened first, so that a path that cannot be written fails before
  // the run rather than after it.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> audio(nullptr, &std::fclose);
  if (!options.audio.empty()) {
    audio.reset(std::fopen(options.audio.c_str(), "wb"));
    if (!audio) {
      fmt::print(stderr, "error: cannot write the sound track to {}: {}\n", options.audio,
                 std::strerror(errno));
      return 1;
    }
  }
  auto speech = improv::apps::open_speech();
  improv::speech::Soundtrack soundtrack;
  if (speech && audio) {
    speech->on_heard([&](double now, const improv::speech::Utterance& said) {
      soundtrack.add(now, said.samples);
    });
  }
  improv::world::StageOptions stage_options{options.rate, options.seed, true};
  stage_options.threads = options.threads;
  improv::world::Stage stage(*scene, stage_options);
  stage.speak_with(speech.get());
  improv::world::Trace trace(file.out, options.dofs);
  stage.observe(&trace);
  for (auto& d : directives) stage.direct(d);
  stage.start();
  auto steps = static_cast<std::uint64_t>(std::llround(options.seconds * stage.rate()));
  // A trace that cannot be written ends the run: nobody would see the rest.
  for (std::uint64_t i = 0; i < steps && trace.write_error() == 0; ++i) stage.step();
  if (audio) {
    std::string error;
    if (!soundtrack.write_wav(audio.get(), stage.time(), &error) ||
        std::fclose(audio.release()) != 0) {
      if (error.empty()) error = std::strerror(errno);
      fmt::print(stderr, "error: cannot write the sound track to {}: {}\n", options.audio, error);
      file.close(trace);
      return 1;
    }
  }
  return file.close(trace) ? 0 : 1;
}

struct ServeCommand {
  std::vector<std::string> files;
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  std::vector<std::string> players;  // actors to print a player's URL for
  std::vector<std::string> hosts, origins;
  std::uint64_t seed = 0;
  double rate = 60;
  int threads = 0;  // the stage's threads; 0: the machine's cores
  int max_errors = improv::apps::kDefaultMaxErrors;
  bool no_page = false;    // no HTTP server: a headless stage (with --trace, --seconds)
  bool no_reload = false;  // --no-reload: the scene's files are not watched
  bool edit = false;       // --edit: the director's page has an editor of the scene's files
  double seconds = improv::world::LiveStage::kForever;
  std::string trace;  // "" for none, "-" for standard output
  bool dofs = false;
  std::string nats;   // a NATS server's URL: the stage on NATS (docs/NETWORK.md); "" for none
  std::string stage;  // the stage's name there; "": the first scene file's stem
  std::string minds = "all";  // the actors whose minds this node asks for: all, none or A,B,…
  bool bodies = false;        // --bodies: --minds none
  std::string creds;          // a credentials file of `improv creds`; "" for none
  std::string domain;         // the JetStream domain of the stage's bucket (across a leaf link)
  std::string ca;             // --nats-ca: more authorities to trust for TLS; "" for none
  std::string cert, key;      // --nats-cert, --nats-key: a client certificate for TLS; "" for none
};

// The actors whose minds `--minds` asks for ([actor]), or nothing, with the reason on standard
// error, when it names an actor the scene lacks. `bodies`: --bodies, the same as `--minds none`.
std::optional<std::vector<bool>> wanted_minds(const improv::lang::Scene& scene,
                                              const std::string& minds, bool bodies) {
  if (bodies || minds == "none") return std::vector<bool>(scene.actors.size(), false);
  if (minds == "all") return std::vector<bool>(scene.actors.size(), true);
  std::vector<bool> wanted(scene.actors.size(), false);
  std::string_view rest = minds;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string name(rest.substr(0, comma));
    const improv::lang::Id actor = scene.actor_named(name);
    if (actor == improv::lang::kNoId) {
      fmt::print(stderr, "error: --minds: the scene has no actor \"{}\"\n", name);
      return std::nullopt;
    }
    wanted[actor] = true;
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
  }
  return wanted;
}

// A trace of the live stage that stops it when the trace can no longer be written.
class LiveTrace final : public improv::world::LiveStage::Adapter {
 public:
  LiveTrace(improv::world::LiveStage& live, improv::world::Trace& trace)
      : live_(live), trace_(trace) {}
  void stepped() override {
    if (trace_.write_error() != 0) live_.stop();
  }

 private:
  improv::world::LiveStage& live_;
  improv::world::Trace& trace_;
};

int serve(const ServeCommand& options) {
  // The scene, its files and its stage live on the heap: a live reload replaces them.
  improv::apps::LoadedStage loaded;
  loaded.sources = std::make_unique<improv::SourceSet>();
  improv::SourceSet& sources = *loaded.sources;
  improv::Diagnostics diagnostics;
  improv::io::MotionFiles motion(sources);
  auto first = improv::lang::load_scene(options.files, sources, diagnostics, nullptr, &motion,
                                        &loaded.files);
  if (first) improv::lang::warn_signals_faster_than_steps(*first, options.rate, diagnostics);
  std::fputs(diagnostics.render(sources, improv::apps::render_limits(options.max_errors)).c_str(),
             stderr);
  if (!first) {
    fmt::print(stderr, "{} error{}\n", diagnostics.error_count(),
               diagnostics.error_count() == 1 ? "" : "s");
    return 1;
  }
  loaded.scene = std::make_unique<improv::lang::Scene>(std::move(*first));
  improv::lang::Scene* scene = loaded.scene.get();
  // What it prints may go to a pipe that closes (`improv serve … | head`): a write then fails
  // instead of ending the server.
  std::signal(SIGPIPE, SIG_IGN);
  // Ctrl-C and SIGTERM stop the server cleanly: a thread waits for them (a signal handler may
  // not touch the server itself).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::vector<improv::lang::Id> players;
  for (const std::string& name : options.players) {
    const improv::lang::Id actor = scene->actor_named(name);
    if (actor == improv::lang::kNoId) {
      fmt::print(stderr, "error: --player {}: the scene has no such actor\n", name);
      return 1;
    }
    players.push_back(actor);
  }
  const bool networked = !options.nats.empty();
  std::unique_ptr<improv::net::StageNode> node;
  std::optional<std::vector<bool>> wanted;
  if (networked) {
    wanted = wanted_minds(*scene, options.minds, options.bodies);
    if (!wanted) return 1;
    if (options.edit && std::find(wanted->begin(), wanted->end(), true) == wanted->end()) {
      fmt::print(stderr,
                 "error: --edit needs a node that runs minds: a node of bodies only runs "
                 "the scene that the mind nodes publish\n");
      return 1;
    }
    improv::net::NodeOptions node_options;
    node_options.connect.url = options.nats;
    // A stage's name as a subject token: "my scene.improv" is the stage my_scene.
    node_options.stage = improv::net::subject_token(
        options.stage.empty() ? std::filesystem::path(options.files.front()).stem().string()
                              : options.stage);
    node_options.connect.name = fmt::format("improv {}", node_options.stage);
    node_options.domain = options.domain;
    if (!options.creds.empty()) {
      improv::Diagnostics diagnostics;
      auto text = improv::read_file(options.creds, {}, diagnostics);
      auto credentials = text ? improv::net::parse_credentials(*text)
                              : improv::net::Result<improv::net::UserPassword>(improv::net::Error{
                                    improv::net::ErrorKind::invalid, 0,
                                    std::string("cannot read it: ") + std::strerror(errno)});
      if (!credentials) {
        fmt::print(stderr, "error: --creds {}: {}\n", options.creds, credentials.error().text);
        return 1;
      }
      node_options.connect.credentials = std::move(*credentials);
    }
    node_options.connect.tls = {options.ca, options.cert, options.key};
    node_options.minds = std::find(wanted->begin(), wanted->end(), true) != wanted->end();
    node_options.proposed = {std::chrono::system_clock::now(), options.rate, options.seed,
                             improv::net::scene_digest(sources)};
    auto opened = improv::net::StageNode::open(std::move(node_options));
    if (!opened) {
      fmt::print(stderr, "error: cannot join the stage on {}: {}\n", options.nats,
                 improv::net::describe(opened.error()));
      // A TLS handshake that failed on the server's certificate, with only the system's
      // authorities to check it against (a hostname mismatch is no matter of authorities).
      const improv::net::Error& error = opened.error();
      if (options.ca.empty() && error.text.find("SSL handshake error") != std::string::npos &&
          error.text.find("certificate") != std::string::npos &&
          error.text.find("hostname mismatch") == std::string::npos) {
        fmt::print(stderr,
                   "note: the server's certificate is not signed by an authority this machine "
                   "trusts; when your own authority signed it, give its certificate with "
                   "--nats-ca FILE\n");
      }
      return 1;
    }
    node = std::move(*opened);
    if (const auto& published = node->published()) {
      // The stage was reloaded since it began: it runs the files its bucket holds, not these.
      std::string report;
      auto reloaded = improv::apps::load_published(*published, options.files.front(),
                                                   options.max_errors, report);
      std::fputs(report.c_str(), stderr);
      if (!reloaded) {
        fmt::print(stderr,
                   "error: the stage {} runs a scene reloaded since it began, which does "
                   "not load here\n",
                   node->name());
        return 1;
      }
      fmt::print(stderr,
                 "note: the stage {} was reloaded since it began: this node runs the "
                 "files its bucket holds, not {}\n",
                 node->name(), options.files.front());
      loaded = std::move(*reloaded);
      scene = loaded.scene.get();
      wanted = wanted_minds(*scene, options.minds, options.bodies);
      if (!wanted) return 1;
    }
  }
  // The program owns the stage; the page's server, the trace and the replication plug into it.
  improv::world::StageOptions stage_options{options.rate, options.seed, true};
  stage_options.threads = options.threads;
  if (node) {
    stage_options.rate = node->record().rate;
    stage_options.seed = node->record().seed;
    stage_options.minds_here.assign(scene->actors.size(), false);  // attach() claims them
  }
  auto speech = improv::apps::open_speech();
  loaded.stage = std::make_unique<improv::world::Stage>(*scene, stage_options);
  improv::world::Stage& stage = *loaded.stage;  // until a live reload replaces it
  stage.speak_with(speech.get());
  improv::world::LiveStage live(stage, *scene);
  if (node) {
    if (improv::net::Status attached = node->attach(live, *wanted); !attached) {
      fmt::print(stderr, "error: cannot join the stage on {}: {}\n", options.nats,
                 improv::net::describe(attached.error()));
      return 1;
    }
  }
  TraceFile file;
  std::unique_ptr<improv::world::Trace> trace;
  std::unique_ptr<LiveTrace> trace_stopper;
  if (!options.trace.empty()) {
    if (!file.open(options.trace)) return 1;
    trace = std::make_unique<improv::world::Trace>(file.out, options.dofs);
    stage.observe(trace.get());
    trace_stopper = std::make_unique<LiveTrace>(live, *trace);
    live.plug(trace_stopper.get());
  }
  // What the server prints goes where the trace does not.
  std::FILE* say = options.trace == "-" ? stderr : stdout;
  std::unique_ptr<improv::server::ViewerServer> server;
  if (!options.no_page) {
    improv::server::ServeOptions serve_options;
    serve_options.players = players;
    serve_options.host = options.host;
    serve_options.hosts = options.hosts;
    serve_options.origins = options.origins;
    serve_options.port = options.port;
    serve_options.web_root = improv::apps::web_root();
    serve_options.sources = loaded.sources.get();
    serve_options.edit = options.edit;
    serve_options.files = options.files;
    serve_options.motion = [](improv::SourceSet& sources) {
      return std::make_unique<improv::io::MotionFiles>(sources);
    };
    try {
      server = std::make_unique<improv::server::ViewerServer>(live, serve_options);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: cannot serve on {}:{}: {}\n", options.host, options.port,
                 e.what());
      return 1;
    }
    // The director's URL first; the page needs its token (docs/PROTOCOL.md, "Roles").
    const improv::server::ViewerServer::Tokens& tokens = server->tokens();
    fmt::print(say, "Improv is serving {} at {} (Ctrl-C stops it)\n", options.files.front(),
               server->url(tokens.director));
    fmt::print(say, "  to watch only: {}\n", server->url(tokens.viewer));
    for (std::size_t i = 0; i < options.players.size(); ++i) {
      fmt::print(say, "  to play {}: {}\n", options.players[i], server->url(tokens.players[i]));
    }
    if (options.edit) {
      fmt::print(say, "  the director's page edits the scene's files in {}\n",
                 std::filesystem::absolute(options.files.front()).parent_path().string());
    }
    if (!server->loopback_only()) {
      fmt::print(say,
                 "  serving beyond this machine: whoever has one of these URLs may do what it "
                 "allows\n");
    }
  } else {
    fmt::print(say, "Improv is running {} without a page (Ctrl-C stops it)\n",
               options.files.front());
  }
  if (node) fmt::print(say, "  on the stage {} at {}\n", node->name(), options.nats);
  // On NATS, a node follows the scenes other nodes publish even when it watches no file.
  std::unique_ptr<improv::apps::LiveReload> reload;
  if (!options.no_reload || node) {
    reload = std::make_unique<improv::apps::LiveReload>(live, options.files, std::move(loaded),
                                                        stage_options, server.get(),
                                                        options.max_errors, say, node.get());
  }
  // A node that runs no mind shows what the mind nodes run: it has no reload of its own to give.
  if (!options.no_reload &&
      (!node || std::find(wanted->begin(), wanted->end(), true) != wanted->end())) {
    if (reload->watch()) {
      std::fputs(node ? "  publishing the scene on the stage when its files are saved\n"
                      : "  reloading the scene when its files are saved\n",
                 say);
    }
  }
  std::fflush(say);
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    live.stop();
  });
  live.run(options.seconds);
  pthread_kill(waiter.native_handle(), SIGTERM);  // if run() ended otherwise, end the waiter
  waiter.join();
  server.reset();
  reload.reset();  // the stage the server showed, when a reload made it
  if (node && node->dropped_writes() > 0) {
    fmt::print(stderr,
               "warning: {} writes to the stage's bucket were dropped: the NATS server did not "
               "keep up (each key was written again at its next change)\n",
               node->dropped_writes());
  }
  if (node && node->failed_writes() > 0) {
    std::optional<improv::net::Error> last = node->last_write_error();
    fmt::print(stderr, "warning: {} writes to the stage were refused or failed; the last: {}\n",
               node->failed_writes(), last ? improv::net::describe(*last) : "unknown");
  }
  node.reset();  // sends what the last steps changed, then frees the minds it ran
  if (trace && !file.close(*trace)) return 1;
  fmt::print(say, "stopped\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Improv: scripting interactive actors (Perlin & Goldberg, SIGGRAPH 1996)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "improv " IMPROV_VERSION " (" IMPROV_COMMIT ")");
  // The options several subcommands share, each with its check.
  auto add_seconds = [](CLI::App* command, double& seconds) {
    command->add_option("--seconds", seconds, "Stage seconds to run, 0 to 1000000 (default 10)")
        ->check(number_from(0, kMaxSeconds, false));
  };
  auto add_rate = [](CLI::App* command, double& rate) {
    command->add_option("--rate", rate, "Steps per second, above 0 and at most 10000 (default 60)")
        ->check(number_from(0, kMaxRate, true));
  };
  auto add_seed = [](CLI::App* command, std::uint64_t& seed) {
    command
        ->add_option("--seed", seed,
                     "Seed of every random choice, 0 to 18446744073709551615 (default 0)")
        ->check(whole_number<std::uint64_t>());
  };
  auto add_threads = [](CLI::App* command, int& threads) {
    command
        ->add_option(
            "--threads", threads,
            fmt::format("Threads that step the minds and bodies, 0 to {}; the trace is the "
                        "same for any number (default 0: one a core of the machine)",
                        kMaxThreads))
        ->check(whole_number<int>(kMaxThreads));
  };
  auto add_max_errors = [](CLI::App* command, int& max_errors) {
    command
        ->add_option("--max-errors", max_errors,
                     "Errors shown per file, then a count of the rest (default 20; 0: all)")
        ->check(whole_number<int>());
  };

  std::vector<std::string> check_files;
  int check_max_errors = improv::apps::kDefaultMaxErrors;
  auto* check_command =
      app.add_subcommand("check", "Check scene files and print what the scene holds");
  check_command->add_option("files", check_files, "Scene files (.improv)")->required();
  double check_rate = 60;
  add_rate(check_command, check_rate);
  add_max_errors(check_command, check_max_errors);

  std::string import_path;
  int import_max_errors = improv::apps::kDefaultMaxErrors;
  auto* import_command = app.add_subcommand(
      "import", "Print what a motion or model file holds and the define lines to paste");
  import_command->add_option("file", import_path, "A motion file (.bvh) or model (.glb, .gltf)")
      ->required();
  add_max_errors(import_command, import_max_errors);

  RunOptions run_options;
  auto* run_command = app.add_subcommand("run", "Run a scene headless and write its trace");
  run_command->add_option("files", run_options.files, "Scene files (.improv)")->required();
  add_seconds(run_command, run_options.seconds);
  add_rate(run_command, run_options.rate);
  add_seed(run_command, run_options.seed);
  add_threads(run_command, run_options.threads);
  run_command->add_option("--trace", run_options.trace,
                          "Where the trace goes: a file, or - (default)");
  run_command->add_flag("--dofs", run_options.dofs, "Also trace every actor's pose every step");
  run_command->add_option("--audio", run_options.audio,
                          "Write the run's sound track (every say at its stage time, mixed) to "
                          "this mono 16-bit WAV file");
  const std::string at_most = fmt::format(" (at most {} MiB)", improv::kMaxFileBytes >> 20);
  run_command->add_option("--directives", run_options.directives,
                          "A file of lines TIME ACTOR COMMAND to direct actors" + at_most);
  add_max_errors(run_command, run_options.max_errors);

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
  add_seconds(plot_command, plot_options.seconds);
  add_rate(plot_command, plot_options.rate);
  add_seed(plot_command, plot_options.seed);
  plot_command->add_option("--directives", plot_options.directives,
                           "A file of lines TIME ACTOR COMMAND" + at_most);
  plot_command->add_option("--out", plot_options.out, "The SVG file to write (default curves.svg)");
  add_max_errors(plot_command, plot_options.max_errors);

  ServeCommand serve_options;
  auto* serve_command =
      app.add_subcommand("serve", "Run a scene in real time and serve it to browsers");
  serve_command->add_option("files", serve_options.files, "Scene files (.improv)")->required();
  serve_command->add_option("--port", serve_options.port,
                            "Port to serve on (default 8080; 0: any free port)");
  serve_command->add_option("--host", serve_options.host,
                            "Address to serve on (default 127.0.0.1, this machine only)");
  serve_command->add_option("--player", serve_options.players,
                            "Also print the URL of a player who directs only this actor "
                            "(repeatable)");
  serve_command->add_option("--allow-host", serve_options.hosts,
                            "A name besides this machine's that pages may use to reach it "
                            "(repeatable)");
  serve_command->add_option("--allow-origin", serve_options.origins,
                            "An origin (http://name:port) whose pages may connect (repeatable)");
  add_seed(serve_command, serve_options.seed);
  add_threads(serve_command, serve_options.threads);
  add_rate(serve_command, serve_options.rate);
  auto* serve_no_page =
      serve_command->add_flag("--no-page", serve_options.no_page,
                              "Serve no page: run the stage headless (with --trace, --seconds)");
  auto* serve_no_reload = serve_command->add_flag(
      "--no-reload", serve_options.no_reload,
      "Do not reload the scene when its files are saved (with --nats: do not publish them; the "
      "scenes other nodes publish are still followed)");
  serve_command
      ->add_flag("--edit", serve_options.edit,
                 "Give the director's page an editor of the scene's files, which saves them "
                 "(only they, only in their folder) and reloads the stage")
      ->excludes(serve_no_page)
      ->excludes(serve_no_reload);
  serve_command
      ->add_option("--seconds", serve_options.seconds,
                   "Stop cleanly after this many stage seconds, 0 to 1000000 (default: run "
                   "until Ctrl-C)")
      ->check(number_from(0, kMaxSeconds, false));
  auto* serve_trace =
      serve_command->add_option("--trace", serve_options.trace,
                                "Also write the trace (JSON Lines, docs/TRACE.md) to FILE, or - "
                                "for standard output");
  serve_command
      ->add_flag("--dofs", serve_options.dofs,
                 "With --trace, also a pose event per actor every step")
      ->needs(serve_trace);
  add_max_errors(serve_command, serve_options.max_errors);
  auto* serve_nats = serve_command->add_option(
      "--nats", serve_options.nats,
      "Put the stage on this NATS server (nats://HOST:PORT, or tls://HOST:PORT for TLS; with "
      "JetStream): docs/NETWORK.md");
  serve_command
      ->add_option("--stage", serve_options.stage,
                   "With --nats, the stage's name, 1 to 64 bytes, any but A-Z a-z 0-9 _ - "
                   "as _ (default: the first scene file's name without .improv)")
      ->needs(serve_nats);
  auto* serve_minds = serve_command
                          ->add_option("--minds", serve_options.minds,
                                       "With --nats, the actors whose minds this node runs: "
                                       "all (default: every one no other node runs), none, or "
                                       "names separated by commas")
                          ->needs(serve_nats);
  serve_command->add_flag("--bodies", serve_options.bodies, "With --nats, the same as --minds none")
      ->needs(serve_nats)
      ->excludes(serve_minds);
  serve_command
      ->add_option("--nats-domain", serve_options.domain,
                   "With --nats, the JetStream domain of the server that holds the stage (a hub "
                   "reached through a leaf server: docs/DEPLOY.md)")
      ->needs(serve_nats);
  serve_command
      ->add_option("--creds", serve_options.creds,
                   "With --nats, connect as the user of this credentials file of `improv creds`")
      ->needs(serve_nats);
  serve_command
      ->add_option("--nats-ca", serve_options.ca,
                   "With --nats, connect by TLS, trusting the authorities of this file (PEM) "
                   "as well as the system's to have signed the server's certificate: "
                   "docs/DEPLOY.md")
      ->needs(serve_nats);
  auto* serve_cert = serve_command
                         ->add_option("--nats-cert", serve_options.cert,
                                      "With --nats, connect by TLS and show this client "
                                      "certificate (PEM) to a server that verifies clients")
                         ->needs(serve_nats);
  auto* serve_key =
      serve_command
          ->add_option("--nats-key", serve_options.key, "With --nats-cert, its private key (PEM)")
          ->needs(serve_cert);
  serve_cert->needs(serve_key);

  improv::apps::CredsOptions creds_options;
  auto* creds_command = app.add_subcommand(
      "creds",
      "Write a stage's NATS account (for nats-server) and a credentials file per role: director, "
      "viewer, each --player, each --mind-node (docs/NETWORK.md, \"Security\")");
  creds_command->add_option("files", creds_options.files, "Scene files (.improv)")->required();
  creds_command
      ->add_option("--stage", creds_options.stage,
                   "The stage's name as serve has it (1 to 64 bytes, any but A-Z a-z 0-9 _ - as _)")
      ->required();
  creds_command->add_option("--out", creds_options.out,
                            "The folder to write them to (default: the current one)");
  creds_command->add_option("--player", creds_options.players,
                            "Also a credential that directs only this actor (repeatable)");
  creds_command->add_option("--mind-node", creds_options.minds,
                            "Also a credential NAME that runs the minds of these actors, given as "
                            "NAME=ACTOR,ACTOR,... (repeatable)");
  creds_command->add_option("--nats-domain", creds_options.domain,
                            "Also grant the subjects of this JetStream domain, for nodes that "
                            "reach the bucket's server across a leaf link (serve --nats-domain)");
  add_max_errors(creds_command, creds_options.max_errors);

  auto* lsp_command = app.add_subcommand(
      "lsp",
      "Be a language server for editors (LSP on standard input and output): diagnostics, "
      "symbols, formatting, definitions, references, rename, hover, completion");

  CLI11_PARSE(app, argc, argv);
  int code = 0;
  if (serve_command->parsed()) code = serve(serve_options);
  if (plot_command->parsed()) code = improv::apps::plot(plot_options);
  if (check_command->parsed()) code = check(check_files, check_rate, check_max_errors);
  if (import_command->parsed()) code = improv::apps::import_file(import_path, import_max_errors);
  if (run_command->parsed()) code = run(run_options);
  if (creds_command->parsed()) code = improv::apps::creds(creds_options);
  if (lsp_command->parsed()) return improv::apps::lsp();
  // What was printed must have gone out: a full disk or a closed standard output is a failure.
  if (code == 0 && (std::fflush(stdout) != 0 || std::ferror(stdout))) {
    fmt::print(stderr, "error: cannot write to standard output: {}\n", std::strerror(errno));
    return 1;
  }
  return code;
}
