// The bad-input matrix: every public entry point that takes measurements or
// parameters, fed each input class that applies to it (NaN, +-Inf, airspeeds, time steps, a
// GNSS jump, a zero quaternion, coinciding waypoints, no legs, invalid parameters). For each
// (entry point, input) a Row records the Status, checks that a rejection left the object bit
// for bit as it was (memcmp of the whole object; for statuses that by design write a
// diagnostic record, such as a gated innovation, the estimate accessors instead), that the next
// good input is accepted and gives the same result as on a fresh object, and that nothing
// allocates. Host-only test code: it may allocate outside the measured calls.
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <new>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "leeway/core/status.hpp"
#include "support/no_alloc.hpp"

namespace rb {

using leeway::Status;

/// The input classes of the matrix, in table column order.
enum Col : int {
  c_nan,
  c_pinf,
  c_ninf,
  c_vneg,
  c_vzero,
  c_v200,
  c_dt0,
  c_dtneg,
  c_dttiny,
  c_dt100,
  c_jump,
  c_quat,
  c_samewp,
  c_nolegs,
  c_params,
  c_count
};

/// Column headers and their legend.
inline const char* col_header(int c) {
  static const char* h[c_count] = {"NaN",    "+Inf",  "-Inf",  "V<0",      "V=0",    "V=200", "dt=0",  "dt<0",
                                   "dt=1e-9", "dt=100", "jump 1 km", "\\|q\\|=0", "same wp", "no legs", "bad params"};
  return h[c];
}
inline const char* col_legend(int c) {
  static const char* l[c_count] = {
      "a NaN in each measurement or parameter argument, one at a time",
      "+infinity in each argument, one at a time",
      "-infinity in each argument, one at a time",
      "a negative airspeed (-5 m/s)",
      "an airspeed of zero",
      "an airspeed of 200 m/s",
      "a time step of 0",
      "a negative time step (-0.1 s)",
      "a time step of 1e-9 s",
      "a time step of 100 s",
      "a GNSS position 1 km from where the estimator has the aircraft",
      "a quaternion of zero norm",
      "coinciding waypoints (a leg of zero length)",
      "a route or mission with no legs",
      "parameters that fail their valid() check (each invalid field, one at a time)"};
  return l[c];
}

/// Whether an ok is a defect for a variant.
enum class Expect { reject, may_accept };

/// One (entry point, input class) outcome.
struct Cell {
  bool applies = false;
  std::vector<std::string> statuses;  ///< distinct statuses over the variants, in order
  std::vector<std::string> problems;  ///< violated properties (empty: all held)
  void add_status(const std::string& s) {
    for (const auto& x : statuses)
      if (x == s) return;
    statuses.push_back(s);
  }
  void add_problem(const std::string& s) {
    for (const auto& x : problems)
      if (x == s) return;
    problems.push_back(s);
  }
};

/// One entry point in one precision.
struct RowResult {
  std::string layer;
  std::string entry;
  std::string header;  ///< the header that implements it (include/leeway/...)
  std::string note;    ///< short remark printed under the table (optional)
  std::array<Cell, c_count> cells;
  Cell& at(int c) { return cells[static_cast<std::size_t>(c)]; }
  const Cell& at(int c) const { return cells[static_cast<std::size_t>(c)]; }
};

/// Object storage zeroed before construction, so that padding compares equal between two
/// objects built the same way.
template <class T>
class Fresh {
 public:
  Fresh() {
    mem_ = ::operator new(sizeof(T), std::align_val_t(alignof(T)));
    std::memset(mem_, 0, sizeof(T));
    obj_ = new (mem_) T();
  }
  ~Fresh() {
    obj_->~T();
    ::operator delete(mem_, std::align_val_t(alignof(T)));
  }
  Fresh(const Fresh&) = delete;
  Fresh& operator=(const Fresh&) = delete;
  T& operator*() { return *obj_; }
  std::vector<unsigned char> bytes() const {
    const auto* p = static_cast<const unsigned char*>(mem_);
    return std::vector<unsigned char>(p, p + sizeof(T));
  }

 private:
  void* mem_ = nullptr;
  T* obj_ = nullptr;
};

/// Values compared bit for bit (doubles hold floats exactly).
using Observed = std::vector<double>;

inline bool same_bits(const Observed& a, const Observed& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
inline bool all_finite(const Observed& a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

/// Appends the coefficients of an Eigen object or a scalar.
template <class D>
void put(Observed& o, const D& m) {
  if constexpr (std::is_arithmetic_v<D>) {
    o.push_back(static_cast<double>(m));
  } else {
    for (int j = 0; j < m.cols(); ++j)
      for (int i = 0; i < m.rows(); ++i) o.push_back(static_cast<double>(m(i, j)));
  }
}
template <class First, class... Rest>
void put(Observed& o, const First& f, const Rest&... r) {
  put(o, f);
  if constexpr (sizeof...(Rest) > 0) put(o, r...);
}

/// An entry point: an object T (the block, or a struct holding a free function's outputs),
/// the arguments A of one call with good defaults, and the call.
template <class T, class A>
class Row {
 public:
  using Setup = std::function<void(T&)>;
  using Call = std::function<Status(T&, const A&)>;
  using Mutate = std::function<void(A&)>;
  using Observe = std::function<Observed(const T&)>;

  Row(std::string layer, std::string entry, std::string header, Setup setup, A good, Call call)
      : setup_(std::move(setup)), good_(std::move(good)), call_(std::move(call)) {
    r_.layer = std::move(layer);
    r_.entry = std::move(entry);
    r_.header = std::move(header);
    diagnostic_ = {Status::rejected_gated, Status::numerically_singular, Status::sensor_fault};
  }

  /// The estimate / output accessors: compared instead of the whole object for statuses that
  /// write a diagnostic record, for the fresh-object comparison, and checked finite after ok.
  Row& observe(Observe o) {
    observe_ = std::move(o);
    return *this;
  }
  /// Statuses after which only observe() must be unchanged (the block records why).
  Row& diagnostic(std::set<Status> s) {
    diagnostic_ = std::move(s);
    return *this;
  }
  /// The next good input is not expected to match a fresh object (the rejection is part of
  /// the block's documented history, e.g. a new SPSA perturbation is drawn).
  Row& no_fresh_compare() {
    fresh_compare_ = false;
    return *this;
  }
  /// A remark on an accepted call (the sub-statuses of a composite step), shown beside its ok.
  Row& detail(std::function<std::string(const T&)> d) {
    detail_ = std::move(d);
    return *this;
  }
  Row& note(std::string n) {
    r_.note = std::move(n);
    return *this;
  }

  /// A variant of column c: the good arguments changed by m.
  Row& bad(int c, Mutate m, Expect e = Expect::reject) {
    variants_.push_back({c, std::move(m), nullptr, e});
    return *this;
  }
  /// A variant of column c whose object is prepared differently (s after the row's setup);
  /// the next good input is not checked (the object itself is the bad input).
  Row& bad_object(int c, Setup s, Mutate m = nullptr, Expect e = Expect::reject) {
    variants_.push_back({c, std::move(m), std::move(s), e});
    return *this;
  }
  /// NaN, +Inf and -Inf through each setter.
  /// (Setters take a double; NaN and the infinities convert exactly to float.)
  using Set = std::function<void(A&, double)>;
  Row& nonfinite(std::vector<Set> setters) {
    const double vals[3] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()};
    for (int k = 0; k < 3; ++k)
      for (const auto& set : setters) {
        const double v = vals[k];
        bad(c_nan + k, [set, v](A& a) { set(a, v); });
      }
    return *this;
  }
  /// The three airspeed classes through one setter.
  Row& airspeed(Set set, Expect neg, Expect zero, Expect high) {
    bad(c_vneg, [set](A& a) { set(a, -5.0); }, neg);
    bad(c_vzero, [set](A& a) { set(a, 0.0); }, zero);
    bad(c_v200, [set](A& a) { set(a, 200.0); }, high);
    return *this;
  }
  /// The four time-step classes through one setter (0 and negative must be rejected).
  Row& dt(Set set, Expect tiny, Expect hundred) {
    bad(c_dt0, [set](A& a) { set(a, 0.0); });
    bad(c_dtneg, [set](A& a) { set(a, -0.1); });
    bad(c_dttiny, [set](A& a) { set(a, 1e-9); }, tiny);
    bad(c_dt100, [set](A& a) { set(a, 100.0); }, hundred);
    return *this;
  }

  RowResult run() const {
    RowResult r = r_;
    for (const auto& v : variants_) run_variant(v, r.at(v.col));
    return r;
  }

 private:
  struct Variant {
    int col;
    Mutate mutate;
    Setup prepare;
    Expect expect;
  };

  Status measured_call(T& t, const A& a, Cell& cell) const {
    Status st = Status::count_;
    const leeway::test::AllocationReport rep = leeway::test::count_allocations([&]() { st = call_(t, a); });
    if (rep.total() != 0u) cell.add_problem("allocates");
    return st;
  }

  void run_variant(const Variant& v, Cell& cell) const {
    cell.applies = true;
    A bad_args = good_;
    if (v.mutate) v.mutate(bad_args);
    Fresh<T> obj;
    setup_(*obj);
    if (v.prepare) v.prepare(*obj);
    const std::vector<unsigned char> before = obj.bytes();
    const Observed seen_before = observe_ ? observe_(*obj) : Observed{};
    const Status st = measured_call(*obj, bad_args, cell);
    std::string text = leeway::to_string(st);
    if (st == Status::ok && detail_) {
      const std::string d = detail_(*obj);
      if (!d.empty()) text += " (" + d + ")";
    }
    cell.add_status(text);
    if (st == Status::ok) {
      if (v.expect == Expect::reject) cell.add_problem("accepted (ok)");
      if (observe_ && !all_finite(observe_(*obj))) cell.add_problem("non-finite state after ok");
    } else if (diagnostic_.count(st) != 0 && observe_) {
      if (!same_bits(seen_before, observe_(*obj))) cell.add_problem("estimate changed on rejection");
    } else if (before != obj.bytes()) {
      cell.add_problem("state changed on rejection");
    }
    if (v.prepare) return;
    const Status next = measured_call(*obj, good_, cell);
    if (next != Status::ok) {
      cell.add_problem(std::string("next good input: ") + leeway::to_string(next));
      return;
    }
    if (st == Status::ok || !fresh_compare_) return;
    Fresh<T> ref;
    setup_(*ref);
    if (call_(*ref, good_) != Status::ok) {
      cell.add_problem("good input rejected on a fresh object");
      return;
    }
    const bool same = observe_ ? same_bits(observe_(*ref), observe_(*obj)) : ref.bytes() == obj.bytes();
    if (!same) cell.add_problem("next good input differs from a fresh object");
  }

  RowResult r_;
  Setup setup_;
  A good_;
  Call call_;
  Observe observe_;
  std::function<std::string(const T&)> detail_;
  std::set<Status> diagnostic_;
  bool fresh_compare_ = true;
  std::vector<Variant> variants_;
};

/// All rows, float and double side by side.
struct Table {
  struct Entry {
    RowResult f;
    RowResult d;
  };
  std::vector<Entry> rows;
  void add(RowResult f, RowResult d) { rows.push_back({std::move(f), std::move(d)}); }
};

/// Adds the float and double results of a row function template fn<S>().
#define RB_BOTH(table, fn) (table).add(fn<float>(), fn<double>())

// The row sets, one per layer (rows_*.cpp).
void add_core_rows(Table& t);
void add_optim_rows(Table& t);
void add_filter_rows(Table& t);
void add_wind_rows(Table& t);
void add_guidance_rows(Table& t);
void add_control_rows(Table& t);
void add_autopilot_rows(Table& t);
void add_sim_rows(Table& t);

}  // namespace rb
