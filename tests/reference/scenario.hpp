// scenario.hpp - deterministic input for the fixed-vs-reference comparison.
//
// One seeded run of a car-like vehicle: a speed profile of constant-acceleration segments
// (forward and a little reverse), an accelerometer bias of -0.20 m/s^2 with 15-degree tilt
// steps (+2.54 m/s^2 for 80 s every 600 s, as the thesis' tilted runs), white noise and an
// engine vibration line, quantised to 12-bit ADC codes; GPS speed at 1 Hz with noise, as
// integer mm/s, received 2 s after the tick it is valid at. Both sides get exactly these
// integers and convert them with their own arithmetic.
#pragma once

#include <cstdint>
#include <vector>

namespace scenario {

struct GpsEpoch {
    uint32_t receive_tick;  // tick (samples integrated) when the receiver delivers it
    uint32_t obs_tick;      // receive_tick - latency: the tick the speed is valid at
    int64_t speed_mmps;     // GPS speed, mm/s
};

struct Input {
    unsigned rate_hz = 10;
    std::vector<uint16_t> codes;        // one ADC code per sample
    std::vector<GpsEpoch> gps;          // in receive order
    std::vector<double> true_speed;     // per tick, for the figures of merit
    std::vector<double> true_bias;      // per sample
};

struct Params {
    uint64_t seed = 20020601;
    double duration_s = 3610.0;
    unsigned rate_hz = 10;
    unsigned latency_ticks = 20;
    double bias_base = -0.20;       // m/s^2
    double scale_error = 0.0;       // k: the sensor reads (1 + k) a (0 keeps the thesis' input bit for bit)
    double tilt_step = 2.54;        // m/s^2, g sin 15 deg
    double tilt_period_s = 600.0;
    double tilt_on_s = 90.0, tilt_off_s = 170.0;
    double accel_noise = 0.03;      // m/s^2, 1 sigma
    double vibration = 0.20;        // m/s^2 amplitude
    double vibration_hz = 3.3;
    double gps_noise = 0.02;        // m/s, 1 sigma
};

Input generate(const Params &p);

}  // namespace scenario
