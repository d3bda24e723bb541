// SPDX-License-Identifier: MIT
// Values echoed in messages: escaped so that what is printed is what the file holds, and
// shortened so that a 100 kB value does not bury the message.
#pragma once
#include <string>

namespace bpm {

/// `text` with every character outside printable ASCII escaped as TOML writes it (\uXXXX or
/// \UXXXXXXXX; \xNN for a byte that is not UTF-8), and when that is over 200 characters (a long
/// path stays whole), its first 100 followed by "... (N bytes)".
std::string printable(const std::string& text);

/// A number for messages: the shortest text that reads back as the same double (1e-07, 0.1, 3.5e+09).
std::string number_text(double v);

/// A string value for messages: printable() of it in double quotes, with " and \ escaped.
std::string quote(const std::string& value);

}  // namespace bpm
