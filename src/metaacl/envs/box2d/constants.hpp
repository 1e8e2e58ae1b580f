// Constants shared by the Box2D worlds (docs/reference.md §5.1, §5.8; the gym BipedalWalker
// family).
#pragma once

namespace metaacl::box2d {

inline constexpr double kFps = 50.0;
inline constexpr double kScale = 30.0;  // pixels per metre
inline constexpr double kViewportWidth = 600.0;
inline constexpr double kTerrainStep = 14.0 / kScale;  // 0.4667 m
inline constexpr int kTerrainLength = 200;             // in terrain steps
inline constexpr int kTerrainGrass = 10;               // the last steps: success beyond them
inline constexpr int kTerrainStartpad = 20;            // in terrain steps
inline constexpr double kFriction = 2.5;
inline constexpr int kLidarCount = 10;
inline constexpr double kLidarRange = 160.0 / kScale;
inline constexpr double kInitialRandomForce = 5.0;  // |horizontal push| on the hull at spawn
inline constexpr int kVelocityIterations = 6 * 30;
inline constexpr int kPositionIterations = 2 * 30;
inline constexpr int kMaxEpisodeSteps = 2000;
inline constexpr double kMotorsTorqueForPenalty = 80.0;  // the penalty uses the original torque
inline constexpr double kSuccessX = (kTerrainLength - kTerrainGrass) * kTerrainStep;  // 88.67 m

inline constexpr unsigned short kTerrainCategory = 0x0001;
inline constexpr unsigned short kAgentCategory = 0x0020;

}  // namespace metaacl::box2d
