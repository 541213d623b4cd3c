// fullact_scenario_docs: the key reference of docs/scenarios.md from the scenario schema table.
// With a file argument it rewrites the generated part of that file in place (between the markers
// of ScenarioSchema.hpp); without, it prints the generated part. Exit 0, 1 when the file cannot be
// read, has no markers or cannot be written, 2 on a bad command line.
#include <fstream>
#include <iostream>
#include <sstream>

#include "scenario/ScenarioSchema.hpp"

int main(int argc, char** argv) {
  if (argc > 2) {
    std::cerr << "usage: " << argv[0] << " [docs/scenarios.md]\n";
    return 2;
  }
  if (argc < 2) {
    std::cout << fullact::sitl::renderScenarioKeyDocs();
    return 0;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::cerr << argv[0] << ": cannot read " << argv[1] << "\n";
    return 1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string updated;
  std::string why;
  if (!fullact::sitl::spliceScenarioKeyDocs(ss.str(), updated, why)) {
    std::cerr << argv[0] << ": " << argv[1] << ": " << why << "\n";
    return 1;
  }
  in.close();
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out << updated;
  if (!out) {
    std::cerr << argv[0] << ": cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}
