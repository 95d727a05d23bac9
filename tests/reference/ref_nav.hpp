// ref_nav.hpp - double-precision reference of the oneaxis estimators and strategies.
//
// Written from the equations in docs/estimation.md, not from firmware/: Eigen solves the
// normal equations in seconds and m/s (H = [1, -tau, -tau^2/2]), the RLS is the textbook
// Joseph-form filter on Eigen 2x2 matrices, and the navigation loop keeps its whole history
// in std::vector. It shares no code with the fixed-point core. Strategy Vehicle runs the double
// vehicle filter (ref_vkf.hpp) at every epoch and integrates each sample as (a - b)(1 - k).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ref_vkf.hpp"

namespace ref {

// in oa_strategy_t's order (the comparisons cast one into the other)
enum class Strategy { Window, OpenLoop, Limit, LimitNudge, LimitRelearn, Rls, Vehicle };

struct Config {
    Strategy strategy = Strategy::Window;
    double rate_hz = 10.0;
    unsigned window_s = 3;
    double limit_mps = 1.0;
    double nudge_gain = 0.15;
    bool bias_rate_state = false;
    double rls_lambda = 0.8;
    double gps_sigma = 0.05;
    double rls_init_speed_sigma = 1.0;
    double rls_init_bias_sigma = 1.0;
    VkfConfig vkf = vkf_default_config();
    bool allow_reverse = false;  // vehicle: false clamps the output speed at 0 (the state is not)
};

struct Obs {
    uint32_t tick;
    double gps;    // m/s
    double asum;   // sum of measured accelerations before tick, m/s^2
};

struct LsSolution {
    uint32_t ref_tick;
    double ref_asum;
    double v0, bias, bias_rate;
};

// Iterated batch LS (thesis 3.1.2) over obs; false when fewer epochs than states.
bool ls_solve(const std::vector<Obs> &obs, double rate_hz, bool bias_rate_state, LsSolution &out);

class Nav {
public:
    explicit Nav(const Config &cfg);
    void sample(double accel);
    void gps(double speed, uint32_t obs_tick);
    double speed() const { return speed_; }
    // the speed the navigator outputs: the vehicle's is clamped at 0 unless allow_reverse
    double output_speed() const;
    double scale() const { return scale_; }
    const Vkf &vkf() const { return vkf_; }
    double distance() const { return distance_; }
    double bias() const;
    double bias_rate() const { return bias_rate_; }
    unsigned resets() const { return resets_; }

private:
    double bias_at(double tick) const;
    void reseed(uint32_t tick, double speed);
    void apply(const LsSolution &s, uint32_t tick, double bias, double bias_rate);
    bool solve_last_window(LsSolution &s) const;

    Config cfg_;
    std::vector<double> hspeed_, hdist_, hasum_, haccel_;
    std::vector<Obs> obs_;
    uint32_t tick_ = 0;
    double speed_ = 0, distance_ = 0, asum_ = 0;
    double bias_ = 0, bias_rate_ = 0;
    double scale_ = 0;  // k of the vehicle filter; 0 for the thesis' strategies
    uint32_t bias_tick_ = 0;
    double first_bias_ = 0, first_rate_ = 0;
    unsigned learned_ = 0, since_ = 0, resets_ = 0;
    // RLS
    bool rls_started_ = false;
    uint32_t rls_tick_ = 0;
    double rls_asum_ = 0;
    Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
    Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
    Vkf vkf_;
};

}  // namespace ref
