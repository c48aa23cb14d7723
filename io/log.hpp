#pragma once
// One logger, printing on rank 0 only (style.md lesson 6). Errors from any rank go
// through fatal(), which names the rank.
#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace rockdem::log {

void set_rank(int rank);
int rank();
void set_quiet(bool quiet);
bool quiet();

template <class... A>
void info(fmt::format_string<A...> f, A&&... args) {
  if (rank() != 0 || quiet()) return;
  std::fputs(fmt::format(f, std::forward<A>(args)...).c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

template <class... A>
void warn(fmt::format_string<A...> f, A&&... args) {
  if (rank() != 0) return;
  std::fputs(("warning: " + fmt::format(f, std::forward<A>(args)...) + "\n").c_str(), stderr);
}

// Print from any rank, prefixed with the rank.
void error_any_rank(const std::string& msg);

}  // namespace rockdem::log
