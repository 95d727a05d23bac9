// fixed_vs_double.cpp - speed of the fixed-point core against the double-precision
// reference of the same algorithm (tests/reference: ref_nav.cpp, scenario.cpp, linked
// as they are), on the same seeded input, on the host. Printed benchmark, no timed check.
//
//   fixed_vs_double [SECONDS [REPS]]     (default 3610 s of input, 7 repetitions)
//
// For each strategy both loops do what reference_deviation's loop does, one side at a
// time: every sample integrated, every GPS epoch applied when it is received, the solution
// read after every sample. Each loop is timed REPS times; the median is
// printed. The clock is the thread's CPU time (CLOCK_THREAD_CPUTIME_ID): on a shared machine
// wall time would count other processes' turns. One line per strategy:
//   fixed-vs-double strategy=<s> samples=<n> reps=<r> fixed_ns_per_sample=<x>
//     double_ns_per_sample=<y> fixed_over_double=<x/y> final_speed_diff_mps=<d>
// (the last figure shows both loops ran the same drive; the accuracy bounds are
// reference_deviation's job).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

extern "C" {
#include "oa_accel.h"
#include "oa_nav.h"
}

#include "ref_nav.hpp"
#include "scenario.hpp"

namespace {

double cpu_ns()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double run_fixed(const scenario::Input &in, oa_strategy_t strategy, double &final_speed)
{
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    oa_accel_t acc;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.strategy = strategy;
    static oa_nav_t nav;
    if (oa_accel_init(&acc, &acfg) != OA_OK || oa_nav_init(&nav, &cfg) != OA_OK) {
        std::fprintf(stderr, "fixed_vs_double: init failed\n");
        std::exit(2);
    }
    const double t0 = cpu_ns();
    size_t next_gps = 0;
    oa_solution_t sol{};
    for (size_t i = 0; i < in.codes.size(); i++) {
        uint32_t flags = 0;
        oa_nav_sample(&nav, oa_accel_mps2(&acc, in.codes[i], &flags));
        while (next_gps < in.gps.size() && in.gps[next_gps].receive_tick == i + 1) {
            const scenario::GpsEpoch &g = in.gps[next_gps++];
            (void)oa_nav_gps(&nav, oa_q32_from_decimal(g.speed_mmps, 3, &flags), g.obs_tick);
        }
        oa_nav_solution(&nav, &sol);
    }
    const double t1 = cpu_ns();
    final_speed = static_cast<double>(sol.speed_mps) / 4294967296.0;
    return t1 - t0;
}

double run_double(const scenario::Input &in, oa_strategy_t strategy, double &final_speed)
{
    ref::Config rcfg;
    rcfg.strategy = static_cast<ref::Strategy>(strategy);
    rcfg.rate_hz = in.rate_hz;
    rcfg.window_s = 3;
    rcfg.limit_mps = 1.0;
    rcfg.nudge_gain = 0.15;
    rcfg.rls_lambda = 0.8;
    rcfg.gps_sigma = 0.05;
    const double t0 = cpu_ns();
    ref::Nav rnav(rcfg);
    size_t next_gps = 0;
    for (size_t i = 0; i < in.codes.size(); i++) {
        rnav.sample(3.92 * (in.codes[i] * 5.0 / 4096.0 - 2.5));
        while (next_gps < in.gps.size() && in.gps[next_gps].receive_tick == i + 1) {
            const scenario::GpsEpoch &g = in.gps[next_gps++];
            rnav.gps(static_cast<double>(g.speed_mmps) / 1000.0, g.obs_tick);
        }
    }
    const double t1 = cpu_ns();
    final_speed = rnav.speed();
    return t1 - t0;
}

}  // namespace

int main(int argc, char **argv)
{
    scenario::Params params;
    int reps = 7;
    if (argc > 1) {
        params.duration_s = std::atof(argv[1]);
    }
    if (argc > 2) {
        reps = std::atoi(argv[2]);
    }
    if (params.duration_s < 30.0 || reps < 1) {
        std::fprintf(stderr, "usage: fixed_vs_double [SECONDS>=30 [REPS>=1]]\n");
        return 2;
    }
    const scenario::Input in = scenario::generate(params);
    const double n = static_cast<double>(in.codes.size());
    for (int s = 0; s < OA_STRATEGY_COUNT; s++) {
        const oa_strategy_t strategy = static_cast<oa_strategy_t>(s);
        std::vector<double> tf, td;
        double vf = 0, vd = 0;
        for (int r = 0; r < reps; r++) {
            tf.push_back(run_fixed(in, strategy, vf));
            td.push_back(run_double(in, strategy, vd));
        }
        const double f = median(tf) / n, d = median(td) / n;
        std::printf("fixed-vs-double strategy=%s samples=%zu reps=%d fixed_ns_per_sample=%.1f "
                    "double_ns_per_sample=%.1f fixed_over_double=%.2f final_speed_diff_mps=%.2e\n",
                    oa_nav_strategy_name(strategy), in.codes.size(), reps, f, d, f / d, std::fabs(vf - vd));
    }
    return 0;
}
