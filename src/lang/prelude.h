#pragma once
// The prelude: what every scene has without declaring it, written in Improv itself. It holds
// the built-in humanoid model with the paper's part names and the "Camera" place.

#include <cstdint>
#include <string_view>

namespace improv::lang {

// The prelude is always the first file of a load, so its file id is 0.
inline constexpr std::uint32_t kPreludeFileId = 0;
inline constexpr std::string_view kPreludePath = "<prelude>";
// The model of an actor that names none.
inline constexpr std::string_view kDefaultModel = "humanoid";

std::string_view prelude_text();

}  // namespace improv::lang
