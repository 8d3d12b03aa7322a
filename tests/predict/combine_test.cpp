// Weighted median and mean of descriptors, by hand.
#include "mopred/predict/combine.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace mopred {
namespace {

TEST(combine, WeightedMedianByHand) {
  const std::vector<double> v = {3.0, 1.0, 2.0};
  EXPECT_EQ(weighted_median(v, std::vector<double>{1, 1, 1}), 2.0);
  // Weights 3, 2, 1 on 3, 1, 2: cumulative in value order 1 -> 2, 2 -> 3 (exactly half of 6), so
  // the mean of 2 and the next value 3.
  EXPECT_EQ(weighted_median(v, std::vector<double>{3, 2, 1}), 2.5);
  EXPECT_EQ(weighted_median(std::vector<double>{1.0, 2.0}, std::vector<double>{1, 1}), 1.5);
  EXPECT_EQ(weighted_median(std::vector<double>{5.0, 1.0, 9.0}, std::vector<double>{5, 4, 3}), 5.0);
  EXPECT_EQ(weighted_median(std::vector<double>{5.0, 1.0, 9.0}, std::vector<double>{0, 0, 3}), 9.0);
  EXPECT_THROW((void)weighted_median(std::vector<double>{}, std::vector<double>{}), ParameterError);
  EXPECT_THROW((void)weighted_median(std::vector<double>{1.0}, std::vector<double>{0}), ParameterError);
  EXPECT_THROW((void)weighted_median(std::vector<double>{1.0}, std::vector<double>{-1}), ParameterError);
  EXPECT_THROW((void)weighted_median(std::vector<double>{std::nan("")}, std::vector<double>{1}), ParameterError);
}

Descriptor make(double base) {
  Descriptor d;
  d.linkage_id = "x";
  d.linkage_version = 1;
  d.coefficients = Eigen::MatrixXd::Constant(4, 2, base);
  d.coefficients(1, 1) = 10 * base;
  d.link_lengths_m = {base, 2 * base};
  d.anchors = {Vec3::Constant(base)};
  d.start = Vec3::Constant(-base);
  d.target = Vec3::Constant(base);
  d.duration_s = base;
  d.rate_hz = 50.0 + base;
  return d;
}

TEST(combine, DescriptorsValueByValue) {
  const Descriptor a = make(1.0), b = make(2.0), c = make(4.0);
  const std::vector<const Descriptor*> ds = {&a, &b, &c};
  const std::vector<double> w = {3, 2, 1};
  const Descriptor mean = combine_descriptors(ds, w, Average::WeightedMean);
  const double expect = (3 * 1.0 + 2 * 2.0 + 1 * 4.0) / 6.0;
  EXPECT_DOUBLE_EQ(mean.coefficients(0, 0), expect);
  EXPECT_DOUBLE_EQ(mean.coefficients(1, 1), 10 * expect);
  EXPECT_DOUBLE_EQ(mean.duration_s, expect);
  EXPECT_DOUBLE_EQ(mean.anchors[0].x(), expect);
  EXPECT_DOUBLE_EQ(mean.link_lengths_m[1], 2 * expect);
  EXPECT_EQ(mean.rate_hz, 54.0) << "the largest rate";
  EXPECT_EQ(mean.frame_count, static_cast<int>(std::lround(expect * 54.0)) + 1);
  const Descriptor med = combine_descriptors(ds, w, Average::WeightedMedian);
  EXPECT_EQ(med.coefficients(0, 0), 1.5);  // cumulative 3 of 6 at value 1: mean of 1 and 2
  EXPECT_EQ(med.start.x(), -1.5);
  Descriptor other = make(1.0);
  other.coefficients.resize(5, 2);
  other.coefficients.setZero();
  const std::vector<const Descriptor*> bad = {&a, &other};
  EXPECT_THROW((void)combine_descriptors(bad, std::vector<double>{1, 1}, Average::WeightedMean), ParameterError);
  Descriptor lk = make(1.0);
  lk.linkage_id = "y";
  const std::vector<const Descriptor*> bad2 = {&a, &lk};
  EXPECT_THROW((void)combine_descriptors(bad2, std::vector<double>{1, 1}, Average::WeightedMean), ParameterError);
}

// The column-wise median of combine_descriptors (all coefficients at once, no sorting) equals
// weighted_median value by value: random counts of descriptors (1 to 20, so both the fast path
// and the sorting one for more than 16), values from a small set (many ties, exact halves) or
// spread, and triangular, equal or random weights.
RC_GTEST_PROP(combine, MedianOfCoefficientsEqualsWeightedMedianPerValue, ()) {
  const int n = *rc::gen::inRange(1, 21);
  const int rows = *rc::gen::inRange(4, 9), cols = *rc::gen::inRange(1, 40);
  const bool ties = *rc::gen::arbitrary<bool>();
  const int scheme = *rc::gen::inRange(0, 3);
  std::vector<Descriptor> ds(static_cast<std::size_t>(n), make(1.0));
  for (Descriptor& d : ds) {
    d.coefficients.resize(rows, cols);
    for (Eigen::Index i = 0; i < d.coefficients.size(); ++i)
      d.coefficients.data()[i] = ties ? static_cast<double>(*rc::gen::inRange(-2, 3))
                                      : *rc::gen::inRange(-100000, 100000) * 1e-3;
  }
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    w[static_cast<std::size_t>(i)] = scheme == 0 ? n - i : scheme == 1 ? 1.0 : *rc::gen::inRange(1, 1000) * 0.01;
  std::vector<const Descriptor*> ptr;
  for (const Descriptor& d : ds) ptr.push_back(&d);
  const Descriptor med = combine_descriptors(ptr, w, Average::WeightedMedian);
  std::vector<double> column(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < med.coefficients.size(); ++i) {
    for (int j = 0; j < n; ++j) column[static_cast<std::size_t>(j)] = ds[static_cast<std::size_t>(j)].coefficients.data()[i];
    RC_ASSERT(med.coefficients.data()[i] == weighted_median(column, w));
  }
}

}  // namespace
}  // namespace mopred
