// A reader for PX4's ULog files (.ulg), as PX4 documents the format ("ULog File Format" in the
// PX4 developer guide): the 16-byte file header, the flag bits with the appended-data offsets,
// formats with nested types and arrays, info and multi-info, parameters and default
// parameters, add/remove logged message, data of multi-instance topics, logged and tagged
// logged strings, sync and dropouts.
//
// Streamed: the file is read message by message through a buffered stream; only the message
// at hand is in memory, and a consumer keeps what it asks for (a Visitor, or read() with the
// topics it wants). Values come out as double (timestamps as uint64, integers exactly through
// Sample::integer / Sample::unsigned_integer). Fields are flattened in the order and with the
// names of PX4's Python parser pyulog: arrays as `q[0]`, `q[1]`..., nested types as
// `parent.child` and `parent[0].child`; the trailing `_padding...` fields left out, any other
// padding field kept as pyulog keeps it.
//
// Errors (UlogError: file, byte offset of the message, what was wrong) and what is tolerated:
// docs/replay.md, "The ULog reader".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace leeway::loop::ulog {

/// A file that is not a ULog file, truncated or corrupt: what() is
/// "<file>: byte <offset>: <what>".
class UlogError : public std::runtime_error {
 public:
  UlogError(const std::string& file, std::uint64_t offset, const std::string& what);
  const std::string& file() const { return file_; }
  std::uint64_t offset() const { return offset_; }  ///< start of the message (or header) at fault
  const std::string& reason() const { return reason_; }  ///< the "what" part alone

 private:
  std::string file_;
  std::uint64_t offset_;
  std::string reason_;
};

/// The basic types of the format.
enum class Type : std::uint8_t {
  int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, boolean, character
};
/// Size of a basic type in bytes.
std::size_t type_size(Type t);

/// One flattened field of a topic: name as pyulog names it, type, offset in the sample.
struct Field {
  std::string name;
  Type type = Type::uint8;
  std::size_t offset = 0;  ///< byte offset in the sample (the data message after its msg_id)
};

/// A logged topic instance ('A' message), its format resolved and flattened.
struct Subscription {
  std::uint16_t msg_id = 0;
  std::uint8_t multi_id = 0;
  std::string topic;
  std::vector<Field> fields;  ///< every field but the trailing `_padding` ones, the timestamp included
  std::size_t size = 0;       ///< bytes of a sample without trailing padding (the least a data message holds)
  std::size_t full_size = 0;  ///< bytes of a sample with trailing padding (the most)
  int timestamp_field = -1;   ///< index in `fields` of the top-level uint64 `timestamp`, -1 if none

  /// Index of the field named `name`, -1 if there is none.
  int find(const std::string& name) const;
};

/// One sample of a subscription, valid during the Visitor call that hands it over.
class Sample {
 public:
  Sample(const Subscription& s, const std::uint8_t* data) : sub_(&s), data_(data) {}
  const Subscription& subscription() const { return *sub_; }
  std::uint64_t timestamp() const;                      ///< [us]; 0 for a topic without one
  double value(std::size_t field) const;                ///< any field as double (bool, char as 0/1, codes)
  std::int64_t integer(std::size_t field) const;        ///< a signed or narrower integer field exactly
  std::uint64_t unsigned_integer(std::size_t field) const;  ///< an unsigned integer field exactly

 private:
  const Subscription* sub_;
  const std::uint8_t* data_;
};

/// A logged string ('L', or 'C' with its tag).
struct LoggedMessage {
  std::uint64_t timestamp = 0;  ///< [us]
  std::uint8_t level = 0;       ///< '0' (emergency) ... '7' (debug), as PX4 writes it
  bool tagged = false;
  std::uint16_t tag = 0;        ///< the tag of a tagged message
  std::string text;
};

/// A dropout ('O'): data lost; at the latest data timestamp before it, as pyulog dates it.
struct Dropout {
  std::uint64_t timestamp = 0;  ///< [us]
  std::uint16_t duration_ms = 0;
};

/// A parameter value (int32 or float, both exact as double).
struct Parameter {
  Type type = Type::int32;
  double value = 0.0;
};

/// A parameter change in the data section, at the latest data timestamp before it.
struct ParameterChange {
  std::uint64_t timestamp = 0;  ///< [us]
  std::string name;
  Parameter value;
};

/// An info value: the type as written ("char[10]", "int32_t", ...) and the value as text
/// (a string as is, a scalar in decimal, other arrays as their raw bytes).
struct Info {
  std::string type;
  std::string value;
};

/// What the definitions and the info/parameter messages of a file say.
struct Metadata {
  std::uint8_t version = 0;          ///< file format version of the header
  std::uint64_t start_timestamp = 0; ///< header timestamp [us]
  std::array<std::uint8_t, 8> compat_flags{};
  std::array<std::uint8_t, 8> incompat_flags{};
  std::vector<std::uint64_t> appended_offsets;  ///< non-zero appended-data offsets
  std::map<std::string, Info> info;             ///< 'I', the latest value of each key
  /// 'M': per key, the values in order, a new list where a message is not a continuation.
  std::map<std::string, std::vector<std::vector<std::string>>> multi_info;
  std::map<std::string, Parameter> parameters;  ///< the initial parameters (definitions section)
  /// 'Q': per default type (bit 0: system, bit 1: current setup), name -> default value.
  std::map<int, std::map<std::string, Parameter>> default_parameters;
};

/// What a consumer does with the data section, in file order. Every call is optional.
class Visitor {
 public:
  virtual ~Visitor() = default;
  /// A topic instance is added; return false to have its samples skipped undecoded.
  virtual bool subscribe(const Subscription& s) { (void)s; return true; }
  virtual void sample(const Sample& s) { (void)s; }
  virtual void message(const LoggedMessage& m) { (void)m; }
  virtual void parameter_change(const ParameterChange& c) { (void)c; }
  virtual void dropout(const Dropout& d) { (void)d; }
};

/// How a file is read.
struct ReaderOptions {
  /// A last message cut off by the end of the file (a log whose writing stopped mid-way) ends
  /// the reading, keeping what came before, instead of being an error.
  bool allow_truncated_end = false;
};

/// What was read besides the visitor's share.
struct ReadStats {
  std::uint64_t bytes = 0;           ///< file size
  std::size_t messages = 0;          ///< messages read
  std::size_t syncs = 0;             ///< sync messages
  std::size_t unknown_messages = 0;  ///< messages of a type the format does not define, skipped
  std::uint64_t truncated_at = 0;    ///< offset of the cut-off last message (allow_truncated_end), else 0
};

/// Reads a ULog file or stream: the header and definitions first, then the data section (and
/// the appended data) through the visitor. Throws UlogError.
class Reader {
 public:
  /// `name` is the file named in errors.
  Reader(std::istream& in, std::string name, const ReaderOptions& options = {});
  /// Reads the whole file (once per Reader); the metadata is complete afterwards.
  void read(Visitor& visitor);
  const Metadata& metadata() const { return meta_; }
  const ReadStats& stats() const { return stats_; }
  /// Every subscription added so far, by msg_id order of arrival.
  const std::vector<Subscription>& subscriptions() const { return added_; }

 private:
  struct FormatField {
    std::string type;  ///< basic or nested type name
    std::size_t count = 1;  ///< array size (1: a scalar, named without an index, as pyulog does)
    std::string name;
  };
  bool next(std::uint64_t end);  // reads the next message before `end` into msg_; false at the end
  void header();
  void dispatch(Visitor& visitor, bool& in_data);  // the message at hand, by its type
  void data_message(Visitor& visitor);
  void flag_bits();
  void format();
  void info(bool multi);
  void parameter(bool in_data, Visitor& visitor);
  void default_parameter();
  void add_logged(Visitor& visitor);
  void flatten(Subscription& s, const std::string& prefix, const std::string& type, int depth,
               std::size_t& offset);
  [[noreturn]] void fail(const std::string& what) const;

  std::istream& in_;
  std::string name_;
  ReaderOptions options_;
  Metadata meta_;
  ReadStats stats_;
  std::map<std::string, std::vector<FormatField>> formats_;
  std::vector<Subscription> added_;
  std::map<std::uint16_t, std::size_t> active_;  // msg_id -> index in added_ (wanted or not)
  std::vector<bool> wanted_;                     // per added_ index
  std::vector<std::uint8_t> msg_;                // payload of the message at hand
  std::uint8_t type_ = 0;                        // its type
  std::uint64_t at_ = 0;                         // its offset
  std::uint64_t pos_ = 0;                        // stream position
  std::uint64_t last_timestamp_ = 0;             // latest data timestamp (dates dropouts, changes)
  std::size_t fields_ = 0;                       // fields of all subscriptions so far
};

/// The data of one topic instance: every sample's timestamp and every field as a column.
struct TopicData {
  Subscription subscription;
  std::vector<std::uint64_t> timestamp;       ///< [us], one per sample
  std::vector<std::vector<double>> columns;   ///< columns[field][sample], fields as subscription.fields
  /// The column of the field named `name`; throws std::out_of_range naming it if absent.
  const std::vector<double>& column(const std::string& name) const;
};

/// Which topics read() keeps: every topic, or those named. `{}` is every topic;
/// `TopicFilter(std::vector<std::string>{})` keeps none (the metadata alone).
class TopicFilter {
 public:
  /// Every topic.
  TopicFilter() = default;
  /// The topics named.
  TopicFilter(std::initializer_list<std::string> names) : every_(false), names_(names) {}
  explicit TopicFilter(std::vector<std::string> names) : every_(false), names_(std::move(names)) {}
  bool operator()(const std::string& topic) const;

 private:
  bool every_ = true;
  std::vector<std::string> names_;
};

/// A whole file as read: the metadata, the data of the topics kept, the logged strings (file
/// order, tagged and untagged), the parameter changes and the dropouts.
struct Log {
  std::string file;
  Metadata metadata;
  ReadStats stats;
  std::vector<Subscription> subscriptions;  ///< every subscription of the file
  std::vector<TopicData> topics;            ///< kept topic instances with at least one sample, by (topic, multi_id)
  std::vector<LoggedMessage> messages;
  std::vector<ParameterChange> parameter_changes;
  std::vector<Dropout> dropouts;
  /// The kept instance `multi_id` of `topic`, nullptr if it has no samples or was not kept.
  const TopicData* find(const std::string& topic, int multi_id = 0) const;
};

/// Reads `path`, keeping the topics `topics` selects. Throws UlogError.
Log read(const std::string& path, const TopicFilter& topics = {}, const ReaderOptions& options = {});
/// Reads a stream (`name` for errors).
Log read(std::istream& in, const std::string& name, const TopicFilter& topics = {},
         const ReaderOptions& options = {});

}  // namespace leeway::loop::ulog
