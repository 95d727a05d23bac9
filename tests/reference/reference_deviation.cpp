// reference_deviation.cpp - run every strategy through the fixed-point core (firmware/) and
// the double reference (ref_nav.cpp) on the same hour of seeded input, and assert that they
// agree: max |d speed| <= 1 mm/s, max |d bias| <= 1e-4 m/s^2, max |d distance| <= 0.1 m,
// and the same number of resets. Prints one line per strategy:
//   reference-deviation strategy=<name> speed_mps=<x> bias_mps2=<y> distance_m=<z>
// and the 3-state model as
//   reference-deviation-3state strategy=<name> speed_mps=<x> bias_mps2=<y> bias_rate_mps3=<r> distance_m=<z>
// plus a figures-of-merit line per strategy (RSS against the true speed, thesis 3.1.3), and the
// vehicle strategy (oa_vkf in oa_nav, no grade) as
//   reference-deviation-vehicle drive=<d> speed_mps=<x> bias_mps2=<y> scale=<k> distance_m=<z>
#include <cmath>
#include <cstdio>
#include <cstdlib>

extern "C" {
#include "oa_accel.h"
#include "oa_nav.h"
}

#include "ref_nav.hpp"
#include "scenario.hpp"

namespace {

double q32_to_double(oa_q32_t v)
{
    return static_cast<double>(v) / 4294967296.0;
}

struct Deviation {
    double speed = 0, bias = 0, bias_rate = 0, distance = 0, scale = 0;
    unsigned resets_fixed = 0, resets_ref = 0;
    double speed_rss = 0; // fixed speed vs true speed
    double final_distance = 0;
};

Deviation run(const scenario::Input &in, oa_strategy_t strategy, bool three_state, int64_t lambda_ppm = 0)
{
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    oa_accel_t acc;
    if (oa_accel_init(&acc, &acfg) != OA_OK) {
        std::fprintf(stderr, "oa_accel_init failed\n");
        std::exit(2);
    }
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.strategy = strategy;
    cfg.bias_rate_state = three_state ? 1 : 0;
    uint32_t cfg_flags = 0;
    if (lambda_ppm != 0) {
        cfg.rls_lambda = oa_q32_from_decimal(lambda_ppm, 6, &cfg_flags);
    }
    static oa_nav_t nav; // large (delay buffer, LS ring): keep it off the stack
    if (oa_nav_init(&nav, &cfg) != OA_OK) {
        std::fprintf(stderr, "oa_nav_init failed\n");
        std::exit(2);
    }

    ref::Config rcfg;
    rcfg.strategy = static_cast<ref::Strategy>(strategy);
    rcfg.rate_hz = in.rate_hz;
    rcfg.window_s = 3;
    rcfg.limit_mps = 1.0;
    rcfg.nudge_gain = 0.15;
    rcfg.bias_rate_state = three_state;
    rcfg.rls_lambda = lambda_ppm != 0 ? static_cast<double>(lambda_ppm) / 1e6 : 0.8;
    rcfg.gps_sigma = 0.05;
    ref::Nav rnav(rcfg);

    Deviation dev;
    size_t next_gps = 0;
    double sq = 0;
    for (size_t i = 0; i < in.codes.size(); i++) {
        const uint16_t code = in.codes[i];
        uint32_t flags = 0;
        oa_nav_sample(&nav, oa_accel_mps2(&acc, code, &flags));
        rnav.sample(3.92 * (code * 5.0 / 4096.0 - 2.5));
        while (next_gps < in.gps.size() && in.gps[next_gps].receive_tick == i + 1) {
            const scenario::GpsEpoch &g = in.gps[next_gps++];
            if (oa_nav_gps(&nav, oa_q32_from_decimal(g.speed_mmps, 3, &flags), g.obs_tick) != OA_OK) {
                std::fprintf(stderr, "oa_nav_gps refused epoch %zu\n", next_gps);
                std::exit(2);
            }
            rnav.gps(static_cast<double>(g.speed_mmps) / 1000.0, g.obs_tick);
        }
        oa_solution_t sol;
        oa_nav_solution(&nav, &sol);
        dev.speed = std::fmax(dev.speed, std::fabs(q32_to_double(sol.speed_mps) - rnav.output_speed()));
        dev.speed = std::fmax(dev.speed, std::fabs(q32_to_double(nav.speed_mps) - rnav.speed())); // the state too
        dev.scale = std::fmax(dev.scale, std::fabs(q32_to_double(nav.scale_err) - rnav.scale()));
        dev.bias = std::fmax(dev.bias, std::fabs(q32_to_double(sol.bias_mps2) - rnav.bias()));
        dev.bias_rate = std::fmax(dev.bias_rate, std::fabs(q32_to_double(sol.bias_rate_mps3) - rnav.bias_rate()));
        dev.distance = std::fmax(dev.distance, std::fabs(q32_to_double(sol.distance_m) - rnav.distance()));
        const double e = q32_to_double(sol.speed_mps) - in.true_speed[i + 1];
        sq += e * e;
        if ((sol.status & OA_STATUS_SATURATED) != 0u) {
            std::fprintf(stderr, "fixed core saturated at tick %u\n", sol.tick);
            std::exit(2);
        }
        dev.resets_fixed = sol.resets;
        dev.final_distance = q32_to_double(sol.distance_m);
    }
    dev.resets_ref = rnav.resets();
    dev.speed_rss = std::sqrt(sq / static_cast<double>(in.codes.size()));
    return dev;
}

bool check(const char *what, const char *name, const Deviation &d, double bias_rate_bound)
{
    bool ok = d.speed <= 1e-3 && d.bias <= 1e-4 && d.distance <= 0.1 && d.bias_rate <= bias_rate_bound &&
              d.resets_fixed == d.resets_ref;
    if (!ok) {
        std::printf("FAIL %s strategy=%s: speed %.3e (<= 1e-3) bias %.3e (<= 1e-4) bias_rate %.3e (<= %.1e) "
                    "distance %.3e (<= 0.1) resets fixed %u ref %u\n",
                    what, name, d.speed, d.bias, d.bias_rate, bias_rate_bound, d.distance, d.resets_fixed,
                    d.resets_ref);
    }
    return ok;
}

}  // namespace

int main()
{
    scenario::Params params;
    const scenario::Input in = scenario::generate(params);
    std::printf("reference-input samples=%zu gps_epochs=%zu duration_s=%.1f seed=%llu\n", in.codes.size(),
                in.gps.size(), in.codes.size() / static_cast<double>(in.rate_hz),
                static_cast<unsigned long long>(params.seed));
    bool ok = true;
    for (int s = 0; s < OA_STRATEGY_COUNT; s++) {
        const oa_strategy_t strategy = static_cast<oa_strategy_t>(s);
        const char *name = oa_nav_strategy_name(strategy);
        const Deviation d = run(in, strategy, false);
        std::printf("reference-deviation strategy=%s speed_mps=%.3e bias_mps2=%.3e distance_m=%.3e\n", name,
                    d.speed, d.bias, d.distance);
        std::printf("reference-fom strategy=%s resets=%u speed_rss_vs_truth_mps=%.3f distance_m=%.1f\n", name,
                    d.resets_fixed, d.speed_rss, d.final_distance);
        ok = check("2-state", name, d, 0.0) && ok;
    }
    // The 3-state model on the strategies that keep re-estimating it (window, limit-relearn).
    const oa_strategy_t three[] = {OA_STRATEGY_WINDOW, OA_STRATEGY_LIMIT_RELEARN};
    for (oa_strategy_t strategy : three) {
        const char *name = oa_nav_strategy_name(strategy);
        const Deviation d = run(in, strategy, true);
        std::printf("reference-deviation-3state strategy=%s speed_mps=%.3e bias_mps2=%.3e bias_rate_mps3=%.3e "
                    "distance_m=%.3e\n",
                    name, d.speed, d.bias, d.bias_rate, d.distance);
        ok = check("3-state", name, d, 1e-4) && ok;
    }
    // The RLS forgetting factor against this scenario's tilt steps (a printed figure, not a
    // check; the deviation bounds still apply to each).
    for (int64_t ppm : {500001, 800000, 990000}) {
        const Deviation d = run(in, OA_STRATEGY_RLS, false, ppm);
        std::printf("reference-rls-lambda lambda=%.6f speed_rss_vs_truth_mps=%.3f deviation_speed_mps=%.3e "
                    "deviation_bias_mps2=%.3e deviation_distance_m=%.3e\n",
                    static_cast<double>(ppm) / 1e6, d.speed_rss, d.speed, d.bias, d.distance);
        ok = check("rls-lambda", "rls", d, 0.0) && ok;
    }
    // The same hour without the tilt steps: the steady-state side of the lambda trade-off.
    scenario::Params steady = params;
    steady.tilt_step = 0.0;
    const scenario::Input in_steady = scenario::generate(steady);
    for (int64_t ppm : {500001, 800000, 990000}) {
        const Deviation d = run(in_steady, OA_STRATEGY_RLS, false, ppm);
        std::printf("reference-rls-lambda-steady lambda=%.6f speed_rss_vs_truth_mps=%.3f deviation_speed_mps=%.3e\n",
                    static_cast<double>(ppm) / 1e6, d.speed_rss, d.speed);
        ok = check("rls-lambda-steady", "rls", d, 0.0) && ok;
    }
    // The vehicle filter in the navigator (strategy vehicle, no grade: oa_nav alone), on this
    // hour and on the real-drive fit (b -1.12 m/s^2, k 0.07, no tilt steps). Bounds from the
    // formats (vkf_deviation.cpp): speed 1e-4 m/s, bias 1e-6 m/s^2, k 1e-6, distance 1e-3 m.
    scenario::Params car = params;
    car.bias_base = -1.12;
    car.scale_error = 0.07;
    car.tilt_step = 0.0;
    const scenario::Input in_car = scenario::generate(car);
    const struct {
        const char *drive;
        const scenario::Input &input;
    } vehicle_drives[] = {{"thesis-hour", in}, {"car-fit", in_car}};
    for (const auto &v : vehicle_drives) {
        const Deviation d = run(v.input, OA_STRATEGY_VEHICLE, false);
        std::printf("reference-deviation-vehicle drive=%s speed_mps=%.3e bias_mps2=%.3e scale=%.3e distance_m=%.3e\n",
                    v.drive, d.speed, d.bias, d.scale, d.distance);
        std::printf("reference-fom strategy=vehicle drive=%s speed_rss_vs_truth_mps=%.3f distance_m=%.1f\n", v.drive,
                    d.speed_rss, d.final_distance);
        const bool pass = d.speed <= 1e-4 && d.bias <= 1e-6 && d.scale <= 1e-6 && d.distance <= 1e-3 &&
                          d.resets_fixed == d.resets_ref;
        if (!pass) {
            std::printf("FAIL vehicle drive=%s: speed %.3e (<= 1e-4) bias %.3e (<= 1e-6) scale %.3e (<= 1e-6) "
                        "distance %.3e (<= 1e-3)\n",
                        v.drive, d.speed, d.bias, d.scale, d.distance);
        }
        ok = pass && ok;
    }
    std::printf("%s\n", ok ? "reference: PASS" : "reference: FAIL");
    return ok ? 0 : 1;
}
