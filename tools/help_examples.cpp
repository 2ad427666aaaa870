#include "help_examples.h"

#include <algorithm>
#include <map>

namespace lsmap::cli {

std::string help_examples(const std::string& command) {
  // Inputs from the repository (data/) or CGAL's demo meshes (scripts/setup.sh),
  // so every example runs from a checkout.
  static const std::map<std::string, std::string> examples = {
      {"map",
       "lsmap map data/e2/m1.off data/e2/m2.off --landmarks data/e2/landmarks.csv --out out/e2\n"
       "  lsmap map cow.off bull.off -l data/demo/cow_bull_landmarks.csv -o out/demo --pictures\n"
       "  lsmap map a.obj b.obj -l a.pp b.pp -o out/ab --mode paper --iterations 5"},
      {"transfer",
       "lsmap transfer --map out/e2 --field f.csv --out g.csv\n"
       "  lsmap transfer --map out/e2 --colors --out m2_coloured.ply --method basis\n"
       "  lsmap transfer --map out/e2 --from 2 --uv --out m1_textured.obj"},
      {"morph", "lsmap morph data/e2/m1.off out/e2/m1_as_m2.obj --frames 10 --out out/morph"},
      {"eval",
       "lsmap eval out/e2/m1_as_m2.obj data/e2/m2.off --gt identity\n"
       "  lsmap eval m1_as_m2.obj B.off --gt A_B.txt --gt-format dense --gt-base 1 --out "
       "eval.json"},
      {"lsmesh",
       "lsmap lsmesh data/e2/m1.off --constraints 10,100,500 --out out/ls/m1.obj --report r.json"},
      {"render",
       "lsmap render data/e2/m1.off --out m1.png\n"
       "  lsmap render --map out/e2 --out figure_6_2.png"},
      {"check", "lsmap check data/e2/m1.off\n  lsmap check horse.ply --json"},
      {"pick",
       "lsmap pick data/e2/m1.off data/e2/m2.off\n"
       "  lsmap pick data/e2/m1.off data/e2/m2.off --landmarks data/e2/landmarks.csv --port 8080"},
  };
  const auto it = examples.find(command);
  return it == examples.end() ? std::string() : "Examples:\n  " + it->second + "\n";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string closest_command(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 3;  // suggest only within 2 edits
  for (const std::string& name : names) {
    const std::size_t d = edit_distance(typed, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

}  // namespace lsmap::cli
