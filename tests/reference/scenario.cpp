// scenario.cpp - the seeded input generator (see scenario.hpp).
#include "scenario.hpp"

#include <algorithm>
#include <cmath>

namespace scenario {
namespace {

// splitmix64: tiny, seedable, identical on every platform.
struct Rng {
    uint64_t s;
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
    double gauss()
    {
        double u1 = std::max(uniform(), 1e-300), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }
};

}  // namespace

Input generate(const Params &p)
{
    Rng rng{p.seed};
    Input in;
    in.rate_hz = p.rate_hz;
    const double dt = 1.0 / p.rate_hz;
    const auto samples = static_cast<size_t>(p.duration_s * p.rate_hz);
    double speed = 0.0, accel = 0.0, segment_left = 0.0;
    in.true_speed.push_back(speed);
    for (size_t i = 0; i < samples; i++) {
        const double t = static_cast<double>(i) * dt;
        if (segment_left <= 0.0) {
            segment_left = 5.0 + 55.0 * rng.uniform();
            accel = -1.5 + 3.0 * rng.uniform();
        }
        segment_left -= dt;
        double a = accel;
        if ((speed >= 40.0 && a > 0.0) || (speed <= -3.0 && a < 0.0)) {
            a = 0.0;
        }
        const double phase = std::fmod(t, p.tilt_period_s);
        const bool tilted = phase >= p.tilt_on_s && phase < p.tilt_off_s;
        const double bias = p.bias_base + (tilted ? p.tilt_step : 0.0);
        const double measured = (1.0 + p.scale_error) * a + bias + p.accel_noise * rng.gauss() +
                                p.vibration * std::sin(2.0 * M_PI * p.vibration_hz * t);
        const double volts = measured / 3.92 + 2.5;
        const long code = std::lround(volts * 4096.0 / 5.0);
        in.codes.push_back(static_cast<uint16_t>(std::clamp(code, 0L, 4095L)));
        in.true_bias.push_back(bias);
        speed += a * dt;
        in.true_speed.push_back(speed);
        const uint32_t tick = static_cast<uint32_t>(i + 1);
        if (tick % p.rate_hz == 0 && tick >= p.latency_ticks) {
            const uint32_t obs = tick - p.latency_ticks;
            const double gps = in.true_speed[obs] + p.gps_noise * rng.gauss();
            in.gps.push_back({tick, obs, static_cast<int64_t>(std::llround(gps * 1000.0))});
        }
    }
    return in;
}

}  // namespace scenario
