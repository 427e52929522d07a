// The ULog reader (ulog.hpp). Format facts from PX4's "ULog File Format" page; where the page
// leaves a choice open (naming of flattened fields, dating of dropouts and parameter changes,
// the message cut at an appended-data offset) the behaviour of PX4's parser pyulog is followed.
#include "ulog.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <istream>
#include <tuple>

namespace leeway::loop::ulog {

namespace {

constexpr std::array<std::uint8_t, 7> kMagic = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr std::array<std::uint8_t, 8> kSyncMagic = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kFlagBitsSize = 40;  // compat[8], incompat[8], appended_offsets[3]
constexpr std::size_t kMaxSample = 65535 - 2;  // a data message's payload after its msg_id
constexpr int kMaxNesting = 16;
// Fields of all subscriptions together: real logs have some thousands; the cap keeps a small
// corrupt file from making the reader allocate gigabytes of field names.
constexpr std::size_t kMaxFields = 1 << 18;
constexpr std::uint8_t kDataAppended = 0x1;  // incompat_flags[0] bit 0

std::uint64_t little_endian(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

bool parse_type(const std::string& name, Type& t) {
  static const std::map<std::string, Type> kTypes = {
      {"int8_t", Type::int8},     {"uint8_t", Type::uint8},   {"int16_t", Type::int16},
      {"uint16_t", Type::uint16}, {"int32_t", Type::int32},   {"uint32_t", Type::uint32},
      {"int64_t", Type::int64},   {"uint64_t", Type::uint64}, {"float", Type::float32},
      {"double", Type::float64},  {"bool", Type::boolean},    {"char", Type::character}};
  const auto it = kTypes.find(name);
  if (it == kTypes.end()) return false;
  t = it->second;
  return true;
}

bool is_signed(Type t) {
  return t == Type::int8 || t == Type::int16 || t == Type::int32 || t == Type::int64 ||
         t == Type::character;
}

std::int64_t sign_extend(std::uint64_t v, std::size_t bytes) {
  if (bytes == 8) return static_cast<std::int64_t>(v);
  const std::uint64_t sign = std::uint64_t{1} << (8 * bytes - 1);
  return static_cast<std::int64_t>((v ^ sign) - sign);
}

double decode(Type t, const std::uint8_t* p) {
  const std::uint64_t raw = little_endian(p, type_size(t));
  switch (t) {
    case Type::float32: {
      std::uint32_t bits = static_cast<std::uint32_t>(raw);
      float f = 0;
      std::memcpy(&f, &bits, sizeof f);
      return static_cast<double>(f);
    }
    case Type::float64: {
      double d = 0;
      std::memcpy(&d, &raw, sizeof d);
      return d;
    }
    default:
      return is_signed(t) ? static_cast<double>(sign_extend(raw, type_size(t)))
                          : static_cast<double>(raw);
  }
}

// A scalar as text: integers in decimal, floating point as the shortest text that reads back.
std::string scalar_text(Type t, const std::uint8_t* p) {
  std::array<char, 32> buf{};
  std::to_chars_result r{};
  const std::uint64_t raw = little_endian(p, type_size(t));
  if (t == Type::float32 || t == Type::float64) {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), decode(t, p));
  } else if (is_signed(t)) {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), sign_extend(raw, type_size(t)));
  } else {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), raw);
  }
  return std::string(buf.data(), r.ptr);
}

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(' ') - b + 1);
}

}  // namespace


UlogError::UlogError(const std::string& file, std::uint64_t offset, const std::string& what)
    : std::runtime_error(file + ": byte " + std::to_string(offset) + ": " + what),
      file_(file),
      offset_(offset),
      reason_(what) {}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::int16:
    case Type::uint16:
      return 2;
    case Type::int32:
    case Type::uint32:
    case Type::float32:
      return 4;
    case Type::int64:
    case Type::uint64:
    case Type::float64:
      return 8;
    default:
      return 1;
  }
}

int Subscription::find(const std::string& name) const {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

std::uint64_t Sample::timestamp() const {
  if (sub_->timestamp_field < 0) return 0;
  return little_endian(data_ + sub_->fields[static_cast<std::size_t>(sub_->timestamp_field)].offset, 8);
}

double Sample::value(std::size_t field) const {
  const Field& f = sub_->fields[field];
  return decode(f.type, data_ + f.offset);
}

std::int64_t Sample::integer(std::size_t field) const {
  const Field& f = sub_->fields[field];
  const std::uint64_t raw = little_endian(data_ + f.offset, type_size(f.type));
  return is_signed(f.type) ? sign_extend(raw, type_size(f.type)) : static_cast<std::int64_t>(raw);
}

std::uint64_t Sample::unsigned_integer(std::size_t field) const {
  const Field& f = sub_->fields[field];
  return little_endian(data_ + f.offset, type_size(f.type));
}

// --- Reader -------------------------------------------------------------------------------

Reader::Reader(std::istream& in, std::string name, const ReaderOptions& options)
    : in_(in), name_(std::move(name)), options_(options) {}

void Reader::fail(const std::string& what) const { throw UlogError(name_, at_, what); }

void Reader::header() {
  in_.seekg(0, std::ios::end);
  const std::streamoff size = in_.tellg();
  in_.seekg(0, std::ios::beg);
  if (!in_ || size < 0) fail("cannot be read");
  stats_.bytes = static_cast<std::uint64_t>(size);
  std::array<std::uint8_t, kHeaderSize> h{};
  in_.read(reinterpret_cast<char*>(h.data()), h.size());
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (got < kHeaderSize)
    fail("file header cut off (" + std::to_string(got) + " of 16 bytes)");
  if (!std::equal(kMagic.begin(), kMagic.end(), h.begin())) fail("not a ULog file (bad magic)");
  meta_.version = h[7];
  meta_.start_timestamp = little_endian(h.data() + 8, 8);
  last_timestamp_ = meta_.start_timestamp;
  pos_ = kHeaderSize;
}

bool Reader::next(std::uint64_t end) {
  at_ = pos_;
  if (pos_ == end) return false;
  const bool at_file_end = end == stats_.bytes;
  auto cut = [&](std::uint64_t need) {
    // At an appended-data offset the message across it is dropped (pyulog does so too).
    if (!at_file_end) return false;
    if (options_.allow_truncated_end) {
      stats_.truncated_at = at_;
      return false;
    }
    fail("message cut off by the end of the file (needs " + std::to_string(need) +
         " bytes, the file has " + std::to_string(stats_.bytes - at_) + " left)");
  };
  if (end - pos_ < 3) return cut(3);
  std::array<std::uint8_t, 3> h{};
  in_.read(reinterpret_cast<char*>(h.data()), h.size());
  const auto size = static_cast<std::size_t>(little_endian(h.data(), 2));
  type_ = h[2];
  if (end - pos_ < 3 + size) return cut(3 + size);
  msg_.resize(size);
  if (size > 0) in_.read(reinterpret_cast<char*>(msg_.data()), static_cast<std::streamsize>(size));
  if (!in_) fail("read error");
  pos_ += 3 + size;
  ++stats_.messages;
  return true;
}

void Reader::read(Visitor& visitor) {
  header();
  bool in_data = false;
  std::size_t segment = 0;
  for (;;) {
    const bool appended = (meta_.incompat_flags[0] & kDataAppended) != 0;
    const std::uint64_t end = appended && segment < meta_.appended_offsets.size()
                                  ? meta_.appended_offsets[segment]
                                  : stats_.bytes;
    if (next(end)) {
      dispatch(visitor, in_data);
      continue;
    }
    if (end == stats_.bytes) break;
    // The data appended after this offset continue the data section.
    in_.seekg(static_cast<std::streamoff>(end));
    pos_ = end;
    ++segment;
  }
}

void Reader::dispatch(Visitor& visitor, bool& in_data) {
  switch (type_) {
    case 'B': flag_bits(); return;
    case 'F': format(); return;
    case 'I': info(false); return;
    case 'M': info(true); return;
    case 'P': parameter(in_data, visitor); return;
    case 'Q': default_parameter(); return;
    default: break;
  }
  // Anything else starts (or continues) the data section.
  in_data = true;
  data_message(visitor);
}

void Reader::flag_bits() {
  if (at_ != kHeaderSize) fail("flag bits message ('B') is not the first message");
  if (msg_.size() < kFlagBitsSize)
    fail("flag bits message ('B') too short (" + std::to_string(msg_.size()) + " of 40 bytes)");
  std::copy_n(msg_.begin(), 8, meta_.compat_flags.begin());
  std::copy_n(msg_.begin() + 8, 8, meta_.incompat_flags.begin());
  for (std::size_t i = 0; i < 8; ++i) {
    const unsigned known = i == 0 ? kDataAppended : 0U;
    const unsigned unknown = meta_.incompat_flags[i] & ~known;
    if (unknown != 0)
      fail("unknown incompatible flag bit set (incompat_flags[" + std::to_string(i) +
           "] = " + std::to_string(meta_.incompat_flags[i]) + "): the file cannot be read");
  }
  std::uint64_t previous = pos_;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint64_t o = little_endian(msg_.data() + 16 + 8 * i, 8);
    if (o == 0) break;
    if (o < previous || o > stats_.bytes)
      fail("appended-data offset " + std::to_string(o) + " outside the rest of the file (bytes " +
           std::to_string(previous) + " to " + std::to_string(stats_.bytes) + ")");
    meta_.appended_offsets.push_back(o);
    previous = o;
  }
}

void Reader::format() {
  const std::string text(msg_.begin(), msg_.end());
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) fail("format message ('F') without a name");
  const std::string name = text.substr(0, colon);
  std::vector<FormatField> fields;
  std::size_t b = colon + 1;
  while (b < text.size()) {
    std::size_t e = text.find(';', b);
    if (e == std::string::npos) e = text.size();
    const std::string item = trimmed(text.substr(b, e - b));
    b = e + 1;
    if (item.empty()) continue;
    const auto space = item.find(' ');
    if (space == std::string::npos)
      fail(std::string("format '").append(name).append("': field '").append(item).append("' without a type and a name"));
    FormatField f;
    f.type = item.substr(0, space);
    f.name = trimmed(item.substr(space + 1));
    const auto open = f.type.find('[');
    if (open != std::string::npos) {
      const auto close = f.type.find(']', open);
      const std::string count = f.type.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
      std::size_t n = 0;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), n);
      if (close == std::string::npos || close + 1 != f.type.size() || count.empty() ||
          r.ec != std::errc{} || r.ptr != count.data() + count.size() || n == 0 || n > kMaxSample)
        fail(std::string("format '").append(name).append("': array size '").append(count).append("' of field '")
                 .append(f.name).append("' is not a number from 1 to 65533"));
      f.count = n;
      f.type = f.type.substr(0, open);
    }
    fields.push_back(std::move(f));
  }
  formats_[name] = std::move(fields);
}

void Reader::info(bool multi) {
  const std::size_t skip = multi ? 1 : 0;
  const char* what = multi ? "multi-info message ('M')" : "info message ('I')";
  if (msg_.size() < skip + 1) fail(std::string(what) + " too short");
  const std::size_t key_len = msg_[skip];
  if (msg_.size() < skip + 1 + key_len) fail(std::string(what) + ": key longer than the message");
  const std::string key(msg_.begin() + static_cast<std::ptrdiff_t>(skip + 1),
                        msg_.begin() + static_cast<std::ptrdiff_t>(skip + 1 + key_len));
  const auto space = key.find(' ');
  if (space == std::string::npos) fail(std::string(what) + ": key '" + key + "' without a type");
  Info value;
  value.type = key.substr(0, space);
  const std::string name = key.substr(space + 1);
  const std::uint8_t* v = msg_.data() + skip + 1 + key_len;
  const std::size_t n = msg_.size() - skip - 1 - key_len;
  Type t{};
  if (parse_type(value.type, t)) {
    if (n != type_size(t))
      fail(std::string(what) + " '" + name + "' of type " + value.type + " has " + std::to_string(n) +
           " bytes of value, not " + std::to_string(type_size(t)));
    value.value = scalar_text(t, v);
  } else {
    value.value.assign(reinterpret_cast<const char*>(v), n);  // a string (char[n]) or raw bytes
  }
  if (!multi) {
    meta_.info[name] = std::move(value);
    return;
  }
  auto& lists = meta_.multi_info[name];
  if (lists.empty() || msg_[0] == 0) lists.emplace_back();
  lists.back().push_back(std::move(value.value));
}

namespace {

// The name and value of a parameter message payload ("<type> <name>" key, then the value).
std::pair<std::string, Parameter> parameter_of(const std::vector<std::uint8_t>& m, std::size_t skip,
                                               const std::string& file, std::uint64_t at) {
  if (m.size() < skip + 1) throw UlogError(file, at, "parameter message too short");
  const std::size_t key_len = m[skip];
  if (m.size() < skip + 1 + key_len) throw UlogError(file, at, "parameter key longer than the message");
  const std::string key(m.begin() + static_cast<std::ptrdiff_t>(skip + 1),
                        m.begin() + static_cast<std::ptrdiff_t>(skip + 1 + key_len));
  const auto space = key.find(' ');
  Parameter p;
  if (space == std::string::npos || !parse_type(key.substr(0, space), p.type))
    throw UlogError(file, at, "parameter key '" + key + "' without a basic type");
  const std::size_t n = m.size() - skip - 1 - key_len;
  if (n != type_size(p.type))
    throw UlogError(file, at, "parameter '" + key + "' has " + std::to_string(n) + " bytes of value, not " +
                                  std::to_string(type_size(p.type)));
  p.value = decode(p.type, m.data() + skip + 1 + key_len);
  return {key.substr(space + 1), p};
}

}  // namespace

void Reader::parameter(bool in_data, Visitor& visitor) {
  auto [name, value] = parameter_of(msg_, 0, name_, at_);
  if (!in_data) {
    meta_.parameters[name] = value;
    return;
  }
  visitor.parameter_change(ParameterChange{last_timestamp_, std::move(name), value});
}

void Reader::default_parameter() {
  if (msg_.empty()) fail("default parameter message ('Q') too short");
  const auto [name, value] = parameter_of(msg_, 1, name_, at_);
  for (int bit = 0; bit < 8; ++bit)
    if ((msg_[0] >> bit) & 1) meta_.default_parameters[bit][name] = value;
}

void Reader::flatten(Subscription& s, const std::string& prefix, const std::string& type, int depth,
                     std::size_t& offset) {
  if (depth > kMaxNesting) fail("format '" + type + "' nested deeper than 16 levels (recursive?)");
  const auto it = formats_.find(type);
  if (it == formats_.end()) fail("no format for type '" + type + "' (topic '" + s.topic + "')");
  for (const FormatField& f : it->second) {
    Type t{};
    const bool basic = parse_type(f.type, t);
    if (!basic && formats_.count(f.type) == 0)
      fail("format '" + type + "': field '" + f.name + "' of unknown type '" + f.type + "'");
    for (std::size_t i = 0; i < f.count; ++i) {
      std::string name = prefix + f.name;
      if (f.count > 1) name.append("[").append(std::to_string(i)).append("]");
      if (!basic) {
        flatten(s, name + ".", f.type, depth + 1, offset);
        continue;
      }
      if (offset + type_size(t) > kMaxSample)
        fail("format of topic '" + s.topic + "' larger than a data message can be");
      if (++fields_ > kMaxFields) fail("more than 262144 fields in the subscriptions (corrupt formats?)");
      if (prefix.empty() && name == "timestamp" && t == Type::uint64)
        s.timestamp_field = static_cast<int>(s.fields.size());
      s.fields.push_back(Field{std::move(name), t, offset});
      offset += type_size(t);
    }
  }
}

void Reader::add_logged(Visitor& visitor) {
  if (msg_.size() < 3) fail("add-logged message ('A') too short");
  Subscription s;
  s.multi_id = msg_[0];
  s.msg_id = static_cast<std::uint16_t>(little_endian(msg_.data() + 1, 2));
  s.topic.assign(msg_.begin() + 3, msg_.end());
  std::size_t offset = 0;
  flatten(s, "", s.topic, 0, offset);
  s.full_size = offset;
  // The trailing padding is not data (a data message may leave it out); pyulog drops those
  // fields and keeps any other padding field.
  while (!s.fields.empty() && starts_with(s.fields.back().name, "_padding")) s.fields.pop_back();
  s.size = s.fields.empty() ? 0 : s.fields.back().offset + type_size(s.fields.back().type);
  const bool wanted = visitor.subscribe(s);
  active_[s.msg_id] = added_.size();
  added_.push_back(std::move(s));
  wanted_.push_back(wanted);
}

void Reader::data_message(Visitor& visitor) {
  switch (type_) {
    case 'A':
      add_logged(visitor);
      return;
    case 'R': {
      if (msg_.size() < 2) fail("remove-logged message ('R') too short");
      const auto id = static_cast<std::uint16_t>(little_endian(msg_.data(), 2));
      if (active_.erase(id) == 0) fail("remove-logged message for msg_id " + std::to_string(id) + ", which is not logged");
      return;
    }
    case 'D': {
      if (msg_.size() < 2) fail("data message ('D') too short");
      const auto id = static_cast<std::uint16_t>(little_endian(msg_.data(), 2));
      const auto it = active_.find(id);
      if (it == active_.end())
        fail("data message for msg_id " + std::to_string(id) + ", which no add-logged message defines");
      const Subscription& s = added_[it->second];
      const std::size_t n = msg_.size() - 2;
      if (n < s.size || n > s.full_size)
        fail("data message of '" + s.topic + "' has " + std::to_string(n) + " bytes, its format " +
             std::to_string(s.size) + (s.size == s.full_size ? "" : " to " + std::to_string(s.full_size)));
      const Sample sample(s, msg_.data() + 2);
      last_timestamp_ = std::max(last_timestamp_, sample.timestamp());
      if (wanted_[it->second]) visitor.sample(sample);
      return;
    }
    case 'L':
    case 'C': {
      const bool tagged = type_ == 'C';
      const std::size_t head = tagged ? 11 : 9;
      if (msg_.size() < head) fail(tagged ? "tagged logging message ('C') too short" : "logging message ('L') too short");
      LoggedMessage m;
      m.level = msg_[0];
      m.tagged = tagged;
      if (tagged) m.tag = static_cast<std::uint16_t>(little_endian(msg_.data() + 1, 2));
      m.timestamp = little_endian(msg_.data() + head - 8, 8);
      m.text.assign(msg_.begin() + static_cast<std::ptrdiff_t>(head), msg_.end());
      visitor.message(m);
      return;
    }
    case 'S':
      if (msg_.size() < kSyncMagic.size() || !std::equal(kSyncMagic.begin(), kSyncMagic.end(), msg_.begin()))
        fail("sync message ('S') without the sync bytes");
      ++stats_.syncs;
      return;
    case 'O':
      if (msg_.size() < 2) fail("dropout message ('O') too short");
      visitor.dropout(Dropout{last_timestamp_, static_cast<std::uint16_t>(little_endian(msg_.data(), 2))});
      return;
    case 'B':
      flag_bits();  // not first: an error
      return;
    case 0:
      fail("message of type 0 (zero-filled or corrupt data)");
    default:
      // A message type this reader does not know: skipped, as the format asks of readers.
      ++stats_.unknown_messages;
      return;
  }
}

// --- read() -------------------------------------------------------------------------------

bool TopicFilter::operator()(const std::string& topic) const {
  return every_ || std::find(names_.begin(), names_.end(), topic) != names_.end();
}

const std::vector<double>& TopicData::column(const std::string& name) const {
  const int i = subscription.find(name);
  if (i < 0) throw std::out_of_range("topic " + subscription.topic + " has no field " + name);
  return columns[static_cast<std::size_t>(i)];
}

const TopicData* Log::find(const std::string& topic, int multi_id) const {
  for (const TopicData& d : topics)
    if (d.subscription.topic == topic && d.subscription.multi_id == multi_id) return &d;
  return nullptr;
}

namespace {

class Collector : public Visitor {
 public:
  Collector(Log& log, const TopicFilter& filter) : log_(log), filter_(filter) {}
  bool subscribe(const Subscription& s) override {
    log_.subscriptions.push_back(s);
    if (!filter_(s.topic)) return false;
    // The same instance added again (after a remove) continues its data.
    std::size_t k = 0;
    while (k < log_.topics.size() && (log_.topics[k].subscription.topic != s.topic ||
                                      log_.topics[k].subscription.multi_id != s.multi_id))
      ++k;
    if (k == log_.topics.size()) {
      log_.topics.push_back(TopicData{s, {}, std::vector<std::vector<double>>(s.fields.size())});
    } else if (log_.topics[k].columns.size() != s.fields.size()) {
      return false;  // a different format under the same name: not mixed into one table
    }
    by_id_[s.msg_id] = k;
    return true;
  }
  void sample(const Sample& s) override {
    TopicData& d = log_.topics[by_id_[s.subscription().msg_id]];
    d.timestamp.push_back(s.timestamp());
    for (std::size_t i = 0; i < d.columns.size(); ++i) d.columns[i].push_back(s.value(i));
  }
  void message(const LoggedMessage& m) override { log_.messages.push_back(m); }
  void parameter_change(const ParameterChange& c) override { log_.parameter_changes.push_back(c); }
  void dropout(const Dropout& d) override { log_.dropouts.push_back(d); }

 private:
  Log& log_;
  const TopicFilter& filter_;
  std::map<std::uint16_t, std::size_t> by_id_;
};

}  // namespace

Log read(std::istream& in, const std::string& name, const TopicFilter& topics, const ReaderOptions& options) {
  Log log;
  log.file = name;
  Collector collector(log, topics);
  Reader reader(in, name, options);
  reader.read(collector);
  log.metadata = reader.metadata();
  log.stats = reader.stats();
  log.topics.erase(std::remove_if(log.topics.begin(), log.topics.end(),
                                  [](const TopicData& d) { return d.timestamp.empty(); }),
                   log.topics.end());
  std::sort(log.topics.begin(), log.topics.end(), [](const TopicData& a, const TopicData& b) {
    return std::tie(a.subscription.topic, a.subscription.multi_id) <
           std::tie(b.subscription.topic, b.subscription.multi_id);
  });
  return log;
}

Log read(const std::string& path, const TopicFilter& topics, const ReaderOptions& options) {
  std::ifstream in;
  std::vector<char> buffer(1 << 16);
  in.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  in.open(path, std::ios::binary);
  if (!in) throw UlogError(path, 0, "cannot be opened");
  return read(in, path, topics, options);
}

}  // namespace leeway::loop::ulog
