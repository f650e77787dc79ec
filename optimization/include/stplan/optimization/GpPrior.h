#pragma once

#include <Eigen/Core>

namespace stplan::optimization
{
/** \brief The constant-velocity Gaussian-process prior (white noise on acceleration) over support states
    xi = (p, v) in R^4 (position in m, velocity in m/s), as docs/DESIGN.md Section 5 and Zhu et al. Eq. (5)-(9) write
   it:

        Phi(dt) = [[I, dt I], [0, I]],
        Q(dt)   = [[dt^3/3 Qc, dt^2/2 Qc], [dt^2/2 Qc, dt Qc]],
        e_i     = Phi(dt) xi_{i-1} - xi_i,            cost 1/2 e_i^T Q(dt)^-1 e_i.

    Qc is the power-spectral density of the acceleration noise (m^2/s^3, symmetric positive definite): a smaller Qc
    makes accelerations dearer, so trajectories come out smoother and hold less tightly to the front end's path.
    The prior's cost of a motion with constant acceleration a over dt is 1/2 a^T Qc^-1 a dt (to first order), so
    the prior is a discretised integral of squared acceleration.

    @par External documentation
    T. Barfoot, C. H. Tong, S. Sarkka, Batch Continuous-Time Trajectory Estimation as Exactly Sparse Gaussian
    Process Regression, RSS 2014; M. Mukadam et al., Continuous-time Gaussian process motion planning via
    probabilistic inference, IJRR 2018 (GPMP2). */
class GpPrior
{
public:
    using Vector4 = Eigen::Matrix<double, 4, 1>;
    using Matrix4 = Eigen::Matrix<double, 4, 4>;

    /** \brief qc: the power-spectral density, symmetric positive definite (m^2/s^3). Throws stplan::world::Exception
        otherwise. */
    explicit GpPrior(const Eigen::Matrix2d &qc);
    /** \brief The isotropic prior Qc = qc I, qc > 0 (m^2/s^3). */
    explicit GpPrior(double qc);

    const Eigen::Matrix2d &qc() const { return qc_; }

    /** \brief Phi(dt), the state transition over dt seconds. */
    static Matrix4 transition(double dt);
    /** \brief Q(dt), the covariance the white noise accumulates over dt > 0 seconds. */
    Matrix4 covariance(double dt) const;
    /** \brief Q(dt)^-1 in closed form: [[12/dt^3, -6/dt^2], [-6/dt^2, 4/dt]] (x) Qc^-1. */
    Matrix4 information(double dt) const;
    /** \brief W with W^T W = Q(dt)^-1 (upper triangular): r = W e is the whitened residual, |r|^2 = e^T Q^-1 e. */
    Matrix4 whitening(double dt) const;

    /** \brief e = Phi(dt) previous - next. */
    static Vector4 error(const Vector4 &previous, const Vector4 &next, double dt);
    /** \brief 1/2 e^T Q(dt)^-1 e, the prior's negative log-likelihood (up to a constant). */
    double cost(const Vector4 &previous, const Vector4 &next, double dt) const;

private:
    Eigen::Matrix2d qc_;
    Eigen::Matrix2d qcInverse_;
};
}  // namespace stplan::optimization
