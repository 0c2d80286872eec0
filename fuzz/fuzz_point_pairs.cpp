// libFuzzer target: point-pair CSV reader (pickopt::calibration::parse_point_pairs, calibration/src/point_pairs_io.cpp),
// in metres and millimetres, plus the camera-row reader of `pickopt transform` (parse_camera_rows), which shares
// the same table reader, in both header-less layouts.
#include "fuzz_common.hpp"
#include "pickopt/calibration/point_pairs.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cal = pickopt::calibration;
  using pickopt_fuzz::require;
  const std::string text = pickopt_fuzz::as_text(data, size);
  for (const cal::LengthUnit unit : {cal::LengthUnit::Metre, cal::LengthUnit::Millimetre}) {
    pickopt_fuzz::expect_clean(
        [&] {
          const cal::PointPairs p = cal::parse_point_pairs(text, "fuzz-pairs.csv", unit);
          require(p.size() >= 3, "at least 3 pairs");
          require(p.base.cols() == p.camera.cols() && p.lines.size() == p.size(), "one camera, base point and line per pair");
          require(p.camera.allFinite() && p.base.allFinite(), "points finite");
          const cal::PointPairs q = p.without(0);
          require(q.size() + 1 == p.size(), "without() drops one pair");
        },
        kKnown);
    for (const auto kind : {cal::CameraRows::Kind::CameraPoint, cal::CameraRows::Kind::PixelDepth}) {
      pickopt_fuzz::expect_clean(
          [&] {
            const cal::CameraRows r = cal::parse_camera_rows(text, "fuzz-rows.csv", unit, kind);
            require(r.values.cols() > 0 && r.lines.size() == static_cast<std::size_t>(r.values.cols()), "one line per row");
            require(r.values.allFinite(), "values finite");
            if (r.kind == cal::CameraRows::Kind::PixelDepth)
              for (Eigen::Index i = 0; i < r.values.cols(); ++i) require(r.values(2, i) > 0, "depth > 0");
          },
          kKnown);
    }
  }
  return 0;
}
