#!/usr/bin/env bash
# Downloads the external test corpus listed in data/MANIFEST.md into DIR and
# checks every file's sha256 against the manifest.
#
#   scripts/fetch_corpus.sh [DIR]        # default ../shared/data beside the checkout
#   LSMAP_TEST_DATA=DIR ctest --test-dir build -L corpus
#
# Needs internet access to github.com and Python 3 (the SHREC'19 shapes also need
# SciPy to read MATLAB .mat files: apt-get install python3-scipy). Files already in
# DIR with the right sha256 are kept; a mismatch after download is reported and the
# script exits 1. It has never been run from the machines this project is built on
# (they reach package registries only), so the download step is untested there;
# the manifest's sha256s were computed from the corpus those machines hold.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dest=${1:-$here/../shared/data}
mkdir -p "$dest"
exec python3 - "$here/data/MANIFEST.md" "$dest" <<'PY'
import hashlib, io, os, re, sys, tarfile, urllib.request, zipfile

manifest, dest = sys.argv[1], sys.argv[2]
row = re.compile(r'^\| `([^`]+)` \| (\S+) @ ([0-9a-f]+) \| `([^`]+)` \| (file|member|mat) \| '
                 r'\S+ \| (\d+) \| `([0-9a-f]{64})` \|$')
rows = [m.groups() for m in map(row.match, open(manifest, encoding='utf-8')) if m]
if not rows:
    sys.exit(f'fetch_corpus: no rows in {manifest}')
cache = {}

def fetch(repo, commit, path):
    url = f'https://github.com/{repo}/raw/{commit}/{path}'
    if url not in cache:
        print(f'  GET {url}', flush=True)
        with urllib.request.urlopen(url, timeout=120) as r:
            cache[url] = r.read()
    return cache[url]

def strip_note(path):
    return re.sub(r' \([^)]*\)$', '', path)

def member(archive, name, blob):
    if archive.endswith('.zip'):
        return zipfile.ZipFile(io.BytesIO(blob)).read(name)
    with tarfile.open(fileobj=io.BytesIO(blob)) as t:
        return t.extractfile(name).read()

def from_mat(blob, what):
    import scipy.io  # only the SHREC'19 rows need it
    mat = scipy.io.loadmat(io.BytesIO(blob), squeeze_me=True, struct_as_record=False)
    if 'smpl_matches' in what:
        return ''.join(f'{int(v)}\n' for v in mat['smpl_matches']).encode()
    shape = mat['Shape_df']
    v, t = shape.VERT, shape.TRIV.astype(int) - 1
    lines = ['OFF', f'{len(v)} {len(t)} 0']
    lines += [' '.join(repr(float(c)) for c in p) for p in v]
    lines += ['3 ' + ' '.join(str(i) for i in f) for f in t]
    return ('\n'.join(lines) + '\n').encode()

bad = 0
for name, repo, commit, path, how, size, sha in rows:
    out = os.path.join(dest, name)
    if os.path.exists(out) and hashlib.sha256(open(out, 'rb').read()).hexdigest() == sha:
        continue
    print(name, flush=True)
    if how == 'file':
        data = fetch(repo, commit, strip_note(path))
    elif how == 'member':
        archive, inner = strip_note(path).split(' -> member ')
        data = member(archive, inner, fetch(repo, commit, archive))
    else:
        data = from_mat(fetch(repo, commit, path.split(',')[0]), path)
    got = hashlib.sha256(data).hexdigest()
    if got != sha:
        print(f'fetch_corpus: {name}: sha256 {got}, the manifest says {sha}', file=sys.stderr)
        bad += 1
        continue
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out + '.part', 'wb') as f:
        f.write(data)
    os.replace(out + '.part', out)
print(f'fetch_corpus: {len(rows) - bad} of {len(rows)} files in {dest}')
sys.exit(1 if bad else 0)
PY
