// Writes the synthetic flight log of the tests (log.csv, log.ulg) into a directory, for the tests
// of the plot script: write_synthetic_log DIR [SAMPLES].
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "LogTestSupport.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: write_synthetic_log DIR [SAMPLES]\n");
    return 2;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 500;
  std::filesystem::create_directories(argv[1]);
  std::string err;
  if (n < 1 || !log_test::writeSyntheticLog(argv[1], n, err)) {
    std::fprintf(stderr, "write_synthetic_log: %s\n",
                 err.empty() ? "bad sample count" : err.c_str());
    return 1;
  }
  return 0;
}
