// The ULog reader: on the five PX4 sample logs it reads what PX4's Python parser pyulog reads
// (the expected CSVs of the "ulog" data set: subscriptions, info, parameters, logged strings,
// dropouts, every field of every sample of the listed topics); on small hand-built files each
// feature of the format and each error, with its message.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "support/test_data.hpp"

#include "ulog.hpp"

namespace ulog = leeway::loop::ulog;

namespace {

const char* kLogs[5] = {"sample", "sample_appended_multiple", "sample_log_small",
                        "sample_logging_tagged_and_default_params", "sample_px4_events"};

// A CSV with quoted cells ("" inside a quoted cell is a quote), as the expected files are.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  Csv csv;
  std::string line;
  REQUIRE(std::getline(in, line));
  csv.header = csv_cells(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    csv.rows.push_back(csv_cells(line));
    REQUIRE(csv.rows.back().size() == csv.header.size());
  }
  return csv;
}

std::uint64_t u64(const std::string& s) { return std::stoull(s); }
double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

// A float printed by Python with full precision reads back as the same double.
bool same_number(double got, const std::string& expected) {
  const double e = number(expected);
  return std::isnan(e) ? std::isnan(got) : got == e;
}

// Every sample of one topic instance as text: integers exactly in decimal, floating point as
// double (compared numerically).
class TopicRows : public ulog::Visitor {
 public:
  TopicRows(std::string topic, int multi_id) : topic_(std::move(topic)), multi_id_(multi_id) {}
  bool subscribe(const ulog::Subscription& s) override {
    if (s.topic != topic_ || s.multi_id != multi_id_) return false;
    names.clear();
    for (const auto& f : s.fields) names.push_back(f.name);
    return true;
  }
  void sample(const ulog::Sample& s) override {
    std::vector<std::string> row;
    std::vector<double> values;
    for (std::size_t i = 0; i < s.subscription().fields.size(); ++i) {
      const ulog::Type t = s.subscription().fields[i].type;
      const bool floating = t == ulog::Type::float32 || t == ulog::Type::float64;
      const bool is_unsigned = t == ulog::Type::uint8 || t == ulog::Type::uint16 ||
                               t == ulog::Type::uint32 || t == ulog::Type::uint64 ||
                               t == ulog::Type::boolean;
      row.push_back(floating      ? std::string()
                    : is_unsigned ? std::to_string(s.unsigned_integer(i))
                                  : std::to_string(s.integer(i)));
      values.push_back(s.value(i));
    }
    integers.push_back(std::move(row));
    doubles.push_back(std::move(values));
  }
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> integers;  // "" for a floating-point field
  std::vector<std::vector<double>> doubles;

 private:
  std::string topic_;
  int multi_id_;
};

void check_topic_csv(const std::string& ulg, const std::string& csv_path, const std::string& topic,
                     int multi_id) {
  INFO(csv_path);
  const Csv expected = read_csv(csv_path);
  std::ifstream in(ulg, std::ios::binary);
  TopicRows rows(topic, multi_id);
  ulog::Reader reader(in, ulg);
  reader.read(rows);
  REQUIRE(rows.names == expected.header);
  REQUIRE(rows.integers.size() == expected.rows.size());
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < expected.rows.size(); ++r) {
    for (std::size_t c = 0; c < expected.header.size(); ++c) {
      const std::string& e = expected.rows[r][c];
      const bool ok = rows.integers[r][c].empty() ? same_number(rows.doubles[r][c], e)
                                                  : rows.integers[r][c] == e;
      if (!ok && mismatches++ < 5) {
        FAIL_CHECK("row " << r + 1 << " field " << expected.header[c] << ": read "
                          << rows.integers[r][c] << " " << rows.doubles[r][c] << ", expected " << e);
      }
    }
  }
  CHECK(mismatches == 0);
}

// --- a small ULog writer for the hand-built files --------------------------------------------

struct Bytes {
  std::string b;
  Bytes& raw(const std::string& s) {
    b += s;
    return *this;
  }
  Bytes& u8(unsigned v) {
    b += static_cast<char>(v & 0xFF);
    return *this;
  }
  Bytes& le(std::uint64_t v, int n) {
    // Bytes beyond the eighth are zero (a shift by 64 or more is undefined).
    for (int i = 0; i < n; ++i) u8(i < 8 ? static_cast<unsigned>(v >> (8 * i)) : 0u);
    return *this;
  }
  Bytes& f32(float f) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, 4);
    return le(bits, 4);
  }
};

std::string message(char type, const std::string& payload) {
  Bytes m;
  m.le(payload.size(), 2).u8(static_cast<unsigned char>(type)).raw(payload);
  return m.b;
}

std::string file_header(std::uint64_t ts = 1000) {
  Bytes h;
  h.raw(std::string("ULog\x01\x12\x35", 7)).u8(1).le(ts, 8);
  return h.b;
}

std::string flag_bits(unsigned incompat0 = 0, std::uint64_t offset = 0, unsigned incompat_other = 0) {
  Bytes p;
  p.le(0, 8).u8(incompat0).u8(incompat_other).le(0, 6).le(offset, 8).le(0, 16);
  return message('B', p.b);
}

std::string key_value(const std::string& key, const std::string& value) {
  Bytes p;
  p.u8(static_cast<unsigned>(key.size())).raw(key).raw(value);
  return p.b;
}

std::string add(unsigned multi_id, unsigned msg_id, const std::string& topic) {
  Bytes p;
  p.u8(multi_id).le(msg_id, 2).raw(topic);
  return message('A', p.b);
}

std::string data(unsigned msg_id, const std::string& sample) {
  Bytes p;
  p.le(msg_id, 2).raw(sample);
  return message('D', p.b);
}

// A topic `t` with a nested type, arrays, padding in the middle, nested and at the end.
const std::string kFormats =
    message('F', "vec:float[2] v;uint8_t[2] _padding0;int16_t k;") +
    message('F', "t:uint64_t timestamp;int8_t s;uint8_t[3] _padding0;vec[2] pair;float[3] q;bool ok;uint8_t[3] _padding1;");

std::string t_sample(std::uint64_t ts, int s) {
  Bytes d;
  d.le(ts, 8).le(static_cast<std::uint64_t>(s), 1).le(0, 3);
  for (int i = 0; i < 2; ++i) d.f32(0.5F + static_cast<float>(i)).f32(-1.0F).le(0, 2).le(static_cast<std::uint64_t>(-300 + i), 2);
  d.f32(1.0F).f32(2.0F).f32(3.0F).u8(1).le(0, 3);
  return d.b;
}

ulog::Log read_bytes(const std::string& bytes, const ulog::ReaderOptions& options = {}) {
  std::istringstream in(bytes);
  return ulog::read(in, "mem.ulg", {}, options);
}

std::string error_of(const std::string& bytes) {
  try {
    read_bytes(bytes);
  } catch (const ulog::UlogError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("ulog: every subscription of the five PX4 sample logs as pyulog reads it (samples, fields, time span)") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  for (const char* name : kLogs) {
    const std::string base = dir + "/" + name;
    INFO(base);
    const ulog::Log log = ulog::read(base + ".ulg");
    const Csv summary = read_csv(base + ".expected/summary.csv");
    CHECK(log.topics.size() == summary.rows.size());
    for (const auto& row : summary.rows) {
      INFO(row[0] << " " << row[1]);
      const ulog::TopicData* d = log.find(row[0], std::stoi(row[1]));
      REQUIRE(d != nullptr);
      CHECK(d->timestamp.size() == std::stoul(row[2]));
      // (the column counts the timestamp, as the topic CSVs' headers show, padding excluded)
      CHECK(d->subscription.fields.size() == std::stoul(row[3]));
      CHECK(d->timestamp.front() == u64(row[4]));
      CHECK(d->timestamp.back() == u64(row[5]));
      for (const auto& column : d->columns) CHECK(column.size() == d->timestamp.size());
    }
  }
}

TEST_CASE("ulog: info, parameters and parameter changes of the five sample logs") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  for (const char* name : kLogs) {
    const std::string base = dir + "/" + name;
    INFO(base);
    const ulog::Log log = ulog::read(base + ".ulg", ulog::TopicFilter(std::vector<std::string>{}));
    // info.csv: the info messages ('I'; the multi-info ones are not in it).
    std::map<std::string, std::string> info;
    for (const auto& [key, value] : log.metadata.info) info[key] = value.value;
    std::map<std::string, std::string> expected_info;
    for (const auto& row : read_csv(base + ".expected/info.csv").rows) expected_info[row[0]] = row[1];
    CHECK(info == expected_info);

    const Csv parameters = read_csv(base + ".expected/parameters.csv");
    CHECK(log.metadata.parameters.size() == parameters.rows.size());
    for (const auto& row : parameters.rows) {
      INFO(row[0]);
      const auto it = log.metadata.parameters.find(row[0]);
      REQUIRE(it != log.metadata.parameters.end());
      CHECK(same_number(it->second.value, row[1]));
    }

    const Csv changes = read_csv(base + ".expected/changed_parameters.csv");
    REQUIRE(log.parameter_changes.size() == changes.rows.size());
    for (std::size_t i = 0; i < changes.rows.size(); ++i) {
      CHECK(log.parameter_changes[i].timestamp == u64(changes.rows[i][0]));
      CHECK(log.parameter_changes[i].name == changes.rows[i][1]);
      CHECK(same_number(log.parameter_changes[i].value.value, changes.rows[i][2]));
    }
  }
}

TEST_CASE("ulog: logged strings (tagged and untagged) and dropouts of the five sample logs") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  for (const char* name : kLogs) {
    const std::string base = dir + "/" + name;
    INFO(base);
    const ulog::Log log = ulog::read(base + ".ulg", ulog::TopicFilter(std::vector<std::string>{}));
    // logged_messages.csv holds the untagged strings; the tagged ones are checked below.
    std::vector<ulog::LoggedMessage> untagged;
    std::vector<ulog::LoggedMessage> tagged;
    for (const auto& m : log.messages) (m.tagged ? tagged : untagged).push_back(m);
    const Csv messages = read_csv(base + ".expected/logged_messages.csv");
    REQUIRE(untagged.size() == messages.rows.size());
    for (std::size_t i = 0; i < messages.rows.size(); ++i) {
      INFO("message " << i);
      CHECK(untagged[i].timestamp == u64(messages.rows[i][0]));
      CHECK(std::to_string(untagged[i].level) == messages.rows[i][1]);
      CHECK(untagged[i].text == messages.rows[i][2]);
    }
    // Only the tagged-logging sample has tagged strings: three 'C' messages, decoded by hand
    // from its bytes (level '6', tag 1, timestamp 280000 us, "tagged message test").
    const bool has_tagged = std::string(name) == "sample_logging_tagged_and_default_params";
    REQUIRE(tagged.size() == (has_tagged ? 3U : 0U));
    for (const auto& m : tagged) {
      CHECK(m.level == '6');
      CHECK(m.tag == 1);
      CHECK(m.timestamp == 280000);
      CHECK(m.text == "tagged message test");
    }
    const Csv dropouts = read_csv(base + ".expected/dropouts.csv");
    REQUIRE(log.dropouts.size() == dropouts.rows.size());
    for (std::size_t i = 0; i < dropouts.rows.size(); ++i) {
      CHECK(log.dropouts[i].timestamp == u64(dropouts.rows[i][0]));
      CHECK(std::to_string(log.dropouts[i].duration_ms) == dropouts.rows[i][1]);
    }
  }
}

TEST_CASE("ulog: every field of every sample of the listed topics of the five sample logs") {
  LEEWAY_REQUIRE_DATA_SET(dir, "ulog");
  const std::vector<std::string> not_topics = {"summary", "info", "parameters", "changed_parameters",
                                               "logged_messages", "dropouts"};
  std::size_t files = 0;
  for (const char* name : kLogs) {
    const std::string base = dir + "/" + name;
    for (const auto& entry : std::filesystem::directory_iterator(base + ".expected")) {
      const std::string stem = entry.path().stem().string();
      if (std::find(not_topics.begin(), not_topics.end(), stem) != not_topics.end()) continue;
      const auto underscore = stem.rfind('_');
      check_topic_csv(base + ".ulg", entry.path().string(), stem.substr(0, underscore),
                      std::stoi(stem.substr(underscore + 1)));
      ++files;
    }
  }
  CHECK(files == 26);  // the topic CSVs the data set's README lists, counted in its folders
}

TEST_CASE("ulog: a hand-built file: nested types and arrays flattened as pyulog names them, trailing padding left out") {
  const std::string file = file_header() + flag_bits() + kFormats + add(2, 7, "t") + data(7, t_sample(5000, -3));
  const ulog::Log log = read_bytes(file);
  const ulog::TopicData* d = log.find("t", 2);
  REQUIRE(d != nullptr);
  // pyulog's names; it leaves out the trailing padding only.
  const std::vector<std::string> names = {
      "timestamp",    "s",           "_padding0[0]",         "_padding0[1]",         "_padding0[2]",
      "pair[0].v[0]", "pair[0].v[1]", "pair[0]._padding0[0]", "pair[0]._padding0[1]", "pair[0].k",
      "pair[1].v[0]", "pair[1].v[1]", "pair[1]._padding0[0]", "pair[1]._padding0[1]", "pair[1].k",
      "q[0]",         "q[1]",        "q[2]",                 "ok"};
  std::vector<std::string> got;
  for (const auto& f : d->subscription.fields) got.push_back(f.name);
  CHECK(got == names);
  CHECK(d->subscription.size == 8 + 1 + 3 + 2 * 12 + 12 + 1);
  CHECK(d->subscription.full_size == d->subscription.size + 3);
  REQUIRE(d->timestamp == std::vector<std::uint64_t>{5000});
  const std::vector<double> values = {5000, -3, 0, 0, 0, 0.5, -1, 0, 0, -300, 1.5, -1, 0, 0, -299, 1, 2, 3, 1};
  REQUIRE(d->columns.size() == values.size());
  for (std::size_t i = 0; i < values.size(); ++i) CHECK(d->columns[i][0] == values[i]);
  CHECK(d->column("pair[1].k")[0] == -299);
}

TEST_CASE("ulog: a hand-built file: info, multi-info continuation, parameters, defaults, changes, strings, dropouts") {
  Bytes f32;
  f32.f32(0.25F);
  Bytes i32;
  i32.le(static_cast<std::uint64_t>(-7), 4);
  std::string file = file_header(10) + flag_bits() + kFormats;
  file += message('I', key_value("char[3] sys_name", "PX4"));
  file += message('I', key_value("int32_t ver_sw_release", i32.b));
  file += message('M', std::string(1, '\0') + key_value("char[1] perf", "a"));
  file += message('M', "\x01" + key_value("char[1] perf", "b"));
  file += message('M', std::string(1, '\0') + key_value("char[1] perf", "c"));
  file += message('P', key_value("float GAIN", f32.b));
  file += message('P', key_value("int32_t MODE", i32.b));
  file += message('Q', "\x03" + key_value("float GAIN", f32.b));
  file += message('O', Bytes().le(12, 2).b);  // before any data: at the header's timestamp
  file += add(0, 1, "t") + data(1, t_sample(300, 0)) + data(1, t_sample(200, 0));
  file += message('P', key_value("int32_t MODE", Bytes().le(4, 4).b));
  file += message('L', Bytes().u8('6').le(250, 8).raw("hello").b);
  file += message('C', Bytes().u8('4').le(9, 2).le(260, 8).raw("tagged").b);
  file += message('S', "\x2F\x73\x13\x20\x25\x0C\xBB\x12");
  file += message('O', Bytes().le(40, 2).b);
  file += message('X', "a future message type");
  const ulog::Log log = read_bytes(file);
  CHECK(log.metadata.start_timestamp == 10);
  CHECK(log.metadata.info.at("sys_name").value == "PX4");
  CHECK(log.metadata.info.at("sys_name").type == "char[3]");
  CHECK(log.metadata.info.at("ver_sw_release").value == "-7");
  CHECK(log.metadata.multi_info.at("perf") == std::vector<std::vector<std::string>>{{"a", "b"}, {"c"}});
  CHECK(log.metadata.parameters.at("GAIN").value == 0.25);
  CHECK(log.metadata.parameters.at("GAIN").type == ulog::Type::float32);
  CHECK(log.metadata.parameters.at("MODE").value == -7);
  CHECK(log.metadata.default_parameters.at(0).at("GAIN").value == 0.25);
  CHECK(log.metadata.default_parameters.at(1).at("GAIN").value == 0.25);
  // Changes and dropouts are dated by the latest data timestamp before them (300, not 200).
  REQUIRE(log.parameter_changes.size() == 1);
  CHECK(log.parameter_changes[0].timestamp == 300);
  CHECK(log.parameter_changes[0].value.value == 4);
  REQUIRE(log.messages.size() == 2);
  CHECK(log.messages[0].text == "hello");
  CHECK(log.messages[0].level == '6');
  CHECK_FALSE(log.messages[0].tagged);
  CHECK(log.messages[1].tagged);
  CHECK(log.messages[1].tag == 9);
  CHECK(log.messages[1].timestamp == 260);
  REQUIRE(log.dropouts.size() == 2);
  CHECK(log.dropouts[0].timestamp == 10);
  CHECK(log.dropouts[0].duration_ms == 12);
  CHECK(log.dropouts[1].timestamp == 300);
  CHECK(log.stats.syncs == 1);
  CHECK(log.stats.unknown_messages == 1);
}

TEST_CASE("ulog: a hand-built file with appended data: the message across the offset is dropped, the appended data read") {
  std::string head = file_header() + "BBB" + std::string(40, '\0') + kFormats + add(0, 1, "t") + data(1, t_sample(100, 1));
  const std::string partial = data(1, t_sample(200, 2)).substr(0, 10);  // writing stopped mid-message
  const std::uint64_t offset = head.size() + partial.size();
  head.replace(16, 43, flag_bits(1, offset));
  const std::string file = head + partial + data(1, t_sample(300, 3));
  const ulog::Log log = read_bytes(file);
  REQUIRE(log.metadata.appended_offsets == std::vector<std::uint64_t>{offset});
  const ulog::TopicData* d = log.find("t");
  REQUIRE(d != nullptr);
  CHECK(d->timestamp == std::vector<std::uint64_t>{100, 300});
  CHECK(d->column("s") == std::vector<double>{1, 3});
}

TEST_CASE("ulog: read() keeps only the topics asked for; a removed msg_id gives no more data") {
  const std::string two = message('F', "u:uint64_t timestamp;float x;");
  const std::string file = file_header() + kFormats + two + add(0, 1, "t") + add(0, 2, "u") +
                           data(1, t_sample(100, 1)) + data(2, Bytes().le(110, 8).f32(4.5F).b) +
                           message('R', Bytes().le(2, 2).b);
  std::istringstream in(file);
  const ulog::Log log = ulog::read(in, "mem.ulg", {"u"});
  CHECK(log.subscriptions.size() == 2);
  REQUIRE(log.topics.size() == 1);
  CHECK(log.topics[0].subscription.topic == "u");
  CHECK(log.topics[0].column("x") == std::vector<double>{4.5});
  CHECK(error_of(file + data(2, Bytes().le(120, 8).f32(1.0F).b)) ==
        "mem.ulg: byte " + std::to_string(file.size()) + ": data message for msg_id 2, which no add-logged message defines");
}

TEST_CASE("ulog: a truncated or corrupt file is a UlogError naming the file, the byte offset and what is wrong") {
  const std::string good = file_header() + flag_bits() + kFormats + add(0, 1, "t");
  const auto at = [](std::size_t offset, const std::string& what) {
    return "mem.ulg: byte " + std::to_string(offset) + ": " + what;
  };
  CHECK(error_of(file_header().substr(0, 10)) == at(0, "file header cut off (10 of 16 bytes)"));
  CHECK(error_of("ULog\x01\x12\x36" + file_header().substr(7)) == at(0, "not a ULog file (bad magic)"));

  const std::string cut = good + data(1, t_sample(100, 1)).substr(0, 20);
  CHECK(error_of(cut) == at(good.size(), "message cut off by the end of the file (needs 57 bytes, the file has 20 left)"));
  ulog::ReaderOptions keep;
  keep.allow_truncated_end = true;
  const ulog::Log kept = read_bytes(good + data(1, t_sample(50, 1)) + data(1, t_sample(100, 1)).substr(0, 20), keep);
  CHECK(kept.stats.truncated_at == good.size() + 57);
  REQUIRE(kept.find("t") != nullptr);
  CHECK(kept.find("t")->timestamp == std::vector<std::uint64_t>{50});
  CHECK(error_of(good + "\x05") == at(good.size(), "message cut off by the end of the file (needs 3 bytes, the file has 1 left)"));

  CHECK(error_of(file_header() + flag_bits(0x02)) ==
        at(16, "unknown incompatible flag bit set (incompat_flags[0] = 2): the file cannot be read"));
  CHECK(error_of(file_header() + flag_bits(0, 0, 0x80)) ==
        at(16, "unknown incompatible flag bit set (incompat_flags[1] = 128): the file cannot be read"));
  CHECK(error_of(file_header() + flag_bits(1, 1 << 20)) ==
        at(16, "appended-data offset 1048576 outside the rest of the file (bytes 59 to 59)"));
  CHECK(error_of(file_header() + kFormats + flag_bits()) ==
        at(16 + kFormats.size(), "flag bits message ('B') is not the first message"));

  const std::string unknown_type = file_header() + message('F', "w:uint64_t timestamp;quaternion q;");
  CHECK(error_of(unknown_type + add(0, 1, "w")) ==
        at(unknown_type.size(), "format 'w': field 'q' of unknown type 'quaternion'"));
  CHECK(error_of(file_header() + add(0, 1, "w")) == at(16, "no format for type 'w' (topic 'w')"));
  CHECK(error_of(file_header() + message('F', "w:float[x] q;")) ==
        at(16, "format 'w': array size 'x' of field 'q' is not a number from 1 to 65533"));
  const std::string loop = file_header() + message('F', "w:uint64_t timestamp;w inner;");
  CHECK(error_of(loop + add(0, 1, "w")) == at(loop.size(), "format 'w' nested deeper than 16 levels (recursive?)"));

  CHECK(error_of(good + data(1, t_sample(100, 1).substr(0, 30))) ==
        at(good.size(), "data message of 't' has 30 bytes, its format 49 to 52"));
  CHECK(error_of(good + message('\0', "xyz")) == at(good.size(), "message of type 0 (zero-filled or corrupt data)"));
  CHECK(error_of(good + message('S', "12345678")) == at(good.size(), "sync message ('S') without the sync bytes"));
  CHECK(error_of(good + message('R', Bytes().le(5, 2).b)) ==
        at(good.size(), "remove-logged message for msg_id 5, which is not logged"));
  CHECK(error_of(good + message('L', "abc")) == at(good.size(), "logging message ('L') too short"));
  CHECK(error_of(file_header() + message('I', key_value("int32_t x", "ab"))) ==
        at(16, "info message ('I') 'x' of type int32_t has 2 bytes of value, not 4"));
  CHECK(error_of(file_header() + message('P', key_value("quaternion q", "abcd"))) ==
        at(16, "parameter key 'quaternion q' without a basic type"));
}

TEST_CASE("ulog: a missing file is a UlogError naming it") {
  CHECK_THROWS_WITH(ulog::read("/nonexistent/flight.ulg"), "/nonexistent/flight.ulg: byte 0: cannot be opened");
}
