// libFuzzer harness: lsmap::read_landmarks_csv (index base 0 and 1) on arbitrary bytes.
#include <sstream>

#include "fuzz_common.h"
#include "landmark_meshes.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/validate.h"

namespace {

void check(const lsmap::RawLandmarks& raw) {
  for (const auto& r : raw) {
    if (r.src.kind != lsmap::RawPoint::Kind::vertex || r.dst.kind != lsmap::RawPoint::Kind::vertex)
      lsmap_fuzz::violation("CSV gave a non-vertex side");
    if (r.src.vertex < 0 || r.dst.vertex < 0)
      lsmap_fuzz::violation("CSV gave a negative vertex index");
  }
}


/// Resolves and validates parsed landmarks on the fixed meshes: only lsmap::Error may escape.
void resolve_and_validate(const lsmap::RawLandmarks& raw, const std::string& source) {
  lsmap::ResolveReport report;
  const lsmap::Landmarks lm = lsmap::resolve_landmarks(raw, lsmap_fuzz::landmark_m1(),
                                                       lsmap_fuzz::landmark_m2(), source, {}, &report);
  lsmap::validate_landmarks(lm, lsmap_fuzz::landmark_m1(), lsmap_fuzz::landmark_m2(), source,
                            lsmap::ComponentPolicy::pin, report.elements);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = lsmap_fuzz::as_string(data, size);
  const std::string source = "fuzz.csv";
  for (lsmap::Index base : {0, 1}) {
    lsmap_fuzz::expect_parse_or_input_error(source, [&] {
      std::istringstream in(text);
      const lsmap::RawLandmarks raw = lsmap::read_landmarks_csv(in, source, base);
      check(raw);
      resolve_and_validate(raw, source);
    });
  }
  return 0;
}
