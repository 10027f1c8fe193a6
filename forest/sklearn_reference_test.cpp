#include "forest/sklearn_reference.h"

#include <vector>

#include <gtest/gtest.h>

namespace posebench::forest {
namespace {

// Two classes told apart by the sign of feature 1 of 3 (the others are a fixed pattern).
void Separable(int n, std::vector<float>& rows, std::vector<int32_t>& labels) {
  for (int i = 0; i < n; ++i) {
    const int32_t label = i % 2;
    labels.push_back(label);
    rows.push_back(static_cast<float>(i % 7));
    rows.push_back((label == 1 ? 1.0f : -1.0f) * (1.0f + static_cast<float>(i % 5)));
    rows.push_back(static_cast<float>((i * 13) % 11));
  }
}

TEST(ScikitLearnReference, LearnsASeparableProblemOrSaysWhyItCannot) {
  std::vector<float> train_rows, test_rows;
  std::vector<int32_t> train_labels, test_labels;
  Separable(400, train_rows, train_labels);
  Separable(100, test_rows, test_labels);
  ScikitLearnOptions options;
  options.trees = 3;
  options.max_depth = 4;
  options.max_features = 2;
  options.n_jobs = 1;
  const ScikitLearnSummary s =
      RunScikitLearnForest(train_rows, train_labels, test_rows, test_labels, 3, options);
  if (!s.available) GTEST_SKIP() << s.reason;
  EXPECT_FALSE(s.version.empty());
  EXPECT_GT(s.accuracy, 0.99);
  EXPECT_GE(s.train_s, 0.0);
  EXPECT_EQ(s.n_jobs, 1);
  EXPECT_EQ(s.criterion, "entropy");
}

TEST(ScikitLearnReference, AMissingInterpreterIsReportedNotThrown) {
  std::vector<float> rows;
  std::vector<int32_t> labels;
  Separable(10, rows, labels);
  ScikitLearnOptions options;
  options.python = "/nonexistent/python3";
  const ScikitLearnSummary s = RunScikitLearnForest(rows, labels, rows, labels, 3, options);
  EXPECT_FALSE(s.available);
  EXPECT_NE(s.reason.find("/nonexistent/python3"), std::string::npos) << s.reason;
}

}  // namespace
}  // namespace posebench::forest
