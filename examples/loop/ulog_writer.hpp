// Writing PX4's ULog format (the PX4 v1.14 dev guide, "ULog File Format": little endian, a
// 16-byte header of magic and version 1, the flag-bits message first, then the definitions
// (formats, info, parameters) and the data (subscriptions, logged data, logged strings, sync
// messages)), and a closed-loop run written as a .ulg with PX4 v1.14's topic and field names
// and types where PX4 has the quantity and `leeway_*` topics for the rest (docs/tools.md lists
// them). Streamed: nothing is held but the formats.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "runner.hpp"

namespace leeway::loop {

/// A file that cannot be written: what() is one line naming the file, the byte offset reached
/// and the reason.
class UlogWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One field of a format: a basic type that UlogRecord writes (uint64_t, int32_t, uint8_t,
/// int8_t, bool, float) and a name of [a-zA-Z0-9_]; `count` > 0 makes it a fixed-size array
/// (`float[4] q`).
struct UlogField {
  std::string type;
  std::string name;
  int count = 0;
};

/// One logged sample, field by field in its format's order; the writer checks the types.
class UlogRecord {
 public:
  UlogRecord& u64(std::uint64_t v);
  UlogRecord& i32(std::int32_t v);
  UlogRecord& u8(std::uint8_t v);
  UlogRecord& i8(std::int8_t v);
  UlogRecord& boolean(bool v);
  UlogRecord& f32(double v);  ///< rounded to float
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  /// One type letter per element written (the writer's check).
  const std::string& types() const { return types_; }

 private:
  UlogRecord& put(std::uint64_t bits, int size, char type);
  std::vector<std::uint8_t> bytes_;
  std::string types_;
};

/// Level of a logged string, as the Linux kernel's (the ULog spec's table): '0' EMERG .. '7' DEBUG.
enum class UlogLevel : char { emergency = '0', alert, critical, error, warning, notice, info, debug };

/// A ULog file being written. Formats go first (before the first subscription or logged
/// string: the definitions section ends there); info and parameters may come at any time.
/// Misuse (a bad name, a record that does not match its format, a timestamp that does not
/// increase, a format after the data started) throws std::invalid_argument, an I/O failure
/// UlogWriteError; both say "<file>: offset <bytes written>: <what>".
class UlogWriter {
 public:
  /// Creates `path` and writes the header (version 1, logging start `start_us`) and the flag
  /// bits (no flag set, no appended data).
  explicit UlogWriter(const std::string& path, std::uint64_t start_us = 0);

  /// Defines a topic's format `name:type name;...;`. The first field must be `uint64_t
  /// timestamp` (every subscribed format needs it). As PX4 does, a trailing `uint8_t[k]
  /// _padding0` rounds the size up to a multiple of 8 and is not logged (the spec allows a
  /// last padding field to be left out of the data).
  void format(const std::string& name, const std::vector<UlogField>& fields);
  /// Info 'I': `char[len] key` = text.
  void info(const std::string& key, const std::string& value);
  /// Parameter 'P' (the spec allows int32_t and float only).
  void parameter(const std::string& name, float value);
  void parameter(const std::string& name, std::int32_t value);

  /// Subscription 'A' of a defined format; returns its msg_id (0, 1, ... in order).
  std::uint16_t subscribe(const std::string& format_name, std::uint8_t multi_id = 0);
  /// Logged data 'D': the record's timestamp (its first field) must increase per msg_id.
  void data(std::uint16_t msg_id, const UlogRecord& record);
  /// Logged string 'L'.
  void log(UlogLevel level, std::uint64_t timestamp_us, const std::string& text);
  /// Synchronization 'S' (a reader resynchronizes on its magic after a corrupt message).
  void sync();
  /// Flushes and closes; throws UlogWriteError when the data did not reach the file.
  void close();
  /// Bytes written so far.
  std::uint64_t offset() const { return offset_; }

 private:
  struct Format {
    std::string types;        ///< type letters of the logged elements (trailing padding excluded)
    std::size_t logged_size = 0;
  };
  struct Subscription {
    const Format* format = nullptr;
    std::string name;
    bool any = false;
    std::uint64_t last = 0;
  };
  void message(char type, const std::vector<std::uint8_t>& body);
  // An 'I' or 'P' message: key "<key_type> <name>", then the value's bytes.
  void key_value(char type, const std::string& key_type, const std::string& name, const std::vector<std::uint8_t>& value);
  [[noreturn]] void fail(const std::string& what) const;    // UlogWriteError
  [[noreturn]] void misuse(const std::string& what) const;  // std::invalid_argument
  std::string path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  bool data_started_ = false;
  std::map<std::string, Format> formats_;
  std::vector<Subscription> subscriptions_;
};

/// What a run's .ulg names: the scenario flown and the run's configuration.
struct UlogRun {
  const Scenario* scenario = nullptr;
  GuidanceLaw guidance = GuidanceLaw::vector_field;
  WindSource wind = WindSource::triangle;
  std::uint64_t seed = 1;
};

/// The topics of a run's .ulg, in subscription order (docs/tools.md: fields, sources, rates);
/// airspeed_validated only for an aircraft with an airspeed sensor.
const std::vector<std::string>& run_ulog_topics();

/// Writes a run log (runner.hpp's rows, in order) as a .ulg: info (sys_name "leeway", ver_sw,
/// the scenario, guidance law, wind source and seed), parameters (PX4's FW_AIRSPD_TRIM,
/// FW_AIRSPD_MAX, FW_R_LIM; leeway's LW_GUIDANCE and LW_WIND_SRC, the position of the
/// guidance law and wind source in all_guidance_laws() and all_wind_sources()), the topics of
/// run_ulog_topics(), logged strings for the segment switches, the scenario's faults (onset
/// and clearance) and the wind source's airspeed-fault verdicts, and a sync message every
/// second. Throws UlogWriteError when the file cannot be written.
void write_run_ulog(const std::string& path, const UlogRun& run, const std::vector<LogRow>& log);

}  // namespace leeway::loop
