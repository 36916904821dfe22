// Quoting file contents in error messages: a message may quote a field of any file the user gave,
// binary ones included, and must stay readable text on a terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace vfe {

// 'TEXT' with every byte outside printable ASCII (and the backslash) written as \xNN, cut after
// max_bytes input bytes with "..." appended: "'\x89PNG\r\n'" for the start of a PNG file.
std::string QuoteForMessage(std::string_view text, std::size_t max_bytes = 40);

}  // namespace vfe
