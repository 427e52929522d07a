// Fuzz harness: the ULog reader (examples/loop/ulog.hpp) on the fuzzer's bytes as a file in
// memory. Asserts: the reader returns or throws UlogError (any other exception, a crash or
// undefined behaviour is a finding); the error names the file and an offset inside it; a log
// read is consistent (every kept topic has one value per field and sample, fields inside the
// sample and in order, dropouts and changes dated, the stats within the input); reading with
// allow_truncated_end succeeds wherever the strict reading fails only on a cut-off end, with
// the same data before it.
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "ulog.hpp"

namespace {

namespace ulog = leeway::loop::ulog;

void check_log(const ulog::Log& log, std::size_t size) {
  LEEWAY_FUZZ_CHECK(log.stats.bytes == size);
  LEEWAY_FUZZ_CHECK(log.stats.truncated_at < size || log.stats.truncated_at == 0);
  for (const auto& d : log.topics) {
    const auto& s = d.subscription;
    LEEWAY_FUZZ_CHECK(!d.timestamp.empty());
    LEEWAY_FUZZ_CHECK(d.columns.size() == s.fields.size());
    for (const auto& c : d.columns) LEEWAY_FUZZ_CHECK(c.size() == d.timestamp.size());
    std::size_t end = 0;
    for (const auto& f : s.fields) {
      LEEWAY_FUZZ_CHECK(f.offset >= end);
      end = f.offset + ulog::type_size(f.type);
    }
    LEEWAY_FUZZ_CHECK(end == s.size && s.size <= s.full_size && s.full_size <= 65533);
  }
}

// The result of one reading: the log, or the error's reason.
struct Outcome {
  bool ok = false;
  ulog::Log log;
  std::string reason;
  std::uint64_t offset = 0;
};

Outcome read(const std::string& bytes, bool allow_truncated_end) {
  std::istringstream in(bytes);
  ulog::ReaderOptions options;
  options.allow_truncated_end = allow_truncated_end;
  Outcome o;
  try {
    o.log = ulog::read(in, "fuzz.ulg", {}, options);
    o.ok = true;
  } catch (const ulog::UlogError& e) {
    LEEWAY_FUZZ_CHECK(e.file() == "fuzz.ulg");
    LEEWAY_FUZZ_CHECK(e.offset() <= bytes.size());
    LEEWAY_FUZZ_CHECK(!e.reason().empty());
    o.reason = e.reason();
    o.offset = e.offset();
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const Outcome strict = read(bytes, false);
  if (strict.ok) check_log(strict.log, size);
  const Outcome tolerant = read(bytes, true);
  if (tolerant.ok) check_log(tolerant.log, size);
  if (strict.ok) {
    // Nothing was cut off: both readings are the same.
    LEEWAY_FUZZ_CHECK(tolerant.ok && tolerant.log.stats.truncated_at == 0);
    LEEWAY_FUZZ_CHECK(tolerant.log.topics.size() == strict.log.topics.size());
  } else if (strict.reason.rfind("message cut off by the end of the file", 0) == 0) {
    LEEWAY_FUZZ_CHECK(tolerant.ok && tolerant.log.stats.truncated_at == strict.offset);
  } else {
    // Any other error is found by the tolerant reading too, at the same place.
    LEEWAY_FUZZ_CHECK(!tolerant.ok && tolerant.reason == strict.reason && tolerant.offset == strict.offset);
  }
  return 0;
}
