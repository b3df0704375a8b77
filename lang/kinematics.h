#pragma once
// Forward kinematics lowered into the expression DAG: position(q) and frame(q, k) of a
// RobotModel become scalar DAG nodes (joints not in the task are fixed at 0). DH models and
// URDF chains alike: constant transforms are folded at load time, each joint's rotation is
// expanded into constant coefficients times cos and sin of its angle, and structural zeros
// never reach the tape.

#include <array>
#include <span>

#include "lang/dag.h"
#include "lang/robot_model.h"

namespace lc::lang {

/// cos and sin of a constant angle, exact (0, +-1) at multiples of 90 degrees so that the
/// common alpha = 0, +-90 deg (and URDF rpy in quarter turns) cost no operations after folding
/// (and cos(pi/2) is not the 6e-17 that std::cos gives).
void constantTrig(double angle, double* c, double* s);

/// 4x4 homogeneous transform as 16 nodes, row-major.
using FrameNodes = std::array<NodeId, 16>;

/// Transform of frame k (0 = base, k = after joint k) given one node per robot joint (pass
/// constant 0 nodes for joints that do not move). For a URDF chain frame k < n is the child
/// link of moving joint k and frame n the tip link (the fixed joints after joint n included).
FrameNodes lowerFrame(Dag& dag, const RobotModel& robot, std::span<const NodeId> joint_angles,
                      int k);
/// Origin of the last frame (mm): the tip link for a URDF chain.
std::array<NodeId, 3> lowerPosition(Dag& dag, const RobotModel& robot,
                                    std::span<const NodeId> joint_angles);

/// Plain double forward kinematics (same conventions) for tests and tools.
std::array<double, 16> frameOf(const RobotModel& robot, std::span<const double> joint_angles,
                               int k);
std::array<double, 3> positionOf(const RobotModel& robot, std::span<const double> joint_angles);

}  // namespace lc::lang
