// Guidance laws, one call each (line and orbit), float and double, at fixed inputs and on 256
// random cases. No PX4 code is built here: docs/benchmarks.md says where the PX4 figures it
// compares with come from.
#include <algorithm>
#include <cmath>

#include "leeway/guidance.hpp"
#include "support/bench_support.hpp"

namespace {

template <class S>
leeway::LinePath<S> bench_line() {
  leeway::LinePath<S> line;
  line.a = leeway::Vector2<S>(S(10), S(-20));
  line.b = leeway::Vector2<S>(S(900), S(300));
  return line;
}

template <class S>
leeway::OrbitPath<S> bench_orbit() {
  leeway::OrbitPath<S> o;
  o.center = leeway::Vector2<S>(S(100), S(50));
  o.radius = S(120);
  o.direction = 1;
  return o;
}

template <class S>
void BM_l1_line(benchmark::State& state) {
  leeway::L1Guidance<S> l1;
  const leeway::LinePath<S> line = bench_line<S>();
  leeway::Vector2<S> p(S(200), S(60));
  const leeway::Vector2<S> v(S(15), S(8));
  leeway::L1Output<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = l1.update_line(p, v, line, S(0.1), out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_l1_line, float);
LEEWAY_BENCH_TEMPLATE(BM_l1_line, double);

template <class S>
void BM_l1_orbit(benchmark::State& state) {
  leeway::L1Guidance<S> l1;
  const leeway::OrbitPath<S> orbit = bench_orbit<S>();
  leeway::Vector2<S> p(S(250), S(60));
  const leeway::Vector2<S> v(S(3), S(17));
  leeway::L1Output<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = l1.update_orbit(p, v, orbit, S(0.1), out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_l1_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_l1_orbit, double);

template <class S>
void BM_vector_field_line(benchmark::State& state) {
  leeway::VectorFieldGuidance<S> vf;
  const leeway::LinePath<S> line = bench_line<S>();
  leeway::Vector2<S> p(S(200), S(60));
  const leeway::Vector2<S> v(S(15), S(8));
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::VectorFieldOutput<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = vf.update_line(p, v, line, S(18), wind, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_vector_field_line, float);
LEEWAY_BENCH_TEMPLATE(BM_vector_field_line, double);

template <class S>
void BM_vector_field_orbit(benchmark::State& state) {
  leeway::VectorFieldGuidance<S> vf;
  const leeway::OrbitPath<S> orbit = bench_orbit<S>();
  leeway::Vector2<S> p(S(250), S(60));
  const leeway::Vector2<S> v(S(3), S(17));
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::VectorFieldOutput<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = vf.update_orbit(p, v, orbit, S(18), wind, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_vector_field_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_vector_field_orbit, double);

template <class S>
void BM_npfg_line(benchmark::State& state) {
  leeway::Npfg<S> npfg;
  const leeway::LinePath<S> line = bench_line<S>();
  leeway::Vector2<S> p(S(200), S(60));
  const leeway::Vector2<S> v(S(15), S(8));
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::NpfgOutput<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = npfg.update_line(p, v, wind, line, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_npfg_line, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_line, double);

template <class S>
void BM_npfg_orbit(benchmark::State& state) {
  leeway::Npfg<S> npfg;
  const leeway::OrbitPath<S> orbit = bench_orbit<S>();
  leeway::Vector2<S> p(S(250), S(60));
  const leeway::Vector2<S> v(S(3), S(17));
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::NpfgOutput<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = npfg.update_orbit(p, v, wind, orbit, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_npfg_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_orbit, double);

// NPFG from a path point (tangent, curvature, cross-track given), as PX4's guideToPath takes
// the closest point and tangent: the guidance alone, without the path geometry.
template <class S, bool orbit>
void npfg_from_path_point(benchmark::State& state) {
  leeway::Npfg<S> npfg;
  leeway::PathPoint<S> pp;
  if (orbit) {
    (void)bench_orbit<S>().evaluate_local(leeway::Vector2<S>(S(250), S(60)), pp);
  } else {
    (void)bench_line<S>().evaluate(leeway::Vector2<S>(S(200), S(60)), pp);
  }
  const leeway::Vector2<S> v = orbit ? leeway::Vector2<S>(S(3), S(17)) : leeway::Vector2<S>(S(15), S(8));
  const leeway::Vector2<S> wind(S(3), S(-4));
  leeway::NpfgOutput<S> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pp);
    const leeway::Status s = npfg.update(pp, v, wind, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
template <class S>
void BM_npfg_path_point_line(benchmark::State& state) {
  npfg_from_path_point<S, false>(state);
}
template <class S>
void BM_npfg_path_point_orbit(benchmark::State& state) {
  npfg_from_path_point<S, true>(state);
}
LEEWAY_BENCH_TEMPLATE(BM_npfg_path_point_line, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_path_point_line, double);
LEEWAY_BENCH_TEMPLATE(BM_npfg_path_point_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_path_point_orbit, double);

// Random inputs: 256 cases cycled (frozen seed), so that branches and the period adaptation vary
// from call to call as in flight, not one fixed point. Air velocity 8-25 m/s, wind up to 0.8 x the
// airspeed in any direction, cross-track up to 300 m, orbit radii 30-400 m.
template <class S>
struct RandomGuidanceCases {
  static constexpr int kCount = 256;
  leeway::PathPoint<S> pp[kCount];
  leeway::Vector2<S> pos[kCount], vg[kCount], wind[kCount];
  leeway::LinePath<S> line[kCount];
  leeway::OrbitPath<S> orbit[kCount];
  explicit RandomGuidanceCases(bool orbits) {
    unsigned state = 12345u;
    auto uniform = [&state](double lo, double hi) {
      state = state * 1664525u + 1013904223u;
      return lo + (hi - lo) * (double(state >> 8) / double(1u << 24));
    };
    for (int i = 0; i < kCount; ++i) {
      const double chi = uniform(-3.14159, 3.14159), va = uniform(8, 25), psi = chi + uniform(-0.5, 0.5);
      const double ws = uniform(0, 0.8) * va, wd = uniform(-3.14159, 3.14159), e = uniform(-300, 300);
      wind[i] = leeway::Vector2<S>(S(ws * std::cos(wd)), S(ws * std::sin(wd)));
      vg[i] = leeway::Vector2<S>(S(va * std::cos(psi)), S(va * std::sin(psi))) + wind[i];
      if (orbits) {
        const double r = uniform(30, 400), at = uniform(-3.14159, 3.14159), d = std::max(1.0, r + e);
        orbit[i].center = leeway::Vector2<S>(S(uniform(-200, 200)), S(uniform(-200, 200)));
        orbit[i].radius = S(r);
        orbit[i].direction = uniform(0, 1) < 0.5 ? -1 : 1;
        pos[i] = orbit[i].center + leeway::Vector2<S>(S(d * std::cos(at)), S(d * std::sin(at)));
        (void)orbit[i].evaluate_local(pos[i], pp[i]);
      } else {
        const double len = uniform(100, 2000), s = uniform(-500, 1500);
        line[i].a = leeway::Vector2<S>(S(uniform(-500, 500)), S(uniform(-500, 500)));
        const leeway::Vector2<S> t(S(std::cos(chi)), S(std::sin(chi)));
        line[i].b = line[i].a + S(len) * t;
        pos[i] = line[i].a + S(s) * t + S(e) * leeway::Vector2<S>(-t(1), t(0));
        (void)line[i].evaluate(pos[i], pp[i]);
      }
    }
  }
};

template <class S, bool orbit>
void npfg_random(benchmark::State& state) {
  leeway::Npfg<S> npfg;
  const RandomGuidanceCases<S> cases(orbit);
  leeway::NpfgOutput<S> out;
  int i = 0;
  for (auto _ : state) {
    const leeway::Status s = npfg.update(cases.pp[i], cases.vg[i], cases.wind[i], out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (RandomGuidanceCases<S>::kCount - 1);
  }
}
template <class S>
void BM_npfg_random_line(benchmark::State& state) {
  npfg_random<S, false>(state);
}
template <class S>
void BM_npfg_random_orbit(benchmark::State& state) {
  npfg_random<S, true>(state);
}
LEEWAY_BENCH_TEMPLATE(BM_npfg_random_line, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_random_line, double);
LEEWAY_BENCH_TEMPLATE(BM_npfg_random_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_npfg_random_orbit, double);

template <class S, bool orbit>
void l1_random(benchmark::State& state) {
  leeway::L1Guidance<S> l1;
  const RandomGuidanceCases<S> cases(orbit);
  leeway::L1Output<S> out;
  int i = 0;
  for (auto _ : state) {
    const leeway::Status s = orbit ? l1.update_orbit(cases.pos[i], cases.vg[i], cases.orbit[i], S(0.1), out)
                                   : l1.update_line(cases.pos[i], cases.vg[i], cases.line[i], S(0.1), out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (RandomGuidanceCases<S>::kCount - 1);
  }
}
template <class S>
void BM_l1_random_line(benchmark::State& state) {
  l1_random<S, false>(state);
}
template <class S>
void BM_l1_random_orbit(benchmark::State& state) {
  l1_random<S, true>(state);
}
LEEWAY_BENCH_TEMPLATE(BM_l1_random_line, float);
LEEWAY_BENCH_TEMPLATE(BM_l1_random_line, double);
LEEWAY_BENCH_TEMPLATE(BM_l1_random_orbit, float);
LEEWAY_BENCH_TEMPLATE(BM_l1_random_orbit, double);

template <class S>
void BM_route_update(benchmark::State& state) {
  leeway::Route<S, 16> route;
  (void)route.add(leeway::Vector3<S>(S(0), S(0), S(-100)));
  (void)route.add(leeway::Vector3<S>(S(1000), S(0), S(-100)));
  (void)route.add(leeway::Vector3<S>(S(1000), S(1000), S(-100)));
  leeway::Vector2<S> p(S(500), S(20));
  bool switched = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    const leeway::Status s = route.update(p, switched);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(switched);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_route_update, float);
LEEWAY_BENCH_TEMPLATE(BM_route_update, double);

template <class S>
void BM_geodetic_to_ned(benchmark::State& state) {
  leeway::LocalFrame<S> frame;
  (void)frame.set_reference(leeway::Geodetic<S>{S(0.8272), S(0.14915), S(488)});
  leeway::Geodetic<S> g{S(0.8273), S(0.14925), S(500)};
  leeway::Vector3<S> ned;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g);
    const leeway::Status s = frame.to_ned(g, ned);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(ned);
  }
}
LEEWAY_BENCH_TEMPLATE(BM_geodetic_to_ned, float);
LEEWAY_BENCH_TEMPLATE(BM_geodetic_to_ned, double);

}  // namespace

BENCHMARK_MAIN();
