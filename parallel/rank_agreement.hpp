#pragma once
// Cross-rank agreement on failure. Work that can fail on some ranks and not on others (a
// file one rank cannot create, a damaged block of rows, a folder only rank 0 makes) must
// end in the same error on every rank at the same point: a rank that threw alone would leave
// the others waiting for ever in their next collective call. run_agreed runs the work on
// every rank, catches what it throws, finds out with one allreduce whether any rank failed,
// and if one did, every rank throws one error: the lowest failing rank's message, naming
// that rank. Snapshots and checkpoints write and read through it.
#include <exception>
#include <stdexcept>
#include <string>

#include "parallel/comm.hpp"

namespace rockdem {

// Runs `work` and returns the message of what it threw, empty if it returned. An exception
// without a message still counts as a failure.
template <class F>
std::string error_of(F&& work) {
  try {
    work();
  } catch (const std::exception& ex) {
    const std::string msg = ex.what();
    return msg.empty() ? std::string("an error without a message") : msg;
  } catch (...) {
    return "an exception that is not a std::exception";
  }
  return {};
}

// Collective. Empty on every rank when every rank's `local_error` is empty; otherwise, the
// same on every rank: the message of the lowest rank whose error is not empty, followed (on
// more than one rank) by "(on rank R)" or "(on rank R and K other ranks)".
std::string agreed_error(const Comm& c, const std::string& local_error);

// Collective: throws Error(agreed_error(c, local_error)) on every rank if any rank failed.
template <class Error = std::runtime_error>
void throw_if_any_rank_failed(const Comm& c, const std::string& local_error) {
  const std::string msg = agreed_error(c, local_error);
  if (!msg.empty()) throw Error(msg);
}

// Collective: runs `work` on every rank; if it threw on any rank, every rank throws Error
// (constructible from the message string) with the agreed message.
template <class Error = std::runtime_error, class F>
void run_agreed(const Comm& c, F&& work) {
  throw_if_any_rank_failed<Error>(c, error_of(work));
}

// Collective: the same for work that only rank 0 does (a folder, a small shared file).
template <class Error = std::runtime_error, class F>
void run_agreed_on_root(const Comm& c, F&& work) {
  throw_if_any_rank_failed<Error>(c, c.root() ? error_of(work) : std::string());
}

}  // namespace rockdem
