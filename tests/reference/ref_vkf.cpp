// ref_vkf.cpp - the double vehicle filter (see ref_vkf.hpp).
#include "ref_vkf.hpp"

#include <algorithm>
#include <cmath>

extern "C" {
#include "oa_config.h"
#include "oa_vkf.h" /* the filter's tuning defaults (OA_VKF_*) */
}

namespace ref {

VkfConfig vkf_default_config()
{
    VkfConfig c;
    c.rate_hz = OA_SAMPLE_RATE_HZ;
    c.gps_sigma = OA_VKF_GPS_SIGMA_MMPS / 1e3;
    c.init_speed_sigma = OA_VKF_INIT_SPEED_SIGMA_MMPS / 1e3;
    c.init_bias_sigma = OA_VKF_INIT_BIAS_SIGMA_MMPS2 / 1e3;
    c.init_scale_sigma = OA_VKF_INIT_SCALE_SIGMA_PPM / 1e6;
    c.accel_noise = OA_VKF_ACCEL_NOISE_MMPS2 / 1e3;
    c.bias_walk = OA_VKF_BIAS_WALK_UMPS2 / 1e6;
    c.scale_walk = OA_VKF_SCALE_WALK_PPM / 1e6;
    c.bias_max = OA_VKF_BIAS_MAX_MMPS2 / 1e3;
    c.scale_max = OA_VKF_SCALE_MAX_PPM / 1e6;
    c.jump_sigmas = OA_VKF_JUMP_SIGMAS;
    return c;
}

bool Vkf::update(uint32_t tick, double asum, double z)
{
    if (!started_) {
        started_ = true;
        tick_ = tick;
        asum_ = asum;
        x_ << z, 0.0, 0.0;
        P_ = Eigen::Vector3d(cfg_.init_speed_sigma * cfg_.init_speed_sigma,
                             cfg_.init_bias_sigma * cfg_.init_bias_sigma,
                             cfg_.init_scale_sigma * cfg_.init_scale_sigma)
                 .asDiagonal();
        return true;
    }
    if (tick <= tick_) {
        return false;
    }
    const double n = tick - tick_, rate = cfg_.rate_hz;
    const double resid = (asum - asum_) - x_(1) * n;  // dA - b n
    const double one_minus_k = 1.0 - x_(2);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 1) = -one_minus_k * n / rate;
    F(0, 2) = -resid / rate;
    x_(0) += one_minus_k * resid / rate;
    const double qv = (cfg_.accel_noise / rate) * (cfg_.accel_noise / rate);
    // k not estimated: k is 0 and known, so its variance stays 0 (no walk): the 2-state filter
    const double qk = cfg_.init_scale_sigma > 0.0 ? cfg_.scale_walk * cfg_.scale_walk * n / rate : 0.0;
    const Eigen::Vector3d q(qv * n, cfg_.bias_walk * cfg_.bias_walk * n / rate, qk);
    P_ = F * P_ * F.transpose();
    P_ += q.asDiagonal();
    const double r = cfg_.gps_sigma * cfg_.gps_sigma;
    if (cfg_.jump_sigmas > 0) {  // a second large innovation of one sign re-opens the bias variance
        const double y = z - x_(0), lim = cfg_.jump_sigmas * cfg_.jump_sigmas * (P_(0, 0) + r);
        if (y * y > lim) {
            const bool positive = y > 0;
            jump_run_ = jump_run_ > 0 && positive == jump_positive_ ? jump_run_ + 1 : 1;
            jump_positive_ = positive;
            if (jump_run_ >= cfg_.jump_epochs) {
                const double b0 = cfg_.init_bias_sigma * cfg_.init_bias_sigma;
                if (P_(1, 1) < b0) {
                    P_(1, 1) = b0;
                    P_(0, 1) = P_(1, 0) = P_(1, 2) = P_(2, 1) = 0.0;
                }
                jumps_++;
                jump_run_ = 0;
            }
        } else {
            jump_run_ = 0;
        }
    }
    const Eigen::RowVector3d H(1.0, 0.0, 0.0);
    const double s = P_(0, 0) + r;
    Eigen::Vector3d K = P_.col(0) / s;
    x_ += K * (z - x_(0));
    const Eigen::Matrix3d IKH = Eigen::Matrix3d::Identity() - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * r * K.transpose();
    const double b = std::clamp(x_(1), -cfg_.bias_max, cfg_.bias_max);
    const double k = std::clamp(x_(2), -cfg_.scale_max, cfg_.scale_max);
    if (b != x_(1) || k != x_(2)) {
        clamps_++;
    }
    x_(1) = b;
    x_(2) = k;
    tick_ = tick;
    asum_ = asum;
    return true;
}

}  // namespace ref
