#include "server/access.h"

#include <unistd.h>

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <random>

namespace improv::server {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return out;
}

// The name of a Host header without its port: `[::1]:8080` → `::1`, `a.b:80` → `a.b`.
std::string_view host_name(std::string_view host) {
  if (!host.empty() && host.front() == '[') {
    std::size_t close = host.find(']');
    return close == std::string_view::npos ? std::string_view{} : host.substr(1, close - 1);
  }
  return host.substr(0, host.find(':'));
}

bool same(std::string_view a, std::string_view b) {  // constant time for equal lengths
  if (a.size() != b.size()) return false;
  unsigned char differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ |= static_cast<unsigned char>(a[i] ^ b[i]);
  return differ == 0;
}

}  // namespace

std::string_view role_name(Role role) {
  switch (role) {
    case Role::viewer:
      return "viewer";
    case Role::player:
      return "player";
    case Role::director:
      return "director";
  }
  return "viewer";
}

Access::Access(std::vector<std::string> hosts, std::vector<std::string> origins)
    : origins_(std::move(origins)) {
  for (const std::string& h : hosts) hosts_.push_back(lower(h));
  hosts_.push_back("localhost");
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) == 0 && name[0]) hosts_.push_back(lower(name));
}

std::string Access::issue(Seat seat) {
  std::random_device device;  // the kernel's random source
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t bits = device();
    for (int nibble = 0; nibble < 8; ++nibble, bits >>= 4) token += kHex[bits & 15];
  }
  tokens_.emplace_back(token, seat);
  return token;
}

std::optional<Seat> Access::seat(std::string_view token) const {
  std::optional<Seat> found;
  for (const auto& [known, seat] : tokens_) {
    if (same(known, token)) found = seat;
  }
  return found;
}

void Access::rename(const lang::Renaming& names) {
  for (auto& [token, seat] : tokens_) {
    if (seat.actor != lang::kNoId) seat.actor = names.actor(seat.actor);
  }
}

bool Access::host_allowed(std::string_view host) const {
  std::string name = lower(host_name(host));
  if (name.empty()) return false;
  boost::system::error_code error;
  boost::asio::ip::make_address(name, error);
  if (!error) return true;  // an address names no domain that could rebind
  return std::find(hosts_.begin(), hosts_.end(), name) != hosts_.end();
}

bool Access::origin_allowed(std::string_view origin, std::string_view host) const {
  if (origin.empty()) return true;
  if (origin.size() == 7 + host.size() && origin.starts_with("http://") &&
      lower(origin.substr(7)) == lower(host)) {
    return true;
  }
  return std::find(origins_.begin(), origins_.end(), origin) != origins_.end();
}

}  // namespace improv::server
