// printf-style formatting into a std::string, for summaries built as text by the libraries and
// printed by the programs (the same conversions as the printf calls they replace).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace trav_costmap {

/// `fmt` with the arguments, as std::printf would print it.
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string formatString(const char* fmt, ...) {
  va_list args, copy;
  va_start(args, fmt);
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? std::size_t(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

}  // namespace trav_costmap
