// Writes the parameter reference (docs/parameters.md) from the parameter table: to the file given
// as the only argument, or to stdout.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "param_file.hpp"

int main(int argc, char** argv) {
  const std::string text = fullact::board::renderParameterDocs();
  if (argc < 2) {
    std::cout << text;
    return 0;
  }
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
