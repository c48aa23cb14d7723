// Cross-rank error agreement (parallel/rank_agreement.hpp), run at 1, 2 and 3 ranks: a
// failure on some ranks becomes the same exception on every rank, carrying the lowest
// failing rank's message and naming that rank. Every collective call comes before any check.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "parallel/rank_agreement.hpp"

using namespace rockdem;

namespace {

struct TestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What `f` threw on this rank (as TestError), or "none".
template <class F>
std::string outcome(F&& f) {
  try {
    f();
  } catch (const TestError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong type: ") + e.what();
  }
  return "none";
}

}  // namespace

TEST_CASE("run_agreed passes when no rank fails and runs the work everywhere", "[agreement]") {
  const Comm c = Comm::world();
  int ran = 0;
  const std::string got = outcome([&] { run_agreed<TestError>(c, [&] { ++ran; }); });
  const long runs = c.sum(static_cast<long>(ran));
  CHECK(got == "none");
  CHECK(runs == c.size);
}

TEST_CASE("a failure on one rank is thrown on every rank, naming it", "[agreement]") {
  const Comm c = Comm::world();
  const int bad = c.size - 1;
  const std::string got = outcome([&] {
    run_agreed<TestError>(c, [&] {
      if (c.rank == bad) throw std::runtime_error(fmt::format("disk full on {}", bad));
    });
  });
  const std::string want = c.size == 1 ? "disk full on 0" : fmt::format("disk full on {} (on rank {})", bad, bad);
  CHECK(got == want);
}

TEST_CASE("failures on several ranks give the lowest rank's message everywhere", "[agreement]") {
  const Comm c = Comm::world();
  const std::string got = outcome(
      [&] { run_agreed<TestError>(c, [&] { throw std::runtime_error(fmt::format("bad block {}", c.rank)); }); });
  std::string want = "bad block 0";
  if (c.size == 2) want += " (on rank 0 and 1 other rank)";
  if (c.size > 2) want += fmt::format(" (on rank 0 and {} other ranks)", c.size - 1);
  CHECK(got == want);
}

TEST_CASE("an exception without a message still counts as a failure", "[agreement]") {
  const Comm c = Comm::world();
  const std::string got = outcome([&] {
    run_agreed<TestError>(c, [&] {
      if (c.rank == 0) throw std::runtime_error("");
    });
  });
  CHECK(got.starts_with("an error without a message"));
}

TEST_CASE("run_agreed_on_root runs the work on rank 0 only and agrees on its failure", "[agreement]") {
  const Comm c = Comm::world();
  int ran = 0;
  const std::string ok = outcome([&] { run_agreed_on_root<TestError>(c, [&] { ++ran; }); });
  const long runs = c.sum(static_cast<long>(ran));
  const std::string failed = outcome(
      [&] { run_agreed_on_root<TestError>(c, [&] { throw std::runtime_error("no folder"); }); });
  CHECK(ok == "none");
  CHECK(runs == 1);
  CHECK(failed == (c.size == 1 ? std::string("no folder") : std::string("no folder (on rank 0)")));
}
