// MPI test runner: every rank runs every test case; only rank 0 reports, and the exit
// code is the worst over ranks, so a failure on any rank fails the test.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <mpi.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Catch::Session session;
  std::vector<char*> args(argv, argv + argc);
  std::string null_out = "--out=/dev/null";
  if (rank != 0) args.push_back(null_out.data());
  if (const int rc = session.applyCommandLine(static_cast<int>(args.size()), args.data()); rc != 0) {
    MPI_Finalize();
    return rc;
  }
  int rc = session.run();
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0 && worst != 0 && rc == 0) std::fprintf(stderr, "a test failed on another rank\n");
  MPI_Finalize();
  return worst;
}
