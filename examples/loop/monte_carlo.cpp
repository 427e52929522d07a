#include "monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

namespace leeway::loop {

Estimate estimate(const std::vector<double>& v) {
  Estimate e;
  e.n = v.size();
  if (v.empty()) return e;
  double s = 0;
  for (double x : v) s += x;
  e.mean = s / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - e.mean) * (x - e.mean);
    e.ci95 = 1.96 * std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
  return e;
}

std::vector<CellResult> run_cells(const std::vector<RunConfig>& configs, int seeds, std::uint64_t first_seed,
                                  unsigned threads, const std::function<void(std::size_t, std::size_t)>& progress,
                                  int logged_seeds) {
  const std::size_t per = static_cast<std::size_t>(seeds > 0 ? seeds : 0);
  const std::size_t total = configs.size() * per;
  const std::size_t logged = std::min(per, static_cast<std::size_t>(std::max(logged_seeds, 0)));
  std::vector<RunResult> results(total);
  std::vector<std::vector<LogRow>> logs(total);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  auto worker = [&] {
    for (std::size_t i = next++; i < total; i = next++) {
      RunConfig c = configs[i / per];
      c.seed = first_seed + i % per;
      results[i] = run(c, i % per < logged ? &logs[i] : nullptr);
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, total);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::vector<CellResult> cells;
  for (std::size_t c = 0; c < configs.size(); ++c) {
    CellResult cell;
    cell.config = configs[c];
    cell.config.seed = first_seed;
    std::vector<double> dt, dow, alt, wind;
    for (std::size_t s = 0; s < per; ++s) {
      const RunResult& r = results[c * per + s];
      cell.per_run.push_back(r);
      if (s < logged) cell.logs.push_back(std::move(logs[c * per + s]));
      dt.push_back(r.cross_track_true.mean_abs);
      dow.push_back(r.cross_track_own.mean_abs);
      alt.push_back(r.altitude.rms);
      wind.push_back(r.wind_error.rms);
      cell.unfinished += r.finished ? 0 : 1;
      cell.non_finite += r.all_finite ? 0 : 1;
      cell.rejections += r.autopilot_rejections;
    }
    cell.runs = static_cast<int>(per);
    cell.deviation_true = estimate(dt);
    cell.deviation_own = estimate(dow);
    cell.altitude_rms = estimate(alt);
    cell.wind_rms = estimate(wind);
    cells.push_back(std::move(cell));
  }
  return cells;
}

}  // namespace leeway::loop
