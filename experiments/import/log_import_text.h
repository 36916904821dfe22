// Text helpers of the log importers: whole-file reading and strict number parsing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace vfe {

// The lines of a text file without their '\n' or "\r\n"; a final empty line is dropped. Throws
// std::runtime_error("PATH: cannot open") if unreadable.
std::vector<std::string> ReadTextLines(const std::string& path);

// Splits on any run of spaces or tabs (leading and trailing ones ignored).
std::vector<std::string_view> SplitWhitespace(std::string_view line);

// Splits on every `separator` (empty fields kept).
std::vector<std::string_view> SplitOn(std::string_view line, char separator);

// Parses a whole field (surrounding spaces allowed) as a finite double. Returns false on anything
// else.
bool ParseFiniteDouble(std::string_view field, double* value);

}  // namespace vfe
