// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include "server/viewer_server.h"
// clang-format on

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "server/inspector.h"
#include "world/directives.h"
#include "world/stage.h"
#include "world/trace.h"

namespace improv::server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

// A client that reads no more than this many messages behind is disconnected: a closed tab or
// a stuck page must not make the server hold memory without bound.
constexpr std::size_t kMaxQueued = 2048;
// Pose frames are only worth the newest: past this many queued, older ones are dropped.
constexpr std::size_t kMaxQueuedPoses = 2;
// A late stage catches up by at most this many steps at once, then lets time slip.
constexpr int kMaxCatchUp = 10;

std::string_view content_type(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

std::string color_of(const lang::Scene& scene, Symbol color) {
  return color.valid() ? scene.names.text(color) : "#b0b0b0";
}

// The scene as the page needs it: actors with their bodies, groups, properties; places.
nlohmann::json describe(const world::Stage& stage) {
  const lang::Scene& scene = stage.scene();
  using nlohmann::json;
  json actors = json::array();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    const lang::Actor& actor = scene.actors[a];
    json parts = json::array();
    if (actor.model != lang::kNoId) {
      for (const lang::Part& p : scene.models[actor.model].parts) {
        parts.push_back({{"name", scene.names.text(p.name)},
                         {"parent", p.parent == lang::kNoId ? -1 : static_cast<int>(p.parent)},
                         {"size", {p.size.x, p.size.y, p.size.z}},
                         {"center", {p.center.x, p.center.y, p.center.z}},
                         {"shape", p.shape.valid() ? scene.names.text(p.shape) : "box"},
                         {"color", color_of(scene, p.color)}});
      }
    }
    json groups = json::array();
    for (lang::Id g : actor.groups) {
      const lang::Group& group = scene.groups[g];
      json members = json::array();
      for (lang::Id m : group.members) {
        members.push_back(scene.names.text(group.kind == lang::GroupKind::actions
                                               ? scene.actions[m].name
                                               : scene.scripts[m].name));
      }
      groups.push_back({{"name", scene.names.text(group.name)},
                        {"kind", group.kind == lang::GroupKind::actions ? "actions" : "scripts"},
                        {"implicit", group.implicit},
                        {"members", members}});
    }
    json properties = json::object();
    for (const lang::PropertyInit& init : actor.properties) {
      if (init.argument) continue;
      if (init.value.kind == lang::Value::Kind::number) {
        properties[scene.names.text(init.name)] = init.value.number;
      }
    }
    actors.push_back({{"name", scene.names.text(actor.name)},
                      {"index", a},
                      {"player", a == scene.player},
                      {"prop", actor.prop},
                      {"parts", parts},
                      {"groups", groups},
                      {"properties", properties}});
  }
  json places = json::array();
  for (const lang::Place& p : scene.places) {
    places.push_back({{"name", scene.names.text(p.name)}, {"at", {p.at.x, p.at.y, p.at.z}}});
  }
  return {{"type", "hello"},
          {"version", 1},
          {"rate", stage.rate()},
          {"actors", actors},
          {"places", places}};
}

}  // namespace

struct ViewerServer::Impl : world::Observer {
  struct Message {
    std::shared_ptr<const std::string> bytes;
    bool binary = false;
  };

  class Session : public std::enable_shared_from_this<Session> {
   public:
    Session(Impl& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {}

    void start(http::request<http::string_body> request) {
      ws_.read_message_max(server_.options.max_message);
      ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) {
        if (error) return;
        self->server_.sessions.insert(self);
        self->send(std::make_shared<const std::string>(self->server_.hello), false);
        for (const auto& [key, widget] : self->server_.widgets) self->send(widget, false);
        self->read();
      });
    }

    void send(std::shared_ptr<const std::string> bytes, bool binary) {
      if (closed_) return;
      if (binary) {
        std::size_t poses = 0;
        for (const Message& m : queue_) poses += m.binary;
        if (poses >= kMaxQueuedPoses) return;  // the client is behind: skip this frame
      }
      if (queue_.size() >= kMaxQueued) {
        close();
        return;
      }
      queue_.push_back({std::move(bytes), binary});
      if (queue_.size() == 1) write();
    }

    void close() {
      if (closed_) return;
      closed_ = true;
      server_.sessions.erase(shared_from_this());
      beast::error_code ignored;
      beast::get_lowest_layer(ws_).socket().close(ignored);
    }

    // The actor this client inspects, or kNoId.
    lang::Id inspected() const { return inspected_; }

   private:
    // A request of the protocol (a JSON object), not a directive: `inspect` for now.
    void request(const std::string& text) {
      auto m = nlohmann::json::parse(text, nullptr, false);
      auto type = m.is_object() ? m.find("type") : m.end();
      if (type == m.end() || !type->is_string() || *type != "inspect") {
        return send(server_.error_message("not a request: send {\"type\":\"inspect\",...}"), false);
      }
      auto actor = m.find("actor");
      if (actor == m.end() || actor->is_null()) {
        inspected_ = lang::kNoId;
        return;
      }
      lang::Id found =
          actor->is_string() ? server_.actor_named(actor->get<std::string>()) : lang::kNoId;
      if (found == lang::kNoId) return send(server_.error_message("no such actor"), false);
      inspected_ = found;
      send(std::make_shared<const std::string>(
               inspect_message(server_.stage, found, server_.options.sources)),
           false);
    }

    void write() {
      const Message& m = queue_.front();
      ws_.binary(m.binary);
      ws_.async_write(asio::buffer(*m.bytes),
                      [self = shared_from_this()](beast::error_code error, std::size_t) {
                        if (error) return self->close();
                        self->queue_.pop_front();
                        if (!self->queue_.empty() && !self->closed_) self->write();
                      });
    }

    void read() {
      ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t) {
        if (error == websocket::error::closed) return self->close();
        if (error == websocket::error::message_too_big) {
          self->send(self->server_.error_message("the message is too long"), false);
          return self->close();
        }
        if (error) return self->close();
        std::string text = beast::buffers_to_string(self->buffer_.data());
        self->buffer_.consume(self->buffer_.size());
        if (!self->ws_.got_text()) {
          self->send(self->server_.error_message("send directives as text messages"), false);
        } else if (!text.empty() && text.front() == '{') {
          self->request(text);
        } else {
          self->send(self->server_.direct(text), false);
        }
        self->read();
      });
    }

    Impl& server_;
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buffer_;
    std::deque<Message> queue_;
    bool closed_ = false;
    lang::Id inspected_ = lang::kNoId;
  };

  class HttpSession : public std::enable_shared_from_this<HttpSession> {
   public:
    HttpSession(Impl& server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {}

    void start() {
      stream_.expires_after(std::chrono::seconds(10));
      parser_.body_limit(server_.options.max_message);
      http::async_read(stream_, buffer_, parser_,
                       [self = shared_from_this()](beast::error_code error, std::size_t) {
                         if (error) return;
                         self->handle(self->parser_.release());
                       });
    }

   private:
    void handle(http::request<http::string_body> request) {
      if (websocket::is_upgrade(request) && request.target() == "/ws") {
        std::make_shared<Session>(server_, stream_.release_socket())->start(std::move(request));
        return;
      }
      auto response = std::make_shared<http::response<http::string_body>>(server_.serve(request));
      http::async_write(stream_, *response,
                        [self = shared_from_this(), response](beast::error_code, std::size_t) {
                          beast::error_code ignored;
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                        });
    }

    Impl& server_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    http::request_parser<http::string_body> parser_;
  };

  Impl(lang::Scene& scene, ServeOptions serve_options)
      : scene(scene),
        options(std::move(serve_options)),
        stage(scene, {options.rate, options.seed, true}),
        acceptor(io),
        timer(io) {
    tcp::endpoint endpoint(asio::ip::make_address(options.host), options.port);
    acceptor.open(endpoint.protocol());
    acceptor.set_option(asio::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen();
    stage.observe(this);
    hello = describe(stage).dump();
  }

  // --- the stage, paced by the wall clock -------------------------------------------------

  void tick() {
    auto now = Clock::now();
    auto due = static_cast<std::uint64_t>(std::chrono::duration<double>(now - started).count() *
                                          stage.rate());
    int steps = 0;
    while (stage.steps() + skipped < due && steps < kMaxCatchUp) {
      stage.step();
      ++steps;
    }
    if (stage.steps() + skipped < due) skipped = due - stage.steps();  // let time slip
    if (steps > 0) broadcast(pose_frame(), true);
    if (steps > 0 && stage.time() >= next_inspect) {
      next_inspect = stage.time() + 1 / std::max(1e-3, options.inspect_rate);
      send_inspections();
    }
    timer.expires_at(started +
                     std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                         static_cast<double>(stage.steps() + skipped + 1) / stage.rate())));
    timer.async_wait([this](beast::error_code error) {
      if (!error) tick();
    });
  }

  // Binary pose frame (docs/PROTOCOL.md): header, then every actor with a body.
  std::shared_ptr<const std::string> pose_frame() {
    frame.clear();
    auto put = [&](const void* data, std::size_t size) {
      frame.append(static_cast<const char*>(data), size);
    };
    const std::uint32_t magic = 0x56504d49, version = 1;  // "IMPV"
    const double t = stage.time();
    std::uint32_t count = 0;
    for (lang::Id a = 0; a < scene.actors.size(); ++a) count += stage.body(a) != nullptr;
    put(&magic, 4);
    put(&version, 4);
    put(&t, 8);
    put(&count, 4);
    for (lang::Id a = 0; a < scene.actors.size(); ++a) {
      const anim::Body* body = stage.body(a);
      if (!body) continue;
      std::span<const float> matrices = body->part_matrices();
      const std::uint32_t index = a, parts = static_cast<std::uint32_t>(matrices.size() / 16);
      put(&index, 4);
      put(&parts, 4);
      put(matrices.data(), matrices.size() * sizeof(float));
      // The deformations (SMILE, BLINK, ...): the DOFs after the parts' six each.
      const std::uint32_t deforms = static_cast<std::uint32_t>(body->dof_count() - 6 * parts);
      put(&deforms, 4);
      for (std::size_t d = 6 * parts; d < body->dof_count(); ++d) {
        float v = body->dof(d);
        put(&v, 4);
      }
    }
    return std::make_shared<const std::string>(frame);
  }

  // Each inspecting client gets its actor's inspect message (made once per actor).
  void send_inspections() {
    std::map<lang::Id, std::shared_ptr<const std::string>> made;
    std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
    for (auto& session : all) {
      lang::Id actor = session->inspected();
      if (actor == lang::kNoId) continue;
      auto& message = made[actor];
      if (!message) {
        message =
            std::make_shared<const std::string>(inspect_message(stage, actor, options.sources));
      }
      session->send(message, false);
    }
  }

  lang::Id actor_named(const std::string& name) const {
    Symbol symbol = scene.names.find(name);
    for (lang::Id a = 0; symbol.valid() && a < scene.actors.size(); ++a) {
      if (scene.actors[a].name == symbol) return a;
    }
    return lang::kNoId;
  }

  void broadcast(std::shared_ptr<const std::string> bytes, bool binary) {
    // Copy: a session may close (and leave the set) while it is sent to.
    std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
    for (auto& session : all) session->send(bytes, binary);
  }

  void on_event(const world::Stage& on, const mind::Event& event) override {
    std::string line = world::Trace::line(on, event);
    auto message = std::make_shared<const std::string>("{\"type\":\"event\"," + line.substr(1));
    // The widgets showing now, so that a page that connects later sees them too.
    if (event.kind == mind::Event::Kind::widget_show ||
        event.kind == mind::Event::Kind::widget_hide) {
      std::string key = std::to_string(event.actor) + '\n' + std::string(event.text);
      if (event.kind == mind::Event::Kind::widget_show)
        widgets[key] = message;
      else
        widgets.erase(key);
    }
    broadcast(message, false);
  }

  // --- what clients send ---------------------------------------------------------------------

  std::shared_ptr<const std::string> error_message(std::string_view message) {
    return std::make_shared<const std::string>(
        nlohmann::json{{"type", "error"}, {"message", message}}.dump());
  }

  // A directive, `"Otto" "Wave_left"`, checked by the front end and applied at the next step.
  std::shared_ptr<const std::string> direct(const std::string& text) {
    SourceSet sources;  // this message's only: a long session keeps nothing of it but its commands
    Diagnostics diagnostics;
    auto directive = world::parse_directive_line(text, stage.time(), scene, sources, diagnostics);
    if (!directive || diagnostics.has_errors()) {
      std::string rendered = diagnostics.render(sources);
      return error_message(rendered.empty() ? "not a directive" : rendered);
    }
    stage.direct(*directive);
    return std::make_shared<const std::string>(
        nlohmann::json{{"type", "ok"}, {"directive", text}}.dump());
  }

  http::response<http::string_body> serve(const http::request<http::string_body>& request) {
    namespace fs = std::filesystem;
    auto reply = [&](http::status status, std::string body, std::string_view type) {
      http::response<http::string_body> response{status, request.version()};
      response.set(http::field::content_type, std::string(type));
      response.set(http::field::cache_control, "no-store");
      response.keep_alive(false);
      response.body() = std::move(body);
      response.prepare_payload();
      return response;
    };
    if (request.method() != http::verb::get) {
      return reply(http::status::method_not_allowed, "GET only\n", "text/plain");
    }
    std::string target(request.target());
    if (auto q = target.find('?'); q != std::string::npos) target.resize(q);
    if (target == "/scene.json") return reply(http::status::ok, hello, "application/json");
    if (target == "/" || target.empty()) target = "/index.html";
    if (target.find("..") != std::string::npos || target.find('\0') != std::string::npos) {
      return reply(http::status::bad_request, "bad path\n", "text/plain");
    }
    fs::path path = fs::path(options.web_root) / target.substr(1);
    std::ifstream in(path, std::ios::binary);
    std::error_code error;
    if (!in || !fs::is_regular_file(path, error)) {
      return reply(http::status::not_found, "not found\n", "text/plain");
    }
    std::ostringstream body;
    body << in.rdbuf();
    return reply(http::status::ok, std::move(body).str(), content_type(path));
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
      if (error) return;  // the acceptor closed: stopping
      std::make_shared<HttpSession>(*this, std::move(socket))->start();
      accept();
    });
  }

  lang::Scene& scene;
  ServeOptions options;
  world::Stage stage;
  asio::io_context io;
  tcp::acceptor acceptor;
  asio::steady_timer timer;
  std::set<std::shared_ptr<Session>> sessions;
  std::string hello;
  std::map<std::string, std::shared_ptr<const std::string>>
      widgets;  // showing now, by actor and label
  std::string frame;
  Clock::time_point started;
  std::uint64_t skipped = 0;  // steps let slip when the stage fell too far behind
  double next_inspect = 0;    // stage time of the next inspect messages
};

ViewerServer::ViewerServer(lang::Scene& scene, ServeOptions options)
    : impl_(std::make_unique<Impl>(scene, std::move(options))) {}

ViewerServer::~ViewerServer() = default;

std::uint16_t ViewerServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void ViewerServer::run() {
  Impl& s = *impl_;
  s.stage.start();
  s.started = Clock::now();
  s.accept();
  s.tick();
  s.io.run();
}

void ViewerServer::stop() {
  asio::post(impl_->io, [this] {
    Impl& s = *impl_;
    beast::error_code ignored;
    s.acceptor.close(ignored);
    s.timer.cancel();
    std::vector<std::shared_ptr<Impl::Session>> all(s.sessions.begin(), s.sessions.end());
    for (auto& session : all) session->close();
    s.io.stop();
  });
}

}  // namespace improv::server
