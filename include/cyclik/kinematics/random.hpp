#pragma once

#include <cstdint>
#include <random>

#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// The random number generator every randomized algorithm takes explicitly. Seed it; the same
/// seed gives the same sequence on every platform (the distributions below are cyclik's own,
/// not the implementation-defined std:: ones).
using Rng = std::mt19937_64;

/// Uniform in [lower, upper).
double uniformReal(Rng& rng, double lower, double upper);

/// A configuration uniform in the limits; continuous variables uniform in [-pi, pi).
/// @throws std::invalid_argument if q.size() != model.nq().
void randomConfiguration(const KinematicModel& model, Rng& rng, Eigen::Ref<VectorXd> q);
VectorXd randomConfiguration(const KinematicModel& model, Rng& rng);

}  // namespace cyclik
