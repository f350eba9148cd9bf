#include "uvtrack/output/plot_thinning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uvtrack/common/error.hpp"

namespace uvtrack::output {

namespace {
bool IsPathColumn(const std::string& name) {
  for (const char* c : {"x", "y", "z", "ref.x", "ref.y", "ref.z"}) {
    if (name == c) return true;
  }
  return false;
}
}  // namespace

StreamingPlotThinner::StreamingPlotThinner(std::size_t expected_rows, std::size_t max_points)
    : max_points_(max_points) {
  if (max_points < 4) throw Error("StreamingPlotThinner: max_points must be >= 4");
  if (expected_rows > max_points) {
    const std::size_t buckets = max_points / 2;
    bucket_ = (expected_rows + buckets - 1) / buckets;
  }
}

void StreamingPlotThinner::Add(const sim::Log& chunk) {
  if (names_.empty()) {
    names_ = chunk.names();
    const std::size_t nc = names_.size();
    UVTRACK_CHECK(nc > 0 && names_[0] == "t", "StreamingPlotThinner: the first column must be t");
    path_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) path_[c] = IsPathColumn(names_[c]);
    out_.assign(nc, {});
    for (auto& o : out_) o.reserve(max_points_);
    first_.assign(nc, 0.0);
    last_.assign(nc, 0.0);
    min_.assign(nc, 0.0);
    max_.assign(nc, 0.0);
    imin_.assign(nc, 0);
    imax_.assign(nc, 0);
    nan_.assign(nc, false);
  }
  UVTRACK_CHECK(chunk.names() == names_, "StreamingPlotThinner: a chunk with other columns");
  const std::size_t nc = names_.size();
  for (std::size_t r = 0; r < chunk.rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = chunk.column(static_cast<int>(c))[r];
      if (count_ == 0) {
        first_[c] = min_[c] = max_[c] = v;
        imin_[c] = imax_[c] = 0;
        nan_[c] = std::isnan(v);
      } else {
        if (std::isnan(v)) nan_[c] = true;
        if (v < min_[c]) {
          min_[c] = v;
          imin_[c] = count_;
        }
        if (v > max_[c]) {
          max_[c] = v;
          imax_[c] = count_;
        }
      }
      last_[c] = v;
    }
    if (++count_ == bucket_) Emit();
  }
}

void StreamingPlotThinner::Emit() {
  if (count_ == 0) return;
  const std::size_t nc = names_.size();
  if (count_ == 1) {
    for (std::size_t c = 0; c < nc; ++c) out_[c].push_back(first_[c]);
  } else {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t c = 0; c < nc; ++c) {
      if (c == 0 || path_[c]) {
        out_[c].push_back(first_[c]);
        out_[c].push_back(last_[c]);
      } else if (nan_[c]) {
        out_[c].push_back(nan);
        out_[c].push_back(nan);
      } else if (imin_[c] <= imax_[c]) {
        out_[c].push_back(min_[c]);
        out_[c].push_back(max_[c]);
      } else {
        out_[c].push_back(max_[c]);
        out_[c].push_back(min_[c]);
      }
    }
  }
  count_ = 0;
}

sim::Log StreamingPlotThinner::Finish() {
  Emit();
  return sim::Log::FromColumns(names_, std::move(out_));
}

}  // namespace uvtrack::output
