// fullact_scenario_docs: the key reference of docs/scenarios.md from the scenario schema table.
// With a file argument it rewrites the generated part of that file in place (between the markers
// of ScenarioSchema.hpp); without, it prints the generated part. Exit 0, 1 when the file cannot be
// read, has no markers or cannot be written, 2 on a bad command line.
#include <iostream>

#include "host_io.hpp"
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
  std::string doc;
  std::string updated;
  std::string why;
  if (!fullact::board::readInputFile(argv[1], doc, why)) {
    std::cerr << argv[0] << ": " << why << "\n";
    return 1;
  }
  if (!fullact::sitl::spliceScenarioKeyDocs(doc, updated, why)) {
    std::cerr << argv[0] << ": " << argv[1] << ": " << why << "\n";
    return 1;
  }
  fullact::board::OutputFile out;
  if (!out.open(argv[1], why) || !out.write(updated, why) || !out.commit(why)) {
    std::cerr << argv[0] << ": " << why << "\n";
    return 1;
  }
  return 0;
}
