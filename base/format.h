// base/format.h: the project's one number formatter. Every message, CSV row
// and summary that prints a double uses it, so that what is printed reads
// back as the same double (std::from_chars, strtod, Python's float()) and
// is as short as that allows: 1e-06, not 9.9999999999999995e-07.
#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace sbb {

// The shortest decimal text that reads back as exactly `v` (std::to_chars'
// round-trip form): "0.1", "1e-06", "180", "-0", "inf", "-inf", "nan".
inline std::string format_number(double v) {
  char buf[32];  // the longest round-trip double is 24 characters
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

}  // namespace sbb
