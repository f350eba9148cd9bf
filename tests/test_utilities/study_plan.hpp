// The check every study's integration test makes of the study's declared plan (StudyInfo's
// planned_runs and planned_simulated_s, the total and ETA of `reproduce`'s progress lines) against
// what the run just made: a study whose cases change must change its plan with them.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "uvtrack/study/study.hpp"

namespace uvtrack::testing {

inline void ExpectPlanMatches(const study::StudyOutcome& o) {
  const study::StudyInfo* info = nullptr;
  const auto studies = study::ListStudies();
  for (const auto& s : studies) {
    if (s.name == o.study) info = &s;
  }
  ASSERT_NE(info, nullptr) << o.study;
  EXPECT_EQ(o.simulations, info->planned_runs) << o.study << ": update planned_runs in src/study/study.cpp";
  EXPECT_NEAR(o.simulated_seconds, info->planned_simulated_s, 1e-9 * std::max(1.0, o.simulated_seconds))
      << o.study << ": update planned_simulated_s in src/study/study.cpp";
  EXPECT_GE(o.simulations, o.runs);
}

}  // namespace uvtrack::testing
