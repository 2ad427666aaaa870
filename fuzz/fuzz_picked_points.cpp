// libFuzzer harness: lsmap::read_picked_points (MeshLab .pp) on arbitrary bytes,
// then pair_picked_points of the result with itself.
#include <sstream>

#include "fuzz_common.h"
#include "lsmap/landmarks/landmark_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.pp";
  lsmap_fuzz::expect_parse_or_input_error(source, [&] {
    std::istringstream in(lsmap_fuzz::as_string(data, size));
    const lsmap::PickedPoints points = lsmap::read_picked_points(in, source);
    const lsmap::RawLandmarks raw = lsmap::pair_picked_points(points, points);
    std::size_t active = 0;
    for (const auto& p : points.points) active += p.active ? 1 : 0;
    if (raw.size() != active) lsmap_fuzz::violation("pairing a .pp file with itself lost points");
  });
  return 0;
}
