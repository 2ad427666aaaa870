// libFuzzer harness: lsmap::read_obj on arbitrary bytes (see fuzz_common.h).
#include "fuzz_common.h"
#include "lsmap/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static lsmap_fuzz::MemFile file;
  const std::string& path = file.write(data, size);
  lsmap_fuzz::expect_parse_or_input_error(path, [&] {
    lsmap::MeshReadInfo info;
    const lsmap::Mesh mesh = lsmap::read_obj(path, &info);
    lsmap_fuzz::check_mesh(mesh);
  });
  return 0;
}
