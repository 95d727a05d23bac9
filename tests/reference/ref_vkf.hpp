// ref_vkf.hpp - double-precision reference of the vehicle filter (firmware/oa_vkf).
//
// Written from the equations of docs/estimation.md ("The vehicle filter") and oa_vkf.h's
// model comment, not from oa_vkf.c: x = [V, b, k] on Eigen 3-vectors, P a Matrix3d,
//   predict over n ticks with the sample sum dA:
//     V <- V + (1 - k)(dA - b n)/rate,  P <- F P F^T + diag(q_v n, q_b n/rate, q_k n/rate),
//     F = [[1, -(1 - k) n/rate, -(dA - b n)/rate], [0, 1, 0], [0, 0, 1]],
//     q_v = (accel_noise/rate)^2, q_b = bias_walk^2, q_k = scale_walk^2;
//   correct with the GPS speed (H = [1, 0, 0], R = gps_sigma^2) in the Joseph form;
//   clamp |b| <= bias_max, |k| <= scale_max (P kept). With init_scale_sigma 0 k is 0 and known:
//   its variance stays 0 (no walk), so this is the 2-state [V, b] filter.
// No floors and no correlation repair: in double they are never needed, and the comparison
// asserts that the fixed filter did not need them either (reinits 0, no flag).
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace ref {

struct VkfConfig {
    double rate_hz = 10.0;
    double gps_sigma = 0.2;          // m/s
    double init_speed_sigma = 1.0;   // m/s
    double init_bias_sigma = 1.0;    // m/s^2
    double init_scale_sigma = 0.05;  // 1 (0: k not estimated)
    double accel_noise = 0.95;       // m/s^2 per sample
    double bias_walk = 0.003;        // m/s^2 per sqrt(s)
    double scale_walk = 0.001;       // 1 per sqrt(s)
    double bias_max = 3.0;           // m/s^2
    double scale_max = 0.3;
    unsigned jump_sigmas = 0;        // bias jumps: 0 off
    unsigned jump_epochs = 2;        // large innovations of one sign in a row that make a jump
};

// The car's values of firmware/oa_config.h (OA_VKF_*), as doubles from the decimal macros.
VkfConfig vkf_default_config();

class Vkf {
public:
    explicit Vkf(const VkfConfig &cfg) : cfg_(cfg) {}
    // One GPS speed z (m/s) valid at tick, with asum = the sum of the samples before tick.
    // The first call seeds V = z. false (nothing changed) for a tick not after the last.
    bool update(uint32_t tick, double asum, double z);
    double speed() const { return x_(0); }
    double bias() const { return x_(1); }
    double scale() const { return x_(2); }
    double speed_sigma() const { return std::sqrt(P_(0, 0)); }
    double bias_sigma() const { return std::sqrt(P_(1, 1)); }
    double scale_sigma() const { return std::sqrt(P_(2, 2)); }
    const Eigen::Matrix3d &cov() const { return P_; }
    unsigned clamps() const { return clamps_; }
    unsigned jumps() const { return jumps_; }

private:
    VkfConfig cfg_;
    bool started_ = false;
    uint32_t tick_ = 0;
    double asum_ = 0;
    Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
    Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
    unsigned clamps_ = 0;
    unsigned jumps_ = 0, jump_run_ = 0;
    bool jump_positive_ = false;
};

}  // namespace ref
