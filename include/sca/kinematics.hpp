#pragma once
/// @file
/// Forward kinematics (2): the pose of every link frame in the world, and volumes' generating
/// points in the world. One implementation (core/kinematics.cpp), shared by both pipelines, tools
/// and tests; a cycle runs it once and hands the poses to the dynamics (dynamics.hpp).

#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sca/model.hpp"

namespace sca {

/// X_WL[k] = pose of link k in the world for configuration q (depth-first single pass).
/// @pre q.size() == model.dof(), X_WL.size() == model.kinematics.links.size().
void computeLinkPoses(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                      std::span<Eigen::Isometry3d> X_WL);

/// Motion of a joint: the pose of the child link frame in the joint frame for joint value q.
Eigen::Isometry3d jointMotion(const Joint& joint, double q);

class DynamicsBackend;  // sca/dynamics.hpp

/// The dynamics at q from the caller's forward kinematics, as a cycle runs it (2): computes
/// X_WL = computeLinkPoses(model, q) into the caller's buffer, then
/// dynamics.setConfiguration(q, X_WL). Allocates nothing itself (whether the backend does:
/// DynamicsBackend::allocationFree()); X_WL holds the poses afterwards, for the distance queries
/// of the same q.
/// @pre as computeLinkPoses; dynamics was made for model.
void setDynamicsConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              std::span<Eigen::Isometry3d> X_WL, DynamicsBackend& dynamics);

}  // namespace sca
