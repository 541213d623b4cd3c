// Flight log of one SITL run: one LogSample per log tick goes to a CSV time series and to a ULog
// file with PX4 topic names (docs/logs.md lists columns, topics and fields).
//
// Both outputs are byte-deterministic: fixed column order, each number as the shortest text that
// reads back to the same value (std::to_chars; the controller's values as the floats they are),
// NaN always as "nan"; the ULog holds only what the samples and options carry.
//
// Both files are written under temporary names ("<path>.part") through checked, buffered writes
// (board::OutputFile): close() renames them to their names, and a log abandoned (or destroyed)
// before close() leaves no file behind. Both files are formatted and written by a thread of their
// own, as PX4's logger writes from its own task: the samples, parameter changes and messages go to
// it in batches, in order, so the bytes are those a single thread would write. Bad arguments are
// refused by the call; a write error is reported by the call that hands over the next batch, or by
// close().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host_io.hpp"
#include "log/LogSample.hpp"
#include "log/UlogWriter.hpp"

namespace fullact::sitl {

// A parameter value for the log: PX4 stores INT32 and FLOAT parameters.
struct LogParam {
  std::string name;
  bool is_int{false};
  double value{0};
};

struct FlightLogOptions {
  std::string csv_path;       // empty: no CSV
  std::string ulog_path;      // empty: no ULog
  uint64_t start_time_us{0};  // ULog header timestamp
  // ULog info messages (string values), e.g. {"sys_name", "FullAct SITL"}. sys_name and ver_hw
  // get defaults ("FullAct SITL", "SITL") when absent, as Flight Review expects them.
  std::vector<std::pair<std::string, std::string>> info;
  std::vector<LogParam> parameters;  // the initial parameter set
};

class FlightLog {
 public:
  FlightLog();
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  // Creates the files and writes the CSV header and the ULog definitions.
  [[nodiscard]] bool open(const FlightLogOptions& options, std::string& error);
  // Appends one sample to both outputs. Samples must come in non-decreasing time.
  [[nodiscard]] bool write(const LogSample& sample, std::string& error);
  // A parameter changed mid-flight: a 'P' message in the ULog data section (CSV unaffected).
  [[nodiscard]] bool parameterChanged(const LogParam& param, std::string& error);
  // A logged string ("waypoint 1 reached", "FA_ATT_MODE -> 2") at simulated time `time_us`.
  [[nodiscard]] bool message(UlogLevel level, uint64_t time_us, const std::string& text,
                             std::string& error);
  // Flushes, closes and renames both files; on a failure of either, neither is left.
  [[nodiscard]] bool close(std::string& error);
  // Removes both files (a run that failed or was abandoned).
  void abandon();

  bool isOpen() const { return open_; }
  size_t sampleCount() const { return samples_; }

  // CSV column names in file order.
  static std::vector<std::string> csvColumns();
  // The CSV row of a sample, without the line end (exposed for tests and the runner's own use).
  static std::string csvRow(const LogSample& sample);
  // The same, appended to `out`. With `cells` (one per column, kept from row to row), a value
  // equal to the column's previous one reuses its text: the same bytes, without formatting.
  struct CsvCell {
    uint64_t bits{0};  // the value's bit pattern
    uint8_t size{0};   // 0: nothing kept yet
    char text[31]{};
  };
  static void appendCsvRow(const LogSample& sample, std::string& out,
                           std::vector<CsvCell>* cells = nullptr);

 private:
  struct Topics;
  class WriterThread;
  bool openUlog(const FlightLogOptions& options, std::string& error);
  bool drainUlog(std::string& error);

  board::OutputFile csv_;
  board::OutputFile ulog_file_;
  std::unique_ptr<UlogWriter> ulog_;
  std::unique_ptr<Topics> topics_;
  std::unique_ptr<WriterThread> writer_;  // after open(), the files' only user until close()
  bool open_{false};
  bool has_csv_{false};
  size_t samples_{0};
  uint64_t last_time_us_{0};
};

}  // namespace fullact::sitl
