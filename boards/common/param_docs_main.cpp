// Writes the parameter reference (docs/parameters.md) from the parameter table: to the file given
// as the only argument, or to stdout.
#include <cstdio>
#include <iostream>

#include "host_io.hpp"
#include "param_file.hpp"

int main(int argc, char** argv) {
  const std::string text = fullact::board::renderParameterDocs();
  if (argc < 2) {
    std::cout << text;
    return 0;
  }
  fullact::board::OutputFile out;
  std::string why;
  if (!out.open(argv[1], why) || !out.write(text, why) || !out.commit(why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  return 0;
}
