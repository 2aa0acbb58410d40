// Unit and fixed-seed property tests for libanim/track/hermite: the one cubic Hermite basis.
#include "libanim/track/hermite.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace anim {
namespace {

constexpr unsigned kSeed = 20261222u;

template <class T>
T blend(const HermiteWeights<T>& h, T v0, T b0, T v1, T a1) {
  return h.v0 * v0 + h.b0 * b0 + h.v1 * v1 + h.a1 * a1;
}

TEST(Hermite, EndsAreTheValuesAndTheirSlopesTheTangents) {
  const double td = 0.4;
  EXPECT_EQ(blend(hermite_weights(0.0, td), 2.0, 5.0, -1.0, 7.0), 2.0);
  EXPECT_EQ(blend(hermite_weights(1.0, td), 2.0, 5.0, -1.0, 7.0), -1.0);
  // Tangents are per second: the slope at the start is b0, at the end a1.
  EXPECT_NEAR(blend(hermite_derivative_weights(0.0, td), 2.0, 5.0, -1.0, 7.0), 5.0, 1e-12);
  EXPECT_NEAR(blend(hermite_derivative_weights(1.0, td), 2.0, 5.0, -1.0, 7.0), 7.0, 1e-12);
  EXPECT_EQ(blend(hermite_weights(0.0f, 0.4f), 2.0f, 5.0f, -1.0f, 7.0f), 2.0f);
  EXPECT_EQ(blend(hermite_weights(1.0f, 0.4f), 2.0f, 5.0f, -1.0f, 7.0f), -1.0f);
}

TEST(Hermite, ReproducesEveryCubicFromItsEndValuesAndSlopes) {
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> coefficient(-3.0, 3.0), span(0.01, 5.0), unit(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double c0 = coefficient(rng), c1 = coefficient(rng), c2 = coefficient(rng), c3 = coefficient(rng);
    const double t0 = coefficient(rng), td = span(rng);
    const auto f = [&](double t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
    const auto df = [&](double t) { return c1 + t * (2 * c2 + t * 3 * c3); };
    const double u = unit(rng), t = t0 + u * td;
    const double value = blend(hermite_weights(u, td), f(t0), df(t0), f(t0 + td), df(t0 + td));
    const double slope = blend(hermite_derivative_weights(u, td), f(t0), df(t0), f(t0 + td), df(t0 + td));
    const double scale = 1 + std::fabs(t0) + td;
    ASSERT_NEAR(value, f(t), 1e-10 * scale * scale * scale) << "case " << i;
    ASSERT_NEAR(slope, df(t), 1e-9 * scale * scale * scale / td) << "case " << i;
  }
}

TEST(Hermite, FloatWeightsAreTheDoubleOnesRounded) {
  std::mt19937 rng(kSeed + 1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), span(0.01f, 5.0f);
  for (int i = 0; i < 1000; ++i) {
    const float u = unit(rng), td = span(rng);
    const HermiteWeights<float> f = hermite_weights(u, td);
    const HermiteWeights<double> d = hermite_weights(double(u), double(td));
    ASSERT_NEAR(f.v0, d.v0, 1e-6) << "case " << i;
    ASSERT_NEAR(f.b0, d.b0, 1e-6 * td) << "case " << i;
    ASSERT_NEAR(f.v1, d.v1, 1e-6) << "case " << i;
    ASSERT_NEAR(f.a1, d.a1, 1e-6 * td) << "case " << i;
  }
}

}  // namespace
}  // namespace anim
