# Sourced by bench/run_experiments.sh and bench/table_6_3.sh: the inputs of
# the thesis' experiments E1-E4 (Table 6.2). Needs `here`, `build` and `shared`;
# generates the E3/E4 meshes (and their ground-truth maps) into
# .cache/experiments if missing, and defines the associative arrays m1, m2, lm
# (meshes and landmark file per experiment) and gt (ground-truth map, E3/E4).
cache="$here/.cache/experiments"
[[ -f "$cache/e3/m1.ply" && -f "$cache/e4/m1.ply" && -f "$cache/e3/ground_truth.txt" ]] ||
  "$build/tools/experiments/lsmap-experiments" all --out "$cache" --data "$shared" --quiet

declare -A m1 m2 lm gt
m1[e1]="$shared/paper/cow.obj";  m2[e1]="$shared/paper/horse.ply"; lm[e1]="$here/data/e1/cow_horse_landmarks.csv"
m1[e2]="$here/data/e2/m1.off";   m2[e2]="$here/data/e2/m2.off";    lm[e2]="$here/data/e2/landmarks.csv"
m1[e3]="$cache/e3/m1.ply";       m2[e3]="$cache/e3/m2.ply";        lm[e3]="$cache/e3/landmarks.csv"
m1[e4]="$cache/e4/m1.ply";       m2[e4]="$cache/e4/m2.ply";        lm[e4]="$cache/e4/landmarks.csv"
gt[e3]="$cache/e3/ground_truth.txt"; gt[e4]="$cache/e4/ground_truth.txt"
