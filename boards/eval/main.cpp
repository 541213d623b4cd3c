// fullact_eval: reads one JSON object per line on stdin, writes one JSON object per line on stdout.
// See docs/eval.md for the keys.
#include <iostream>
#include <string>

#include "eval_setpoint.hpp"

int main(int argc, char** argv) {
  if (argc > 1) {
    std::cerr << "usage: " << argv[0] << " < requests.jsonl > results.jsonl (see docs/eval.md)\n";
    return std::string(argv[1]) == "--help" ? 0 : 2;
  }
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;  // blank lines carry no request
    }
    std::cout << fullact::eval::evalLine(line) << '\n' << std::flush;
  }
  return 0;
}
