// A downstream program linking lsmap::engine from an installed tree.
#include <cstdio>
#include <lsmap/mesh/mesh.h>

int main() {
  lsmap::Points v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  lsmap::Triangles f(1, 3);
  f << 0, 1, 2;
  const lsmap::Mesh m(v, f);
  if (m.area() != 0.5) {
    std::printf("unexpected area %g\n", m.area());
    return 1;
  }
  std::printf("consumer ok: %d vertices\n", m.num_vertices());
  return 0;
}
