// libFuzzer harness: lsmap::read_landmarks_json on arbitrary bytes.
#include <sstream>

#include "fuzz_common.h"
#include "landmark_meshes.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/validate.h"

namespace {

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
  const std::string source = "fuzz.json";
  lsmap_fuzz::expect_parse_or_input_error(source, [&] {
    std::istringstream in(lsmap_fuzz::as_string(data, size));
    const lsmap::RawLandmarks raw = lsmap::read_landmarks_json(in, source);
    for (const auto& r : raw) {
      for (const lsmap::RawPoint* p : {&r.src, &r.dst}) {
        if (p->kind == lsmap::RawPoint::Kind::vertex && p->vertex < 0)
          lsmap_fuzz::violation("JSON gave a negative vertex index");
        if (p->kind == lsmap::RawPoint::Kind::face && p->face < 0)
          lsmap_fuzz::violation("JSON gave a negative face index");
      }
    }
    resolve_and_validate(raw, source);
  });
  return 0;
}
