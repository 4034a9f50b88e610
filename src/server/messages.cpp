#include "server/messages.h"

#include <fmt/format.h>

#include "server/inspector.h"
#include "server/scene_description.h"

namespace improv::server {
namespace {

using nlohmann::json;

std::string dump(const json& message) {
  // Text that is not UTF-8 is replaced, never thrown about.
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

// `text` cut to at most `limit` bytes at a character boundary, "…" marking the cut.
std::string cut(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return std::string(text);
  std::size_t end = limit - 3;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xc0) == 0x80) --end;
  return std::string(text.substr(0, end)) + "…";
}

}  // namespace

std::string error_message(std::string_view message) {
  return dump({{"type", "error"}, {"message", cut(message, kMaxReply)}});
}

Messages::Messages(world::Stage& stage, lang::Scene& scene, world::DirectiveCompiler& directives,
                   const SourceSet* sources)
    : stage_(stage),
      scene_(scene),
      sources_(sources),
      compiler_(directives),
      description_(describe_scene(stage)),
      seated_(scene.actors.size(), 0) {}

std::string Messages::hello(const Client& client) const {
  json message = description_;
  message["role"] = role_name(client.seat.role);
  message["seat"] = client.seat.actor == lang::kNoId
                        ? json(nullptr)
                        : json(scene_.names.text(scene_.actors[client.seat.actor].name));
  message["edit"] = editor_ != nullptr && client.seat.role == Role::director;
  return dump(message);
}

std::string Messages::handle(Client& client, std::string_view text) {
  if (!text.empty() && text.front() == '{') return request(client, text);
  return direct(client, text);
}

void Messages::rejoin(Client& client, const lang::Renaming& names) {
  if (client.seat.actor != lang::kNoId) client.seat.actor = names.actor(client.seat.actor);
  if (client.inspected != lang::kNoId) client.inspected = names.actor(client.inspected);
  if (client.seated && client.seat.actor == lang::kNoId) client.seated = false;
  if (client.seated) ++seated_[client.seat.actor];
}

void Messages::leave(Client& client) {
  if (client.seated) --seated_[client.seat.actor];
  client = Client{};
}

// A directive, `"Otto" "Wave_left"`, checked by the front end and applied at the next step.
std::string Messages::direct(const Client& client, std::string_view text) {
  if (client.seat.role == Role::viewer) {
    return error_message(
        "a viewer's page directs nobody; ask for a player's seat with {\"type\":\"seat\"}");
  }
  SourceSet sources;  // this message's only: a long session keeps nothing of it but its commands
  Diagnostics diagnostics;
  auto directive = compiler_.compile(std::string(text), stage_.time(), sources, diagnostics);
  if (!directive || diagnostics.has_errors()) {
    // A few errors, each quoting a bounded stretch of the line: a reply of a few KB at most.
    std::string rendered = diagnostics.render(sources, {.max_per_file = 3, .more_hint = {}});
    return error_message(rendered.empty() ? "not a directive" : rendered);
  }
  if (std::string why = refusal(client.seat, *directive); !why.empty()) {
    compiler_.withdraw();
    return error_message(why);
  }
  if (!stage_.runs_mind(directive->actor)) {
    // Its mind runs on another node: that node applies it.
    compiler_.withdraw();
    world::DirectiveForwarder* forwarder = compiler_.forwarder();
    if (!forwarder) return error_message("no node runs that actor's mind");
    forwarder->forward(std::string(text), directive->actor, client.seat.role != Role::director);
    return dump({{"type", "ok"}, {"directive", text}, {"forwarded", true}});
  }
  stage_.direct(*directive);
  return dump({{"type", "ok"}, {"directive", text}});
}

std::string Messages::refusal(const Seat& seat, const world::Directive& directive) const {
  if (seat.role == Role::director) return "";
  return world::player_refusal(scene_, seat.actor, directive);
}

// A request of the protocol (a JSON object), not a directive.
std::string Messages::request(Client& client, std::string_view text) {
  json m = json::parse(text, nullptr, false);
  auto type = m.is_object() ? m.find("type") : m.end();
  if (type != m.end() && *type == "seat") return seat(client, m);
  if (type != m.end() && (*type == "files" || *type == "check" || *type == "apply")) {
    return edit(client, m);
  }
  if (type == m.end() || *type != "inspect") {
    return error_message(R"(not a request: send {"type":"inspect",...} or {"type":"seat"})");
  }
  auto actor = m.find("actor");
  if (actor == m.end() || actor->is_null()) {
    client.inspected = lang::kNoId;
    return "";
  }
  lang::Id found = actor->is_string() ? scene_.actor_named(actor->get<std::string>()) : lang::kNoId;
  if (found == lang::kNoId) return error_message("no such actor");
  client.inspected = found;
  return inspect_message(stage_, found, sources_);
}

// `files`, `check` and `apply` (server/scene_editor.h): the director's, on a server started with
// --edit.
std::string Messages::edit(const Client& client, const json& request) {
  if (!editor_) return error_message("this server does not edit the scene: start it with --edit");
  if (client.seat.role != Role::director) {
    return error_message("only the director's page may edit the scene");
  }
  // The request's `id` (a number), echoed in its reply, so that a page can match them.
  auto answer = [&](json reply) {
    auto id = request.find("id");
    if (id != request.end() && id->is_number()) reply["id"] = *id;
    return dump(reply);
  };
  if (request["type"] == "files") return answer(editor_->files());
  auto path = request.find("path");
  auto text = request.find("text");
  if (path == request.end() || !path->is_string() || text == request.end() || !text->is_string()) {
    return answer(json::parse(
        error_message(R"(send {"type":"check" or "apply","path":"scene.improv","text":"..."})")));
  }
  const std::string& p = path->get_ref<const std::string&>();
  const std::string& t = text->get_ref<const std::string&>();
  return answer(request["type"] == "check" ? editor_->check(p, t) : editor_->apply(p, t));
}

// `{"type":"seat"}` (or with `"actor"`): a viewer takes the free seat of an actor controlled
// by the user.
std::string Messages::seat(Client& client, const json& request) {
  if (client.seat.role != Role::viewer) {
    return error_message(client.seat.role == Role::director
                             ? "a director directs every actor already"
                             : "you have a seat already");
  }
  lang::Id actor = scene_.player;
  auto named = request.find("actor");
  if (named != request.end() && named->is_string())
    actor = scene_.actor_named(named->get<std::string>());
  if (actor == lang::kNoId || !scene_.actors[actor].controlled_by_user) {
    return error_message("no such seat: only an actor controlled by the user has one");
  }
  const std::string& name = scene_.names.text(scene_.actors[actor].name);
  if (seated_[actor] > 0) return error_message(fmt::format("\"{}\"'s seat is taken", name));
  ++seated_[actor];
  client.seat = {Role::player, actor};
  client.seated = true;
  return dump({{"type", "seat"}, {"role", "player"}, {"seat", name}});
}

}  // namespace improv::server
