// The FullAct firmware image for QEMU's mps2-an386 (Cortex-M4F). Two jobs, chosen by the
// semihosting command line (-semihosting-config arg=...):
//   replay IN OUT [METHOD]  plays a flight recorded by fullact_sitl --record through
//   FlightController
//                           (CA_METHOD forced to METHOD if given) and writes the rotor commands
//   bench [IN]              the cost figures of `make firmware-bench`: instructions (QEMU -icount:
//                           instructions, not cycles) per step, for init() and a parameter push,
//                           stack high-water by painting, sizeof of the main classes; with IN, the
//                           saturated steps of that recorded flight
// Exit status: 0 done, 1 refused input, 2 bad command line, 3 fault.
#include <cstring>

#include "Replay.hpp"
#include "airframe_params.hpp"
#include "board.hpp"
#include "fullact/flight_controller/FlightController.hpp"

using namespace fullact;

namespace {

// The controller and its store live in static storage, as on an autopilot.
ParameterStore g_store;
FlightController g_fc(g_store);

class FileSource final : public replay::ByteSource {
 public:
  explicit FileSource(int fd) : fd_(fd) {}
  bool read(void* data, size_t n) override {
    auto* out = static_cast<uint8_t*>(data);
    while (n > 0) {
      if (pos_ == len_) {
        size_t got = 0;
        (void)board::read(fd_, buf_, sizeof(buf_), &got);
        pos_ = 0;
        len_ = got;
        if (got == 0) {
          return false;
        }
      }
      const size_t k = n < len_ - pos_ ? n : len_ - pos_;
      std::memcpy(out, buf_ + pos_, k);
      out += k;
      pos_ += k;
      n -= k;
    }
    return true;
  }

 private:
  int fd_;
  uint8_t buf_[2048];
  size_t pos_{0};
  size_t len_{0};
};

class FileSink final : public replay::ByteSink {
 public:
  explicit FileSink(int fd) : fd_(fd) {}
  bool write(const void* data, size_t n) override {
    const auto* in = static_cast<const uint8_t*>(data);
    while (n > 0) {
      if (len_ == sizeof(buf_) && !flush()) {
        return false;
      }
      const size_t k = n < sizeof(buf_) - len_ ? n : sizeof(buf_) - len_;
      std::memcpy(buf_ + len_, in, k);
      len_ += k;
      in += k;
      n -= k;
    }
    return true;
  }
  bool flush() {
    const bool ok = len_ == 0 || board::writeFile(fd_, buf_, len_);
    len_ = 0;
    return ok;
  }

 private:
  int fd_;
  uint8_t buf_[2048];
  size_t len_{0};
};

// Instruction counts of a set of steps: mean, worst, and p99 from a histogram of clock ticks.
class Stats {
 public:
  void add(uint32_t ticks) {
    ++n_;
    sum_ += ticks;
    worst_ = ticks > worst_ ? ticks : worst_;
    ++hist_[ticks < kBins ? ticks : kBins - 1];
  }
  void print(const char* what) const {
    board::write(what);
    board::writeInt(" steps", static_cast<int64_t>(n_));
    if (n_ == 0) {
      return;
    }
    board::write(what);
    board::writeInt(" mean_instructions",
                    static_cast<int64_t>(sum_ * board::kInstructionsPerTick / n_));
    uint64_t seen = 0;
    uint32_t p99 = 0;
    for (uint32_t b = 0; b < kBins; ++b) {
      seen += hist_[b];
      if (seen * 100 >= n_ * 99) {
        p99 = b;
        break;
      }
    }
    board::write(what);
    board::writeInt(" p99_instructions", static_cast<int64_t>(p99) * board::kInstructionsPerTick);
    board::write(what);
    board::writeInt(" worst_instructions",
                    static_cast<int64_t>(worst_) * board::kInstructionsPerTick);
  }

 private:
  static constexpr uint32_t kBins = 2500;  // up to 100 k instructions
  uint64_t n_{0};
  uint64_t sum_{0};
  uint32_t worst_{0};
  uint32_t hist_[kBins]{};
};
Stats g_hover;
Stats g_hover_rate;      // updates that ran the rate loop only
Stats g_hover_attitude;  // the attitude and rate loops, not the position loop
Stats g_saturated;
Stats g_all;

bool saturated(const FlightControllerOutput& out) {
  for (size_t i = 0; i < 6; ++i) {
    if (out.saturation_positive[i] || out.saturation_negative[i]) {
      return true;
    }
  }
  return false;
}

// Splits the command line into words (in place).
int split(char* line, char** words, int max) {
  int n = 0;
  for (char* p = line; *p != '\0' && n < max;) {
    while (*p == ' ') {
      *p++ = '\0';
    }
    if (*p == '\0') {
      break;
    }
    words[n++] = p;
    while (*p != '\0' && *p != ' ') {
      ++p;
    }
  }
  return n;
}

// Plays a replay file; every update's instructions go to `stats` (the saturated ones also to
// g_saturated), its outputs to `sink` if given.
int play(const char* in_path, replay::ByteSink* sink, const replay::Forced* forced) {
  const int in = board::open(in_path, false);
  if (in < 0) {
    board::writeLine("replay: cannot open the input file");
    return 1;
  }
  FileSource source(in);
  replay::Reader reader(source);
  if (!reader.header()) {
    board::writeLine("replay: not a replay file of this version");
    return 1;
  }
  replay::Record r;
  const char* why = "";
  int64_t updates = 0;
  bool painted = false;
  while (reader.next(r, &why)) {
    if (r.kind == replay::Kind::Update && !painted) {
      board::paintStack();  // after init(): from here on the high-water is the updates'
      painted = true;
    }
    if (r.kind == replay::Kind::End) {
      board::close(in);
      board::writeInt("replay: updates", updates);
      return 0;
    }
    if (r.kind != replay::Kind::Update) {
      if (!replay::apply(r, g_store, g_fc, forced, &why)) {
        break;
      }
      continue;
    }
    const uint32_t t0 = board::ticks();
    const FlightControllerOutput& out = g_fc.update(r.time_us, r.state);
    const uint32_t t = board::ticks() - t0;
    ++updates;
    g_all.add(t);
    if (saturated(out) && (out.flags & kFcRanRate) != 0) {
      g_saturated.add(t);
    }
    if (sink != nullptr && !replay::writeOutput(*sink, out)) {
      why = "replay: cannot write the output file";
      break;
    }
  }
  board::write("replay: ");
  board::writeLine(why);
  return 1;
}

int replayCommand(int argc, char** argv) {
  if (argc < 3) {
    board::writeLine("usage: replay IN OUT [CA_METHOD]");
    return 2;
  }
  replay::Forced forced{ParamId::CA_METHOD, 0.f};
  const bool force = argc > 3;
  if (force) {
    forced.value = static_cast<float>(argv[3][0] - '0');
  }
  const int out = board::open(argv[2], true);
  if (out < 0) {
    board::writeLine("replay: cannot open the output file");
    return 1;
  }
  FileSink sink(out);
  const int rc = play(argv[1], &sink, force ? &forced : nullptr);
  const bool flushed = sink.flush();
  board::close(out);
  return rc != 0 ? rc : (flushed ? 0 : 1);
}

void printSize(const char* what, size_t n) { board::writeInt(what, static_cast<int64_t>(n)); }

int benchCommand(int argc, char** argv) {
  printSize("sizeof FlightController", sizeof(FlightController));
  printSize("sizeof ControlAllocation", sizeof(ControlAllocation));
  printSize("sizeof ActuatorEffectivenessRotors", sizeof(ActuatorEffectivenessRotors));
  printSize("sizeof Effectiveness", sizeof(Effectiveness));
  printSize("sizeof LateralThrustLimit", sizeof(LateralThrustLimit));
  printSize("sizeof LateralLimitBuilder", sizeof(LateralLimitBuilder));
  printSize("sizeof PositionControl", sizeof(PositionControl));
  printSize("sizeof AttitudeSetpointGenerator", sizeof(AttitudeSetpointGenerator));
  printSize("sizeof ThrustSetpointGenerator", sizeof(ThrustSetpointGenerator));
  printSize("sizeof ParameterStore", sizeof(ParameterStore));

  // The clock: a loop of a known instruction count (subs + bne per pass, 2 per pass).
  {
    uint32_t n = 100000;
    const uint32_t t0 = board::ticks();
    asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n));
    board::writeInt("clock check: instructions for 200000",
                    static_cast<int64_t>(board::ticks() - t0) * board::kInstructionsPerTick);
  }

  // init(): the airframe table compiled in, then the whole start-up (geometry, effectiveness,
  // lateral table).
  if (!board::loadAirframe(g_store)) {
    board::writeLine("bench: the compiled-in airframe was refused");
    return 1;
  }
  board::paintStack();
  uint32_t t0 = board::ticks();
  const Result init = g_fc.init();
  uint32_t t = board::ticks() - t0;
  printSize("init stack_bytes", board::stackUsed());
  if (!init) {
    board::write("bench: init refused: ");
    board::writeLine(init.message);
    return 1;
  }
  board::writeInt("init instructions", static_cast<int64_t>(t) * board::kInstructionsPerTick);

  // Hover: in the air at rest at the hover point; an update that runs all three loops.
  board::paintStack();
  VehicleState hover;
  hover.position = Vec3(0.f, 0.f, -5.f);
  if (!g_fc.arm() || !g_fc.startInAir(hover)) {
    board::writeLine("bench: arm refused");
    return 1;
  }
  uint64_t now = 1000000;
  for (int k = 0; k < 2000; ++k, now += 1000) {
    t0 = board::ticks();
    const FlightControllerOutput& out = g_fc.update(now, hover);
    t = board::ticks() - t0;
    const uint32_t all = kFcRanPosition | kFcRanAttitude | kFcRanRate;
    const uint32_t ran = out.flags & all;
    if (k > 100) {
      // Each loop's share of the hover step: the differences of these three.
      if (ran == all) {
        g_hover.add(t);
      } else if (ran == (kFcRanAttitude | kFcRanRate)) {
        g_hover_attitude.add(t);
      } else if (ran == kFcRanRate) {
        g_hover_rate.add(t);
      }
    }
  }
  g_hover.print("hover");
  g_hover_attitude.print("hover attitude+rate");
  g_hover_rate.print("hover rate only");

  // Parameter push: one gain changed; the next update reads, validates and applies every module's
  // parameters.
  (void)g_store.setFloat(ParamId::MC_ROLLRATE_P, 0.16f);
  t0 = board::ticks();
  (void)g_fc.update(now, hover);
  t = board::ticks() - t0;
  now += 1000;
  board::writeInt("parameter push instructions",
                  static_cast<int64_t>(t) * board::kInstructionsPerTick);

  // A CA_* change on the ground: the table is rebuilt one LP per update.
  g_fc.disarm();
  (void)g_store.setFloat(ParamId::CA_ROTOR0_CT, g_store.getFloat(ParamId::CA_ROTOR0_CT) * 0.99f);
  static Stats rebuild;
  int updates = 0;
  do {
    t0 = board::ticks();
    (void)g_fc.update(now, hover);
    rebuild.add(board::ticks() - t0);
    now += 1000;
    ++updates;
  } while (!g_fc.lateralLimitComplete() && updates < 100000);
  board::writeInt("rebuild updates", updates);
  rebuild.print("rebuild");

  // Parameter text, with a long-digit value (newlib's strtof would take heap for it).
  static const char kText[] =
      "# bench\n1\t1\tMC_ROLL_P\t6.5000000000000000000000000001\t9\n"
      "1\t1\tMPC_XY_P\t0.95\t9\n1\t1\tCA_METHOD\t2\t6\n1\t1\tMC_YAWRATE_P\t2e-1\t9\n";
  ParameterStore text_store;
  t0 = board::ticks();
  const Result loaded = loadParamsText(text_store, kText, sizeof(kText) - 1, nullptr);
  t = board::ticks() - t0;
  board::writeInt("parameter text load instructions",
                  static_cast<int64_t>(t) * board::kInstructionsPerTick);
  board::writeInt("parameter text load ok", loaded.ok ? 1 : 0);

  printSize("update stack_bytes (hover, push, rebuild)", board::stackUsed());
  if (argc > 1) {
    g_all = Stats{};
    g_saturated = Stats{};
    const int rc = play(argv[1], nullptr, nullptr);
    printSize("update stack_bytes (recorded flight, below the replay loop)", board::stackUsed());
    if (rc != 0) {
      return rc;
    }
    g_all.print("flight");
    g_saturated.print("saturated");
  }
  return 0;
}

// A call the QEMU exec trace can find: what follows it is the profiled part.
[[gnu::noinline]] void profileMarker() { asm volatile("" ::: "memory"); }

// `profile`: init(), then 200 hover updates after profileMarker(), for a per-function instruction
// profile from QEMU's exec trace (boards/qemu/mps2-an386/profile.py).
int profileCommand() {
  if (!board::loadAirframe(g_store) || !g_fc.init()) {
    board::writeLine("profile: init refused");
    return 1;
  }
  VehicleState hover;
  hover.position = Vec3(0.f, 0.f, -5.f);
  if (!g_fc.arm() || !g_fc.startInAir(hover)) {
    board::writeLine("profile: arm refused");
    return 1;
  }
  uint64_t now = 1000000;
  for (int k = 0; k < 200; ++k, now += 1000) {
    (void)g_fc.update(now, hover);
  }
  profileMarker();
  for (int k = 0; k < 200; ++k, now += 1000) {
    (void)g_fc.update(now, hover);
  }
  profileMarker();
  return 0;
}

}  // namespace

extern "C" int firmware_main() {
  board::startClock();
  static char line[256];
  std::strncpy(line, board::commandLine(), sizeof(line) - 1);
  char* argv[8];
  const int argc = split(line, argv, 8);
  if (argc >= 1 && std::strcmp(argv[0], "replay") == 0) {
    return replayCommand(argc, argv);
  }
  if (argc >= 1 && std::strcmp(argv[0], "bench") == 0) {
    return benchCommand(argc, argv);
  }
  if (argc >= 1 && std::strcmp(argv[0], "profile") == 0) {
    return profileCommand();
  }
  board::writeLine("usage: replay IN OUT [CA_METHOD] | bench [IN]");
  return 2;
}
