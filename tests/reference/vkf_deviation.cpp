// vkf_deviation.cpp - the vehicle filter (firmware/oa_vkf, Q32 states, Q16.48 covariance)
// against its double reference (ref_vkf.cpp) on the seeded drives of scenario.cpp, fed the
// same integers (ADC codes, GPS mm/s) that each side converts itself. After every epoch the
// speed, bias, k and the three sigmas are compared; the largest differences are printed as
//   vkf-deviation drive=<d> speed_mps=.. bias_mps2=.. scale=.. speed_sigma_mps=.. bias_sigma_mps2=.. scale_sigma=..
// and asserted against bounds derived from the formats (docs/estimation.md, "Fixed core vs the
// double reference"): speed 1e-4 m/s, bias 1e-6 m/s^2, k 1e-6, each sigma 1e-6 of itself.
// The fixed filter must not saturate, re-initialise P or clamp differently from the double.
// With k not estimated (drive car-fit-k-off) the reference is the 2-state [V, b] filter and the
// fixed filter's scale sigma (printed as scale_sigma_rel, absolute there) must be 0.
// A line per drive against the truth (vkf-fom) shows what the filter learnt.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" {
#include "oa_accel.h"
#include "oa_vkf.h"
}

#include "ref_vkf.hpp"
#include "scenario.hpp"

namespace {

constexpr double kQ32 = 4294967296.0;

struct Drive {
    const char *name;
    scenario::Params params;
    unsigned outage_every_s;  // 0: GPS throughout; else outages of outage_s[] in turn
    bool scale_off = false;   // init_scale_sigma 0: k not estimated (the 2-state filter)
};

constexpr unsigned kOutageS[] = {60, 180, 300};

struct Result {
    double speed = 0, bias = 0, scale = 0, speed_sigma = 0, bias_sigma = 0, scale_sigma = 0;
    unsigned epochs = 0, outages = 0, clamps_fixed = 0, clamps_ref = 0, reinits = 0, jumps_fixed = 0, jumps_ref = 0;
    uint32_t fix_flags = 0;
    double bias_err_truth = 0, scale_fixed = 0, speed_rss_truth = 0;
};

bool withheld(const Drive &d, uint32_t obs_tick, unsigned rate, bool &starts)
{
    starts = false;
    if (d.outage_every_s == 0) {
        return false;
    }
    const uint32_t s = obs_tick / rate;
    if (s < d.outage_every_s) {
        return false;
    }
    const unsigned len = kOutageS[(s / d.outage_every_s) % (sizeof kOutageS / sizeof kOutageS[0])];
    const uint32_t in_cycle = s % d.outage_every_s;
    starts = in_cycle == 0 && obs_tick % rate == 0;
    return in_cycle < len;
}

double rel(double fixed, double ref)
{
    return std::fabs(fixed - ref) / std::fmax(ref, 1e-300);
}

Result run(const Drive &d, const scenario::Input &in)
{
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    oa_accel_t acc;
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    cfg.sample_rate_hz = static_cast<uint8_t>(in.rate_hz);
    if (d.scale_off) {
        cfg.init_scale_sigma = 0;
    }
    oa_vkf_t vkf;
    if (oa_accel_init(&acc, &acfg) != OA_OK || oa_vkf_init(&vkf, &cfg) != OA_OK) {
        std::fprintf(stderr, "vkf_deviation: init failed\n");
        std::exit(2);
    }
    ref::VkfConfig rcfg = ref::vkf_default_config();
    rcfg.rate_hz = in.rate_hz;
    if (d.scale_off) {
        rcfg.init_scale_sigma = 0.0;
    }
    ref::Vkf rvkf(rcfg);
    // A(t) on both sides: the sum of the samples before tick t
    std::vector<oa_q32_t> asum_fixed(1, 0);
    std::vector<double> asum_ref(1, 0.0);
    uint32_t flags = 0;
    for (uint16_t code : in.codes) {
        asum_fixed.push_back(oa_q32_add(asum_fixed.back(), oa_accel_mps2(&acc, code, &flags), &flags));
        asum_ref.push_back(asum_ref.back() + 3.92 * (code * 5.0 / 4096.0 - 2.5));
    }
    Result r;
    double sq = 0;
    for (const scenario::GpsEpoch &g : in.gps) {
        bool starts = false;
        if (withheld(d, g.obs_tick, in.rate_hz, starts)) {
            r.outages += starts ? 1u : 0u;
            continue;
        }
        const oa_q32_t z = oa_q32_from_decimal(g.speed_mmps, 3, &flags);
        if (oa_vkf_update(&vkf, g.obs_tick, asum_fixed[g.obs_tick], z) != OA_OK ||
            !rvkf.update(g.obs_tick, asum_ref[g.obs_tick], static_cast<double>(g.speed_mmps) / 1000.0)) {
            std::fprintf(stderr, "vkf_deviation: an epoch was refused at tick %u\n", g.obs_tick);
            std::exit(2);
        }
        r.epochs++;
        r.speed = std::fmax(r.speed, std::fabs(vkf.speed_mps / kQ32 - rvkf.speed()));
        r.bias = std::fmax(r.bias, std::fabs(vkf.bias_mps2 / kQ32 - rvkf.bias()));
        r.scale = std::fmax(r.scale, std::fabs(vkf.scale_err / kQ32 - rvkf.scale()));
        r.speed_sigma = std::fmax(r.speed_sigma, rel(oa_vkf_speed_sigma(&vkf) / kQ32, rvkf.speed_sigma()));
        r.bias_sigma = std::fmax(r.bias_sigma, rel(oa_vkf_bias_sigma(&vkf) / kQ32, rvkf.bias_sigma()));
        r.scale_sigma = std::fmax(r.scale_sigma, d.scale_off ? oa_vkf_scale_sigma(&vkf) / kQ32
                                                             : rel(oa_vkf_scale_sigma(&vkf) / kQ32, rvkf.scale_sigma()));
        const double e = vkf.speed_mps / kQ32 - in.true_speed[g.obs_tick];
        sq += e * e;
    }
    r.clamps_fixed = vkf.clamps;
    r.clamps_ref = rvkf.clamps();
    r.jumps_fixed = vkf.jumps;
    r.jumps_ref = rvkf.jumps();
    r.reinits = vkf.reinits;
    r.fix_flags = vkf.fix_flags | flags;
    r.bias_err_truth = vkf.bias_mps2 / kQ32 - in.true_bias.back();
    r.scale_fixed = vkf.scale_err / kQ32;
    r.speed_rss_truth = std::sqrt(sq / r.epochs);
    return r;
}

}  // namespace

int main()
{
    scenario::Params thesis;  // reference.deviation's hour: tilt steps, k = 0
    scenario::Params car;     // the real-drive fit of docs/estimation.md, no tilt steps
    car.bias_base = -1.12;
    car.scale_error = 0.07;
    car.tilt_step = 0.0;
    scenario::Params car_noisy = car;  // the filter's own GPS sigma
    car_noisy.gps_noise = 0.2;
    car_noisy.seed = 20261217;
    scenario::Params car_level_scale = car_noisy;  // a sensor without scale error, k not estimated
    car_level_scale.scale_error = 0.0;
    const Drive drives[] = {
        {"thesis-hour", thesis, 0},
        {"car-fit", car, 0},
        {"car-fit-outages", car_noisy, 900},
        {"car-fit-k-off", car_level_scale, 0, true},
    };
    bool ok = true;
    for (const Drive &d : drives) {
        const scenario::Input in = scenario::generate(d.params);
        const Result r = run(d, in);
        std::printf("vkf-deviation drive=%s epochs=%u outages=%u speed_mps=%.3e bias_mps2=%.3e scale=%.3e "
                    "speed_sigma_rel=%.3e bias_sigma_rel=%.3e scale_sigma_rel=%.3e\n",
                    d.name, r.epochs, r.outages, r.speed, r.bias, r.scale, r.speed_sigma, r.bias_sigma,
                    r.scale_sigma);
        std::printf("vkf-jumps drive=%s fixed=%u ref=%u\n", d.name, r.jumps_fixed, r.jumps_ref);
        std::printf("vkf-fom drive=%s clamps=%u bias_err_vs_truth_mps2=%.4f scale=%.4f (truth k/(1+k)=%.4f) "
                    "speed_rss_vs_truth_mps=%.3f\n",
                    d.name, r.clamps_fixed, r.bias_err_truth, r.scale_fixed,
                    d.params.scale_error / (1.0 + d.params.scale_error), r.speed_rss_truth);
        const bool pass = r.speed <= 1e-4 && r.bias <= 1e-6 && r.scale <= 1e-6 && r.speed_sigma <= 1e-6 &&
                          r.bias_sigma <= 1e-6 && r.scale_sigma <= 1e-6 && r.clamps_fixed == r.clamps_ref &&
                          r.reinits == 0 && r.fix_flags == 0 && r.epochs > 3000;
        if (!pass) {
            std::printf("FAIL drive=%s: speed %.3e (<= 1e-4) bias %.3e (<= 1e-6) scale %.3e (<= 1e-6) sigmas %.3e "
                        "%.3e %.3e (<= 1e-6 relative) clamps fixed %u ref %u reinits %u flags %u epochs %u\n",
                        d.name, r.speed, r.bias, r.scale, r.speed_sigma, r.bias_sigma, r.scale_sigma, r.clamps_fixed,
                        r.clamps_ref, r.reinits, r.fix_flags, r.epochs);
        }
        ok = ok && pass;
    }
    std::printf("%s\n", ok ? "vkf-reference: PASS" : "vkf-reference: FAIL");
    return ok ? 0 : 1;
}
