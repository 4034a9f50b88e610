#pragma once
// Who may use the viewer server, and as what (docs/PROTOCOL.md, "Roles"). Every client comes
// with a token that the server printed; the token's seat says what it may do:
//   director — direct every actor;
//   player   — direct only the actor it was given (the user's avatar);
//   viewer   — watch, inspect, and ask for a free player's seat.
// The same model as the NATS stage's accounts (DESIGN.md). Requests also name their host, and
// browsers their origin: a page of another site, or a name that only rebinds to this machine,
// gets nothing.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/renaming.h"
#include "lang/scene.h"

namespace improv::server {

enum class Role : std::uint8_t { viewer, player, director };

struct Seat {
  Role role = Role::viewer;
  lang::Id actor = lang::kNoId;  // player: the actor it directs
};

// "viewer", "player", "director".
std::string_view role_name(Role role);

class Access {
 public:
  // `hosts`: names besides this machine's own (its host name, `localhost`, any IP address) that
  // requests may give as their Host; `origins`: origins besides the server's own (e.g.
  // `http://example.org:8000`) whose pages may open the WebSocket.
  Access(std::vector<std::string> hosts, std::vector<std::string> origins);

  // A new random token (128 bits, hex) for `seat`.
  std::string issue(Seat seat);
  // The seat of `token`, or nothing (compared in constant time).
  std::optional<Seat> seat(std::string_view token) const;

  // Every player's token directs `names`' actor of the same name from now on (a scene
  // reloaded: LiveStage::replace), or nobody when it is gone.
  void rename(const lang::Renaming& names);

  // Whether a request's Host header (`127.0.0.1:8080`, `[::1]:8080`, `studio.local`) names
  // this server: an IP address, `localhost`, this machine's name, or one of `hosts`. A DNS
  // rebinding page's Host is its own domain name, which is none of these.
  bool host_allowed(std::string_view host) const;
  // Whether a WebSocket request's Origin may use the stage: none (not a browser), the page's
  // own (`http://` + `host`), or one of `origins`.
  bool origin_allowed(std::string_view origin, std::string_view host) const;

 private:
  std::vector<std::string> hosts_;  // lower case
  std::vector<std::string> origins_;
  std::vector<std::pair<std::string, Seat>> tokens_;
};

}  // namespace improv::server
