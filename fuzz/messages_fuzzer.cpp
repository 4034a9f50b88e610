// What clients send the viewer server, under libFuzzer: any bytes as WebSocket messages (one a
// line) from a director, a player or a viewer (the first byte picks), to the Extended Example's
// stage, which steps between them. Every reply must be one JSON object of at most a few KB,
// nothing may crash or hang, and once the stage has applied them the directives' compiled
// commands are gone from the scene.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "lang/loader.h"
#include "server/messages.h"

namespace {

improv::lang::Scene& joke() {
  static improv::SourceSet sources;
  static improv::Diagnostics diagnostics;
  static auto scene =
      improv::lang::load_scene({IMPROV_SOURCE_DIR "/examples/joke.improv"}, sources, diagnostics);
  if (!scene) __builtin_trap();
  return *scene;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace improv;
  if (size == 0) return 0;
  lang::Scene& scene = joke();
  const lang::Scene::Extent loaded = scene.extent();
  world::Stage stage(scene, {30, 1, true});
  stage.start();
  world::DirectiveCompiler directives(scene);
  server::Messages messages(stage, scene, directives, nullptr);
  server::Client client;
  client.seat.role = static_cast<server::Role>(data[0] % 3);
  if (client.seat.role == server::Role::player) client.seat.actor = scene.player;
  std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  messages.hello(client);
  for (int sent = 0; !rest.empty() && sent < 64; ++sent) {
    std::string_view message = rest.substr(0, rest.find('\n'));
    rest.remove_prefix(std::min(rest.size(), message.size() + 1));
    std::string reply = messages.handle(client, message);
    if (!reply.empty()) {
      auto parsed = nlohmann::json::parse(reply, nullptr, false);
      if (!parsed.is_object() || !parsed.contains("type")) __builtin_trap();
      bool inspect = parsed["type"] == "inspect";  // an actor's whole state, not an error
      if (!inspect && reply.size() > server::kMaxReply + 1024) __builtin_trap();
    }
    stage.step();
    if (!stage.directing()) directives.forget();  // as the live stage does after each step
  }
  messages.leave(client);
  const lang::Scene::Extent now = scene.extent();
  if (now.commands != loaded.commands || now.conditions != loaded.conditions ||
      now.choices != loaded.choices) {
    __builtin_trap();  // a directive's commands outlived it
  }
  return 0;
}
