// Parsing of command-line values shared by the `vfe` commands. Every failure is a UsageError that
// names the option and quotes the text.
#pragma once

#include <Eigen/Core>
#include <string>

namespace vfe::cli {

// "X,Y,Z" -> three finite numbers (spaces around each allowed). `what` says what they are, e.g.
// "R,P,Y (deg)".
Eigen::Vector3d ParseTriple(const std::string& text, const std::string& option, const char* what);

// `value` if finite and >= 0 (a noise sigma of 0 declares noise-free data), else UsageError.
double NonNegative(double value, const std::string& option);
// `value` if finite and > 0, else UsageError.
double Positive(double value, const std::string& option);

}  // namespace vfe::cli
