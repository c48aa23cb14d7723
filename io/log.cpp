#include "io/log.hpp"

namespace rockdem::log {
namespace {
int g_rank = 0;
bool g_quiet = false;
}  // namespace
void set_rank(int r) { g_rank = r; }
int rank() { return g_rank; }
void set_quiet(bool q) { g_quiet = q; }
bool quiet() { return g_quiet; }
void error_any_rank(const std::string& msg) {
  std::fputs(fmt::format("rockdem: error (rank {}): {}\n", g_rank, msg).c_str(), stderr);
  std::fflush(stderr);
}
}  // namespace rockdem::log
