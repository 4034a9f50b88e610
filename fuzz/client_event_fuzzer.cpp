// The C client library's event reader (clients/c/src/event.c) on any bytes: events come from
// the network, so whatever arrives must give a value or an error, never a read past the text.

#include <improv/client.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string event(reinterpret_cast<const char*>(data), size);  // NUL-terminated
  char text[32];
  double number;
  for (const char* field : {"t", "actor", "event", "action", "a", ""}) {
    const int n = improv_event_text(event.c_str(), field, text, sizeof text);
    if (n >= static_cast<int>(sizeof text)) __builtin_trap();  // a length that does not fit
    if (n >= 0 && text[n] != '\0') __builtin_trap();
    (void)improv_event_number(event.c_str(), field, &number);
  }
  return 0;
}
