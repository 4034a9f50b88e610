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
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "server/inspector.h"
#include "server/messages.h"
#include "server/pose_frame.h"
#include "server/scene_description.h"
#include "server/scene_editor.h"
#include "server/web_files.h"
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

// A client that reads no more than this many messages, or bytes of text, behind is
// disconnected: a closed tab or a stuck page must not make the server hold memory without bound.
constexpr std::size_t kMaxQueued = 2048;
constexpr std::size_t kMaxQueuedBytes = 8 << 20;
// Pose frames are only worth the newest: past this many queued, older ones are dropped.
constexpr std::size_t kMaxQueuedPoses = 2;
// Connections open at once (pages, sockets being read); more are closed as they come.
constexpr std::size_t kMaxConnections = 512;
// After a failed accept (no file descriptor left, say), the next waits this long, doubling
// up to the longest while they go on failing.
constexpr auto kAcceptBackoff = std::chrono::milliseconds(10);
constexpr auto kAcceptBackoffLongest = std::chrono::milliseconds(500);

// The value of `name` in a request target's query (`/ws?token=ab12`), or "".
std::string_view query_value(std::string_view target, std::string_view name) {
  std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    std::string_view pair = query.substr(0, query.find('&'));
    query.remove_prefix(std::min(query.size(), pair.size() + 1));
    if (pair.size() > name.size() && pair.starts_with(name) && pair[name.size()] == '=') {
      return pair.substr(name.size() + 1);
    }
  }
  return {};
}

std::string_view view(beast::string_view text) { return {text.data(), text.size()}; }

// One more open connection for as long as it lives.
class Counted {
 public:
  explicit Counted(std::size_t& count) : count_(count) { ++count_; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;
  ~Counted() { --count_; }

 private:
  std::size_t& count_;
};

}  // namespace

struct ViewerServer::Impl : world::Observer {
  struct Message {
    std::shared_ptr<const std::string> bytes;
    bool binary = false;
  };

  class Session : public std::enable_shared_from_this<Session> {
   public:
    Session(Impl& server, tcp::socket socket, Seat seat)
        : server_(server), counted_(server.connections), ws_(std::move(socket)) {
      client_.seat = seat;
    }

    void start(http::request<http::string_body> request) {
      // The director's editor sends whole files (SceneEditor::kMaxText).
      const bool edits = server_.editor && client_.seat.role == Role::director;
      ws_.read_message_max(edits ? SceneEditor::kMaxText + 4096 : server_.options.max_message);
      ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) {
        if (error) return;
        self->server_.sessions.insert(self);
        self->send(self->server_.messages->hello(self->client_));
        self->send(self->server_.widgets_message());  // one message, however many
        if (!self->server_.errors.empty()) self->send(self->server_.errors_message());
        self->read();
      });
    }

    void send(std::string text) {
      if (!text.empty()) send(std::make_shared<const std::string>(std::move(text)), false);
    }

    void send(std::shared_ptr<const std::string> bytes, bool binary) {
      if (closed_) return;
      if (binary) {
        std::size_t poses = 0;
        for (const Message& m : queue_) poses += m.binary;
        if (poses >= kMaxQueuedPoses) return;  // the client is behind: skip this frame
      }
      if (queue_.size() >= kMaxQueued ||
          (!binary && queued_text_ + bytes->size() > kMaxQueuedBytes)) {
        close();
        return;
      }
      if (!binary) queued_text_ += bytes->size();
      queue_.push_back({std::move(bytes), binary});
      if (queue_.size() == 1) write();
    }

    void close() {
      if (closed_) return;
      closed_ = true;
      server_.messages->leave(client_);
      server_.sessions.erase(shared_from_this());
      beast::error_code ignored;
      beast::get_lowest_layer(ws_).socket().close(ignored);
    }

    // The actor this client inspects, or kNoId.
    lang::Id inspected() const { return client_.inspected; }

    // The scene was reloaded: the client's seat there, and the new scene's hello.
    void rejoin(const lang::Renaming& names) {
      server_.messages->rejoin(client_, names);
      send(server_.messages->hello(client_));
      send(server_.widgets_message());
    }

   private:
    void write() {
      const Message& m = queue_.front();
      ws_.binary(m.binary);
      ws_.async_write(asio::buffer(*m.bytes),
                      [self = shared_from_this()](beast::error_code error, std::size_t) {
                        if (error) return self->close();
                        const Message& sent = self->queue_.front();
                        if (!sent.binary) self->queued_text_ -= sent.bytes->size();
                        self->queue_.pop_front();
                        if (!self->queue_.empty() && !self->closed_) self->write();
                      });
    }

    void read() {
      ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t) {
        if (error == websocket::error::message_too_big) {
          self->send(error_message("the message is too long"));
          return self->close();
        }
        if (error) return self->close();
        std::string text = beast::buffers_to_string(self->buffer_.data());
        self->buffer_.consume(self->buffer_.size());
        if (!self->ws_.got_text()) {
          self->send(error_message("send directives as text messages"));
        } else {
          self->send(self->server_.messages->handle(self->client_, text));
        }
        self->read();
      });
    }

    Impl& server_;
    Counted counted_;
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buffer_;
    std::deque<Message> queue_;
    std::size_t queued_text_ = 0;  // bytes of the text messages queued (poses skip instead)
    bool closed_ = false;
    Client client_;
  };

  class HttpSession : public std::enable_shared_from_this<HttpSession> {
   public:
    HttpSession(Impl& server, tcp::socket socket)
        : server_(server), counted_(server.connections), stream_(std::move(socket)) {}

    void start() {
      stream_.expires_after(std::chrono::seconds(10));
      parser_.header_limit(8 * 1024);
      parser_.body_limit(server_.options.max_message);
      http::async_read(stream_, buffer_, parser_,
                       [self = shared_from_this()](beast::error_code error, std::size_t) {
                         if (error) return;
                         self->handle(self->parser_.release());
                       });
    }

   private:
    void handle(http::request<http::string_body> request) {
      const Access& access = server_.access;
      const std::string_view host = view(request[http::field::host]);
      const std::string_view target = view(request.target());
      std::string_view path = target.substr(0, target.find('?'));
      if (!access.host_allowed(host)) {
        return reply(request, http::status::forbidden, "this server does not serve that host\n");
      }
      if (websocket::is_upgrade(request) && path == "/ws") {
        if (!access.origin_allowed(view(request[http::field::origin]), host)) {
          return reply(request, http::status::forbidden, "pages of that origin may not connect\n");
        }
        auto seat = access.seat(query_value(target, "token"));
        if (!seat) return reply(request, http::status::forbidden, kNeedsToken);
        std::make_shared<Session>(server_, stream_.release_socket(), *seat)
            ->start(std::move(request));
        return;
      }
      if (request.method() != http::verb::get) {
        return reply(request, http::status::method_not_allowed, "GET only\n");
      }
      if (path == "/scene.json") {
        auto seat = access.seat(query_value(target, "token"));
        if (!seat) return reply(request, http::status::forbidden, kNeedsToken);
        Client client;
        client.seat = *seat;
        return reply(request, http::status::ok, server_.messages->hello(client),
                     "application/json");
      }
      if (const motion::Mesh::File* model = model_file(server_.live.scene(), path)) {
        auto seat = access.seat(query_value(target, "token"));
        if (!seat) return reply(request, http::status::forbidden, kNeedsToken);
        return reply(request, http::status::ok, model->bytes, model_type(model->uri));
      }
      auto file = server_.files.resolve(target);
      auto bytes = file ? WebFiles::read(*file) : std::nullopt;
      if (!bytes) return reply(request, http::status::not_found, "not found\n");
      reply(request, http::status::ok, std::move(*bytes), WebFiles::content_type(*file));
    }

    void reply(const http::request<http::string_body>& request, http::status status,
               std::string body, std::string_view type = "text/plain; charset=utf-8") {
      auto response =
          std::make_shared<http::response<http::string_body>>(status, request.version());
      response->set(http::field::content_type, std::string(type));
      response->set(http::field::cache_control, "no-store");
      response->keep_alive(false);
      response->body() = std::move(body);
      response->prepare_payload();
      http::async_write(stream_, *response,
                        [self = shared_from_this(), response](beast::error_code, std::size_t) {
                          beast::error_code ignored;
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                        });
    }

    // The type of a model's file by its name's end (glTF's registered types).
    static std::string_view model_type(std::string_view uri) {
      auto ends = [&](std::string_view end) {
        return uri.size() >= end.size() && uri.substr(uri.size() - end.size()) == end;
      };
      if (ends(".glb")) return "model/gltf-binary";
      if (ends(".gltf")) return "model/gltf+json";
      if (ends(".png")) return "image/png";
      if (ends(".jpg") || ends(".jpeg")) return "image/jpeg";
      return "application/octet-stream";
    }

    static constexpr const char* kNeedsToken =
        "this needs a token: open the URL that improv serve printed\n";

    Impl& server_;
    Counted counted_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    http::request_parser<http::string_body> parser_;
  };

  Impl(world::LiveStage& live, ServeOptions serve_options)
      : live(live),
        options(std::move(serve_options)),
        messages(std::make_unique<Messages>(live.stage(), live.scene(), live.directives(),
                                            options.sources)),
        access(options.hosts, options.origins),
        files(options.web_root),
        acceptor(live.io()),
        accept_timer(live.io()) {
    tcp::endpoint endpoint(asio::ip::make_address(options.host), options.port);
    acceptor.open(endpoint.protocol());
    acceptor.set_option(asio::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen();
    live.stage().observe(this);
    if (options.edit) {
      editor = std::make_unique<SceneEditor>(options.files, options.motion);
      messages->edit_with(editor.get());
    }
    tokens.director = access.issue({Role::director, lang::kNoId});
    tokens.viewer = access.issue({Role::viewer, lang::kNoId});
    for (lang::Id actor : options.players) {
      tokens.players.push_back(access.issue({Role::player, actor}));
    }
    accept();
  }

  // After the steps of a tick: one pose frame for every page, and the inspections when due.
  void stepped() {
    write_pose_frame(live.stage(), frame);
    broadcast(std::make_shared<const std::string>(frame), true);
    if (live.stage().time() >= next_inspect) {
      next_inspect = live.stage().time() + 1 / std::max(1e-3, options.inspect_rate);
      send_inspections();
    }
  }

  // The live stage runs a reloaded scene's stage (which observes for this already: Stage::
  // take_over): every client, seat, token and showing widget is moved to it by name, and every
  // page gets the new scene's hello (and, when it showed errors, word that they are gone).
  void reloaded(const lang::Renaming& names) {
    options.sources = sources;
    messages =
        std::make_unique<Messages>(live.stage(), live.scene(), live.directives(), options.sources);
    messages->edit_with(editor.get());
    access.rename(names);
    for (lang::Id& actor : options.players) actor = names.actor(actor);
    std::map<std::string, std::uint64_t> kept;
    for (const auto& [key, order] : widget_order) {
      const std::size_t cut = key.find('\n');
      const lang::Id actor = names.actor(static_cast<lang::Id>(std::stoul(key.substr(0, cut))));
      if (actor == lang::kNoId) {
        widgets.erase(order);
      } else {
        kept[std::to_string(actor) + key.substr(cut)] = order;
      }
    }
    widget_order = std::move(kept);
    const bool had_errors = !errors.empty();
    errors.clear();
    std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
    for (auto& session : all) {
      session->rejoin(names);
      if (had_errors) session->send(errors_message());
    }
  }

  // `{"type":"scene.errors","text":…}`: what keeps the scene's files from loading now ("" when
  // nothing does), rendered as `improv check` renders it.
  std::string errors_message() const {
    return nlohmann::json{{"type", "scene.errors"}, {"text", errors}}.dump(
        -1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  void show_errors(std::string text) {
    errors = std::move(text);
    broadcast(std::make_shared<const std::string>(errors_message()), false);
  }

  void stopping() {
    beast::error_code ignored;
    acceptor.close(ignored);
    accept_timer.cancel();
    std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
    for (auto& session : all) session->close();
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
        message = std::make_shared<const std::string>(
            inspect_message(live.stage(), actor, options.sources));
      }
      session->send(message, false);
    }
  }

  void broadcast(std::shared_ptr<const std::string> bytes, bool binary) {
    // Copy: a session may close (and leave the set) while it is sent to.
    std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
    for (auto& session : all) session->send(bytes, binary);
  }

  void on_event(const world::Stage& on, const mind::Event& event) override {
    std::string line = world::Trace::line(on, event);
    auto message = std::make_shared<const std::string>("{\"type\":\"event\"," + line.substr(1));
    // The widgets showing now, so that a page that connects later sees them too (the minds
    // show at most a few dozen an actor).
    const auto* show = std::get_if<mind::Event::WidgetShow>(&event.what);
    const auto* hide = std::get_if<mind::Event::WidgetHide>(&event.what);
    if (show || hide) {
      std::string key =
          std::to_string(event.actor) + '\n' + std::string(show ? show->label : hide->label);
      // In the order shown, as a page that saw them come lists them: showing one again moves it
      // last, as on the page.
      if (auto old = widget_order.find(key); old != widget_order.end()) {
        widgets.erase(old->second);
        widget_order.erase(old);
      }
      if (show) {
        widget_order[key] = ++widgets_shown;
        widgets[widgets_shown] = message;
      }
    }
    broadcast(message, false);
  }

  // `{"type":"widgets","widgets":[…]}`: the widget.show event of every widget showing now.
  std::string widgets_message() const {
    std::string out = "{\"type\":\"widgets\",\"widgets\":[";
    for (const auto& [key, event] : widgets) {
      if (out.back() != '[') out += ',';
      out += *event;
    }
    return out + "]}";
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
      if (!acceptor.is_open()) return;  // stopping
      if (error) {
        // Out of file descriptors, or the connection went before it was taken: try again
        // after a pause, longer while it goes on failing.
        accept_backoff = std::min<Clock::duration>(accept_backoff * 2, kAcceptBackoffLongest);
        accept_timer.expires_after(accept_backoff);
        accept_timer.async_wait([this](beast::error_code) { accept(); });
        return;
      }
      accept_backoff = kAcceptBackoff / 2;
      if (connections < kMaxConnections) {
        std::make_shared<HttpSession>(*this, std::move(socket))->start();
      }  // else the socket closes as it goes out of scope
      accept();
    });
  }

  world::LiveStage& live;
  ServeOptions options;
  std::unique_ptr<Messages> messages;
  std::unique_ptr<SceneEditor> editor;  // with --edit
  const SourceSet* sources = nullptr;   // the scene's files after a reload (reload_sources)
  std::string errors;                   // the scene's files' errors now, rendered; "": none
  Access access;
  WebFiles files;
  Tokens tokens;
  tcp::acceptor acceptor;
  asio::steady_timer accept_timer;
  Clock::duration accept_backoff = kAcceptBackoff / 2;
  std::size_t connections = 0;  // open now, HTTP and WebSocket
  std::set<std::shared_ptr<Session>> sessions;
  // The widgets showing now: their widget.show events in the order shown, and where each
  // actor's label stands in it.
  std::map<std::uint64_t, std::shared_ptr<const std::string>> widgets;
  std::map<std::string, std::uint64_t> widget_order;
  std::uint64_t widgets_shown = 0;
  std::string frame;
  double next_inspect = 0;  // stage time of the next inspect messages
};

ViewerServer::ViewerServer(world::LiveStage& live, ServeOptions options)
    : impl_(std::make_unique<Impl>(live, std::move(options))) {
  live.plug(this);
}

ViewerServer::~ViewerServer() = default;

void ViewerServer::stepped() { impl_->stepped(); }
void ViewerServer::stopping() { impl_->stopping(); }
void ViewerServer::reloaded(const lang::Renaming& names) { impl_->reloaded(names); }
void ViewerServer::show_errors(std::string text) { impl_->show_errors(std::move(text)); }
void ViewerServer::reload_sources(const SourceSet* sources) { impl_->sources = sources; }

std::uint16_t ViewerServer::port() const { return impl_->acceptor.local_endpoint().port(); }

bool ViewerServer::loopback_only() const {
  return impl_->acceptor.local_endpoint().address().is_loopback();
}

const ViewerServer::Tokens& ViewerServer::tokens() const { return impl_->tokens; }

std::string ViewerServer::url(std::string_view token) const {
  std::string host = impl_->options.host;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(port()) + "/?token=" + std::string(token);
}

}  // namespace improv::server
