#pragma once
// The constants of Gymnasium's car_racing.py and car_dynamics.py (see shared/spec/carracing.md §2, §5).
// Expressions are kept in Python's evaluation order so the doubles round identically.
#include <numbers>

namespace kerb::env {

inline constexpr int kStateW = 96, kStateH = 96;
inline constexpr int kVideoW = 600, kVideoH = 400;
inline constexpr int kWindowW = 1000, kWindowH = 800;
inline constexpr double kScale = 6.0;
inline constexpr double kTrackRad = 900 / kScale;
inline constexpr double kPlayfield = 2000 / kScale;
inline constexpr int kFps = 50;
inline constexpr double kZoom = 2.7;
inline constexpr double kTrackDetailStep = 21 / kScale;
inline constexpr double kTrackTurnRate = 0.31;
inline constexpr double kTrackWidth = 40 / kScale;
inline constexpr double kBorder = 8 / kScale;
inline constexpr int kBorderMinCount = 4;
inline constexpr double kGrassDim = kPlayfield / 20.0;
inline constexpr int kCheckpoints = 12;
inline constexpr int kVelocityIterations = 6 * 30;
inline constexpr int kPositionIterations = 2 * 30;
inline constexpr int kMaxEpisodeSteps = 1000;
inline constexpr double kPi = std::numbers::pi;

// car_dynamics.py
inline constexpr double kSize = 0.02;
inline constexpr double kEnginePower = 100000000 * kSize * kSize;
inline constexpr double kWheelMomentOfInertia = 4000 * kSize * kSize;
inline constexpr double kFrictionLimit = 1000000 * kSize * kSize;
inline constexpr double kWheelR = 27;
inline constexpr double kWheelW = 14;

// numpy's sign: 0 only at exactly 0 (EnvPool's port treats |x| <= 1e-8 as 0; Gymnasium does not).
inline double np_sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

struct Rgb {
  double r = 0, g = 0, b = 0;
};
inline constexpr Rgb kRoadColor{102, 102, 102};
inline constexpr Rgb kBgColor{102, 204, 102};
inline constexpr Rgb kGrassColor{102, 230, 102};

}  // namespace kerb::env
