// Host side of the replay check: `fullact_replay_host play IN OUT [CA_METHOD]` plays a recorded
// flight through FlightController as the firmware image does; `fullact_replay_host compare A B TOL`
// compares two replay outputs (rotor counts and flags equal, every command within TOL). Exit 0
// agree / done, 1 disagree or a file problem, 2 bad command line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "Replay.hpp"

using namespace fullact;

namespace {

class StreamSource final : public replay::ByteSource {
 public:
  explicit StreamSource(std::istream& in) : in_(in) {}
  bool read(void* data, size_t n) override {
    in_.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
    return static_cast<size_t>(in_.gcount()) == n;
  }

 private:
  std::istream& in_;
};

class StreamSink final : public replay::ByteSink {
 public:
  explicit StreamSink(std::ostream& out) : out_(out) {}
  bool write(const void* data, size_t n) override {
    out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    return static_cast<bool>(out_);
  }

 private:
  std::ostream& out_;
};

int play(const std::string& in_path, const std::string& out_path, const char* method) {
  std::ifstream in(in_path, std::ios::binary);
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  if (!in || !out) {
    std::cerr << "fullact_replay: cannot open " << (in ? out_path : in_path) << "\n";
    return 1;
  }
  StreamSource source(in);
  StreamSink sink(out);
  replay::Reader reader(source);
  if (!reader.header()) {
    std::cerr << "fullact_replay: " << in_path << " is not a replay file of this version\n";
    return 1;
  }
  ParameterStore store;
  FlightController fc(store);
  replay::Forced forced{ParamId::CA_METHOD, method != nullptr ? std::strtof(method, nullptr) : 0.f};
  replay::Record r;
  const char* why = "";
  long updates = 0;
  while (reader.next(r, &why)) {
    if (r.kind == replay::Kind::End) {
      std::printf("replay: updates %ld\n", updates);
      return out.good() ? 0 : 1;
    }
    if (r.kind == replay::Kind::Update) {
      ++updates;
      if (!replay::writeOutput(sink, fc.update(r.time_us, r.state))) {
        why = "cannot write the output";
        break;
      }
    } else if (!replay::apply(r, store, fc, method != nullptr ? &forced : nullptr, &why)) {
      break;
    }
  }
  std::cerr << "fullact_replay: " << why << "\n";
  return 1;
}

struct Step {
  std::vector<float> u;
  uint32_t flags{0};
};

bool readOutputs(const std::string& path, std::vector<Step>& steps) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return false;
  }
  uint8_t n = 0;
  while (in.read(reinterpret_cast<char*>(&n), 1)) {
    Step s;
    s.u.resize(n);
    in.read(reinterpret_cast<char*>(s.u.data()), static_cast<std::streamsize>(n * sizeof(float)));
    in.read(reinterpret_cast<char*>(&s.flags), sizeof(s.flags));
    if (!in) {
      return false;
    }
    steps.push_back(s);
  }
  return true;
}

int compare(const std::string& a_path, const std::string& b_path, double tol) {
  std::vector<Step> a;
  std::vector<Step> b;
  if (!readOutputs(a_path, a) || !readOutputs(b_path, b)) {
    std::cerr << "fullact_replay: cannot read " << a_path << " or " << b_path << "\n";
    return 1;
  }
  if (a.size() != b.size() || a.empty()) {
    std::cerr << "fullact_replay: " << a.size() << " vs " << b.size() << " updates\n";
    return 1;
  }
  double worst = 0.;
  size_t worst_at = 0;
  size_t over = 0;
  size_t flag_diffs = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].u.size() != b[k].u.size()) {
      std::cerr << "fullact_replay: rotor count differs at update " << k << "\n";
      return 1;
    }
    flag_diffs += a[k].flags != b[k].flags ? 1 : 0;
    double d = 0.;
    for (size_t i = 0; i < a[k].u.size(); ++i) {
      d = std::fmax(d, std::fabs(static_cast<double>(a[k].u[i]) - b[k].u[i]));
    }
    over += d > tol ? 1 : 0;
    if (d > worst) {
      worst = d;
      worst_at = k;
    }
  }
  std::printf(
      "compare: %zu updates, largest rotor command difference %.3g (update %zu), %zu over "
      "%.0e, %zu with different flags\n",
      a.size(), worst, worst_at, over, tol, flag_diffs);
  return over == 0 && flag_diffs == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "play" && (argc == 4 || argc == 5)) {
    return play(argv[2], argv[3], argc == 5 ? argv[4] : nullptr);
  }
  if (cmd == "compare" && argc == 5) {
    return compare(argv[2], argv[3], std::atof(argv[4]));
  }
  std::cerr << "usage: fullact_replay_host play IN OUT [CA_METHOD] | compare A B TOL\n";
  return 2;
}
