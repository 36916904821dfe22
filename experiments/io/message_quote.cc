#include "experiments/io/message_quote.h"

#include <cstdio>

namespace vfe {

std::string QuoteForMessage(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  const std::string_view shown = text.substr(0, max_bytes);
  for (const char c : shown) {
    const unsigned char byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && byte != '\\') {
      out.push_back(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
  }
  if (text.size() > max_bytes) out += "...";
  return out + "'";
}

}  // namespace vfe
