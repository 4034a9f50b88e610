#pragma once
// Private to the net layer: nats.c's statuses as net::Error values.

#include <nats/nats.h>

#include <string>
#include <string_view>

#include "net/status.h"

namespace improv::net {

ErrorKind kind_of(natsStatus status);

// The error of a nats.c call on this thread that returned `status`, with nats.c's words (its
// thread's last error when that is about this status, else the status's own text); `context`,
// when given, comes first: "CONTEXT: TEXT".
Error error_from(natsStatus status, std::string_view context = {});

// Whether `text` is the server's refusal to let this user publish to `subject`:
// `Permissions Violation for Publish to "SUBJECT"`.
bool refuses_publish(std::string_view text, std::string_view subject);

}  // namespace improv::net
