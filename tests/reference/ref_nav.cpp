// ref_nav.cpp - the double reference (see ref_nav.hpp).
#include "ref_nav.hpp"

#include <cmath>

namespace ref {

bool ls_solve(const std::vector<Obs> &obs, double rate_hz, bool bias_rate_state, LsSolution &out)
{
    const int p = bias_rate_state ? 3 : 2;
    const int n = static_cast<int>(obs.size());
    if (n < p) {
        return false;
    }
    const Obs &o0 = obs.front();
    Eigen::MatrixXd H(n, p);
    Eigen::VectorXd y(n);
    for (int j = 0; j < n; j++) {
        const double tau = (obs[j].tick - o0.tick) / rate_hz;
        H(j, 0) = 1.0;
        H(j, 1) = -tau;
        if (p == 3) {
            H(j, 2) = -tau * tau / 2.0;
        }
        y(j) = obs[j].gps - (obs[j].asum - o0.asum) / rate_hz;
    }
    const Eigen::MatrixXd M = H.transpose() * H;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (lu.rank() < p) {
        return false;
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
    for (int it = 0; it < 8; it++) {
        const Eigen::VectorXd dx = lu.solve(H.transpose() * (y - H * x));
        x += dx;
        if (dx.cwiseAbs().maxCoeff() <= 1e-12) {
            break;
        }
    }
    out.ref_tick = o0.tick;
    out.ref_asum = o0.asum;
    out.v0 = x(0);
    out.bias = x(1);
    out.bias_rate = p == 3 ? x(2) : 0.0;
    return true;
}

static VkfConfig at_rate(VkfConfig c, double rate_hz)
{
    c.rate_hz = rate_hz;
    return c;
}

Nav::Nav(const Config &cfg) : cfg_(cfg), vkf_(at_rate(cfg.vkf, cfg.rate_hz))
{
    hspeed_.push_back(0);
    hdist_.push_back(0);
    hasum_.push_back(0);
    P_ << cfg.rls_init_speed_sigma * cfg.rls_init_speed_sigma, 0, 0,
        cfg.rls_init_bias_sigma * cfg.rls_init_bias_sigma;
}

double Nav::bias_at(double tick) const
{
    return bias_ + bias_rate_ * (tick - (double)bias_tick_) / cfg_.rate_hz;
}

double Nav::output_speed() const
{
    return cfg_.strategy == Strategy::Vehicle && !cfg_.allow_reverse && speed_ < 0.0 ? 0.0 : speed_;
}

double Nav::bias() const
{
    return bias_at(static_cast<double>(tick_));
}

void Nav::sample(double accel)
{
    haccel_.push_back(accel);
    // a sample's bias is the one at the middle of its interval (docs/estimation.md)
    const double v1 = speed_ + (accel - bias_at(tick_ + 0.5)) * (1.0 - scale_) / cfg_.rate_hz;
    distance_ += (speed_ + v1) / (2.0 * cfg_.rate_hz);
    speed_ = v1;
    asum_ += accel;
    tick_++;
    hspeed_.push_back(speed_);
    hdist_.push_back(distance_);
    hasum_.push_back(asum_);
}

void Nav::reseed(uint32_t tick, double speed)
{
    double v = speed, d = hdist_[tick];
    hspeed_[tick] = v;
    for (uint32_t t = tick; t < tick_; t++) {
        const double v1 = v + (haccel_[t] - bias_at(t + 0.5)) * (1.0 - scale_) / cfg_.rate_hz;
        d += (v + v1) / (2.0 * cfg_.rate_hz);
        v = v1;
        hspeed_[t + 1] = v;
        hdist_[t + 1] = d;
    }
    speed_ = v;
    distance_ = d;
}

static double ls_speed_at(const LsSolution &s, double rate, uint32_t tick, double asum)
{
    const double tau = ((double)tick - (double)s.ref_tick) / rate;
    return s.v0 + (asum - s.ref_asum) / rate - s.bias * tau - s.bias_rate * tau * tau / 2.0;
}

void Nav::apply(const LsSolution &s, uint32_t tick, double bias, double bias_rate)
{
    const double v = ls_speed_at(s, cfg_.rate_hz, tick, hasum_[tick]);
    bias_ = bias;
    bias_rate_ = bias_rate;
    bias_tick_ = s.ref_tick;
    reseed(tick, v);
}

bool Nav::solve_last_window(LsSolution &s) const
{
    const size_t want = cfg_.window_s + 1;
    const size_t n = obs_.size() < want ? obs_.size() : want;
    std::vector<Obs> last(obs_.end() - static_cast<long>(n), obs_.end());
    return ls_solve(last, cfg_.rate_hz, cfg_.bias_rate_state, s);
}

void Nav::gps(double z, uint32_t k)
{
    obs_.push_back({k, z, hasum_[k]});
    const double ins = hspeed_[k];
    if (cfg_.strategy == Strategy::Vehicle) {
        vkf_.update(k, hasum_[k], z);
        bias_ = vkf_.bias();
        scale_ = vkf_.scale();
        bias_rate_ = 0.0;
        bias_tick_ = k;
        reseed(k, vkf_.speed());
        return;
    }
    if (cfg_.strategy == Strategy::Rls) {
        if (!rls_started_) {
            rls_started_ = true;
            x_ << z, 0.0;
        } else {
            const double dt = (k - rls_tick_) / cfg_.rate_hz;
            x_(0) += (hasum_[k] - rls_asum_) / cfg_.rate_hz - x_(1) * dt;
            Eigen::Matrix2d F;
            F << 1.0, -dt, 0.0, 1.0;
            P_ = F * P_ * F.transpose() / cfg_.rls_lambda;
            const double r = cfg_.gps_sigma * cfg_.gps_sigma;
            const Eigen::RowVector2d H(1.0, 0.0);
            const double s = (H * P_ * H.transpose())(0, 0) + r;
            const Eigen::Vector2d K = P_ * H.transpose() / s;
            x_ += K * (z - x_(0));
            const Eigen::Matrix2d IKH = Eigen::Matrix2d::Identity() - K * H;
            P_ = IKH * P_ * IKH.transpose() + K * r * K.transpose();
        }
        rls_tick_ = k;
        rls_asum_ = hasum_[k];
        bias_ = x_(1);
        bias_rate_ = 0.0;
        bias_tick_ = k;
        reseed(k, x_(0));
        return;
    }
    if (obs_.size() == 1) {
        reseed(k, z);
        since_ = 0;
        return;
    }
    const bool learning = cfg_.strategy != Strategy::Window && learned_ < 2;
    if (cfg_.strategy == Strategy::Window || learning) {
        if (++since_ < cfg_.window_s) {
            return;
        }
        since_ = 0;
        LsSolution s;
        if (!solve_last_window(s)) {
            return;
        }
        if (!learning) {
            apply(s, k, s.bias, s.bias_rate);
        } else if (learned_ == 0) {
            first_bias_ = s.bias;
            first_rate_ = s.bias_rate;
            apply(s, k, s.bias, s.bias_rate);
            learned_ = 1;
        } else {
            apply(s, k, (first_bias_ + s.bias) / 2.0, (first_rate_ + s.bias_rate) / 2.0);
            learned_ = 2;
        }
        return;
    }
    if (cfg_.strategy == Strategy::OpenLoop) {
        return;
    }
    const double diff = ins - z;
    if (std::fabs(diff) <= cfg_.limit_mps) {
        return;
    }
    resets_++;
    if (cfg_.strategy == Strategy::LimitRelearn) {
        LsSolution s;
        if (solve_last_window(s)) {
            apply(s, k, s.bias, s.bias_rate);
            return;
        }
    } else if (cfg_.strategy == Strategy::LimitNudge) {
        bias_ += cfg_.nudge_gain * diff;
    }
    reseed(k, z);
}

}  // namespace ref
