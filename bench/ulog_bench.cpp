// The ULog reader's speed on the largest PX4 sample log of the "ulog" data set (sample.ulg,
// 4.05 MB; LEEWAY_DATA_DIR, default ../shared/data): a streamed scan that decodes every
// sample's timestamp and keeps nothing, read() keeping every topic, and read() keeping the
// replay's topics. Bytes per second are the file's bytes over the time of one reading.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/bench_support.hpp"
#include "ulog.hpp"

namespace {

namespace ulog = leeway::loop::ulog;

std::string sample_log() {
  const char* root = std::getenv("LEEWAY_DATA_DIR");
  return std::string(root != nullptr && *root != '\0' ? root : "../shared/data") + "/ulog/sample.ulg";
}

class Scan : public ulog::Visitor {
 public:
  void sample(const ulog::Sample& s) override { sum += s.timestamp(); }
  std::uint64_t sum = 0;
};

template <class Read>
void run(benchmark::State& state, Read read) {
  const std::string path = sample_log();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no " + path + " (the ulog data set, LEEWAY_DATA_DIR)").c_str());
    return;
  }
  for (auto _ : state) read(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}

void BM_ulog_scan(benchmark::State& state) {
  run(state, [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    Scan scan;
    ulog::Reader reader(in, path);
    reader.read(scan);
    benchmark::DoNotOptimize(scan.sum);
  });
}

void BM_ulog_read_all(benchmark::State& state) {
  run(state, [](const std::string& path) {
    const ulog::Log log = ulog::read(path);
    benchmark::DoNotOptimize(log.topics.data());
  });
}

void BM_ulog_read_replay_topics(benchmark::State& state) {
  run(state, [](const std::string& path) {
    const ulog::Log log = ulog::read(path, {"vehicle_attitude", "vehicle_gps_position", "sensor_gps",
                                            "airspeed_validated", "airspeed", "wind", "airspeed_wind",
                                            "wind_estimate", "vehicle_local_position", "vehicle_angular_velocity"});
    benchmark::DoNotOptimize(log.topics.data());
  });
}

}  // namespace

LEEWAY_BENCH(BM_ulog_scan)->Unit(benchmark::kMillisecond);
LEEWAY_BENCH(BM_ulog_read_all)->Unit(benchmark::kMillisecond);
LEEWAY_BENCH(BM_ulog_read_replay_topics)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
